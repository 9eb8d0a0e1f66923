// The ROS message conversions of the glue (src/ros/conversions.cpp), without a roscore.
#include <gtest/gtest.h>

#include <cmath>

#include "iver3_interface/ros/conversions.h"

using namespace iver3_interface;
using can_msgs::HelmCommand;

namespace {
Calibration calibration() {
  Calibration cal;
  std::string err;
  EXPECT_TRUE(loadCalibrationFile(CONFIG_DIR "/calibration_default.yaml", &cal, &err)) << err;
  return cal;
}
}  // namespace

TEST(RosConversions, OsiToActuatorsDepthAndFrontseatFix) {
  protocol::Osi o;
  o.fins_raw = {{128, 138, 118, 128}};
  o.motor_raw = 128;
  o.lat_deg = 41.5;
  o.lon_deg = -70.6;
  o.depth_m = 3.0;
  const ros::Time t(1559743387.25);
  const Calibration cal = calibration();
  const auto a = toActuatorState(o, cal, t, "base_link");
  EXPECT_EQ(a.header.frame_id, "base_link");
  EXPECT_DOUBLE_EQ(a.header.stamp.toSec(), t.toSec());
  EXPECT_DOUBLE_EQ(a.fin_top, finCountsToRad(cal, kFinTop, 128));
  EXPECT_DOUBLE_EQ(a.fin_bottom, finCountsToRad(cal, kFinBottom, 138));
  EXPECT_DOUBLE_EQ(a.fin_port, finCountsToRad(cal, kFinPort, 118));
  EXPECT_NEAR(a.prop_speed, 0.0, 1e-12);
  EXPECT_TRUE(a.commanded);
  const auto d = toDepth(o, 0.01, t, "depth_sensor");
  EXPECT_DOUBLE_EQ(d.depth, 3.0);
  EXPECT_DOUBLE_EQ(d.variance, 0.01);
  EXPECT_EQ(d.header.frame_id, "depth_sensor");
  const auto f = toFrontseatFix(o, t, "base_link");
  EXPECT_EQ(f.status.status, sensor_msgs::NavSatStatus::STATUS_NO_FIX);
  EXPECT_DOUBLE_EQ(f.latitude, 41.5);
  EXPECT_DOUBLE_EQ(f.altitude, -3.0);
}

TEST(RosConversions, ImuIsEnuFluAndRefusesNaN) {
  sensor_msgs::Imu m;
  // Level, heading north: FLU x points north = ENU +y, a yaw of +90 deg.
  ASSERT_TRUE(toImu(0.0, 0.0, 0.0, 0.01, 0.03, ros::Time(1.0), "imu", &m));
  EXPECT_NEAR(m.orientation.w, std::cos(M_PI / 4), 1e-12);
  EXPECT_NEAR(m.orientation.z, std::sin(M_PI / 4), 1e-12);
  EXPECT_DOUBLE_EQ(m.orientation_covariance[0], 1e-4);
  EXPECT_DOUBLE_EQ(m.orientation_covariance[8], 9e-4);
  EXPECT_DOUBLE_EQ(m.angular_velocity_covariance[0], -1.0);
  sensor_msgs::Imu untouched;
  EXPECT_FALSE(toImu(NAN, 0.0, 0.0, 0.01, 0.03, ros::Time(1.0), "imu", &untouched));
  EXPECT_EQ(untouched.header.frame_id, "");
}

TEST(RosConversions, GpsFixAndStatus) {
  protocol::Gprmc g;
  g.valid = true;
  g.lat_deg = 41.0;
  g.lon_deg = -70.0;
  const auto f = toGpsFix(g, 3.0, ros::Time(2.0), "gps");
  EXPECT_EQ(f.status.status, sensor_msgs::NavSatStatus::STATUS_FIX);
  EXPECT_DOUBLE_EQ(f.position_covariance[0], 9.0);
  EXPECT_DOUBLE_EQ(f.position_covariance[8], 36.0);
  protocol::Osi o;
  o.mode = "N";
  o.error = "N";
  o.battery_pct = 87.0;
  const auto s = toFrontseatStatus(o, true, "none", ros::Time(2.0));
  EXPECT_EQ(s.mode_description, "normal (backseat set-points)");
  EXPECT_TRUE(s.backseat_commanding);
  EXPECT_DOUBLE_EQ(s.battery_percent, 87.0);
  o.battery_pct.reset();
  EXPECT_DOUBLE_EQ(toFrontseatStatus(o, false, "", ros::Time(2.0)).battery_percent, -1.0);
}

TEST(RosConversions, HelmCommandHeadingIsCopiedNed) {
  HelmCommand c;
  c.header.stamp = ros::Time(10.0);
  c.mode = HelmCommand::HEADING_DEPTH_SPEED;
  c.heading = M_PI / 2;  // NED east, as $OMS sends it: no frame conversion on the way
  c.depth = 5.0;
  c.speed = 1.2;
  c.max_pitch = 0.2;
  protocol::HelmRequest r;
  ASSERT_TRUE(fromHelmCommand(c, &r));
  EXPECT_EQ(r.kind, protocol::HelmRequest::Kind::kHeadingDepthSpeed);
  EXPECT_DOUBLE_EQ(r.heading_rad, M_PI / 2);
  EXPECT_DOUBLE_EQ(r.depth_m, 5.0);
  EXPECT_DOUBLE_EQ(r.speed_mps, 1.2);
  EXPECT_DOUBLE_EQ(r.max_pitch_rad, 0.2);
  EXPECT_DOUBLE_EQ(r.stamp_s, 10.0);
  c.heading = NAN;
  ASSERT_TRUE(fromHelmCommand(c, &r));
  EXPECT_TRUE(std::isnan(r.heading_rad));  // left to the safety checker, which refuses it
  c.mode = HelmCommand::FINS_PROP;
  c.fin_port = 0.1;
  c.prop_speed = 50.0;
  ASSERT_TRUE(fromHelmCommand(c, &r));
  EXPECT_DOUBLE_EQ(r.fins_rad[2], 0.1);
  EXPECT_DOUBLE_EQ(r.prop_rad_s, 50.0);
  c.mode = 7;
  protocol::HelmRequest before = r;
  EXPECT_FALSE(fromHelmCommand(c, &r));
  EXPECT_DOUBLE_EQ(r.prop_rad_s, before.prop_rad_s);
}
