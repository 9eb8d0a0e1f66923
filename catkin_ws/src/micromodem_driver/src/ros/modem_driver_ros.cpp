#include "micromodem_driver/ros/modem_driver_ros.h"

#include <std_msgs/String.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "marine_io/civil_time.h"
#include "marine_io/replay.h"
#include "marine_io/ros/params.h"
#include "marine_io/serial_port.h"
#include "marine_io/sound_speed.h"
#include "micromodem_driver/protocol/clock_sync.h"
#include "micromodem_driver/protocol/sentences.h"
#include "micromodem_driver/ros/conversions.h"

namespace micromodem_driver {

using namespace protocol;

namespace {

template <typename T>
T get(const ros::NodeHandle& n, const std::string& key, const T& def, const std::string& log_name) {
  return marine_io::optionalParam<T>(n, key, def, log_name);
}

// A key renamed to the unit-suffix convention (CONTRIBUTING.md): the old name is still read,
// with a warning naming the new one.
double getRenamed(const ros::NodeHandle& n, const std::string& key, const std::string& old_key,
                  double def, const std::string& log_name) {
  return marine_io::optionalParam<double>(n, marine_io::Renamed{key, old_key, {}}, def, log_name);
}

using marine_io::xmlNumber;

bool loadSlots(const ros::NodeHandle& pnh, TdmaConfig* c, const std::string& log_name,
               std::string* error) {
  XmlRpc::XmlRpcValue list;
  if (!pnh.getParam("tdma/slots", list)) return true;  // keep the Table 2 default
  if (list.getType() != XmlRpc::XmlRpcValue::TypeArray) {
    *error = "tdma/slots must be a list";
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
      *error = "tdma/slots[" + std::to_string(i) + "] needs offset_s, duration_s, type, src";
      return false;
    }
    Slot slot;
    double src = 0, dest = 0, rate = 1;
    if (!marine_io::xmlRenamedNumber(s, "offset_s", "offset", where, log_name, &slot.offset_sec) ||
        !marine_io::xmlRenamedNumber(s, "duration_s", "duration", where, log_name,
                                     &slot.duration_sec) ||
        !xmlNumber(s["src"], &src) || (s.hasMember("dest") && !xmlNumber(s["dest"], &dest)) ||
        (s.hasMember("rate") && !xmlNumber(s["rate"], &rate)) ||
        s["type"].getType() != XmlRpc::XmlRpcValue::TypeString ||
        !slotTypeFromName(static_cast<std::string>(s["type"]), &slot.type)) {
      *error = "tdma/slots[" + std::to_string(i) + "] has a bad value";
      return false;
    }
    slot.src = static_cast<int>(src);
    slot.dest = static_cast<int>(dest);
    slot.rate = static_cast<int>(rate);
    c->slots.push_back(slot);
  }
  return true;
}

}  // namespace

