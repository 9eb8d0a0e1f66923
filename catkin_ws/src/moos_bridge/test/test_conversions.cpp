#include <gtest/gtest.h>

#include <cmath>

#include "moos_bridge/ros/conversions.h"

using namespace moos_bridge;

namespace {
geometry_msgs::Quaternion yawQuat(double yaw_enu) {
  geometry_msgs::Quaternion q;
  q.w = std::cos(yaw_enu / 2);
  q.z = std::sin(yaw_enu / 2);
  return q;
}
}  // namespace

// Heading <-> yaw itself is tested with marine_io (test_heading.cpp), its one copy.

TEST(Conversions, FixDepthAndCovariance) {
  sensor_msgs::NavSatFix f;
  f.status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
  f.latitude = 41.5;
  f.longitude = -70.6;
  f.altitude = -12.0;
  f.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_KNOWN;
  f.position_covariance = {4, 0.5, 0, 0.5, 9, 0, 0, 0, 1};
  core::NavFix c;
  ASSERT_TRUE(fixToCore(f, &c));
  EXPECT_EQ(c.depth_m, 12.0);  // altitude = -depth
  EXPECT_EQ(c.var_east_m2, 4.0);
  EXPECT_EQ(c.var_north_m2, 9.0);
  EXPECT_EQ(c.cov_en_m2, 0.5);
  f.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_UNKNOWN;
  ASSERT_TRUE(fixToCore(f, &c));
  EXPECT_LT(c.var_east_m2, 0.0);
  f.latitude = NAN;
  EXPECT_FALSE(fixToCore(f, &c));
  f.latitude = 41.5;
  f.status.status = sensor_msgs::NavSatStatus::STATUS_NO_FIX;
  EXPECT_FALSE(fixToCore(f, &c));
}

TEST(Conversions, OdomHeadingAndSpeedOverGround) {
  nav_msgs::Odometry o;
  // Facing north-west (yaw 135 deg ENU), moving 1 m/s forward and 0.5 m/s to port (FLU).
  o.pose.pose.orientation = yawQuat(0.75 * M_PI);
  o.twist.twist.linear.x = 1.0;
  o.twist.twist.linear.y = 0.5;
  o.twist.twist.linear.z = 0.3;  // vertical: not part of NAV_SPEED
  core::NavMotion m;
  ASSERT_TRUE(odomToCore(o, &m));
  EXPECT_NEAR(m.heading_rad, 1.75 * M_PI, 1e-9);  // 315 deg
  EXPECT_NEAR(m.speed_mps, std::hypot(1.0, 0.5), 1e-9);
  // Pitched 90 deg nose up, all forward speed is vertical: no speed over ground.
  o.pose.pose.orientation.w = std::cos(-M_PI / 4);
  o.pose.pose.orientation.x = 0;
  o.pose.pose.orientation.y = std::sin(-M_PI / 4);  // FLU pitch about +y, negative = nose up
  o.pose.pose.orientation.z = 0;
  o.twist.twist.linear.y = 0.0;
  o.twist.twist.linear.z = 0.0;
  ASSERT_TRUE(odomToCore(o, &m));
  EXPECT_NEAR(m.speed_mps, 0.0, 1e-9);
  o.pose.pose.orientation = geometry_msgs::Quaternion();
  o.pose.pose.orientation.w = 0.0;  // zero norm
  EXPECT_FALSE(odomToCore(o, &m));
  o.pose.pose.orientation = yawQuat(0.0);
  o.twist.twist.linear.x = NAN;
  EXPECT_FALSE(odomToCore(o, &m));
}

TEST(Conversions, SetpointToHelmCommand) {
  core::HelmSetpoint sp;
  sp.stamp_s = 1700000000.25;
  sp.heading_rad = M_PI / 2;  // east
  sp.depth_m = 6.0;
  sp.speed_mps = 1.2;
  const auto c = setpointToHelm(sp, 0.2);
  EXPECT_EQ(c.mode, can_msgs::HelmCommand::HEADING_DEPTH_SPEED);
  EXPECT_EQ(c.heading, M_PI / 2);  // NED east, copied: no ENU round trip
  EXPECT_EQ(c.depth, 6.0);
  EXPECT_EQ(c.speed, 1.2);
  EXPECT_EQ(c.max_pitch, 0.2);
  EXPECT_NEAR(c.header.stamp.toSec(), 1700000000.25, 1e-6);
  // A stamp that is no ros::Time must not throw: it becomes 0, which the driver finds stale.
  sp.stamp_s = -5.0;
  EXPECT_EQ(setpointToHelm(sp, 0.2).header.stamp, ros::Time(0));
  sp.stamp_s = NAN;
  EXPECT_EQ(setpointToHelm(sp, 0.2).header.stamp, ros::Time(0));
}

TEST(Conversions, Status) {
  can_msgs::NavStatus s;
  s.estimator = "can_kin";
  s.initialized = true;
  s.ranges_used = 4;
  const auto h = statusToCore(s);
  EXPECT_TRUE(h.known);
  EXPECT_EQ(h.estimator, "can_kin");
  EXPECT_TRUE(h.initialized);
  EXPECT_EQ(h.ranges_used, 4u);
}
