// rostest: the can_nav nodelet in a manager, fed a synthetic surface scenario with a known
// geometry. Vehicle stationary at the surface 100 m north and 50 m east of the origin, facing
// east; ship stationary at the origin; OWTT ranges consistent with that geometry.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <can_msgs/ActuatorState.h>
#include <can_msgs/Depth.h>
#include <can_msgs/Innovation.h>
#include <can_msgs/NavStatus.h>
#include <can_msgs/OwttRange.h>
#include <can_msgs/SoundSpeedProfile.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <visualization_msgs/MarkerArray.h>

#include <marine_io/ros/rostest_main.h>
#include <marine_io/testing/wait_for.h>

#include "can_nav/core/local_frame.h"

namespace {

using marine_io::testing::waitFor;

constexpr double kOriginLat = 41.5, kOriginLon = -70.6;  // as in nav_nodelet.test
constexpr double kNorth = 100.0, kEast = 50.0, kDepth = 0.2;
constexpr double kShipDepth = 1.0;
constexpr double kT0 = 1700000010.0;  // a TDMA cycle start (multiple of 30 s)
constexpr double kDuration = 20.0;
constexpr double kSoundSpeed = 1500.0;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

bool finiteArray(const boost::array<double, 36>& a) {
  return std::all_of(a.begin(), a.end(), [](double v) { return std::isfinite(v); });
}

class NavNodeletTest : public ::testing::Test {
 protected:
  void SetUp() override {
    odom_sub_ = nh_.subscribe("/can_nav/odom", 100, &NavNodeletTest::onOdom, this);
    ship_sub_ = nh_.subscribe("/can_nav/ship/odom", 100, &NavNodeletTest::onShip, this);
    fix_sub_ = nh_.subscribe("/can_nav/fix", 100, &NavNodeletTest::onFix, this);
    status_sub_ = nh_.subscribe("/can_nav/status", 10, &NavNodeletTest::onStatus, this);
    diag_sub_ = nh_.subscribe("/diagnostics", 10, &NavNodeletTest::onDiagnostics, this);
    innovation_sub_ =
        nh_.subscribe("/can_nav/innovation", 1000, &NavNodeletTest::onInnovation, this);
    marker_sub_ = nh_.subscribe("/can_nav/markers", 10, &NavNodeletTest::onMarkers, this);
    act_pub_ = nh_.advertise<can_msgs::ActuatorState>("/actuators", 100);
    imu_pub_ = nh_.advertise<sensor_msgs::Imu>("/imu/data", 100);
    depth_pub_ = nh_.advertise<can_msgs::Depth>("/depth", 100);
    gps_pub_ = nh_.advertise<sensor_msgs::NavSatFix>("/gps/fix", 100);
    ship_pub_ = nh_.advertise<sensor_msgs::NavSatFix>("/ship/fix", 100);
    owtt_pub_ = nh_.advertise<can_msgs::OwttRange>("/owtt", 100);
    profile_pub_ = nh_.advertise<can_msgs::SoundSpeedProfile>("/sound_speed_profile", 1);
  }

  // The spinner threads outlive each test's fixture: stop the callbacks (shutdown waits for a
  // running one) before the members they touch are destroyed.
  void TearDown() override {
    for (ros::Subscriber* s : {&odom_sub_, &ship_sub_, &fix_sub_, &status_sub_, &diag_sub_,
                               &innovation_sub_, &marker_sub_})
      s->shutdown();
  }

  void onOdom(const nav_msgs::Odometry::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    odom_.push_back(*m);
  }
  void onShip(const nav_msgs::Odometry::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    ship_.push_back(*m);
  }
  void onFix(const sensor_msgs::NavSatFix::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    fix_.push_back(*m);
  }
  void onStatus(const can_msgs::NavStatus::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    status_ = *m;
    have_status_ = true;
  }