bool loadParams(const ros::NodeHandle& pnh, EngineParams* e, TdmaConfig* t, DriverOptions* o,
                std::string* error) {
  const std::string n = "micromodem_driver";
  std::string role;
  if (!pnh.getParam("role", role) || (role != "ship" && role != "vehicle")) {
    *error = "required parameter ~role must be 'ship' or 'vehicle'";
    return false;
  }
  e->role = role == "ship" ? Role::kShip : Role::kVehicle;
  if (!pnh.getParam("modem_id", e->modem_id) || e->modem_id < 1 || e->modem_id > 127) {
    *error = "required parameter ~modem_id must be 1-127";
    return false;
  }
  o->transport = get<std::string>(pnh, "transport", o->transport, n);
  o->port = get<std::string>(pnh, "port", o->port, n);
  o->baud = get<int>(pnh, "baud", o->baud, n);
  o->reconnect_period_sec =
      getRenamed(pnh, "reconnect_period_s", "reconnect_period", o->reconnect_period_sec, n);
  o->replay_file = get<std::string>(pnh, "replay/file", o->replay_file, n);
  o->replay_realtime = get<bool>(pnh, "replay/realtime", o->replay_realtime, n);
  o->replay_rate = get<double>(pnh, "replay/rate", o->replay_rate, n);
  o->replay_wait_for_subscribers =
      get<bool>(pnh, "replay/wait_for_subscribers", o->replay_wait_for_subscribers, n);
  o->set_clock = get<bool>(pnh, "set_clock", o->set_clock, n);
  o->allowed_clock_skew_sec =
      getRenamed(pnh, "allowed_clock_skew_s", "allowed_clock_skew", o->allowed_clock_skew_sec, n);
  o->keepalive_period_sec =
      getRenamed(pnh, "keepalive_period_s", "keepalive_period", o->keepalive_period_sec, n);
  o->diagnostics_period_sec =
      getRenamed(pnh, "diagnostics_period_s", "diagnostics_period", o->diagnostics_period_sec, n);
  o->toa_age_warn_sec = getRenamed(pnh, "toa_age_warn_s", "toa_age_warn", o->toa_age_warn_sec, n);
  o->frame_id = get<std::string>(pnh, "frame_id", o->frame_id, n);
  o->tdma_enabled = get<bool>(pnh, "tdma/enabled", o->tdma_enabled, n);
  if (o->transport != "serial" && o->transport != "replay") {
    *error = "~transport must be 'serial' or 'replay'";
    return false;
  }
  if (o->transport == "serial" && !marine_io::SerialPort::validBaud(o->baud)) {
    *error = "~baud not supported";
    return false;
  }
  if (o->transport == "replay" && o->replay_file.empty()) {
    *error = "~replay/file is required with transport replay";
    return false;
  }
  if (!(o->reconnect_period_sec > 0.0) || !(o->keepalive_period_sec > 0.0) ||
      !(o->diagnostics_period_sec > 0.0)) {
    *error = "periods must be > 0";
    return false;
  }

  e->mm2 = get<bool>(pnh, "mm2", e->mm2, n);
  const std::string cm = get<std::string>(pnh, "clock_mode_format", "legacy", n);
  if (cm != "legacy" && cm != "bitfield") {
    *error = "~clock_mode_format must be 'legacy' or 'bitfield'";
    return false;
  }
  e->clock_format = cm == "legacy" ? ClockModeFormat::kLegacy : ClockModeFormat::kBitfield;
  e->require_checksum = get<bool>(pnh, "require_checksum", e->require_checksum, n);
  e->max_line_length = static_cast<std::size_t>(
      get<int>(pnh, "max_line_length", static_cast<int>(e->max_line_length), n));

  std::vector<std::string> nvram;
  if (!pnh.getParam("nvram", nvram)) {
    // SNV=1 so the ship launches on PPS edges; CST/XST/REV for TOA, TOL and reboot detection.
    nvram = {"SRC," + std::to_string(e->modem_id), "SNV,1", "CST,1", "XST,1", "REV,1", "TOA,0"};
  }
  e->nvram.clear();
  for (const auto& kvs : nvram) {
    const auto c = kvs.find(',');
    if (c == std::string::npos || c == 0) {
      *error = "~nvram entries are 'NAME,VALUE': " + kvs;
      return false;
    }
    e->nvram.emplace_back(kvs.substr(0, c), kvs.substr(c + 1));
  }

  e->snv_launch_delay_sec = getRenamed(pnh, "ship/snv_launch_delay_s", "ship/snv_launch_delay",
                                       e->snv_launch_delay_sec, n);
  e->tol_offset_sec = getRenamed(pnh, "ship/tol_offset_s", "ship/tol_offset", e->tol_offset_sec, n);
  e->tol_check_tolerance_sec = getRenamed(
      pnh, "ship/tol_check_tolerance_s", "ship/tol_check_tolerance", e->tol_check_tolerance_sec, n);
  e->transducer_depth_m =
      getRenamed(pnh, "ship/transducer_depth_m", "ship/transducer_depth", e->transducer_depth_m, n);
  e->max_fix_age_sec =
      getRenamed(pnh, "ship/max_fix_age_s", "ship/max_fix_age", e->max_fix_age_sec, n);

  std::vector<int> acc;
  if (pnh.getParam("vehicle/accepted_src", acc)) {
    e->accepted_src = std::set<int>(acc.begin(), acc.end());
  } else {
    e->accepted_src = {1};
  }
  e->owtt.require_pps = get<bool>(pnh, "vehicle/require_pps", e->owtt.require_pps, n);
  e->owtt.require_utc_good =
      get<bool>(pnh, "vehicle/require_utc_good", e->owtt.require_utc_good, n);
  e->owtt.host_rx_latency_sec = getRenamed(
      pnh, "vehicle/host_rx_latency_s", "vehicle/host_rx_latency", e->owtt.host_rx_latency_sec, n);
  e->owtt.max_host_error_sec = getRenamed(pnh, "vehicle/max_host_error_s", "vehicle/max_host_error",
                                          e->owtt.max_host_error_sec, n);
  e->owtt.min_travel_time_sec = getRenamed(
      pnh, "vehicle/min_travel_time_s", "vehicle/min_travel_time", e->owtt.min_travel_time_sec, n);
  e->owtt.max_travel_time_sec = getRenamed(
      pnh, "vehicle/max_travel_time_s", "vehicle/max_travel_time", e->owtt.max_travel_time_sec, n);
  e->owtt.clock_drift = get<double>(pnh, "vehicle/clock_drift", e->owtt.clock_drift, n);
  e->owtt.max_unsynced_age_sec =
      get<double>(pnh, "vehicle/max_unsynced_age_s", e->owtt.max_unsynced_age_sec, n);
  e->unsynced_range_sigma_m =
      get<double>(pnh, "vehicle/unsynced_range_sigma_m", e->unsynced_range_sigma_m, n);
  e->require_sender_sync = get<bool>(pnh, "vehicle/require_sender_sync", e->require_sender_sync, n);
  e->doppler_positive_closing =
      get<bool>(pnh, "vehicle/doppler_positive_closing", e->doppler_positive_closing, n);
  e->max_abs_doppler_mps = getRenamed(pnh, "vehicle/max_abs_doppler_mps", "vehicle/max_abs_doppler",
                                      e->max_abs_doppler_mps, n);
  e->range_sigma_m =
      getRenamed(pnh, "vehicle/range_sigma_m", "vehicle/range_sigma", e->range_sigma_m, n);
  e->range_rate_sigma_mps = getRenamed(pnh, "vehicle/range_rate_sigma_mps",
                                       "vehicle/range_rate_sigma", e->range_rate_sigma_mps, n);
  e->pair_timeout_sec =
      getRenamed(pnh, "vehicle/pair_timeout_s", "vehicle/pair_timeout", e->pair_timeout_sec, n);
  if (!(e->owtt.max_travel_time_sec > e->owtt.min_travel_time_sec) ||
      !(e->owtt.max_host_error_sec > 0.0 && e->owtt.max_host_error_sec < 0.5) ||
      e->range_sigma_m < 0.0 || e->range_rate_sigma_mps < 0.0) {
    *error = "vehicle/* limits out of range (max_host_error must be in (0, 0.5))";
    return false;
  }
  if (!checkClockParams(e->owtt, error)) return false;
  if (!(e->unsynced_range_sigma_m > 0.0)) {
    *error = "vehicle/unsynced_range_sigma_m must be > 0 (m)";
    return false;
  }

  o->sound_speed_source = get<std::string>(pnh, "sound_speed/source", o->sound_speed_source, n);
  const double c_param = getRenamed(pnh, "sound_speed/value_mps", "sound_speed/value", 1500.0, n);
  if (o->sound_speed_source == "ts") {
    const std::string formula = get<std::string>(pnh, "sound_speed/formula", "mackenzie", n);
    const double tc =
        getRenamed(pnh, "sound_speed/temperature_c", "sound_speed/temperature", 10.0, n);
    const double s = getRenamed(pnh, "sound_speed/salinity_psu", "sound_speed/salinity", 35.0, n);
    const double d = getRenamed(pnh, "sound_speed/depth_m", "sound_speed/depth", 10.0, n);
    const double lat = getRenamed(pnh, "sound_speed/latitude_deg", "sound_speed/latitude", 45.0, n);
    if (formula == "mackenzie") {
      e->sound_speed_mps = marine_io::soundSpeedMackenzie(tc, s, d);
    } else if (formula == "unesco") {
      e->sound_speed_mps = marine_io::soundSpeedUnescoDepth(tc, s, d, lat);
    } else {
      *error = "~sound_speed/formula must be 'mackenzie' or 'unesco'";
      return false;
    }
  } else if (o->sound_speed_source == "param" || o->sound_speed_source == "topic") {
    e->sound_speed_mps = c_param;
  } else {
    *error = "~sound_speed/source must be 'param', 'topic' or 'ts'";
    return false;
  }
  if (!(e->sound_speed_mps > 1300.0 && e->sound_speed_mps < 1700.0)) {
    *error = "sound speed out of range 1300-1700 m/s";
    return false;
  }

  const int ship_id = get<int>(pnh, "tdma/ship_id", 1, n);
  const int auv_id = get<int>(pnh, "tdma/vehicle_id", 2, n);
  *t = paperTable2(ship_id, auv_id);
  t->cycle_sec = getRenamed(pnh, "tdma/cycle_s", "tdma/cycle", t->cycle_sec, n);
  t->max_skew_sec = getRenamed(pnh, "tdma/max_skew_s", "tdma/max_skew", t->max_skew_sec, n);
  if (!loadSlots(pnh, t, n, error)) return false;
  std::string terr;
  if (!validateTdma(*t, &terr)) {
    *error = "tdma: " + terr;
    return false;
  }
  return true;
}

