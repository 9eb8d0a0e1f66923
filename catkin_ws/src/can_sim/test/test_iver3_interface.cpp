// rostest: the driver nodelet, loaded in a manager, against the frontseat simulator on a pty.
// Checks outputs (frames, ENU conversion, covariances, DR/GPS flags, diagnostics) and the helm
// path (forwarding, refusal of NaN, watchdog release).
#include <can_msgs/ActuatorState.h>
#include <can_msgs/Depth.h>
#include <can_msgs/HelmCommand.h>
#include <can_msgs/RawSentence.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <iver3_interface/FrontseatStatus.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <std_msgs/Empty.h>
#include <std_msgs/String.h>

#include <cmath>
#include <functional>
#include <limits>
#include <mutex>

#include "marine_io/ros/rostest_main.h"
#include "marine_io/testing/wait_for.h"

namespace {
std::mutex g_mu;
sensor_msgs::Imu::ConstPtr g_imu;
can_msgs::Depth::ConstPtr g_depth;
can_msgs::ActuatorState::ConstPtr g_act;
sensor_msgs::NavSatFix::ConstPtr g_dr, g_gps;
iver3_interface::FrontseatStatus::ConstPtr g_status;
int g_raw_rx = 0, g_raw_tx = 0;
std::string g_last_oms;  // the last $OMS written to the UVC
std::map<std::string, std::string> g_diag;

template <typename M>
void keep(typename M::ConstPtr* slot, const typename M::ConstPtr& m) {
  std::lock_guard<std::mutex> l(g_mu);
  *slot = m;
}

template <typename M, typename F>
ros::Subscriber sub(ros::NodeHandle& nh, const std::string& topic, F f) {
  return nh.subscribe<M>(topic, 100, boost::function<void(const typename M::ConstPtr&)>(f));
}

// The conditions read what the subscriber callbacks write: each poll takes their lock.
bool waitFor(const std::function<bool()>& cond, double timeout_s) {
  return marine_io::testing::waitFor(
      [&] {
        std::lock_guard<std::mutex> l(g_mu);
        return cond();
      },
      timeout_s, 0.02);
}

can_msgs::HelmCommand hds(double heading_ned_rad, double depth, double speed) {
  can_msgs::HelmCommand c;
  c.header.stamp = ros::Time::now();
  c.mode = can_msgs::HelmCommand::HEADING_DEPTH_SPEED;
  c.heading = heading_ned_rad;
  c.depth = depth;
  c.speed = speed;
  return c;
}
}  // namespace

class NodeletInterface : public ::testing::Test {
 protected:
  void SetUp() override {
    ros::NodeHandle nh("auv");
    subs_.push_back(sub<sensor_msgs::Imu>(nh, "imu/data", [](const sensor_msgs::Imu::ConstPtr& m) {
      keep<sensor_msgs::Imu>(&g_imu, m);
    }));
    subs_.push_back(sub<can_msgs::Depth>(nh, "depth", [](const can_msgs::Depth::ConstPtr& m) {
      keep<can_msgs::Depth>(&g_depth, m);
    }));
    subs_.push_back(sub<can_msgs::ActuatorState>(nh, "actuators",
                                                 [](const can_msgs::ActuatorState::ConstPtr& m) {
                                                   keep<can_msgs::ActuatorState>(&g_act, m);
                                                 }));
    subs_.push_back(sub<sensor_msgs::NavSatFix>(
        nh, "frontseat/fix",
        [](const sensor_msgs::NavSatFix::ConstPtr& m) { keep<sensor_msgs::NavSatFix>(&g_dr, m); }));
    subs_.push_back(
        sub<sensor_msgs::NavSatFix>(nh, "gps/fix", [](const sensor_msgs::NavSatFix::ConstPtr& m) {
          keep<sensor_msgs::NavSatFix>(&g_gps, m);
        }));
    subs_.push_back(sub<iver3_interface::FrontseatStatus>(
        nh, "frontseat/status", [](const iver3_interface::FrontseatStatus::ConstPtr& m) {
          keep<iver3_interface::FrontseatStatus>(&g_status, m);
        }));
    subs_.push_back(
        sub<can_msgs::RawSentence>(nh, "raw", [](const can_msgs::RawSentence::ConstPtr& m) {
          std::lock_guard<std::mutex> l(g_mu);
          (m->outgoing ? g_raw_tx : g_raw_rx)++;
          if (m->outgoing && m->sentence.rfind("$OMS,", 0) == 0) g_last_oms = m->sentence;
        }));
    subs_.push_back(sub<diagnostic_msgs::DiagnosticArray>(
        nh, "/diagnostics", [](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
          std::lock_guard<std::mutex> l(g_mu);
          for (const auto& s : m->status) {
            if (s.name.find("frontseat link") == std::string::npos) continue;
            for (const auto& kv : s.values) g_diag[kv.key] = kv.value;
            g_diag["__level"] = std::to_string(static_cast<int>(s.level));
          }
        }));
    helm_ = nh.advertise<can_msgs::HelmCommand>("helm/command", 10);
  }
  std::vector<ros::Subscriber> subs_;
  ros::Publisher helm_;
};