  void onInnovation(const can_msgs::Innovation::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    if (m->sensor == "range") ranges_.push_back(*m);
  }
  void onMarkers(const visualization_msgs::MarkerArray::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    markers_ = *m;
  }
  // Waits for a ~markers message that has a marker in namespace ns.
  bool waitForMarkers(const std::string& ns, double timeout) {
    return waitFor(
        [&] {
          std::lock_guard<std::mutex> l(mutex_);
          return std::any_of(markers_.markers.begin(), markers_.markers.end(),
                             [&](const visualization_msgs::Marker& m) { return m.ns == ns; });
        },
        timeout, 0.05);
  }
  void onDiagnostics(const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    for (const auto& st : m->status)
      for (const auto& kv : st.values) diag_[st.name + "/" + kv.key] = kv.value;
  }
  std::string diag(const std::string& key) {
    std::lock_guard<std::mutex> l(mutex_);
    auto it = diag_.find(key);
    return it == diag_.end() ? "" : it->second;
  }

  bool waitForSubscribers() {
    return waitFor(
        [&] {
          return act_pub_.getNumSubscribers() && imu_pub_.getNumSubscribers() &&
                 depth_pub_.getNumSubscribers() && gps_pub_.getNumSubscribers() &&
                 ship_pub_.getNumSubscribers() && owtt_pub_.getNumSubscribers() &&
                 odom_pub_connected();
        },
        30.0, 0.05);
  }
  bool odom_pub_connected() {
    return odom_sub_.getNumPublishers() && fix_sub_.getNumPublishers() &&
           status_sub_.getNumPublishers();
  }

  sensor_msgs::NavSatFix fixAt(double t, double n, double e) const {
    sensor_msgs::NavSatFix f;
    f.header.stamp = ros::Time(t);
    f.header.frame_id = "gps";
    f.status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
    double depth;
    frame_.toGeodetic(Eigen::Vector3d(n, e, 0.0), &f.latitude, &f.longitude, &depth);
    f.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_APPROXIMATED;
    return f;
  }

  void publishImu(double t, double qw, double qz) {
    sensor_msgs::Imu::Ptr m(new sensor_msgs::Imu);
    m->header.stamp = ros::Time(t);
    m->header.frame_id = "base_link";
    m->orientation.w = qw;
    m->orientation.z = qz;
    m->orientation_covariance[0] = m->orientation_covariance[4] = 1e-4;
    m->orientation_covariance[8] = 3e-4;
    m->angular_velocity_covariance[0] = -1;
    m->linear_acceleration_covariance[0] = -1;
    imu_pub_.publish(m);
  }
  void publishDepth(double t, double d) {
    can_msgs::Depth::Ptr m(new can_msgs::Depth);
    m->header.stamp = ros::Time(t);
    m->depth = d;
    depth_pub_.publish(m);
  }

  // The synthetic scenario, in time order, at 10 Hz, starting at t0 (a TDMA cycle start).
  void publishScenario(double t0 = kT0) {
    const double range =
        std::sqrt(kNorth * kNorth + kEast * kEast + (kDepth - kShipDepth) * (kDepth - kShipDepth));
    std::vector<double> tols = {t0 + 5.0, t0 + 10.0, t0 + 15.0};
    size_t next_range = 0;
    for (int k = 0; k <= static_cast<int>(kDuration * 10); ++k) {
      const double t = t0 + 0.1 * k;
      can_msgs::ActuatorState::Ptr a(new can_msgs::ActuatorState);
      a->header.stamp = ros::Time(t);
      a->commanded = true;
      act_pub_.publish(a);
      // Heading 90 deg (east) is ENU yaw 0: the identity quaternion.
      publishImu(t, 1.0, 0.0);
      publishDepth(t, kDepth);
      if (k % 10 == 0) {
        gps_pub_.publish(fixAt(t, kNorth, kEast));
        ship_pub_.publish(fixAt(t, 0.0, 0.0));
      }
      const double toa_next =
          next_range < tols.size() ? tols[next_range] + range / kSoundSpeed : 1e300;
      if (toa_next <= t) {
        can_msgs::OwttRange::Ptr r(new can_msgs::OwttRange);
        r->header.stamp = ros::Time(toa_next);
        r->tol = ros::Time(tols[next_range]);
        r->toa = ros::Time(toa_next);
        r->src = 1;
        r->dest = 2;
        r->travel_time = range / kSoundSpeed;
        r->sound_speed = kSoundSpeed;
        r->range = range;
        r->range_rate = 0.0;
        r->range_rate_valid = true;
        const sensor_msgs::NavSatFix s = fixAt(tols[next_range], 0.0, 0.0);
        r->ship_latitude = s.latitude;
        r->ship_longitude = s.longitude;
        r->ship_depth = kShipDepth;
        r->ship_position_valid = true;
        owtt_pub_.publish(r);
        ++next_range;
      }
      ros::WallDuration(0.01).sleep();  // 10x real time
    }
  }

