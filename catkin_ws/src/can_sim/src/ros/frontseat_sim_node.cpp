// frontseat_sim_node: the frontseat simulator of frontseat_sim (same command line, same
// simulator, built by sim_setup) plus the true vehicle state on ROS topics, so that other
// simulators (the modem channel) and system tests can see where the vehicle really is.
// Nothing on the vehicle may subscribe to these topics.
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/NavSatFix.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "can_nav/core/local_frame.h"
#include "can_sim/core/frontseat_pty_server.h"
#include "can_sim/core/frontseat_sim_setup.h"
#include "can_sim/ros/default_model.h"
#include "iver3_interface/core/conversions.h"
#include "marine_io/ros/params.h"

namespace {

using can_sim::frontseat::SimTruth;

// ENU/FLU per REP-103: position in the map frame, attitude of the FLU body, twist in the body.
void toOdometry(const SimTruth& t, const can_nav::core::LocalFrame& map, const ros::Time& stamp,
                const std::string& map_frame, const std::string& child_frame,
                nav_msgs::Odometry* o) {
  namespace iv = iver3_interface;
  o->header.stamp = stamp;
  o->header.frame_id = map_frame;
  o->child_frame_id = child_frame;
  const Eigen::Vector3d ned = map.toNed(t.lat_deg, t.lon_deg, t.depth_m);
  o->pose.pose.position.x = ned(1);
  o->pose.pose.position.y = ned(0);
  o->pose.pose.position.z = -ned(2);
  const iv::Quaternion q = iv::attitudeNedFrdToEnuFlu(t.roll_rad, t.pitch_rad, t.heading_rad);
  o->pose.pose.orientation.w = q.w;
  o->pose.pose.orientation.x = q.x;
  o->pose.pose.orientation.y = q.y;
  o->pose.pose.orientation.z = q.z;
  const auto v = iv::frdToFlu(t.vel_ground_frd);
  const auto w = iv::frdToFlu(t.rates_frd);
  o->twist.twist.linear.x = v[0];
  o->twist.twist.linear.y = v[1];
  o->twist.twist.linear.z = v[2];
  o->twist.twist.angular.x = w[0];
  o->twist.twist.angular.y = w[1];
  o->twist.twist.angular.z = w[2];
  // Truth: exact, so zero covariance is the honest value here.
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = can_sim::frontseat;
  ros::init(argc, argv, "frontseat_sim");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  fs::SimCommandLine cl;
  if (!fs::parseSimCommandLine(argc, argv, &cl)) {
    ROS_FATAL_STREAM(fs::simUsage("frontseat_sim_node"));
    return 2;
  }
  std::string err;
  if (cl.model_file.empty() && (cl.model_file = fs::defaultVehicleModelFile(&err)).empty()) {
    ROS_FATAL_STREAM("frontseat_sim_node: " << err);
    return 1;
  }
  fs::CanNavModelOptions mo;
  std::vector<std::string> warnings;
  auto simulator = fs::makeFrontseatSim(cl, &mo, &err, &warnings);
  for (const auto& w : warnings) ROS_WARN_STREAM("frontseat_sim_node: " << w);
  if (!simulator) {
    ROS_FATAL_STREAM("frontseat_sim_node: " << err);
    return 1;
  }
  const fs::SimConfig cfg = simulator->config();

  // Keys renamed to the unit-suffix convention (CONTRIBUTING.md) are read under their old names
  // too, with a warning naming the new one.
  marine_io::ParamReader r(pnh, "frontseat_sim_node");
  const double period_s =
      r.renamed<double>("truth_period_s", "truth_rate", 0.1, marine_io::hertzToPeriod);
  const double origin_lat =
      r.renamed<double>("map_origin/latitude_deg", "map_origin/latitude", cfg.origin_lat_deg);
  const double origin_lon =
      r.renamed<double>("map_origin/longitude_deg", "map_origin/longitude", cfg.origin_lon_deg);
  const int modem_id = r.optional<int>("modem_id", 2);
  const std::string map_frame = r.optional<std::string>("map_frame_id", "map");
  const std::string child_frame = r.optional<std::string>("child_frame_id", "sim_base_link");
  r.check(period_s >= 0.001 && std::isfinite(period_s), "truth_period_s", "must be >= 0.001 s");
  r.check(std::abs(origin_lat) < 90.0 && std::abs(origin_lon) <= 180.0, "map_origin",
          "must be a valid latitude_deg/longitude_deg");
  r.check(modem_id <= 127, "modem_id", "must be <= 127 (<= 0: no modem fix)");
  if (!r.finish(&err)) {
    ROS_FATAL_STREAM("frontseat_sim_node: " << err);
    return 1;
  }
  const double rate_hz = 1.0 / period_s;
  const std::string fix_topic = "sim/modem_" + std::to_string(modem_id) + "/fix";
  ROS_INFO("frontseat_sim_node: truth at %.1f Hz in %s (origin %.7f, %.7f), modem fix %s", rate_hz,
           map_frame.c_str(), origin_lat, origin_lon, modem_id > 0 ? fix_topic.c_str() : "off");
  const can_nav::core::LocalFrame map(origin_lat, origin_lon);

  ros::Publisher truth_pub = nh.advertise<nav_msgs::Odometry>("sim/vehicle/truth", 10);
  ros::Publisher fix_pub;
  if (modem_id > 0) fix_pub = nh.advertise<sensor_msgs::NavSatFix>(fix_topic, 10);

  fs::PtySimServer server(std::move(simulator), cl.link);
  if (!server.start(&err)) {
    ROS_FATAL_STREAM("frontseat_sim_node: " << err);
    return 1;
  }
  ROS_INFO_STREAM("frontseat_sim_node: serving the simulated UVC at "
                  << cl.link << " (Remote Helm " << cfg.proto.remote_helm_version
                  << ", vehicle model " << cl.model_file << ")");

  // The simulator runs on the wall clock (UTC), like the drivers' stamps: a wall timer, and
  // wall stamps even if someone sets /use_sim_time.
  ros::WallTimer timer =
      nh.createWallTimer(ros::WallDuration(period_s), [&](const ros::WallTimerEvent&) {
        SimTruth t;
        server.withSim(
            [&](fs::FrontseatSim& s) { t = fs::simTruth(s, mo.current_n_mps, mo.current_e_mps); });
        const ros::Time stamp(ros::WallTime::now().toSec());
        auto odom = boost::make_shared<nav_msgs::Odometry>();
        toOdometry(t, map, stamp, map_frame, child_frame, odom.get());
        truth_pub.publish(odom);
        if (modem_id > 0) {
          auto fix = boost::make_shared<sensor_msgs::NavSatFix>();
          fix->header.stamp = stamp;
          fix->header.frame_id = "vehicle_modem";
          fix->status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
          fix->latitude = t.lat_deg;
          fix->longitude = t.lon_deg;
          fix->altitude = -t.depth_m;  // modem_sim reads depth as -altitude
          fix->position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_UNKNOWN;
          fix_pub.publish(fix);
        }
      });
  ros::spin();
  timer.stop();
  server.stop();
  return 0;
}
