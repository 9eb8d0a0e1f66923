// The status reporter and the topside as nodes (fleet.test): the reporter's packet for fake
// can_nav and frontseat input, the topside's fix (position by GeographicLib, covariance from
// the ellipse in closed form, stamp = the estimate's time), summary counters, markers and the
// stale warning, for relayed, encoded, foreign and malformed uplinks.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <can_msgs/FleetSummary.h>
#include <can_msgs/ModemData.h>
#include <can_msgs/NavStatus.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <iver3_interface/FrontseatStatus.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/NavSatFix.h>
#include <visualization_msgs/MarkerArray.h>
#include <GeographicLib/LocalCartesian.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>

#include "can_fleet/core/status_packet.h"
#include "marine_io/ros/rostest_main.h"
#include "marine_io/testing/wait_for.h"

namespace cf = can_fleet::core;
using marine_io::testing::waitFor;

namespace {

constexpr double kPi = 3.14159265358979323846;

// What the test heard, under one lock.
struct Heard {
  std::mutex m;
  can_msgs::ModemData::ConstPtr payload;
  sensor_msgs::NavSatFix::ConstPtr fix1, fix2;
  can_msgs::FleetSummary::ConstPtr summary;
  visualization_msgs::MarkerArray::ConstPtr markers;
  std::map<std::string, diagnostic_msgs::DiagnosticStatus> diag;
};

class Fleet : public ::testing::Test {
 protected:
  void SetUp() override {
    odom_ = nh_.advertise<nav_msgs::Odometry>("/auv1/can_nav/odom", 10);
    status_ = nh_.advertise<can_msgs::NavStatus>("/auv1/can_nav/status", 10, true);
    frontseat_ =
        nh_.advertise<iver3_interface::FrontseatStatus>("/auv1/frontseat/status", 10, true);
    uplink_ = nh_.advertise<can_msgs::ModemData>("/ship/modem/uplink", 50);
    subs_.push_back(nh_.subscribe<can_msgs::ModemData>(
        "/auv1/modem/uplink_payload", 10, [this](const can_msgs::ModemData::ConstPtr& m) {
          std::lock_guard<std::mutex> lk(h_.m);
          h_.payload = m;
        }));
    subs_.push_back(nh_.subscribe<sensor_msgs::NavSatFix>(
        "/ship/topside/auv1/fix", 10, [this](const sensor_msgs::NavSatFix::ConstPtr& m) {
          std::lock_guard<std::mutex> lk(h_.m);
          h_.fix1 = m;
        }));
    subs_.push_back(nh_.subscribe<sensor_msgs::NavSatFix>(
        "/ship/topside/auv2/fix", 10, [this](const sensor_msgs::NavSatFix::ConstPtr& m) {
          std::lock_guard<std::mutex> lk(h_.m);
          h_.fix2 = m;
        }));
    subs_.push_back(nh_.subscribe<can_msgs::FleetSummary>(
        "/ship/topside/summary", 10, [this](const can_msgs::FleetSummary::ConstPtr& m) {
          std::lock_guard<std::mutex> lk(h_.m);
          h_.summary = m;
        }));
    subs_.push_back(nh_.subscribe<visualization_msgs::MarkerArray>(
        "/ship/topside/markers", 10, [this](const visualization_msgs::MarkerArray::ConstPtr& m) {
          std::lock_guard<std::mutex> lk(h_.m);
          h_.markers = m;
        }));
    subs_.push_back(nh_.subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 50, [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
          std::lock_guard<std::mutex> lk(h_.m);
          for (const auto& s : m->status) h_.diag[s.name] = s;
        }));
  }

  nav_msgs::Odometry odom(double east, double north, double depth) const {
    nav_msgs::Odometry o;
    o.header.stamp = ros::Time::now();
    o.header.frame_id = "map";
    o.child_frame_id = "base_link";
    o.pose.pose.position.x = east;
    o.pose.pose.position.y = north;
    o.pose.pose.position.z = -depth;
    // Yaw 30 deg ENU: heading 60 deg NED.
    o.pose.pose.orientation.z = std::sin(kPi / 12);
    o.pose.pose.orientation.w = std::cos(kPi / 12);
    o.twist.twist.linear.x = 1.5;
    // A 5 m x 2 m ellipse, major axis 30 deg from east: R diag(25, 4) R^T.
    const double c = std::cos(kPi / 6), s = std::sin(kPi / 6);
    o.pose.covariance[0] = 25 * c * c + 4 * s * s;
    o.pose.covariance[7] = 25 * s * s + 4 * c * c;
    o.pose.covariance[1] = o.pose.covariance[6] = (25 - 4) * c * s;
    return o;
  }

  void sendUplink(int src, const std::vector<uint8_t>& bytes) {
    can_msgs::ModemData m;
    m.header.stamp = ros::Time::now();
    m.src = src;
    m.dest = 1;
    m.rate = 0;
    m.data = bytes;
    uplink_.publish(m);
  }

  ros::NodeHandle nh_;
  ros::Publisher odom_, status_, frontseat_, uplink_;
  std::vector<ros::Subscriber> subs_;
  Heard h_;
};

