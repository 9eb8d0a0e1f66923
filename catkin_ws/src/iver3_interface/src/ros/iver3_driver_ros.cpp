#include "iver3_interface/ros/iver3_driver_ros.h"

#include <can_msgs/ActuatorState.h>
#include <can_msgs/Depth.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <std_msgs/Empty.h>
#include <std_msgs/String.h>
#include <std_msgs/UInt16.h>

#include <boost/make_shared.hpp>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <utility>

#include "iver3_interface/FrontseatStatus.h"
#include "iver3_interface/protocol/messages.h"
#include "iver3_interface/ros/conversions.h"
#include "marine_io/fields.h"
#include "marine_io/ros/diagnostics.h"
#include "marine_io/ros/params.h"
#include "marine_io/ros/time.h"

namespace iver3_interface {

namespace {

using marine_io::degreesToRadians;

// ~url, or ~transport with ~port/~baud or ~replay_*.
void readTransport(marine_io::ParamReader& r, marine_io::TransportOptions* t) {
  const std::string url = r.optional<std::string>("url", "");
  if (!url.empty()) {
    std::string why;
    if (!marine_io::parseTransportUrl(url, t, &why)) r.fail("parameter ~url: " + why);
    return;
  }
  const std::string kind = r.optional<std::string>("transport", "serial");
  r.check(kind == "serial" || kind == "replay", "transport", "must be serial or replay");
  if (kind == "serial") {
    t->kind = marine_io::TransportKind::kSerial;
    t->path = r.required<std::string>("port");
    t->serial.baud = r.optional<int>("baud", 19200);
    r.check(marine_io::SerialPort::validBaud(t->serial.baud), "baud", "unsupported rate");
  } else {
    t->kind = marine_io::TransportKind::kReplay;
    t->path = r.required<std::string>("replay_file");
    t->replay.rate = r.optional<double>("replay_rate", 1.0);
    r.check(t->replay.rate >= 0, "replay_rate", "must be >= 0");
    t->replay.start_delay_s = r.optional<double>("replay_start_delay_s", 1.0);
    r.check(t->replay.start_delay_s >= 0, "replay_start_delay_s", "must be >= 0");
  }
}

GlueParams readGlueParams(marine_io::ParamReader& r) {
  GlueParams p;
  auto& link = p.driver.link;
  auto& lim = link.limits;
  readTransport(r, &p.driver.transport);
  // Which Remote Helm version decides units on the wire; guessing it wrong mis-scales depth
  // set-points by 3.28, so it has no default.
  link.proto.remote_helm_version = r.required<int>("remote_helm_version");
  r.check(link.proto.remote_helm_version >= 1 && link.proto.remote_helm_version <= 20,
          "remote_helm_version", "must be a major version number (e.g. 4 or 5)");
  link.proto.osi_altitude_unit_m =
      r.optional<double>("osi_altitude_unit_m", protocol::ProtocolOptions().osi_altitude_unit_m);
  link.proto.osi_depth_unit_m =
      r.optional<double>("osi_depth_unit_m", protocol::ProtocolOptions().osi_depth_unit_m);
  link.proto.compass_depth_unit_m =
      r.optional<double>("compass_depth_unit_m", protocol::ProtocolOptions().compass_depth_unit_m);
  const double omw = r.optional<double>("omw_depth_unit_m", -1.0);
  if (omw > 0) link.proto.omw_depth_unit_m = omw;
  link.proto.require_checksum = r.optional<bool>("require_checksum", false);
  r.check(link.proto.osi_altitude_unit_m > 0, "osi_altitude_unit_m", "must be > 0");
  r.check(link.proto.osi_depth_unit_m > 0, "osi_depth_unit_m", "must be > 0");
  r.check(link.proto.compass_depth_unit_m > 0, "compass_depth_unit_m", "must be > 0");

  link.poll_period_s =
      r.renamed<double>("poll_period_s", "poll_rate_hz", 0.1, marine_io::hertzToPeriod);
  r.check(link.poll_period_s >= 0.02, "poll_period_s", "must be >= 0.02 (at most 50 Hz)");
  link.osd.gps = r.optional<bool>("poll_gps", true);
  link.osd.compass = r.optional<bool>("poll_compass", true);
  link.osd.state = r.optional<bool>("poll_state", true);
  link.osd.power = r.optional<bool>("poll_power", true);
  link.resend_period_s = r.optional<double>("resend_period_s", 1.0);
  link.min_command_interval_s = r.optional<double>("min_command_interval_s", 0.2);
  link.ack_timeout_s = r.optional<double>("ack_timeout_s", 2.0);
  link.max_retries = r.optional<int>("max_retries", 2);
  link.oms_timeout_s = r.optional<int>("oms_timeout_s", 5);
  link.omp_timeout_s = r.optional<int>("omp_timeout_s", 2);
  link.silence_timeout_s = r.optional<double>("silence_timeout_s", 3.0);
  r.check(link.oms_timeout_s >= 1 && link.oms_timeout_s <= 120, "oms_timeout_s", "1-120 s");
  r.check(link.omp_timeout_s >= 1 && link.omp_timeout_s <= 120, "omp_timeout_s", "1-120 s");
  r.check(link.resend_period_s > 0 && link.resend_period_s < link.oms_timeout_s, "resend_period_s",
          "must be > 0 and below oms_timeout_s, or the UVC times out");
  r.check(link.ack_timeout_s > 0, "ack_timeout_s", "must be > 0");
  r.check(link.max_retries >= 0, "max_retries", "must be >= 0");
  p.driver.reconnect_period_s = r.optional<double>("reconnect_period_s", 1.0);
  p.driver.silence_reconnect_s = r.optional<double>("silence_reconnect_s", 10.0);

  lim.min_depth_m = r.optional<double>("limits/min_depth_m", lim.min_depth_m);
  lim.max_depth_m = r.optional<double>("limits/max_depth_m", lim.max_depth_m);
  lim.min_altitude_m = r.optional<double>("limits/min_altitude_m", lim.min_altitude_m);
  lim.max_pitch_rad = r.renamed<double>("limits/max_pitch_rad", "limits/max_pitch_deg",
                                        lim.max_pitch_rad, degreesToRadians);
  lim.default_pitch_rad = r.renamed<double>("limits/default_pitch_rad", "limits/default_pitch_deg",
                                            lim.default_pitch_rad, degreesToRadians);
  lim.min_speed_mps = r.optional<double>("limits/min_speed_mps", lim.min_speed_mps);
  lim.max_speed_mps = r.optional<double>("limits/max_speed_mps", lim.max_speed_mps);
  lim.max_fin_rad = r.renamed<double>("limits/max_fin_rad", "limits/max_fin_deg", lim.max_fin_rad,
                                      degreesToRadians);
  lim.max_prop_rad_s = r.optional<double>("limits/max_prop_rad_s", lim.max_prop_rad_s);
  lim.command_timeout_s = r.optional<double>("limits/command_timeout_s", lim.command_timeout_s);
  lim.max_future_s = r.optional<double>("limits/max_future_s", lim.max_future_s);
  lim.nav_timeout_s = r.optional<double>("limits/nav_timeout_s", lim.nav_timeout_s);
  lim.require_nav = r.optional<bool>("limits/require_nav", lim.require_nav);
  r.check(lim.min_depth_m >= 0 && lim.max_depth_m > lim.min_depth_m, "limits/max_depth_m",
          "need 0 <= min_depth_m < max_depth_m");
  r.check(lim.min_altitude_m >= 0, "limits/min_altitude_m", "must be >= 0");
  r.check(lim.default_pitch_rad > 0 && lim.default_pitch_rad <= lim.max_pitch_rad,
          "limits/default_pitch_rad", "must be in (0, max_pitch_rad]");
  r.check(lim.max_speed_mps > lim.min_speed_mps, "limits/max_speed_mps", "must exceed min");
  r.check(lim.command_timeout_s > 0 && lim.nav_timeout_s > 0, "limits/command_timeout_s",
          "timeouts must be > 0");

  p.calibration_file = r.required<std::string>("calibration_file");
  p.frame_id = r.optional<std::string>("frame_id", p.frame_id);
  p.imu_frame_id = r.optional<std::string>("imu_frame_id", p.imu_frame_id);
  p.depth_frame_id = r.optional<std::string>("depth_frame_id", p.depth_frame_id);
  p.gps_frame_id = r.optional<std::string>("gps_frame_id", p.gps_frame_id);
  const std::string hs = r.optional<std::string>("heading_source", "osi");
  r.check(hs == "osi" || hs == "compass", "heading_source", "must be osi or compass");
  p.heading_from_osi = hs == "osi";
  p.roll_pitch_stddev_rad = r.renamed<double>("roll_pitch_stddev_rad", "roll_pitch_stddev_deg",
                                              p.roll_pitch_stddev_rad, degreesToRadians);
  p.yaw_stddev_rad =
      r.renamed<double>("yaw_stddev_rad", "yaw_stddev_deg", p.yaw_stddev_rad, degreesToRadians);
  p.depth_variance_m2 = r.optional<double>("depth_variance_m2", 0.01);
  p.gps_stddev_m = r.optional<double>("gps_stddev_m", 3.0);
  p.surface_depth_m = r.optional<double>("surface_depth_m", 0.5);
  p.diagnostics_period_s = r.optional<double>("diagnostics_period_s", 1.0);
  r.check(p.roll_pitch_stddev_rad > 0 && p.yaw_stddev_rad > 0 && p.gps_stddev_m > 0,
          "yaw_stddev_rad", "noise parameters must be > 0");
  r.check(p.diagnostics_period_s > 0, "diagnostics_period_s", "must be > 0");
  return p;
}

}  // namespace

bool loadGlueParams(const ros::NodeHandle& pnh, const std::string& log_name, GlueParams* out,
                    std::string* error) {
  marine_io::ParamReader reader(pnh, log_name);
  GlueParams p = readGlueParams(reader);
  if (!reader.finish(error)) return false;
  *out = p;
  return true;
}

Iver3DriverRos::Iver3DriverRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& log_name)
    : name_(log_name), nh_(nh) {
  std::string err;
  if (!loadGlueParams(pnh, log_name, &p_, &err)) throw std::runtime_error(err);
  if (!loadCalibrationFile(p_.calibration_file, &cal_, &err)) {
    throw std::runtime_error("calibration: " + err);
  }
  p_.driver.link.limits.max_fin_rad = std::min(p_.driver.link.limits.max_fin_rad, cal_.max_fin_rad);

  pub_actuators_ = nh_.advertise<can_msgs::ActuatorState>("actuators", 20);
  pub_imu_ = nh_.advertise<sensor_msgs::Imu>("imu/data", 20);
  pub_depth_ = nh_.advertise<can_msgs::Depth>("depth", 20);
  pub_gps_ = nh_.advertise<sensor_msgs::NavSatFix>("gps/fix", 10);
  pub_dr_ = nh_.advertise<sensor_msgs::NavSatFix>("frontseat/fix", 10);
  pub_status_ = nh_.advertise<FrontseatStatus>("frontseat/status", 10);
  pub_raw_ = marine_io::RawSentencePublisher(nh_, "raw", p_.frame_id);
  pub_diag_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 5);

  const Calibration cal = cal_;
  auto encoder = [cal](const protocol::HelmRequest& r) {
    protocol::OmpCommand c;
    for (int i = 0; i < 4; ++i) c.fins_raw[i] = finRadToCounts(cal, i, r.fins_rad[i], nullptr);
    c.motor_raw = motorRadPerSecToCounts(cal, r.prop_rad_s, nullptr);
    return c;
  };
  driver::FrontseatDriver::Callbacks cb;
  cb.on_rx = [this](const protocol::ParseResult& r, const std::string& l, double t) {
    onRx(r, l, t);
  };
  cb.on_tx = [this](const std::string& l, double t) { onTx(l, t); };
  cb.on_event = [this](const protocol::LinkEvent& e) { onEvent(e); };
  driver_ = driver::FrontseatDriver::create(p_.driver, encoder, cb, &err);
  if (!driver_) throw std::runtime_error(err);
  // Subscribe only now: nodelet callbacks may run as soon as subscribe() returns.
  sub_helm_ = nh_.subscribe("helm/command", 10, &Iver3DriverRos::onHelm, this);
  sub_release_ = nh_.subscribe<std_msgs::Empty>(
      "helm/release", 1, [this](const std_msgs::Empty::ConstPtr&) { onRelease(); });
  sub_mission_start_ = nh_.subscribe<std_msgs::String>(
      "helm/mission_start", 1, [this](const std_msgs::String::ConstPtr& m) {
        protocol::OmstartCommand c;
        c.mission_name = m->data;
        if (c.mission_name.empty() ||
            c.mission_name.find_first_of(",*$\r\n") != std::string::npos) {
          ROS_WARN_STREAM_NAMED(name_, "refused mission start: bad mission name");
          return;
        }
        sendOneShot(protocol::SentenceType::kOmstart, protocol::serialize(c, p_.driver.link.proto));
      });
  sub_mission_stop_ = nh_.subscribe<std_msgs::Empty>(
      "helm/mission_stop", 1, [this](const std_msgs::Empty::ConstPtr&) {
        sendOneShot(protocol::SentenceType::kOmstop,
                    protocol::serialize(protocol::OmstopCommand{}, p_.driver.link.proto));
      });
  sub_jump_ = nh_.subscribe<std_msgs::UInt16>(
      "helm/jump_to_waypoint", 1, [this](const std_msgs::UInt16::ConstPtr& m) {
        if (m->data > 999) {
          ROS_WARN_STREAM_NAMED(name_, "refused waypoint jump: " << m->data << " > 999");
          return;
        }
        sendOneShot(protocol::SentenceType::kOjw,
                    protocol::serialize(protocol::OjwCommand{m->data}, p_.driver.link.proto));
      });
  diag_timer_ = nh_.createWallTimer(ros::WallDuration(p_.diagnostics_period_s),
                                    [this](const ros::WallTimerEvent&) { publishDiagnostics(); });
  driver_->start();
  ROS_INFO_STREAM_NAMED(name_, "Iver3 frontseat driver on "
                                   << marine_io::transportUrl(p_.driver.transport)
                                   << ", Remote Helm " << p_.driver.link.proto.remote_helm_version);
}