TEST_F(NodeletInterface, PublishesConvertedOutputs) {
  // Raw tx is checked too: the first batch received may be all replies, before the next poll.
  ASSERT_TRUE(waitFor(
      [] { return g_imu && g_depth && g_act && g_dr && g_status && g_gps && g_raw_tx > 0; }, 30.0))
      << "imu " << !!g_imu << " depth " << !!g_depth << " act " << !!g_act << " dr " << !!g_dr
      << " status " << !!g_status << " gps " << !!g_gps;
  std::lock_guard<std::mutex> l(g_mu);
  // Simulator at rest, level, heading north: FLU x along ENU +y, i.e. yaw +90 deg.
  EXPECT_EQ(g_imu->header.frame_id, "base_link");
  EXPECT_NEAR(g_imu->orientation.w, std::cos(M_PI / 4), 0.02);
  EXPECT_NEAR(g_imu->orientation.z, std::sin(M_PI / 4), 0.02);
  EXPECT_GT(g_imu->orientation_covariance[0], 0.0);
  EXPECT_NEAR(g_imu->orientation_covariance[8], std::pow(2.0 * M_PI / 180.0, 2), 1e-9);
  EXPECT_EQ(g_imu->angular_velocity_covariance[0], -1.0);
  EXPECT_GE(g_depth->depth, 0.0);
  EXPECT_LT(g_depth->depth, 0.5);
  EXPECT_NEAR(g_act->fin_top, 0.0, 1e-9);  // neutral counts = 0 rad
  EXPECT_NEAR(g_act->prop_speed, 0.0, 1e-9);
  EXPECT_TRUE(g_act->commanded);
  EXPECT_EQ(g_dr->status.status, sensor_msgs::NavSatStatus::STATUS_NO_FIX);  // DR flag
  EXPECT_NEAR(g_dr->latitude, 41.5, 1e-3);
  EXPECT_NEAR(g_dr->longitude, -70.6, 1e-3);
  EXPECT_EQ(g_gps->status.status, sensor_msgs::NavSatStatus::STATUS_FIX);  // at the surface
  EXPECT_EQ(g_status->mode, "S");
  EXPECT_EQ(g_status->error, "N");
  EXPECT_GT(g_raw_rx, 0);
  EXPECT_GT(g_raw_tx, 0);
}