TEST_F(Fleet, ReporterToTopsideEndToEnd) {
  can_msgs::NavStatus st;
  st.estimator = "can_dyn";
  st.initialized = true;
  st.ranges_used = 12;
  st.ranges_rejected = 2;
  status_.publish(st);
  iver3_interface::FrontseatStatus fs;
  fs.mode = "N";
  fs.error = "N";
  fs.battery_percent = 81.0;
  fs.backseat_commanding = true;
  frontseat_.publish(fs);
  ASSERT_TRUE(waitFor([&] { return odom_.getNumSubscribers() > 0; }, 10.0));

  // A payload that reflects the odometry: wait for one whose position is it.
  const nav_msgs::Odometry o = odom(812.3, -455.6, 14.2);
  cf::StatusReport r;
  ASSERT_TRUE(waitFor(
      [&] {
        odom_.publish(o);
        std::lock_guard<std::mutex> lk(h_.m);
        if (!h_.payload) return false;
        return cf::decodeStatus(h_.payload->data.data(), h_.payload->data.size(),
                                ros::Time::now().toSec(), &r) == cf::StatusError::kNone &&
               r.position_valid && std::abs(r.east_m - 812.3) < 0.06 && r.initialized &&
               r.helm == cf::HelmMode::kNormal;
      },
      10.0, 0.1));
  can_msgs::ModemData payload;
  {
    std::lock_guard<std::mutex> lk(h_.m);
    payload = *h_.payload;
  }
  EXPECT_EQ(payload.src, 2);
  EXPECT_EQ(payload.rate, 0);
  EXPECT_EQ(payload.data.size(), 32u);
  EXPECT_NEAR(r.time_s, o.header.stamp.toSec(), 0.0006);
  EXPECT_NEAR(r.north_m, -455.6, 0.06);
  EXPECT_NEAR(r.depth_m, 14.2, 0.011);
  EXPECT_NEAR(r.sigma_major_m, 5.0, 0.006);
  EXPECT_NEAR(r.sigma_minor_m, 2.0, 0.006);
  EXPECT_NEAR(r.orientation_rad, kPi / 6, cf::kOrientationStepRad);
  EXPECT_NEAR(r.heading_rad, kPi / 3, 1e-3);
  EXPECT_NEAR(r.speed_mps, 1.5, 0.011);
  EXPECT_EQ(r.estimator, cf::Estimator::kCanDyn);
  EXPECT_EQ(r.ranges_used, 12u);
  EXPECT_EQ(r.battery_percent, 81);
  EXPECT_TRUE(r.backseat_commanding);

  // The fake ship modem relays it.
  sendUplink(payload.src, payload.data);
  ASSERT_TRUE(waitFor(
      [&] {
        std::lock_guard<std::mutex> lk(h_.m);
        return h_.fix1 != nullptr;
      },
      5.0));
  sensor_msgs::NavSatFix fix;
  {
    std::lock_guard<std::mutex> lk(h_.m);
    fix = *h_.fix1;
  }
  GeographicLib::LocalCartesian lc(41.5, -70.6, 0.0);
  double lat, lon, hgt;
  lc.Reverse(r.east_m, r.north_m, -r.depth_m, lat, lon, hgt);
  EXPECT_NEAR(fix.latitude, lat, 1e-9);
  EXPECT_NEAR(fix.longitude, lon, 1e-9);
  EXPECT_NEAR(fix.altitude, -r.depth_m, 1e-9);
  EXPECT_NEAR(fix.header.stamp.toSec(), r.time_s, 1e-6);
  EXPECT_EQ(fix.header.frame_id, "map");
  EXPECT_EQ(fix.position_covariance_type, sensor_msgs::NavSatFix::COVARIANCE_TYPE_KNOWN);
  const double a = r.sigma_major_m, b = r.sigma_minor_m, c = std::cos(r.orientation_rad),
               s = std::sin(r.orientation_rad);
  EXPECT_NEAR(fix.position_covariance[0], a * a * c * c + b * b * s * s, 1e-9);
  EXPECT_NEAR(fix.position_covariance[4], a * a * s * s + b * b * c * c, 1e-9);
  EXPECT_NEAR(fix.position_covariance[1], (a * a - b * b) * c * s, 1e-9);
  EXPECT_NEAR(fix.position_covariance[3], fix.position_covariance[1], 1e-12);
}