Iver3DriverRos::~Iver3DriverRos() {
  // Members die in reverse order, driver_ first: no callback may reach it after that.
  sub_helm_.shutdown();
  sub_release_.shutdown();
  sub_mission_start_.shutdown();
  sub_mission_stop_.shutdown();
  sub_jump_.shutdown();
  diag_timer_.stop();
  // The driver thread calls into the publishers: stop it while they still exist.
  if (driver_) driver_->stop();
}

void Iver3DriverRos::onTx(const std::string& line, double t) {
  pub_raw_.publish(line, true, t);
}

void Iver3DriverRos::onRx(const protocol::ParseResult& r, const std::string& line, double t) {
  pub_raw_.publish(line, false, t);
  const ros::Time stamp = marine_io::toRosTimeOr(t);
  if (!r.ok) {
    ROS_DEBUG_STREAM_NAMED(name_, "bad line (" << r.error << "): " << line);
    return;
  }
  if (const auto* o = std::get_if<protocol::Osi>(&r.data)) {
    publishOsi(*o, stamp);
  } else if (const auto* c = std::get_if<protocol::Compass>(&r.data)) {
    publishCompass(*c, stamp);
  } else if (const auto* g = std::get_if<protocol::Gprmc>(&r.data)) {
    publishGps(*g, stamp);
  }
}

