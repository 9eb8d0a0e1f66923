// ship_sim_node: the surface ship of sim.launch. Flies a ShipTrack and publishes its true
// transducer position for the modem channel simulator and a noisy GPS fix for the ship's modem
// driver (and the estimator's ship GPS input). Wall clock throughout, like the drivers.
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/NavSatFix.h>

#include <cmath>
#include <string>

#include "can_sim/core/ship_track.h"
#include "marine_io/ros/params.h"
#include "marine_io/ros/time.h"

namespace {

namespace cb = can_sim::ship;

const char* const kLog = "ship_sim";

struct ShipSimParams {
  cb::ShipTrackParams track;
  double gps_sigma_m = 1.5;
  double gps_period_s = 1.0;
  double truth_period_s = 0.1;
  int seed = 1;
  int modem_id = 1;
  double start_offset_s = 0.0;
  std::string frame_id = "ship_gps";
};

bool loadParams(const ros::NodeHandle& pnh, ShipSimParams* out, std::string* error) {
  marine_io::ParamReader r(pnh, kLog);
  ShipSimParams p;
  cb::ShipTrackParams& t = p.track;
  p.frame_id = r.optional("frame_id", p.frame_id);
  t.origin_lat_deg =
      r.required<double>(marine_io::Renamed{"origin/latitude_deg", "origin/latitude", {}});
  t.origin_lon_deg =
      r.required<double>(marine_io::Renamed{"origin/longitude_deg", "origin/longitude", {}});
  const XmlRpc::XmlRpcValue wps = r.required<XmlRpc::XmlRpcValue>("waypoints");
  if (r.check(wps.getType() == XmlRpc::XmlRpcValue::TypeArray, "waypoints",
              "a list of [north, east] (m) is required")) {
    for (int i = 0; i < wps.size(); ++i) {
      XmlRpc::XmlRpcValue wp = wps[i];
      double n, e;
      if (wp.getType() != XmlRpc::XmlRpcValue::TypeArray || wp.size() != 2 ||
          !marine_io::xmlNumber(wp[0], &n) || !marine_io::xmlNumber(wp[1], &e)) {
        r.fail("waypoint " + std::to_string(i) + " is not [north, east] (m)");
        break;
      }
      t.waypoints_ne.emplace_back(n, e);
    }
  }
  t.speed_mps = r.renamed("speed_mps", "speed", t.speed_mps);
  t.loop = r.optional("loop", t.loop);
  t.transducer_depth_m = r.renamed("transducer_depth_m", "transducer_depth", t.transducer_depth_m);
  p.gps_sigma_m = r.renamed("gps_sigma_m", "gps_sigma", p.gps_sigma_m);
  p.gps_period_s = r.renamed("gps_period_s", "gps_rate", p.gps_period_s, marine_io::hertzToPeriod);
  p.truth_period_s =
      r.renamed("truth_period_s", "truth_rate", p.truth_period_s, marine_io::hertzToPeriod);
  p.seed = r.optional("seed", p.seed);
  p.modem_id = r.optional("modem_id", p.modem_id);
  p.start_offset_s = r.renamed("start_offset_s", "start_offset", p.start_offset_s);
  if (!r.finish(error) || !cb::ShipTrack::validate(t, error)) return false;
  if (!(p.gps_sigma_m >= 0.0) || !(p.gps_period_s > 0.0) || !(p.truth_period_s > 0.0) ||
      p.modem_id < 1 || p.modem_id > 127 || !std::isfinite(p.start_offset_s)) {
    *error =
        "gps_sigma_m must be >= 0, gps_period_s and truth_period_s > 0, modem_id 1-127, "
        "start_offset_s finite";
    return false;
  }
  *out = std::move(p);
  return true;
}

sensor_msgs::NavSatFix::Ptr toFix(const cb::ShipSample& s, double altitude_m, double sigma_m,
                                  const ros::Time& stamp, const std::string& frame) {
  auto f = boost::make_shared<sensor_msgs::NavSatFix>();
  f->header.stamp = stamp;
  f->header.frame_id = frame;
  f->status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
  f->status.service = sensor_msgs::NavSatStatus::SERVICE_GPS;
  f->latitude = s.lat_deg;
  f->longitude = s.lon_deg;
  f->altitude = altitude_m;
  if (sigma_m > 0.0) {
    // ENU; the vertical is not simulated, so it gets a large variance rather than a made-up one.
    f->position_covariance = {sigma_m * sigma_m, 0, 0, 0, sigma_m * sigma_m, 0, 0, 0, 100.0};
    f->position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN;
  } else {
    f->position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_UNKNOWN;
  }
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "ship_sim");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  ShipSimParams params;
  std::string error;
  if (!loadParams(pnh, &params, &error)) {
    ROS_FATAL("ship_sim: %s", error.c_str());
    return 1;
  }
  const cb::ShipTrackParams& tp = params.track;
  const double gps_sigma = params.gps_sigma_m, gps_period = params.gps_period_s;
  const double truth_period = params.truth_period_s, start_offset = params.start_offset_s;
  const int seed = params.seed, modem_id = params.modem_id;
  const std::string frame_id = params.frame_id;
  const cb::ShipTrack track(tp);
  cb::NoisyGps gps(gps_sigma, static_cast<uint32_t>(seed));
  ROS_INFO("ship_sim: %zu waypoints, %.0f m per pass at %.2f m/s%s; GPS %.2f m every %.2f s",
           tp.waypoints_ne.size(), track.length(), tp.speed_mps, tp.loop ? " (loop)" : "",
           gps_sigma, gps_period);

