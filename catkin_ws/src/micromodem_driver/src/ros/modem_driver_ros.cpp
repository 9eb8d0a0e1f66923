#include "micromodem_driver/ros/modem_driver_ros.h"

#include <std_msgs/String.h>

#include <algorithm>
#include <set>
#include <stdexcept>
#include <vector>

#include "marine_io/civil_time.h"
#include "marine_io/ros/params.h"
#include "marine_io/sound_speed.h"
#include "micromodem_driver/protocol/clock_sync.h"
#include "micromodem_driver/ros/conversions.h"

namespace micromodem_driver {

using namespace protocol;

namespace {

using marine_io::ParamReader;
using marine_io::xmlNumber;

bool loadSlots(ParamReader& r, TdmaConfig* c) {
  XmlRpc::XmlRpcValue list;
  const ros::NodeHandle& pnh = r.handle();
  if (!pnh.getParam("tdma/slots", list)) return true;  // keep the Table 2 default
  if (list.getType() != XmlRpc::XmlRpcValue::TypeArray) {
    r.fail("tdma/slots must be a list");
    return false;
  }
  c->slots.clear();
  for (int i = 0; i < list.size(); ++i) {
    XmlRpc::XmlRpcValue& s = list[i];
    const std::string where = pnh.resolveName("tdma/slots") + "[" + std::to_string(i) + "]";
    if (s.getType() != XmlRpc::XmlRpcValue::TypeStruct ||
        !(s.hasMember("offset_s") || s.hasMember("offset")) ||
        !(s.hasMember("duration_s") || s.hasMember("duration")) || !s.hasMember("type") ||
        !s.hasMember("src")) {
      r.fail("tdma/slots[" + std::to_string(i) + "] needs offset_s, duration_s, type, src");
      return false;
    }
    Slot slot;
    double src = 0, dest = 0, rate = 1;
    if (!marine_io::xmlRenamedNumber(s, "offset_s", "offset", where, r.logName(), &slot.offset_s) ||
        !marine_io::xmlRenamedNumber(s, "duration_s", "duration", where, r.logName(),
                                     &slot.duration_s) ||
        !xmlNumber(s["src"], &src) || (s.hasMember("dest") && !xmlNumber(s["dest"], &dest)) ||
        (s.hasMember("rate") && !xmlNumber(s["rate"], &rate)) ||
        s["type"].getType() != XmlRpc::XmlRpcValue::TypeString ||
        !slotTypeFromName(static_cast<std::string>(s["type"]), &slot.type)) {
      r.fail("tdma/slots[" + std::to_string(i) + "] has a bad value");
      return false;
    }
    slot.src = static_cast<int>(src);
    slot.dest = static_cast<int>(dest);
    slot.rate = static_cast<int>(rate);
    c->slots.push_back(slot);
  }
  return true;
}

// ~url, or the older ~transport with ~port/~baud or ~replay/*.
void readTransport(ParamReader& r, GlueParams* p) {
  marine_io::TransportOptions& t = p->driver.transport;
  const std::string url = r.optional<std::string>("url", "");
  if (!url.empty()) {
    std::string why;
    if (!marine_io::parseTransportUrl(url, &t, &why)) r.fail("parameter ~url: " + why);
    return;
  }
  const std::string kind = r.optional<std::string>("transport", "serial");
  r.check(kind == "serial" || kind == "replay", "transport", "must be 'serial' or 'replay'");
  if (kind == "replay") {
    t.kind = marine_io::TransportKind::kReplay;
    t.path = r.optional<std::string>("replay/file", "");
    r.check(!t.path.empty(), "replay/file", "is required with transport replay");
    const bool realtime = r.optional<bool>("replay/realtime", true);
    const double rate = r.optional<double>("replay/rate", 1.0);
    t.replay.rate = !realtime ? 0.0 : (rate > 0.0 ? rate : 1.0);
  } else {
    t.kind = marine_io::TransportKind::kSerial;
    t.path = r.optional<std::string>("port", t.path);
    t.serial.baud = r.optional<int>("baud", t.serial.baud);
    r.check(marine_io::SerialPort::validBaud(t.serial.baud), "baud", "not supported");
  }
  std::string why;
  if (!marine_io::validateTransportOptions(t, &why)) r.fail("transport: " + why);
}

void readEngine(ParamReader& r, EngineParams* e) {
  const std::string role = r.required<std::string>("role");
  r.check(role == "ship" || role == "vehicle", "role", "must be 'ship' or 'vehicle'");
  e->role = role == "ship" ? Role::kShip : Role::kVehicle;
  e->modem_id = r.required<int>("modem_id");
  r.check(e->modem_id >= 1 && e->modem_id <= 127, "modem_id", "must be 1-127");
  e->mm2 = r.optional<bool>("mm2", e->mm2);
  const std::string cm = r.optional<std::string>("clock_mode_format", "legacy");
  r.check(cm == "legacy" || cm == "bitfield", "clock_mode_format",
          "must be 'legacy' or 'bitfield'");
  e->clock_format = cm == "legacy" ? ClockModeFormat::kLegacy : ClockModeFormat::kBitfield;
  e->require_checksum = r.optional<bool>("require_checksum", e->require_checksum);
  e->max_line_length = static_cast<std::size_t>(
      r.optional<int>("max_line_length", static_cast<int>(e->max_line_length)));

  std::vector<std::string> nvram;
  if (!r.handle().getParam("nvram", nvram)) {
    // SNV=1 so the ship launches on PPS edges; CST/XST/REV for TOA, TOL and reboot detection.
    nvram = {"SRC," + std::to_string(e->modem_id), "SNV,1", "CST,1", "XST,1", "REV,1", "TOA,0"};
  }
  e->nvram.clear();
  for (const auto& kvs : nvram) {
    const auto c = kvs.find(',');
    if (c == std::string::npos || c == 0) {
      r.fail("~nvram entries are 'NAME,VALUE': " + kvs);
      continue;
    }
    e->nvram.emplace_back(kvs.substr(0, c), kvs.substr(c + 1));
  }

  e->snv_launch_delay_s =
      r.renamed("ship/snv_launch_delay_s", "ship/snv_launch_delay", e->snv_launch_delay_s);
  e->tol_offset_s = r.renamed("ship/tol_offset_s", "ship/tol_offset", e->tol_offset_s);
  e->tol_check_tolerance_s =
      r.renamed("ship/tol_check_tolerance_s", "ship/tol_check_tolerance", e->tol_check_tolerance_s);
  e->transducer_depth_m =
      r.renamed("ship/transducer_depth_m", "ship/transducer_depth", e->transducer_depth_m);
  e->max_fix_age_s = r.renamed("ship/max_fix_age_s", "ship/max_fix_age", e->max_fix_age_s);

  std::vector<int> acc;
  if (r.handle().getParam("vehicle/accepted_src", acc)) {
    e->accepted_src = std::set<int>(acc.begin(), acc.end());
  } else {
    e->accepted_src = {1};
  }
  OwttParams& o = e->owtt;
  o.require_pps = r.optional<bool>("vehicle/require_pps", o.require_pps);
  o.require_utc_good = r.optional<bool>("vehicle/require_utc_good", o.require_utc_good);
  o.host_rx_latency_s =
      r.renamed("vehicle/host_rx_latency_s", "vehicle/host_rx_latency", o.host_rx_latency_s);
  o.max_host_error_s =
      r.renamed("vehicle/max_host_error_s", "vehicle/max_host_error", o.max_host_error_s);
  o.min_travel_time_s =
      r.renamed("vehicle/min_travel_time_s", "vehicle/min_travel_time", o.min_travel_time_s);
  o.max_travel_time_s =
      r.renamed("vehicle/max_travel_time_s", "vehicle/max_travel_time", o.max_travel_time_s);
  o.clock_drift = r.optional<double>("vehicle/clock_drift", o.clock_drift);
  o.max_unsynced_age_s = r.optional<double>("vehicle/max_unsynced_age_s", o.max_unsynced_age_s);
  e->unsynced_range_sigma_m =
      r.optional<double>("vehicle/unsynced_range_sigma_m", e->unsynced_range_sigma_m);
  e->require_sender_sync = r.optional<bool>("vehicle/require_sender_sync", e->require_sender_sync);
  e->doppler_positive_closing =
      r.optional<bool>("vehicle/doppler_positive_closing", e->doppler_positive_closing);
  e->max_abs_doppler_mps =
      r.renamed("vehicle/max_abs_doppler_mps", "vehicle/max_abs_doppler", e->max_abs_doppler_mps);
  e->range_sigma_m = r.renamed("vehicle/range_sigma_m", "vehicle/range_sigma", e->range_sigma_m);
  e->range_rate_sigma_mps = r.renamed("vehicle/range_rate_sigma_mps", "vehicle/range_rate_sigma",
                                      e->range_rate_sigma_mps);
  e->pair_timeout_s =
      r.renamed("vehicle/pair_timeout_s", "vehicle/pair_timeout", e->pair_timeout_s);
  r.check(o.max_travel_time_s > o.min_travel_time_s && o.max_host_error_s > 0.0 &&
              o.max_host_error_s < 0.5 && e->range_sigma_m >= 0.0 && e->range_rate_sigma_mps >= 0.0,
          "vehicle", "limits out of range (max_host_error_s must be in (0, 0.5))");
  std::string why;
  if (!checkClockParams(o, &why)) r.fail(why);
  r.check(e->unsynced_range_sigma_m > 0.0, "vehicle/unsynced_range_sigma_m", "must be > 0 (m)");
}

void readSoundSpeed(ParamReader& r, GlueParams* p) {
  EngineParams& e = p->driver.engine;
  p->sound_speed_source = r.optional<std::string>("sound_speed/source", p->sound_speed_source);
  const double c_param = r.renamed("sound_speed/value_mps", "sound_speed/value", 1500.0);
  if (p->sound_speed_source == "ts") {
    const std::string formula = r.optional<std::string>("sound_speed/formula", "mackenzie");
    const double tc = r.renamed("sound_speed/temperature_c", "sound_speed/temperature", 10.0);
    const double s = r.renamed("sound_speed/salinity_psu", "sound_speed/salinity", 35.0);
    const double d = r.renamed("sound_speed/depth_m", "sound_speed/depth", 10.0);
    const double lat = r.renamed("sound_speed/latitude_deg", "sound_speed/latitude", 45.0);
    r.check(formula == "mackenzie" || formula == "unesco", "sound_speed/formula",
            "must be 'mackenzie' or 'unesco'");
    e.sound_speed_mps = formula == "unesco" ? marine_io::soundSpeedUnescoDepth(tc, s, d, lat)
                                            : marine_io::soundSpeedMackenzie(tc, s, d);
  } else {
    r.check(p->sound_speed_source == "param" || p->sound_speed_source == "topic",
            "sound_speed/source", "must be 'param', 'topic' or 'ts'");
    e.sound_speed_mps = c_param;
  }
  r.check(e.sound_speed_mps > 1300.0 && e.sound_speed_mps < 1700.0, "sound_speed",
          "out of range 1300-1700 m/s");
}

// ~tdma/vehicle_ids makes the fleet plan; without it, paper Table 2 for one vehicle. An explicit
// ~tdma/slots list replaces either.
void readTdma(ParamReader& r, GlueParams* p) {
  TdmaConfig& t = p->driver.tdma;
  p->driver.tdma_enabled = r.optional<bool>("tdma/enabled", p->driver.tdma_enabled);
  const int ship_id = r.optional<int>("tdma/ship_id", 1);
  const int auv_id = r.optional<int>("tdma/vehicle_id", 2);
  t = paperTable2(ship_id, auv_id);
  t.cycle_s = r.renamed("tdma/cycle_s", "tdma/cycle", t.cycle_s);
  t.max_skew_s = r.renamed("tdma/max_skew_s", "tdma/max_skew", t.max_skew_s);
  std::vector<int> fleet;
  if (r.handle().getParam("tdma/vehicle_ids", fleet)) {
    FleetPlanParams fp;
    fp.ship_id = ship_id;
    fp.vehicle_ids = fleet;
    fp.cycle_s = t.cycle_s;
    fp.max_skew_s = t.max_skew_s;
    fp.slot_s = r.optional<double>("tdma/slot_s", fp.slot_s);
    fp.can_slots = r.optional<int>("tdma/can_slots", fp.can_slots);
    fp.can_rate = r.optional<int>("tdma/can_rate", fp.can_rate);
    fp.status_rate = r.optional<int>("tdma/status_rate", fp.status_rate);
    std::string why;
    if (!fleetPlan(fp, &t, &why)) {
      r.fail(r.handle().resolveName("tdma") + ": " + why);
      return;
    }
    // A vehicle the plan leaves out would never get a status slot, and never say why.
    const EngineParams& e = p->driver.engine;
    if (e.role == Role::kVehicle &&
        std::find(fleet.begin(), fleet.end(), e.modem_id) == fleet.end()) {
      r.fail(r.handle().resolveName("tdma/vehicle_ids") + ": this vehicle's modem_id " +
             std::to_string(e.modem_id) + " is not in the fleet");
      return;
    }
  }
  if (!loadSlots(r, &t)) return;
  std::string why;
  if (!validateTdma(t, &why)) r.fail("tdma: " + why);
}

// Read after the TDMA plan: the defaults come from it.
void readUplink(ParamReader& r, GlueParams* p) {
  EngineParams& e = p->driver.engine;
  e.uplink_max_age_s = r.optional<double>("vehicle/uplink_max_age_s", p->driver.tdma.cycle_s);
  r.check(e.uplink_max_age_s > 0.0, "vehicle/uplink_max_age_s", "must be > 0 (s)");
  std::vector<int> acc;
  if (r.handle().getParam("ship/uplink_accepted_src", acc)) {
    e.uplink_accepted_src = std::set<int>(acc.begin(), acc.end());
  } else {
    // Whoever has a status slot addressed to this modem.
    e.uplink_accepted_src.clear();
    for (const Slot& s : p->driver.tdma.slots) {
      if (s.type == SlotType::kAuvStatus && s.dest == e.modem_id)
        e.uplink_accepted_src.insert(s.src);
    }
  }
}

}  // namespace

bool loadParams(const ros::NodeHandle& pnh, const std::string& log_name, GlueParams* out,
                std::string* error) {
  ParamReader r(pnh, log_name);
  GlueParams p = *out;
  readEngine(r, &p.driver.engine);
  readTransport(r, &p);
  driver::ModemDriverOptions& d = p.driver;
  d.reconnect_period_s = r.renamed("reconnect_period_s", "reconnect_period", d.reconnect_period_s);
  d.set_clock = r.optional<bool>("set_clock", d.set_clock);
  d.allowed_clock_skew_s =
      r.renamed("allowed_clock_skew_s", "allowed_clock_skew", d.allowed_clock_skew_s);
  d.keepalive_period_s = r.renamed("keepalive_period_s", "keepalive_period", d.keepalive_period_s);
  p.diagnostics_period_s =
      r.renamed("diagnostics_period_s", "diagnostics_period", p.diagnostics_period_s);
  p.toa_age_warn_s = r.renamed("toa_age_warn_s", "toa_age_warn", p.toa_age_warn_s);
  p.frame_id = r.optional<std::string>("frame_id", p.frame_id);
  p.replay_wait_for_subscribers =
      r.optional<bool>("replay/wait_for_subscribers", p.replay_wait_for_subscribers);
  r.check(d.reconnect_period_s > 0.0 && d.keepalive_period_s > 0.0 && p.diagnostics_period_s > 0.0,
          "reconnect_period_s", "periods must be > 0");
  readSoundSpeed(r, &p);
  readTdma(r, &p);
  readUplink(r, &p);
  if (!r.finish(error)) return false;
  *out = p;
  return true;
}

ModemDriverRos::ModemDriverRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : name_(name), nh_(nh) {
  std::string err;
  if (!loadParams(pnh, name_, &p_, &err)) throw std::runtime_error(err);
  const bool vehicle = p_.driver.engine.role == Role::kVehicle;
  raw_rx_pub_ = marine_io::RawSentencePublisher(nh_, "modem/raw/rx", p_.frame_id);
  raw_tx_pub_ = marine_io::RawSentencePublisher(nh_, "modem/raw/tx", p_.frame_id);
  status_pub_ = nh_.advertise<std_msgs::String>("modem/status", 20);
  diag_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  if (vehicle) owtt_pub_ = nh_.advertise<can_msgs::OwttRange>("owtt", 20);
  if (!vehicle) uplink_pub_ = nh_.advertise<can_msgs::ModemData>("modem/uplink", 20);
  if (p_.replay_wait_for_subscribers && vehicle) {
    p_.driver.transport.replay.start_gate = [this] { return owtt_pub_.getNumSubscribers() > 0; };
  }

  driver::ModemDriver::Callbacks cb;
  cb.on_range = [this](const OwttResult& r) { onRange(r); };
  cb.on_uplink = [this](const UplinkFrame& f) { onUplink(f); };
  cb.on_status = [this](const std::string& level, const std::string& text) {
    onStatus(level, text);
  };
  cb.on_rx = [this](const std::string& l, double t) { raw_rx_pub_.publish(l, false, t); };
  cb.on_tx = [this](const std::string& l, double t) { raw_tx_pub_.publish(l, true, t); };
  cb.on_link = [this](bool up, const std::string& detail) { onLink(up, detail); };
  driver_ = driver::ModemDriver::create(p_.driver, cb, &err);
  if (!driver_) throw std::runtime_error(err);

  // Subscribe only now: nodelet callbacks may run as soon as subscribe() returns.
  if (!vehicle) fix_sub_ = nh_.subscribe("gps/fix", 10, &ModemDriverRos::onFix, this);
  if (vehicle) {
    payload_sub_ =
        nh_.subscribe("modem/uplink_payload", 10, &ModemDriverRos::onUplinkPayload, this);
  }
  if (p_.sound_speed_source == "topic") {
    sound_speed_sub_ = nh_.subscribe("sound_speed", 10, &ModemDriverRos::onSoundSpeed, this);
  }
  diag_timer_ = nh_.createWallTimer(ros::WallDuration(p_.diagnostics_period_s),
                                    &ModemDriverRos::onDiagTimer, this);
  driver_->start();
  ROS_INFO_STREAM_NAMED(
      "driver", name_ << ": " << (vehicle ? "vehicle" : "ship") << " modem id "
                      << p_.driver.engine.modem_id << " on " << driver_->status().transport << ", "
                      << p_.driver.tdma.slots.size()
                      << " TDMA slots, c = " << p_.driver.engine.sound_speed_mps << " m/s");
}

ModemDriverRos::~ModemDriverRos() {
  fix_sub_.shutdown();
  payload_sub_.shutdown();
  sound_speed_sub_.shutdown();
  diag_timer_.stop();
  // The driver threads call into the publishers: stop them while they still exist.
  if (driver_) driver_->stop();
}

void ModemDriverRos::onRange(const OwttResult& r) {
  can_msgs::OwttRange::Ptr m(new can_msgs::OwttRange(toMsg(r, p_.frame_id)));
  if (!allFinite(*m)) {
    ROS_WARN_STREAM_NAMED("driver", name_ << ": non-finite range dropped");
    return;
  }
  owtt_pub_.publish(m);
}

void ModemDriverRos::onUplink(const UplinkFrame& f) {
  can_msgs::ModemData::Ptr m(new can_msgs::ModemData(toMsg(f, p_.frame_id)));
  uplink_pub_.publish(m);
}

void ModemDriverRos::onUplinkPayload(const can_msgs::ModemDataConstPtr& msg) {
  driver_->setUplinkPayload(fromModemData(*msg, marine_io::wallNow()));
}

void ModemDriverRos::onStatus(const std::string& level, const std::string& text) {
  if (level == "error") {
    ROS_ERROR_STREAM_NAMED("driver", name_ << ": " << text);
  } else {
    ROS_WARN_STREAM_NAMED("driver", name_ << ": " << text);
  }
  std_msgs::String::Ptr m(new std_msgs::String);
  m->data = level + ": " + text;
  status_pub_.publish(m);
}

void ModemDriverRos::onLink(bool up, const std::string& detail) {
  if (up) {
    ROS_INFO_STREAM_NAMED("driver", name_ << ": modem link up (" << detail << ")");
  } else {
    ROS_WARN_STREAM_NAMED("driver", name_ << ": modem link lost (" << detail << "), reconnecting");
  }
}

void ModemDriverRos::onFix(const sensor_msgs::NavSatFixConstPtr& msg) {
  driver_->setShipFix(fromNavSatFix(*msg, marine_io::wallNow()));
}

void ModemDriverRos::onSoundSpeed(const std_msgs::Float64ConstPtr& msg) {
  if (!driver_->setSoundSpeed(msg->data)) {
    ROS_WARN_STREAM_NAMED(
        "driver", name_ << ": sound speed " << msg->data << " m/s ignored (outside 1300-1700)");
  }
}

void ModemDriverRos::onDiagTimer(const ros::WallTimerEvent&) {
  const driver::ModemDriverStatus st = driver_->status();
  DiagInput in;
  in.name = name_;
  in.vehicle = p_.driver.engine.role == Role::kVehicle;
  in.now_s = marine_io::wallNow();
  in.toa_age_warn_s = p_.toa_age_warn_s;
  in.link = st.link;
  in.tdma = st.tdma;
  in.engine = st.engine;
  in.sound_speed_mps = st.sound_speed_mps;
  diagnostic_msgs::DiagnosticArray::Ptr a(new diagnostic_msgs::DiagnosticArray);
  a->header.stamp = ros::Time::now();
  a->status.push_back(toDiagnostic(in));
  diag_pub_.publish(a);
}

}  // namespace micromodem_driver