ModemDriverRos::ModemDriverRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : name_(name), nh_(nh), pnh_(pnh) {
  std::string err;
  if (!loadParams(pnh_, &eparams_, &tdma_cfg_, &opt_, &err)) throw std::runtime_error(err);
  const bool vehicle = eparams_.role == Role::kVehicle;
  raw_rx_pub_ = marine_io::RawSentencePublisher(nh_, "modem/raw/rx", opt_.frame_id);
  raw_tx_pub_ = marine_io::RawSentencePublisher(nh_, "modem/raw/tx", opt_.frame_id);
  status_pub_ = nh_.advertise<std_msgs::String>("modem/status", 20);
  diag_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  if (vehicle) owtt_pub_ = nh_.advertise<can_msgs::OwttRange>("owtt", 20);
  if (!vehicle) fix_sub_ = nh_.subscribe("gps/fix", 10, &ModemDriverRos::onFix, this);
  if (opt_.sound_speed_source == "topic") {
    sound_speed_sub_ = nh_.subscribe("sound_speed", 10, &ModemDriverRos::onSoundSpeed, this);
  }

  EngineOutput out;
  out.send = [this](const std::string& l) { sendLine(l); };
  out.range = [this](const OwttResult& r) {
    can_msgs::OwttRange::Ptr m(new can_msgs::OwttRange(toMsg(r, opt_.frame_id)));
    if (!allFinite(*m)) {
      ROS_WARN_STREAM_NAMED("driver", name_ << ": non-finite range dropped");
      return;
    }
    owtt_pub_.publish(m);
  };
  out.status = [this](const std::string& level, const std::string& text) {
    if (level == "error") {
      ROS_ERROR_STREAM_NAMED("driver", name_ << ": " << text);
    } else {
      ROS_WARN_STREAM_NAMED("driver", name_ << ": " << text);
    }
    std_msgs::String::Ptr m(new std_msgs::String);
    m->data = level + ": " + text;
    status_pub_.publish(m);
  };
  engine_.reset(new ModemEngine(eparams_, out));

  running_ = true;
  std::unique_ptr<marine_io::Transport> transport;
  if (opt_.transport == "serial") {
    marine_io::SerialOptions so;
    so.baud = opt_.baud;
    // The modem prints its boot banner ($CAREV) before the driver may have opened the port:
    // keep what is queued. MM2 garbles its output with RTS asserted (goby).
    so.flush_on_open = false;
    so.deassert_rts = true;
    transport = std::make_unique<marine_io::SerialPort>(opt_.port, so);
    clock_thread_ = std::thread(&ModemDriverRos::clockLoop, this);
  } else {
    marine_io::ReplayOptions ro;
    ro.rate = !opt_.replay_realtime ? 0.0 : (opt_.replay_rate > 0.0 ? opt_.replay_rate : 1.0);
    if (opt_.replay_wait_for_subscribers && vehicle) {
      ro.start_gate = [this] { return owtt_pub_.getNumSubscribers() > 0; };
    }
    transport = std::make_unique<marine_io::ReplayTransport>(opt_.replay_file, ro);
    opt_.tdma_enabled = false;  // a recorded log already contains the slots that happened
    opt_.set_clock = false;
  }
  marine_io::LineLinkOptions lo;
  lo.reconnect_period_s = opt_.reconnect_period_sec;
  lo.max_line_length = eparams_.max_line_length;
  link_ = std::make_unique<marine_io::LineLink>(std::move(transport), lo);
  marine_io::LineLink::Callbacks cb;
  cb.on_line = [this](const std::string& l, double t) { onLine(l, t); };
  cb.on_link = [this](marine_io::LinkEvent e, const std::string& why) {
    if (e == marine_io::LinkEvent::kConnected) onLink(true);
    if (e == marine_io::LinkEvent::kLost) onLink(false, why);
  };
  link_->start(std::move(cb));
  if (opt_.tdma_enabled) {
    tdma_.reset(new TdmaRunner(TdmaSchedule(tdma_cfg_), marine_io::wallNow,
                               [this](const SlotEvent& ev) { onSlot(ev); }));
    tdma_->start();
  }
  diag_timer_ = nh_.createWallTimer(ros::WallDuration(opt_.diagnostics_period_sec),
                                    &ModemDriverRos::onDiagTimer, this);
  if (opt_.transport == "serial") {
    keepalive_timer_ = nh_.createWallTimer(ros::WallDuration(opt_.keepalive_period_sec),
                                           &ModemDriverRos::onKeepAlive, this);
  }
  ROS_INFO_STREAM_NAMED("driver", name_
                                      << ": " << (vehicle ? "vehicle" : "ship") << " modem id "
                                      << eparams_.modem_id << " on " << opt_.transport << " "
                                      << (opt_.transport == "serial" ? opt_.port : opt_.replay_file)
                                      << ", " << tdma_cfg_.slots.size()
                                      << " TDMA slots, c = " << eparams_.sound_speed_mps << " m/s");
}