  const std::string truth_topic = "sim/modem_" + std::to_string(modem_id) + "/fix";
  ros::Publisher truth_pub = nh.advertise<sensor_msgs::NavSatFix>(truth_topic, 10);
  ros::Publisher odom_pub = nh.advertise<nav_msgs::Odometry>("sim/ship/truth", 10);
  ros::Publisher gps_pub = nh.advertise<sensor_msgs::NavSatFix>("gps/fix", 10);
  const ros::WallTime t0 = ros::WallTime::now();
  auto elapsed = [&] { return (ros::WallTime::now() - t0).toSec() + start_offset; };
  // Wall stamps even under /use_sim_time: the modem simulator and drivers run on the wall clock.
  auto stamp = [] { return marine_io::toRosTimeOr(ros::WallTime::now().toSec()); };

  ros::WallTimer truth_timer =
      nh.createWallTimer(ros::WallDuration(truth_period), [&](const ros::WallTimerEvent&) {
        const cb::ShipSample s = track.at(elapsed());
        const ros::Time now = stamp();
        truth_pub.publish(toFix(s, -tp.transducer_depth_m, 0.0, now, "ship_modem"));
        auto o = boost::make_shared<nav_msgs::Odometry>();
        o->header.stamp = now;
        o->header.frame_id = "sim_ship_origin";  // ENU at the track origin
        o->child_frame_id = "sim_ship";
        o->pose.pose.position.x = s.east_m;
        o->pose.pose.position.y = s.north_m;
        o->pose.pose.position.z = -tp.transducer_depth_m;
        o->pose.pose.orientation.w = 1.0;
        o->twist.twist.linear.x = s.vel_east_mps;
        o->twist.twist.linear.y = s.vel_north_mps;
        odom_pub.publish(o);
      });
  ros::WallTimer gps_timer =
      nh.createWallTimer(ros::WallDuration(gps_period), [&](const ros::WallTimerEvent&) {
        const cb::ShipSample m = gps.measure(track.at(elapsed()), track.frame());
        gps_pub.publish(toFix(m, 0.0, gps_sigma, stamp(), frame_id));
      });
  ros::spin();
  return 0;
}