  // Waits until an odometry message stamped at or after t has arrived.
  bool waitForOdomAfter(double t, double timeout) {
    return waitFor(
        [&] {
          std::lock_guard<std::mutex> l(mutex_);
          return !odom_.empty() && odom_.back().header.stamp.toSec() >= t;
        },
        timeout, 0.05);
  }

  bool waitForRejection(const std::string& reason, double timeout) {
    return waitFor(
        [&] {
          std::lock_guard<std::mutex> l(mutex_);
          return std::any_of(status_.rejection_reasons.begin(), status_.rejection_reasons.end(),
                             [&](const std::string& r) { return r.rfind(reason + "=", 0) == 0; });
        },
        timeout, 0.05);
  }

  ros::NodeHandle nh_;
  const can_nav::core::LocalFrame frame_{kOriginLat, kOriginLon, 0.0};
  ros::Subscriber odom_sub_, ship_sub_, fix_sub_, status_sub_, diag_sub_, innovation_sub_,
      marker_sub_;
  visualization_msgs::MarkerArray markers_;
  std::vector<can_msgs::Innovation> ranges_;
  std::map<std::string, std::string> diag_;
  ros::Publisher act_pub_, imu_pub_, depth_pub_, gps_pub_, ship_pub_, owtt_pub_, profile_pub_;
  std::mutex mutex_;
  std::vector<nav_msgs::Odometry> odom_, ship_;
  std::vector<sensor_msgs::NavSatFix> fix_;
  can_msgs::NavStatus status_;
  bool have_status_ = false;
};

TEST_F(NavNodeletTest, SurfaceScenarioAndNanInputs) {
  ASSERT_TRUE(waitForSubscribers()) << "the nodelet did not connect";
  publishScenario();
  ASSERT_TRUE(waitForOdomAfter(kT0 + kDuration - 0.5, 20.0)) << "no odometry near the end";

  // Inputs with NaN: rejected by the glue, counted, and nothing non-finite comes out.
  publishImu(kT0 + kDuration + 0.1, kNan, 0.0);
  publishDepth(kT0 + kDuration + 0.1, kNan);
  sensor_msgs::NavSatFix bad = fixAt(kT0 + kDuration + 0.1, kNorth, kEast);
  bad.latitude = kNan;
  gps_pub_.publish(bad);
  EXPECT_TRUE(waitForRejection("nan:depth", 10.0));
  EXPECT_TRUE(waitForRejection("invalid:imu", 10.0));
  EXPECT_TRUE(waitForRejection("no_fix:gps", 10.0));
  ros::WallDuration(1.5).sleep();  // past the idle flush, so the NaN inputs went through

  std::lock_guard<std::mutex> l(mutex_);
  ASSERT_FALSE(odom_.empty());
  ASSERT_FALSE(fix_.empty());
  ASSERT_FALSE(ship_.empty());
  for (const auto& o : odom_) {
    EXPECT_TRUE(std::isfinite(o.pose.pose.position.x) && std::isfinite(o.pose.pose.position.y) &&
                std::isfinite(o.pose.pose.position.z) && std::isfinite(o.pose.pose.orientation.w));
    EXPECT_TRUE(finiteArray(o.pose.covariance) && finiteArray(o.twist.covariance));
  }
  for (const auto& f : fix_) EXPECT_TRUE(std::isfinite(f.latitude) && std::isfinite(f.longitude));

  const nav_msgs::Odometry& o = odom_.back();
  EXPECT_EQ(o.header.frame_id, "map");
  EXPECT_EQ(o.child_frame_id, "base_link");
  // ENU: x east, y north, z up.
  EXPECT_NEAR(o.pose.pose.position.x, kEast, 3.0);
  EXPECT_NEAR(o.pose.pose.position.y, kNorth, 3.0);
  EXPECT_NEAR(o.pose.pose.position.z, -kDepth, 0.5);
  // Facing east = ENU yaw 0: the quaternion's z part is small, w dominant.
  const auto& q = o.pose.pose.orientation;
  const double yaw = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
  EXPECT_NEAR(yaw, 0.0, 0.05);
  for (int i = 0; i < 6; ++i) EXPECT_GT(o.pose.covariance[7 * i], 0.0) << "pose variance " << i;
  EXPECT_LT(o.pose.covariance[0], 25.0);
  EXPECT_LT(o.pose.covariance[7], 25.0);

  const sensor_msgs::NavSatFix& f = fix_.back();
  EXPECT_EQ(f.header.stamp, o.header.stamp);  // the estimate's time, not the wall clock
  const Eigen::Vector3d ned = frame_.toNed(f.latitude, f.longitude, 0.0);
  EXPECT_NEAR(ned(0), kNorth, 3.0);
  EXPECT_NEAR(ned(1), kEast, 3.0);
  EXPECT_EQ(f.position_covariance_type, sensor_msgs::NavSatFix::COVARIANCE_TYPE_KNOWN);

  const nav_msgs::Odometry& s = ship_.back();
  EXPECT_EQ(s.child_frame_id, "ship");
  EXPECT_NEAR(s.pose.pose.position.x, 0.0, 3.0);
  EXPECT_NEAR(s.pose.pose.position.y, 0.0, 3.0);

  ASSERT_TRUE(have_status_);
  for (const auto& r : status_.rejection_reasons) std::cout << "rejected " << r << "\n";
  EXPECT_TRUE(status_.initialized);
  EXPECT_FALSE(status_.diverged);
  EXPECT_GE(status_.ranges_used, 1u);
  // Consistent ranges: accepted, with a small innovation against the known geometry.
  ASSERT_FALSE(ranges_.empty());
  for (const auto& r : ranges_) {
    EXPECT_TRUE(r.accepted) << r.reason;
    ASSERT_EQ(r.innovation.size(), 1u);
    EXPECT_LT(std::abs(r.innovation[0]), 3.0);
    EXPECT_TRUE(std::isfinite(r.nis));
  }
}

TEST_F(NavNodeletTest, MarkersAndLatency) {
  // Runs after SurfaceScenarioAndNanInputs (same nodelet): its three ranges are in the filter.
  ASSERT_TRUE(waitForSubscribers()) << "the nodelet did not connect";
  ASSERT_TRUE(waitForMarkers("ranges_accepted", 10.0)) << "no range circles on ~markers";
  ros::WallDuration(1.0).sleep();  // a diagnostics period
  std::lock_guard<std::mutex> l(mutex_);
  std::map<std::string, int> count;
  for (const auto& m : markers_.markers) {
    ++count[m.ns];
    EXPECT_EQ(m.header.frame_id, "map");
    EXPECT_EQ(m.type, visualization_msgs::Marker::LINE_STRIP) << m.ns;
    EXPECT_EQ(m.action, visualization_msgs::Marker::ADD) << m.ns;
    EXPECT_GE(m.points.size(), 2u) << m.ns;
    for (const auto& p : m.points)
      ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) << m.ns;
    if (m.ns == "ranges_accepted") {
      // Centred on the ship (origin), radius the horizontal range to the vehicle.
      for (const auto& p : m.points)
        EXPECT_NEAR(std::hypot(p.x, p.y), std::hypot(kNorth, kEast), 3.0);
    }
    if (m.ns == "vehicle_ellipse") {
      double cx = 0.0, cy = 0.0;
      for (size_t i = 0; i + 1 < m.points.size(); ++i) {
        cx += m.points[i].x;
        cy += m.points[i].y;
      }
      EXPECT_NEAR(cx / (m.points.size() - 1), kEast, 3.0);  // ENU
      EXPECT_NEAR(cy / (m.points.size() - 1), kNorth, 3.0);
    }
  }
  for (const char* ns : {"vehicle_track", "ship_track", "update_ellipses", "ranges_accepted",
                         "vehicle_ellipse", "ship_ellipse"})
    EXPECT_GE(count[ns], 1) << ns;
  EXPECT_EQ(count["ranges_rejected"], 0);
  EXPECT_EQ(count["update_ellipses"], count["ranges_accepted"]);