TEST_F(NodeletInterface, HelmForwardRefuseAndWatchdog) {
  ASSERT_TRUE(waitFor([] { return g_status && g_diag.count("acks_ok"); }, 30.0));
  ASSERT_TRUE(waitFor([&] { return helm_.getNumSubscribers() > 0; }, 10.0));
  // Heading east (NED pi/2), 2 m, 1 m/s, refreshed at 4 Hz.
  for (int i = 0; i < 12; ++i) {
    helm_.publish(hds(M_PI / 2, 2.0, 1.0));
    ros::WallDuration(0.25).sleep();
  }
  EXPECT_TRUE(waitFor([] { return g_status->backseat_commanding && g_status->mode == "N"; }, 3.0))
      << "mode " << g_status->mode;
  {
    // The heading reaches the wire as it was sent: 90 degrees clockwise from north, no line end.
    std::lock_guard<std::mutex> l(g_mu);
    EXPECT_EQ(g_last_oms.rfind("$OMS,90.0,2.0,", 0), 0u) << g_last_oms;
    EXPECT_EQ(g_last_oms.find_first_of("\r\n"), std::string::npos);
  }
  // NaN is refused and counted; nothing crashes.
  helm_.publish(hds(std::numeric_limits<double>::quiet_NaN(), 2.0, 1.0));
  EXPECT_TRUE(waitFor(
      [] { return g_diag.count("commands_refused") && std::stoi(g_diag["commands_refused"]) >= 1; },
      3.0));
  // Stop refreshing: the watchdog releases after command_timeout_s (3 s).
  EXPECT_TRUE(waitFor([] { return !g_status->backseat_commanding; }, 8.0));
  {
    std::lock_guard<std::mutex> l(g_mu);
    EXPECT_EQ(g_status->last_release_reason, "watchdog: command_stale");
    EXPECT_EQ(g_diag["connected"], "true");
    EXPECT_EQ(g_diag["__level"], "0");
  }
  // Direct mode: angles -> counts ($OMP) in the driver, counts -> angles in the simulator and
  // back through $OSI, so the published fin matches within one count (0.3529 deg).
  can_msgs::HelmCommand f;
  f.mode = can_msgs::HelmCommand::FINS_PROP;
  f.fin_top = 5.0 * M_PI / 180.0;
  f.fin_bottom = 5.0 * M_PI / 180.0;
  f.prop_speed = 50.0;
  bool seen = false;
  for (int i = 0; i < 20 && !seen; ++i) {
    f.header.stamp = ros::Time::now();
    helm_.publish(f);
    ros::WallDuration(0.25).sleep();
    std::lock_guard<std::mutex> l(g_mu);
    seen = g_status->mode == "A" && std::fabs(g_act->fin_top - f.fin_top) < 0.0062 &&
           std::fabs(g_act->prop_speed - 50.0) < 1.3;
  }
  std::lock_guard<std::mutex> l(g_mu);
  EXPECT_TRUE(seen) << "mode " << g_status->mode << " fin_top " << g_act->fin_top << " prop "
                    << g_act->prop_speed;
  EXPECT_NEAR(g_act->fin_port, 0.0, 0.0062);
}

TEST_F(NodeletInterface, MissionCommandsAreAckTracked) {
  ASSERT_TRUE(
      waitFor([] { return g_diag.count("acks_error") && g_diag["connected"] == "true"; }, 30.0));
  ros::NodeHandle nh("auv");
  ros::Publisher start = nh.advertise<std_msgs::String>("helm/mission_start", 1);
  ros::Publisher stop = nh.advertise<std_msgs::Empty>("helm/mission_stop", 1);
  ASSERT_TRUE(
      waitFor([&] { return start.getNumSubscribers() > 0 && stop.getNumSubscribers() > 0; }, 10.0));
  int errors0, ok0;
  {
    std::lock_guard<std::mutex> l(g_mu);
    errors0 = std::stoi(g_diag["acks_error"]);
    ok0 = std::stoi(g_diag["acks_ok"]);
  }
  std_msgs::String name;
  name.data = "no_such_mission.mis";  // the simulator answers ACK,3,1,1 (file not found)
  start.publish(name);
  EXPECT_TRUE(waitFor([&] { return std::stoi(g_diag["acks_error"]) > errors0; }, 5.0));
  stop.publish(std_msgs::Empty());
  EXPECT_TRUE(waitFor([&] { return std::stoi(g_diag["acks_ok"]) > ok0; }, 5.0));
}

MARINE_IO_ROSTEST_MAIN("test_iver3_interface")