void Iver3DriverRos::publishOsi(const protocol::Osi& o, const ros::Time& stamp) {
  {
    std::lock_guard<std::mutex> l(mu_);
    last_osi_ = o;
    last_osi_s_ = stamp.toSec();
  }
  pub_actuators_.publish(
      boost::make_shared<can_msgs::ActuatorState>(toActuatorState(o, cal_, stamp, p_.frame_id)));
  pub_depth_.publish(boost::make_shared<can_msgs::Depth>(
      toDepth(o, p_.depth_variance_m2, stamp, p_.depth_frame_id)));
  pub_dr_.publish(
      boost::make_shared<sensor_msgs::NavSatFix>(toFrontseatFix(o, stamp, p_.frame_id)));
  const auto st = driver_->status();
  FrontseatStatus::Ptr s = boost::make_shared<FrontseatStatus>(
      toFrontseatStatus(o, st.commanding, st.last_release_reason, stamp));
  pub_status_.publish(s);
  if (o.error != "N" && !o.error.empty()) {
    ROS_WARN_STREAM_THROTTLE_NAMED(
        10.0, name_, "UVC safety state " << o.error << " (" << s->error_description << ")");
  }
}

void Iver3DriverRos::publishCompass(const protocol::Compass& c, const ros::Time& stamp) {
  double heading = c.heading_rad;
  {
    std::lock_guard<std::mutex> l(mu_);
    // The $OSI true heading is what goby uses; the $C heading is magnetic. Fall back to
    // $C + declination when $OSI is older than a second.
    if (p_.heading_from_osi && last_osi_ && stamp.toSec() - last_osi_s_ < 1.0) {
      heading = last_osi_->heading_rad;
    } else if (last_osi_ && last_osi_->magdec_rad) {
      heading = c.heading_rad + *last_osi_->magdec_rad;
    }
  }
  sensor_msgs::Imu::Ptr m(new sensor_msgs::Imu);
  if (!toImu(c.roll_rad, c.pitch_rad, heading, p_.roll_pitch_stddev_rad, p_.yaw_stddev_rad, stamp,
             p_.imu_frame_id, m.get())) {
    std::lock_guard<std::mutex> l(mu_);
    ++nan_suppressed_;
    return;
  }
  pub_imu_.publish(m);
}