ModemDriverRos::~ModemDriverRos() {
  shutdown();
}

void ModemDriverRos::shutdown() {
  diag_timer_.stop();
  keepalive_timer_.stop();
  {
    // Under the mutex, so the clock thread cannot miss the wake-up between test and wait.
    std::lock_guard<std::mutex> lk(clock_mtx_);
    running_ = false;
  }
  clock_cv_.notify_all();
  if (tdma_) tdma_->stop();
  if (link_) link_->stop();
  if (clock_thread_.joinable()) clock_thread_.join();
}

void ModemDriverRos::sendLine(const std::string& line) {
  ++tx_lines_;
  if (link_) link_->writeLine(line);
  raw_tx_pub_.publish(line, true, link_ ? link_->now() : marine_io::wallNow());
}

void ModemDriverRos::onLine(const std::string& line, double host_sec) {
  raw_rx_pub_.publish(line, false, host_sec);
  std::vector<std::string> reconfigure;
  {
    std::lock_guard<std::mutex> lk(engine_mtx_);
    const double skew_before = engine_->stats().modem_clock_skew_sec;
    const uint64_t reboots_before = engine_->stats().reboots;
    engine_->onLine(line, host_sec);
    const double skew = engine_->stats().modem_clock_skew_sec;
    if (opt_.set_clock && skew != skew_before && std::fabs(skew) > opt_.allowed_clock_skew_sec) {
      requestClockSet();
    }
    // A rebooted modem may have lost volatile settings and its clock (goby does the same).
    if (engine_->stats().reboots != reboots_before && opt_.transport == "serial") {
      reconfigure = engine_->startupLines();
    }
  }
  if (!reconfigure.empty()) {
    for (const auto& l : reconfigure) sendLine(l);
    if (opt_.set_clock) {
      std::lock_guard<std::mutex> lk(clock_mtx_);
      clock_attempts_ = 0;
      clock_request_ = true;
      clock_cv_.notify_all();
    }
  }
}