  const std::string n = diag_["can_nav: filter/range_to_odom_latency_count"];
  ASSERT_FALSE(n.empty());
  EXPECT_GE(std::stoi(n), 1);
  const double p50 = std::stod(diag_["can_nav: filter/range_to_odom_latency_p50_ms"]);
  const double p99 = std::stod(diag_["can_nav: filter/range_to_odom_latency_p99_ms"]);
  EXPECT_TRUE(std::isfinite(p50) && p50 >= 0.0);  // a benchmark, not a timing assertion
  EXPECT_GE(p99, p50);
  EXPECT_EQ(diag_["can_nav: filter/nan_markers_skipped"], "0");
}

TEST_F(NavNodeletTest, ASoundSpeedProfileOnItsTopic) {
  ASSERT_TRUE(waitForSubscribers()) << "the nodelet did not connect";
  // The overlay names a profile file that is not there: a warning, counted, and until a profile
  // comes on the topic, the ranges' own speed.
  EXPECT_TRUE(waitForRejection("bad_profile:param", 10.0));
  waitFor([&] { return !diag("can_nav: filter/sound_speed_source").empty(); }, 5.0, 0.05);
  EXPECT_EQ(diag("can_nav: filter/sound_speed_source"), "ranges");
  waitFor([&] { return profile_pub_.getNumSubscribers() > 0; }, 5.0, 0.05);
  ASSERT_GT(profile_pub_.getNumSubscribers(), 0u);
  // A garbled cast (depths out of order) is refused, counted, and changes nothing.
  can_msgs::SoundSpeedProfile bad;
  bad.depth = {10.0, 5.0};
  bad.sound_speed = {1482.0, 1483.0};
  profile_pub_.publish(bad);
  EXPECT_TRUE(waitForRejection("bad_profile:topic", 10.0));
  EXPECT_EQ(diag("can_nav: filter/sound_speed_source"), "ranges");
  can_msgs::SoundSpeedProfile good;
  good.depth = {0.0, 50.0};
  good.sound_speed = {1482.0, 1484.0};
  profile_pub_.publish(good);
  const bool got =
      waitFor([&] { return diag("can_nav: filter/sound_speed_source") == "/sound_speed_profile"; },
              10.0, 0.05);
  EXPECT_TRUE(got) << diag("can_nav: filter/sound_speed_source");
  // With the profile's prior: 0.3 % (nav_default.yaml).
  const std::string sigma = diag("can_nav: filter/range_scale_sigma");
  ASSERT_FALSE(sigma.empty());
  EXPECT_GT(std::stod(sigma), 0.0);  // the filter runs (the scenario test came first)
  EXPECT_LE(std::stod(sigma), 0.0031);
}

