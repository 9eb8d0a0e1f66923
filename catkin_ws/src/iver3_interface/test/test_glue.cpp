// rostest: the glue class in-process. Parameter validation fails loudly, and a timestamped
// replay goes through the real publishing path with known values (protocols.md examples).
#include <can_msgs/ActuatorState.h>
#include <can_msgs/Depth.h>
#include <can_msgs/RawSentence.h>
#include <gtest/gtest.h>
#include <iver3_interface/FrontseatStatus.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>

#include <cmath>
#include <functional>
#include <mutex>
#include <stdexcept>

#include "iver3_interface/ros/iver3_driver_ros.h"
#include "marine_io/ros/rostest_main.h"
#include "marine_io/testing/wait_for.h"

using iver3_interface::Iver3DriverRos;
using marine_io::testing::waitFor;

namespace {
void baseParams(ros::NodeHandle& p) {
  p.setParam("remote_helm_version", 5);
  p.setParam("calibration_file", std::string(CONFIG_DIR "/calibration_default.yaml"));
  p.setParam("port", std::string("/nonexistent/tty"));
}

std::string constructError(ros::NodeHandle& p) {
  try {
    Iver3DriverRos glue(ros::NodeHandle(), p, "test");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(GlueParams, RequiredKeysAndRangesFailLoudly) {
  ros::NodeHandle p("~missing_rh");
  p.setParam("calibration_file", std::string(CONFIG_DIR "/calibration_default.yaml"));
  p.setParam("port", std::string("/nonexistent/tty"));
  EXPECT_NE(constructError(p).find("remote_helm_version"), std::string::npos);

  ros::NodeHandle q("~missing_port");
  q.setParam("remote_helm_version", 5);
  q.setParam("calibration_file", std::string(CONFIG_DIR "/calibration_default.yaml"));
  EXPECT_NE(constructError(q).find("port"), std::string::npos);

  ros::NodeHandle r("~bad_cal");
  baseParams(r);
  r.setParam("calibration_file", std::string("/nonexistent/cal.yaml"));
  EXPECT_NE(constructError(r).find("calibration"), std::string::npos);

  ros::NodeHandle s("~bad_range");
  baseParams(s);
  s.setParam("resend_period_s", 9.0);  // beyond oms_timeout_s = 5: the UVC would time out
  EXPECT_NE(constructError(s).find("resend_period_s"), std::string::npos);

  ros::NodeHandle t("~bad_transport");
  baseParams(t);
  t.setParam("transport", std::string("carrier_pigeon"));
  EXPECT_NE(constructError(t).find("transport"), std::string::npos);

  // Keys renamed to the unit-suffix convention still work under their old names: a 100 Hz
  // poll_rate_hz is read as a 0.01 s poll_period_s, and refused under the new name.
  ros::NodeHandle u("~old_name");
  baseParams(u);
  u.setParam("poll_rate_hz", 100.0);
  EXPECT_NE(constructError(u).find("poll_period_s"), std::string::npos);
  ros::NodeHandle v("~old_names_ok");
  baseParams(v);
  v.setParam("poll_rate_hz", 5.0);
  v.setParam("limits/max_pitch_deg", 30.0);
  v.setParam("limits/default_pitch_deg", 10.0);
  v.setParam("yaw_stddev_deg", 1.0);
  EXPECT_EQ(constructError(v), "");
  iver3_interface::GlueParams gp;
  std::string err;
  ASSERT_TRUE(iver3_interface::loadGlueParams(v, "test", &gp, &err)) << err;
  EXPECT_NEAR(gp.driver.link.poll_period_s, 0.2, 1e-12);
  EXPECT_NEAR(gp.driver.link.limits.max_pitch_rad, 30.0 * M_PI / 180.0, 1e-12);
  EXPECT_NEAR(gp.yaw_stddev_rad, M_PI / 180.0, 1e-12);
  // An old name in a user's overlay wins over the default file's new name.
  v.setParam("limits/default_pitch_rad", 0.1);
  ASSERT_TRUE(iver3_interface::loadGlueParams(v, "test", &gp, &err)) << err;
  EXPECT_NEAR(gp.driver.link.limits.default_pitch_rad, 10.0 * M_PI / 180.0, 1e-12);

  // ~url replaces ~transport/~port/~baud; a bad one names what is wrong.
  ros::NodeHandle w("~bad_url");
  baseParams(w);
  w.setParam("url", std::string("serial:///dev/ttyUSB0?baud=1234"));
  const std::string url_error = constructError(w);
  EXPECT_NE(url_error.find("url"), std::string::npos) << url_error;
  EXPECT_NE(url_error.find("1234"), std::string::npos) << url_error;
  ros::NodeHandle x("~url_ok");
  baseParams(x);
  x.deleteParam("port");  // not needed with a URL
  x.setParam("url", std::string("serial:///nonexistent/tty?baud=9600"));
  ASSERT_TRUE(iver3_interface::loadGlueParams(x, "test", &gp, &err)) << err;
  EXPECT_EQ(gp.driver.transport.path, "/nonexistent/tty");
  EXPECT_EQ(gp.driver.transport.serial.baud, 9600);
  EXPECT_EQ(constructError(x), "");

  ros::NodeHandle ok("~ok");
  baseParams(ok);
  EXPECT_EQ(constructError(ok), "");  // a missing device is retried, not fatal
}

TEST(GlueReplay, PublishesKnownValues) {
  ros::NodeHandle nh("replay");
  ros::NodeHandle p("~replay");
  p.setParam("remote_helm_version", 5);
  p.setParam("calibration_file", std::string(CONFIG_DIR "/calibration_default.yaml"));
  p.setParam("transport", std::string("replay"));
  p.setParam("replay_file", std::string(TEST_DATA_DIR "/replay_sample.txt"));
  p.setParam("replay_rate", 0.0);
  p.setParam("replay_start_delay_s", 1.0);  // lets the subscribers connect first
  std::mutex mu;
  sensor_msgs::Imu::ConstPtr imu;
  can_msgs::Depth::ConstPtr depth;
  can_msgs::ActuatorState::ConstPtr act;
  sensor_msgs::NavSatFix::ConstPtr dr;
  iver3_interface::FrontseatStatus::ConstPtr status;
  int raw = 0;
  can_msgs::RawSentence::ConstPtr first_raw;
  auto s1 = nh.subscribe<sensor_msgs::Imu>("imu/data", 10,
                                           boost::function<void(const sensor_msgs::Imu::ConstPtr&)>(
                                               [&](const sensor_msgs::Imu::ConstPtr& m) {
                                                 std::lock_guard<std::mutex> l(mu);
                                                 if (!imu) imu = m;
                                               }));
  auto s2 = nh.subscribe<can_msgs::Depth>("depth", 10,
                                          boost::function<void(const can_msgs::Depth::ConstPtr&)>(
                                              [&](const can_msgs::Depth::ConstPtr& m) {
                                                std::lock_guard<std::mutex> l(mu);
                                                depth = m;
                                              }));
  auto s3 = nh.subscribe<can_msgs::ActuatorState>(
      "actuators", 10,
      boost::function<void(const can_msgs::ActuatorState::ConstPtr&)>(
          [&](const can_msgs::ActuatorState::ConstPtr& m) {
            std::lock_guard<std::mutex> l(mu);
            act = m;
          }));
  auto s4 = nh.subscribe<sensor_msgs::NavSatFix>(
      "frontseat/fix", 10,
      boost::function<void(const sensor_msgs::NavSatFix::ConstPtr&)>(
          [&](const sensor_msgs::NavSatFix::ConstPtr& m) {
            std::lock_guard<std::mutex> l(mu);
            dr = m;
          }));
  auto s5 = nh.subscribe<iver3_interface::FrontseatStatus>(
      "frontseat/status", 10,
      boost::function<void(const iver3_interface::FrontseatStatus::ConstPtr&)>(
          [&](const iver3_interface::FrontseatStatus::ConstPtr& m) {
            std::lock_guard<std::mutex> l(mu);
            status = m;
          }));
  auto s6 = nh.subscribe<can_msgs::RawSentence>(
      "raw", 100,
      boost::function<void(const can_msgs::RawSentence::ConstPtr&)>(
          [&](const can_msgs::RawSentence::ConstPtr& m) {
            std::lock_guard<std::mutex> l(mu);
            if (!first_raw) first_raw = m;
            ++raw;
          }));
  Iver3DriverRos glue(nh, p, "replay");
  ASSERT_TRUE(waitFor(
      [&] {
        std::lock_guard<std::mutex> l(mu);
        return imu && depth && act && dr && status && raw >= 8;
      },
      10.0));
  std::lock_guard<std::mutex> l(mu);
  // $OSI depth 10.00 ft; stamp from the file.
  EXPECT_NEAR(depth->depth, 3.048, 1e-9);
  EXPECT_NEAR(depth->header.stamp.toSec(), 1559743387.00, 1e-3);
  // $C pitch -3.89, roll -2.63 with the $OSI true heading 271.3 deg:
  // ENU yaw = 90 - 271.3 = -181.3 -> 178.7 deg; FLU pitch = +3.89 deg; roll = -2.63 deg.
  const auto& q = imu->orientation;
  const double roll = std::atan2(2 * (q.w * q.x + q.y * q.z), 1 - 2 * (q.x * q.x + q.y * q.y));
  const double pitch = std::asin(2 * (q.w * q.y - q.z * q.x));
  const double yaw = std::atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z));
  EXPECT_NEAR(roll * 180 / M_PI, -2.63, 1e-6);
  EXPECT_NEAR(pitch * 180 / M_PI, 3.89, 1e-6);
  EXPECT_NEAR(yaw * 180 / M_PI, 178.7, 1e-6);
  EXPECT_NEAR(imu->header.stamp.toSec(), 1559743387.02, 1e-3);
  EXPECT_NEAR(act->fin_top, 0.0, 1e-12);  // 0x80 counts = neutral
  EXPECT_NEAR(dr->latitude, 41.123456, 1e-9);
  EXPECT_NEAR(dr->longitude, -70.654321, 1e-9);
  EXPECT_NEAR(dr->altitude, -3.048, 1e-9);
  // The raw topic carries the line as read, without its line end, stamped with the file time.
  EXPECT_FALSE(first_raw->outgoing);
  EXPECT_EQ(first_raw->sentence.rfind("$OSI,8080808080,N,3,", 0), 0u) << first_raw->sentence;
  EXPECT_EQ(first_raw->sentence.back(), 'A');  // "*3A", no CR LF
  EXPECT_NEAR(first_raw->header.stamp.toSec(), 1559743387.00, 1e-3);
  EXPECT_EQ(status->mode, "N");
  EXPECT_EQ(status->error, "N");
  EXPECT_DOUBLE_EQ(status->battery_percent, 87.0);
}

MARINE_IO_ROSTEST_MAIN("test_glue")
