// ROS messages <-> can_fleet's core: the cases the node test does not reach (unknown
// covariance, no ellipse, no position, not finite input).
#include <gtest/gtest.h>

#include <cmath>

#include "can_fleet/ros/conversions.h"

namespace cf = can_fleet::core;

namespace {
nav_msgs::Odometry odom() {
  nav_msgs::Odometry o;
  o.header.stamp = ros::Time(1798200000, 500000000);
  o.header.frame_id = "map";
  o.pose.pose.position.x = 10.0;
  o.pose.pose.position.y = 20.0;
  o.pose.pose.position.z = -3.0;
  o.pose.pose.orientation.w = 1.0;  // yaw 0 ENU: heading east, pi/2 NED
  o.twist.twist.linear.x = 2.0;
  return o;
}
}  // namespace

TEST(Conversions, OdometryWithoutCovarianceHasNoEllipse) {
  cf::NavEstimate e;
  ASSERT_TRUE(can_fleet::odomToEstimate(odom(), &e));
  EXPECT_DOUBLE_EQ(e.time_s, 1798200000.5);
  EXPECT_DOUBLE_EQ(e.east_m, 10.0);
  EXPECT_DOUBLE_EQ(e.north_m, 20.0);
  EXPECT_DOUBLE_EQ(e.depth_m, 3.0);
  EXPECT_FALSE(e.covariance_valid);  // all zeros: ROS's "unknown"
  EXPECT_TRUE(e.heading_valid);
  EXPECT_NEAR(e.heading_rad, M_PI / 2, 1e-12);
  EXPECT_NEAR(e.speed_mps, 2.0, 1e-12);
}

TEST(Conversions, UnusableOdometry) {
  cf::NavEstimate e;
  nav_msgs::Odometry o = odom();
  o.pose.pose.position.y = NAN;
  EXPECT_FALSE(can_fleet::odomToEstimate(o, &e));
  o = odom();
  o.header.stamp = ros::Time();
  EXPECT_FALSE(can_fleet::odomToEstimate(o, &e));
  o = odom();
  o.pose.pose.orientation.w = 0.0;  // zero quaternion: position kept, no heading or speed
  ASSERT_TRUE(can_fleet::odomToEstimate(o, &e));
  EXPECT_FALSE(e.heading_valid);
  EXPECT_FALSE(e.speed_valid);
}

TEST(Conversions, FixWithoutEllipseOrPosition) {
  cf::StatusReport r;
  r.time_s = 1798200000.25;
  sensor_msgs::NavSatFix f;
  EXPECT_FALSE(can_fleet::reportToFix(r, 41.5, -70.6, "map", 1.0, &f));  // no position
  r.position_valid = true;
  ASSERT_TRUE(can_fleet::reportToFix(r, 41.5, -70.6, "map", 1.0, &f));
  EXPECT_EQ(f.position_covariance_type, sensor_msgs::NavSatFix::COVARIANCE_TYPE_UNKNOWN);
  EXPECT_NEAR(f.header.stamp.toSec(), 1798200000.25, 1e-6);
  r.time_s = -5.0;  // no ros::Time
  EXPECT_FALSE(can_fleet::reportToFix(r, 41.5, -70.6, "map", 1.0, &f));
}

TEST(Conversions, MarkersDeletedWithoutPosition) {
  cf::VehicleTrack t;
  t.id = {"auv3", 4};
  const can_msgs::VehicleReport v = can_fleet::trackToMsg(t, 0, 0, true, -1.0, 100.0, "map");
  EXPECT_FALSE(v.received);
  EXPECT_EQ(v.battery_percent, -1);
  EXPECT_DOUBLE_EQ(v.rx_age, -1.0);
  visualization_msgs::MarkerArray a;
  can_fleet::vehicleMarkers(v, 2, "map", &a);
  ASSERT_EQ(a.markers.size(), 3u);
  for (const auto& m : a.markers) {
    EXPECT_EQ(m.action, visualization_msgs::Marker::DELETE) << m.ns;
    EXPECT_EQ(m.id, 2);
  }
}
