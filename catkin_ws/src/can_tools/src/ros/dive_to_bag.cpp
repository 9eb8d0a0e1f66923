#include "can_tools/ros/dive_to_bag.h"

#include <can_msgs/ActuatorState.h>
#include <can_msgs/Depth.h>
#include <can_msgs/Dvl.h>
#include <can_msgs/OwttRange.h>
#include <rosbag/bag.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>

#include "can_nav/ros/conversions.h"

namespace can_tools {

namespace cr = can_nav::ros_glue;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

sensor_msgs::NavSatFix fix(const ros::Time& stamp, const std::string& frame, double lat, double lon,
                           double sigma_m) {
  sensor_msgs::NavSatFix f;
  f.header.stamp = stamp;
  f.header.frame_id = frame;
  f.status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
  f.status.service = sensor_msgs::NavSatStatus::SERVICE_GPS;
  f.latitude = lat;
  f.longitude = lon;
  f.altitude = 0.0;
  f.position_covariance[0] = f.position_covariance[4] = sigma_m * sigma_m;
  f.position_covariance[8] = 100.0;  // no vertical information in the dive files
  f.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN;
  return f;
}

}  // namespace

bool writeDiveBag(const Dive& dive, const std::string& path, const BagTopics& topics,
                  std::map<std::string, size_t>* counts, std::string* error) {
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    *error = path + ": " + e.what();
    return false;
  }
  counts->clear();
  bool ok = true;
  auto stamp = [&](double t, ros::Time* s) {
    // Bags refuse stamps before ros::TIME_MIN: a dive in relative time cannot become one.
    if (!cr::toRosTime(t, s) || *s < ros::TIME_MIN) {
      *error = "time " + std::to_string(t) + " is not a UTC epoch time a bag can hold";
      ok = false;
    }
    return ok;
  };
  auto write = [&](const std::string& topic, const ros::Time& s, const auto& msg) {
    bag.write(topic, s, msg);
    ++(*counts)[topic];
  };
  ros::Time s;
  try {
    const auto& a = dive.actuators;
    for (size_t i = 0; i < a.rows() && stamp(a.col("t")[i], &s); ++i) {
      can_msgs::ActuatorState m;
      m.header.stamp = s;
      m.header.frame_id = "base_link";
      m.fin_top = a.col("fin_top_deg")[i];  // already rad: readDive converts
      m.fin_bottom = a.col("fin_bottom_deg")[i];
      m.fin_port = a.col("fin_port_deg")[i];
      m.fin_starboard = a.col("fin_stbd_deg")[i];
      m.prop_speed = a.col("prop_rpm")[i];  // rad/s
      m.commanded = true;
      write(topics.actuators, s, m);
    }
    const auto& h = dive.ahrs;
    for (size_t i = 0; i < h.rows() && stamp(h.col("t")[i], &s); ++i) {
      sensor_msgs::Imu m;
      m.header.stamp = s;
      m.header.frame_id = "base_link";
      const Eigen::Quaterniond q = cr::rpyNedToQuaternionEnu(
          h.col("roll_deg")[i], h.col("pitch_deg")[i], h.col("heading_deg")[i]);
      m.orientation.w = q.w();
      m.orientation.x = q.x();
      m.orientation.y = q.y();
      m.orientation.z = q.z();
      const double var = std::pow(1.0 * kDeg, 2);  // Table 1: 1 deg
      m.orientation_covariance[0] = m.orientation_covariance[4] = m.orientation_covariance[8] = var;
      m.angular_velocity_covariance[0] = -1.0;  // not measured (REP-145)
      m.linear_acceleration_covariance[0] = -1.0;
      write(topics.imu, s, m);
    }
    const auto& d = dive.depth;
    for (size_t i = 0; i < d.rows() && stamp(d.col("t")[i], &s); ++i) {
      can_msgs::Depth m;
      m.header.stamp = s;
      m.header.frame_id = "depth_sensor";
      m.depth = d.col("depth_m")[i];
      m.variance = 0.0;
      write(topics.depth, s, m);
    }
    if (dive.has_dvl()) {
      const auto& v = dive.dvl;
      for (size_t i = 0; i < v.rows() && stamp(v.col("t")[i], &s); ++i) {
        can_msgs::Dvl m;
        m.header.stamp = s;
        m.header.frame_id = "base_link";
        const Eigen::Vector3d flu =
            cr::frdToFlu(Eigen::Vector3d(v.col("u_mps")[i], v.col("v_mps")[i], v.col("w_mps")[i]));
        m.velocity.x = flu(0);
        m.velocity.y = flu(1);
        m.velocity.z = flu(2);
        m.altitude = -1.0;
        m.valid = true;
        write(topics.dvl, s, m);
      }
    }
    const auto& g = dive.vehicle_gps;
    for (size_t i = 0; i < g.rows() && stamp(g.col("t")[i], &s); ++i)
      write(topics.gps, s, fix(s, "gps", g.col("lat_deg")[i], g.col("lon_deg")[i], 2.0));
    const auto& sh = dive.ship_gps;
    for (size_t i = 0; i < sh.rows() && stamp(sh.col("t")[i], &s); ++i)
      write(topics.ship, s, fix(s, "ship_gps", sh.col("lat_deg")[i], sh.col("lon_deg")[i], 1.5));
    const auto& o = dive.owtt;
    for (size_t i = 0; i < o.rows() && stamp(o.col("toa")[i], &s); ++i) {
      can_msgs::OwttRange m;
      m.header.stamp = s;
      m.header.frame_id = "modem";
      ros::Time tol;
      if (!stamp(o.col("tol")[i], &tol)) break;
      m.tol = tol;
      m.toa = s;
      m.src = static_cast<uint8_t>(o.col("src")[i]);
      m.dest = static_cast<uint8_t>(o.col("dest")[i]);
      m.travel_time = o.col("travel_time_s")[i];
      m.sound_speed = dive.meta.sound_speed_mps;
      m.range = m.travel_time * m.sound_speed;
      m.range_rate = o.col("range_rate_mps")[i];
      m.range_rate_valid = true;
      m.ship_latitude = o.col("ship_lat_deg")[i];
      m.ship_longitude = o.col("ship_lon_deg")[i];
      m.ship_depth = o.col("ship_depth_m")[i];
      m.ship_position_valid = true;
      write(topics.owtt, s, m);
    }
  } catch (const rosbag::BagException& e) {
    *error = path + ": " + e.what();
    ok = false;
  }
  bag.close();
  return ok;
}

}  // namespace can_tools