void ModemDriverRos::onLink(bool up, const std::string& why) {
  if (!up) {
    ROS_WARN_STREAM_NAMED("driver", name_ << ": modem link lost (" << why << "), reconnecting");
    return;
  }
  ROS_INFO_STREAM_NAMED("driver", name_ << ": modem link up");
  if (opt_.transport != "serial") return;
  std::vector<std::string> lines;
  {
    std::lock_guard<std::mutex> lk(engine_mtx_);
    lines = engine_->startupLines();
  }
  for (const auto& l : lines) sendLine(l);
  if (opt_.set_clock) {
    std::lock_guard<std::mutex> lk(clock_mtx_);
    clock_attempts_ = 0;
    clock_request_ = true;
    clock_cv_.notify_all();
  }
}

void ModemDriverRos::requestClockSet() {
  std::lock_guard<std::mutex> lk(clock_mtx_);
  if (clock_attempts_ >= 5) return;  // goby gives up too; diagnostics keep showing the skew
  clock_request_ = true;
  clock_cv_.notify_all();
}

void ModemDriverRos::clockLoop() {
  std::unique_lock<std::mutex> lk(clock_mtx_);
  while (running_) {
    clock_cv_.wait(lk, [this] { return clock_request_ || !running_; });
    if (!running_) break;
    clock_request_ = false;
    ++clock_attempts_;
    // WHOI's sync-nav note: send 50-100 ms after a second boundary, carrying the next second.
    const double now = marine_io::wallNow();
    const double boundary = std::floor(now) + 1.0;
    clock_cv_.wait_for(lk, std::chrono::duration<double>(boundary + 0.075 - now),
                       [this] { return !running_; });
    if (!running_) break;
    // Never hold clock_mtx_ while taking engine_mtx_: onLine() takes them in the other order.
    lk.unlock();
    std::string line;
    {
      std::lock_guard<std::mutex> elk(engine_mtx_);
      line = engine_->clockSetLine(boundary + 1.0);
      engine_->onClockSetSent();
    }
    sendLine(line);
    lk.lock();
  }
}