TEST_F(NavNodeletTest, TimeJumpBackResets) {
  ASSERT_TRUE(waitForSubscribers()) << "the nodelet did not connect";
  // Runs after SurfaceScenarioAndNanInputs (same nodelet): a bag loop sends time back 1 h.
  const double t0 = kT0 - 3600.0;
  publishScenario(t0);
  const bool got = waitFor(
      [&] {
        std::lock_guard<std::mutex> l(mutex_);
        return !odom_.empty() && odom_.back().header.stamp.toSec() >= t0 + kDuration - 0.5 &&
               odom_.back().header.stamp.toSec() < kT0;
      },
      20.0, 0.05);
  ASSERT_TRUE(got) << "no odometry after the time jump";
  ros::WallDuration(1.5).sleep();  // a diagnostics period
  EXPECT_EQ(diag("can_nav: filter/resets"), "1");
  EXPECT_EQ(diag("can_nav: input imu/topic"), "/imu/data");
  std::lock_guard<std::mutex> l(mutex_);
  const nav_msgs::Odometry& o = odom_.back();
  EXPECT_NEAR(o.pose.pose.position.x, kEast, 3.0);
  EXPECT_NEAR(o.pose.pose.position.y, kNorth, 3.0);
}

}  // namespace

MARINE_IO_ROSTEST_MAIN("test_nav_nodelet")