void Iver3DriverRos::publishGps(const protocol::Gprmc& g, const ros::Time& stamp) {
  if (!g.valid || !g.lat_deg || !g.lon_deg) return;
  {
    std::lock_guard<std::mutex> l(mu_);
    // Below the surface the UVC's RMC is stale or dead reckoned: only surface fixes are GPS.
    if (last_osi_ && last_osi_->depth_m > p_.surface_depth_m) return;
  }
  sensor_msgs::NavSatFix::Ptr f = boost::make_shared<sensor_msgs::NavSatFix>(
      toGpsFix(g, p_.gps_stddev_m, stamp, p_.gps_frame_id));
  pub_gps_.publish(f);
}

void Iver3DriverRos::onEvent(const protocol::LinkEvent& e) {
  {
    std::lock_guard<std::mutex> l(mu_);
    last_event_ = e.text;
  }
  switch (e.level) {
    case protocol::LinkEvent::Level::kInfo:
      ROS_INFO_STREAM_NAMED(name_, e.text);
      break;
    case protocol::LinkEvent::Level::kWarn:
      ROS_WARN_STREAM_NAMED(name_, e.text);
      break;
    case protocol::LinkEvent::Level::kError:
      ROS_ERROR_STREAM_NAMED(name_, e.text);
      break;
  }
}

