// ship_sim_node: the surface ship of sim.launch. Flies a ShipTrack and publishes its true
// transducer position for the modem channel simulator and a noisy GPS fix for the ship's modem
// driver (and the estimator's ship GPS input). Wall clock throughout, like the drivers.
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/NavSatFix.h>

#include <cmath>
#include <functional>
#include <string>

#include "can_sim/core/ship_track.h"
#include "marine_io/ros/params.h"

namespace {

namespace cb = can_sim::ship;

const char* const kLog = "ship_sim";

// A key renamed to the unit-suffix convention (CONTRIBUTING.md): the old name is still read,
// with a warning naming the new one.
bool renamed(const ros::NodeHandle& pnh, const std::string& key, const std::string& old_key,
             double* v, const std::function<double(double)>& from_old = {}) {
  return marine_io::getRenamedParam<double>(pnh, marine_io::Renamed{key, old_key, from_old}, v,
                                            kLog);
}

bool loadParams(const ros::NodeHandle& pnh, cb::ShipTrackParams* p, double* gps_sigma_m,
                double* gps_period_s, double* truth_period_s, int* seed, int* modem_id,
                double* start_offset_s, std::string* error) {
  if (!renamed(pnh, "origin/latitude_deg", "origin/latitude", &p->origin_lat_deg) ||
      !renamed(pnh, "origin/longitude_deg", "origin/longitude", &p->origin_lon_deg)) {
    *error = pnh.resolveName("origin/latitude_deg") + " and origin/longitude_deg are required";
    return false;
  }
  XmlRpc::XmlRpcValue wps;
  if (!pnh.getParam("waypoints", wps) || wps.getType() != XmlRpc::XmlRpcValue::TypeArray) {
    *error = pnh.resolveName("waypoints") + " is required: a list of [north, east] (m)";
    return false;
  }
  for (int i = 0; i < wps.size(); ++i) {
    double n, e;
    if (wps[i].getType() != XmlRpc::XmlRpcValue::TypeArray || wps[i].size() != 2 ||
        !marine_io::xmlNumber(wps[i][0], &n) || !marine_io::xmlNumber(wps[i][1], &e)) {
      *error = "waypoint " + std::to_string(i) + " is not [north, east] (m)";
      return false;
    }
    p->waypoints_ne.emplace_back(n, e);
  }
  renamed(pnh, "speed_mps", "speed", &p->speed_mps);
  pnh.param("loop", p->loop, p->loop);
  renamed(pnh, "transducer_depth_m", "transducer_depth", &p->transducer_depth_m);
  renamed(pnh, "gps_sigma_m", "gps_sigma", gps_sigma_m);
  renamed(pnh, "gps_period_s", "gps_rate", gps_period_s, marine_io::hertzToPeriod);
  renamed(pnh, "truth_period_s", "truth_rate", truth_period_s, marine_io::hertzToPeriod);
  pnh.param("seed", *seed, *seed);
  pnh.param("modem_id", *modem_id, *modem_id);
  renamed(pnh, "start_offset_s", "start_offset", start_offset_s);
  if (!cb::ShipTrack::validate(*p, error)) return false;
  if (!(*gps_sigma_m >= 0.0) || !(*gps_period_s > 0.0) || !(*truth_period_s > 0.0) ||
      *modem_id < 1 || *modem_id > 127 || !std::isfinite(*start_offset_s)) {
    *error =
        "gps_sigma_m must be >= 0, gps_period_s and truth_period_s > 0, modem_id 1-127, "
        "start_offset_s finite";
    return false;
  }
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
  cb::ShipTrackParams tp;
  double gps_sigma = 1.5, gps_period = 1.0, truth_period = 0.1, start_offset = 0.0;
  int seed = 1, modem_id = 1;
  std::string frame_id = "ship_gps", error;
  pnh.param("frame_id", frame_id, frame_id);
  if (!loadParams(pnh, &tp, &gps_sigma, &gps_period, &truth_period, &seed, &modem_id, &start_offset,
                  &error)) {
    ROS_FATAL("ship_sim: %s", error.c_str());
    return 1;
  }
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
  auto stamp = [] { return ros::Time(ros::WallTime::now().toSec()); };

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