void ModemDriverRos::onSlot(const SlotEvent& ev) {
  std::lock_guard<std::mutex> lk(engine_mtx_);
  engine_->onSlot(tdma_cfg_.slots[ev.index], ev, marine_io::wallNow());
}

void ModemDriverRos::onFix(const sensor_msgs::NavSatFixConstPtr& msg) {
  const ShipFix f = fromNavSatFix(*msg, marine_io::wallNow());
  std::lock_guard<std::mutex> lk(engine_mtx_);
  engine_->setShipFix(f);
}

void ModemDriverRos::onSoundSpeed(const std_msgs::Float64ConstPtr& msg) {
  std::lock_guard<std::mutex> lk(engine_mtx_);
  if (!engine_->setSoundSpeed(msg->data)) {
    ROS_WARN_STREAM_NAMED(
        "driver", name_ << ": sound speed " << msg->data << " m/s ignored (outside 1300-1700)");
  }
}

void ModemDriverRos::onKeepAlive(const ros::WallTimerEvent&) {
  std::string line;
  {
    std::lock_guard<std::mutex> lk(engine_mtx_);
    line = engine_->keepAliveLine();
  }
  sendLine(line);
}

void ModemDriverRos::onDiagTimer(const ros::WallTimerEvent&) {
  DiagInput in;
  in.name = name_;
  in.vehicle = eparams_.role == Role::kVehicle;
  in.now_sec = marine_io::wallNow();
  in.toa_age_warn_sec = opt_.toa_age_warn_sec;
  in.link = link_->stats();
  if (tdma_) in.tdma = tdma_->stats();
  {
    std::lock_guard<std::mutex> lk(engine_mtx_);
    in.engine = engine_->stats();
    in.engine.tx_lines = tx_lines_.load();
    in.sound_speed_mps = engine_->soundSpeed();
  }
  diagnostic_msgs::DiagnosticArray::Ptr a(new diagnostic_msgs::DiagnosticArray);
  a->header.stamp = ros::Time::now();
  a->status.push_back(toDiagnostic(in));
  diag_pub_.publish(a);
}

}  // namespace micromodem_driver