void Iver3DriverRos::onHelm(const can_msgs::HelmCommand::ConstPtr& msg) {
  protocol::HelmRequest r;
  if (!fromHelmCommand(*msg, &r)) {
    ROS_WARN_STREAM_NAMED(name_, "refused helm command: unknown mode " << int(msg->mode));
    return;
  }
  // Refusals are logged by the driver's event callback, with their reason.
  driver_->submit(r);
}

void Iver3DriverRos::sendOneShot(protocol::SentenceType type, const std::string& line) {
  const std::string r = driver_->sendCommand(type, line);
  if (r != "ok") {
    ROS_WARN_STREAM_NAMED(name_, "refused " << protocol::sentenceTypeName(type) << ": " << r);
  } else {
    ROS_INFO_STREAM_NAMED(name_, "sending " << marine_io::trim(line));
  }
}

void Iver3DriverRos::onRelease() {
  driver_->release("released by helm/release");
}

void Iver3DriverRos::publishDiagnostics() {
  using diagnostic_msgs::DiagnosticStatus;
  const auto st = driver_->status();
  diagnostic_msgs::DiagnosticArray::Ptr arr(new diagnostic_msgs::DiagnosticArray);
  arr->header.stamp = ros::Time::now();
  marine_io::DiagnosticBuilder d(name_ + ": frontseat link", st.transport);
  const bool silent =
      !st.seconds_since_rx || *st.seconds_since_rx > p_.driver.link.silence_timeout_s;
  if (!st.connected) {
    d.level(DiagnosticStatus::ERROR, "not connected: " + st.last_error);
  } else if (silent && !st.finished) {
    d.level(DiagnosticStatus::WARN, "connected, but the UVC is silent");
  } else {
    d.level(DiagnosticStatus::OK, st.commanding ? "backseat commanding" : "monitoring");
  }
  d.add("connected", st.connected);
  if (st.seconds_since_rx) {
    d.add("seconds_since_rx", *st.seconds_since_rx);
  } else {
    d.add("seconds_since_rx", "never");
  }
  const std::pair<const char*, uint64_t> counters[] = {
      {"reconnects", st.reconnects},
      {"rx_lines", st.link.rx_lines},
      {"rx_bad", st.link.rx_bad},
      {"tx_lines", st.tx_lines},
      {"write_failures", st.write_failures},
      {"garbage_bytes", st.framer_garbage_bytes},
      {"overflow_lines", st.framer_overflow_lines},
      {"restarted_lines", st.framer_restarted_lines},
      {"polls_sent", st.link.polls_sent},
      {"commands_accepted", st.link.commands_accepted},
      {"commands_refused", st.link.commands_refused},
      {"commands_sent", st.link.commands_sent},
      {"acks_ok", st.link.acks_ok},
      {"acks_error", st.link.acks_error},
      {"ack_timeouts", st.link.ack_timeouts},
      {"retries", st.link.retries},
      {"watchdog_trips", st.link.watchdog_trips},
  };
  for (const auto& c : counters) d.add(c.first, c.second);
  d.add("commanding", st.commanding);
  d.add("last_release_reason", st.last_release_reason);
  {
    std::lock_guard<std::mutex> l(mu_);
    d.add("nan_suppressed", nan_suppressed_);
    d.add("last_event", last_event_);
  }
  for (const auto& e : st.rx_errors) d.add("rx_error/" + e.first, e.second);
  arr->status.push_back(d.status());
  pub_diag_.publish(arr);
}

}  // namespace iver3_interface