TEST_F(Fleet, CountersMarkersAndStaleWarning) {
  ASSERT_TRUE(waitFor([&] { return uplink_.getNumSubscribers() > 0; }, 10.0));
  // auv2 reports once, then falls silent; auv3 never reports.
  cf::StatusReport r;
  r.time_s = ros::Time::now().toSec() - 2.0;
  r.position_valid = true;
  r.east_m = -300.0;
  r.north_m = 150.0;
  r.ellipse_valid = true;
  r.sigma_major_m = 4.0;
  r.sigma_minor_m = 1.0;
  r.orientation_rad = 0.0;
  r.heading_valid = r.speed_valid = true;
  r.seq = 5;
  cf::StatusBytes good{};
  ASSERT_EQ(cf::encodeStatus(r, &good), cf::StatusError::kNone);
  std::vector<uint8_t> bytes(good.begin(), good.end());
  sendUplink(3, bytes);
  sendUplink(3, bytes);  // the same report again
  sendUplink(9, bytes);  // a modem id not in the fleet
  std::vector<uint8_t> bad = bytes;
  bad[10] ^= 0x40;
  sendUplink(3, bad);
  sendUplink(3, std::vector<uint8_t>(bytes.begin(), bytes.begin() + 20));
  std::vector<uint8_t> foreign(32, 0x55);  // not a status packet
  sendUplink(3, foreign);

  ASSERT_TRUE(waitFor(
      [&] {
        std::lock_guard<std::mutex> lk(h_.m);
        return h_.fix2 && h_.summary && h_.summary->vehicles.size() == 3 &&
               h_.summary->vehicles[1].packets_bad == 3 && h_.summary->vehicles[1].duplicates == 1;
      },
      5.0));
  {
    std::lock_guard<std::mutex> lk(h_.m);
    EXPECT_NEAR(h_.fix2->header.stamp.toSec(), r.time_s, 1e-3);
    const auto& s = *h_.summary;
    EXPECT_EQ(s.foreign_packets, 1u);
    const auto has = [&](const std::string& d) {
      return std::find(s.dropped.begin(), s.dropped.end(), d) != s.dropped.end();
    };
    EXPECT_TRUE(has("foreign_src=1"));
    EXPECT_TRUE(has("crc=1"));
    EXPECT_TRUE(has("truncated=1"));
    EXPECT_TRUE(has("magic=1"));
    EXPECT_TRUE(has("duplicate=1"));
    const auto& v = s.vehicles[1];
    EXPECT_EQ(v.name, "auv2");
    EXPECT_EQ(v.modem_id, 3);
    EXPECT_TRUE(v.received);
    EXPECT_EQ(v.packets_ok, 1u);
    EXPECT_NEAR(v.east, -300.0, 1e-9);
    EXPECT_NEAR(v.sigma_major, 4.0, 1e-9);
    EXPECT_GE(v.age, 2.0);
    EXPECT_FALSE(s.vehicles[2].received);
  }
  // Markers: auv2's sphere at its position, its 3-sigma disc 6 sigma across, its label.
  ASSERT_TRUE(waitFor(
      [&] {
        std::lock_guard<std::mutex> lk(h_.m);
        if (!h_.markers) return false;
        for (const auto& m : h_.markers->markers) {
          if (m.ns == "ellipse_3sigma" && m.id == 1 && m.action == m.ADD) return true;
        }
        return false;
      },
      5.0));
  {
    std::lock_guard<std::mutex> lk(h_.m);
    bool sphere = false, disc = false, label = false;
    for (const auto& m : h_.markers->markers) {
      if (m.id != 1) continue;
      EXPECT_EQ(m.header.frame_id, "map");
      if (m.ns == "position") {
        sphere = true;
        EXPECT_NEAR(m.pose.position.x, -300.0, 1e-9);
        EXPECT_NEAR(m.pose.position.y, 150.0, 1e-9);
      } else if (m.ns == "ellipse_3sigma") {
        disc = true;
        EXPECT_NEAR(m.scale.x, 24.0, 1e-9);
        EXPECT_NEAR(m.scale.y, 6.0, 1e-9);
      } else if (m.ns == "label") {
        label = true;
        EXPECT_EQ(m.text.rfind("auv2 ", 0), 0u) << m.text;
        EXPECT_NE(m.text.find(" s"), std::string::npos) << m.text;
        // North of the disc (semi-major 12 m), clear of it: the text's lower edge (it is
        // centred on its position, scale.z high) above the disc's edge.
        EXPECT_GT(m.pose.position.y, 150.0 + 12.0);
        EXPECT_GT(m.scale.z, 0.0);
        EXPECT_GE(m.pose.position.y - 0.5 * m.scale.z, 150.0 + 12.0);
      }
    }
    EXPECT_TRUE(sphere && disc && label);
  }
  // Stale after 2 cycles of 1 s without a report: a WARN that says so, for auv2 and auv3.
  ASSERT_TRUE(waitFor(
      [&] {
        std::lock_guard<std::mutex> lk(h_.m);
        const auto it = h_.diag.find("ship/topside: auv2");
        return it != h_.diag.end() && it->second.level == diagnostic_msgs::DiagnosticStatus::WARN;
      },
      6.0));
  std::lock_guard<std::mutex> lk(h_.m);
  EXPECT_NE(h_.diag["ship/topside: auv2"].message.find("stale"), std::string::npos);
  EXPECT_EQ(h_.diag["ship/topside: auv3"].level, diagnostic_msgs::DiagnosticStatus::WARN);
  EXPECT_NE(h_.diag["ship/topside: auv3"].message.find("never"), std::string::npos);
  ASSERT_TRUE(h_.summary);
  EXPECT_TRUE(h_.summary->vehicles[1].stale);
}

}  // namespace

MARINE_IO_ROSTEST_MAIN("can_fleet_test_fleet")
