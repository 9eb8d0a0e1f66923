// Bag regression: a benchmark dive imported into a bag (`rosrun can_tools import`), played
// through launch/replay.launch into the can_nav nodelet, scored against the dive's truth.csv,
// and compared with can_tools' offline evaluator (runDive + scoreRun) on the same dive, with
// the same parameter file and model. The two run the same filter on the same data, so the XY
// RMSE must agree; what can differ is only what ROS adds (transport order, the reorder buffer,
// output sampling).
#include <can_msgs/NavStatus.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include <marine_io/ros/rostest_main.h>
#include <marine_io/testing/wait_for.h>

#include "can_nav/config_io.h"
#include "can_tools/dataset.h"
#include "can_tools/evaluation.h"

namespace {

namespace nc = can_nav::core;
using marine_io::testing::waitFor;

/// Starts argv[0] (PATH lookup) with stdout and stderr into log_path, in its own process group.
pid_t spawn(const std::vector<std::string>& argv, const std::string& log_path) {
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  // A test killed by its time limit must not leave a launch running behind it.
  ::prctl(PR_SET_PDEATHSIG, SIGINT);
  ::setpgid(0, 0);
  const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0) {
    ::dup2(fd, 1);
    ::dup2(fd, 2);
  }
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  ::execvp(args[0], args.data());
  ::_exit(127);
}

/// Waits for pid. @return its exit status, or -1 when it had to be stopped after timeout_s.
int waitForExit(pid_t pid, double timeout_s) {
  int status = 0;
  auto exited = [&] { return ::waitpid(pid, &status, WNOHANG) == pid; };
  if (waitFor(exited, timeout_s, 0.1))
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  ::kill(-pid, SIGINT);
  const bool stopped = waitFor(exited, 15.0, 0.1);
  ::kill(-pid, SIGKILL);  // the group: what the launch left behind
  if (!stopped) ::waitpid(pid, &status, 0);
  return -1;
}

std::string tailOf(const std::string& path, size_t max_chars = 3000) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  const std::string t = s.str();
  return t.size() > max_chars ? t.substr(t.size() - max_chars) : t;
}

/// What the test hears from the replay.
struct Collected {
  std::mutex mu;
  std::vector<nav_msgs::Odometry::ConstPtr> odom;
  can_msgs::NavStatus::ConstPtr status;
  size_t non_finite = 0;
};

bool finiteOdom(const nav_msgs::Odometry& o) {
  const auto& p = o.pose.pose;
  bool ok = std::isfinite(p.position.x) && std::isfinite(p.position.y) &&
            std::isfinite(p.position.z) && std::isfinite(p.orientation.w) &&
            std::isfinite(o.twist.twist.linear.x) && std::isfinite(o.twist.twist.linear.y);
  for (double c : o.pose.covariance) ok = ok && std::isfinite(c);
  return ok;
}

/// The replayed odometry as a can_tools run, so that the offline scorer judges both runs.
/// can_nav's map is ENU at the dive origin (replay.launch origin_lat/lon); the dive is NED.
can_tools::RunResult toRun(const std::vector<nav_msgs::Odometry::ConstPtr>& odom) {
  can_tools::RunResult r;
  r.estimator = "can_dyn";
  for (const auto& o : odom) {
    can_tools::EstimateRow row;
    row.t = o->header.stamp.toSec();
    row.north_m = o->pose.pose.position.y;
    row.east_m = o->pose.pose.position.x;
    row.depth_m = -o->pose.pose.position.z;
    row.var_e = o->pose.covariance[0];
    row.var_n = o->pose.covariance[7];
    row.cov_ne = o->pose.covariance[1];
    row.u = o->twist.twist.linear.x;   // FLU x = FRD x
    row.v = -o->twist.twist.linear.y;  // FLU y = -FRD y
    row.w = -o->twist.twist.linear.z;
    r.rows.push_back(row);
  }
  return r;
}

/// The replay on the offline evaluator's grid (whole seconds). Outputs come at input times:
/// at 1x one at each 10 Hz actuator stamp, so one falls on every whole second, with every input
/// up to that second processed, exactly like the offline row. At high rates there is one
/// output per batch of inputs, up to 0.5 s of message time apart; the output nearest to the
/// second is then moved to it with its own velocity over ground (the short prediction the
/// offline runner makes), so that sampling does not put a rate-dependent bias of about the
/// offset times the speed into the comparison.
can_tools::RunResult atWholeSeconds(const std::vector<nav_msgs::Odometry::ConstPtr>& odom) {
  std::vector<nav_msgs::Odometry::ConstPtr> on_grid;
  if (odom.empty()) return toRun(on_grid);
  std::vector<double> t;
  for (const auto& o : odom) t.push_back(o->header.stamp.toSec());
  for (double k = std::ceil(t.front()); k <= t.back(); k += 1.0) {
    size_t i = std::lower_bound(t.begin(), t.end(), k) - t.begin();
    if (i == t.size() || (i > 0 && k - t[i - 1] < t[i] - k)) --i;
    const double dt = k - t[i];
    if (std::abs(dt) > 0.5) continue;
    const auto& q = odom[i]->pose.pose.orientation;
    const auto& v = odom[i]->twist.twist.linear;
    const Eigen::Vector3d v_enu =
        Eigen::Quaterniond(q.w, q.x, q.y, q.z) * Eigen::Vector3d(v.x, v.y, v.z);
    auto o = boost::make_shared<nav_msgs::Odometry>(*odom[i]);
    o->header.stamp.fromSec(k);
    o->pose.pose.position.x += v_enu(0) * dt;
    o->pose.pose.position.y += v_enu(1) * dt;
    on_grid.push_back(o);
  }
  return toRun(on_grid);
}

}  // namespace

TEST(ReplayRegression, ReplayedBagMatchesTheOfflineEvaluator) {
  ros::NodeHandle nh, pnh("~");
  std::string dive_name = "lawnmower_a";
  double rate = 20.0, duration = 0.0, tolerance = 0.05;
  pnh.param("dive", dive_name, dive_name);
  pnh.param("rate", rate, rate);
  pnh.param("duration_s", duration, duration);
  pnh.param("tolerance_m", tolerance, tolerance);

  // The benchmark dives ship in data/dives/ and are unpacked into the build tree (<ws>/build/
  // dives, by make build or scripts/dives.sh), unless $CAN_DATASETS names another folder. A
  // missing folder is a failure with the reason, never a silent skip.
  // CAN_BRINGUP_TEST_OUTPUT_DIR is <ws>/build/can_bringup/test_data, which may not exist yet:
  // its build folder is found by cutting the last two components, not by "/../..".
  std::string build_dir = CAN_BRINGUP_TEST_OUTPUT_DIR;
  for (int i = 0; i < 2; ++i) build_dir = build_dir.substr(0, build_dir.find_last_of('/'));
  const char* env = std::getenv("CAN_DATASETS");
  const std::string root = (env && *env) ? std::string(env) : build_dir + "/dives";
  const std::string dir = root + "/" + dive_name;
  ASSERT_EQ(::access((dir + "/meta.json").c_str(), R_OK), 0)
      << "no benchmark dive at " << dir
      << " (run make build or scripts/dives.sh catkin_ws/build/dives, or set CAN_DATASETS)";
  can_tools::Dive dive;
  std::string err;
  ASSERT_TRUE(can_tools::readDive(dir, false, &dive, &err))
      << "cannot read the benchmark dive " << dir << ": " << err;

  // Import into the build tree, as a user would.
  const std::string out_dir = CAN_BRINGUP_TEST_OUTPUT_DIR;
  ::mkdir(out_dir.c_str(), 0755);
  const std::string bag = out_dir + "/" + dive_name + ".bag";
  const int import_rc =
      waitForExit(spawn({"rosrun", "can_tools", "import", "--dataset", dir, "--out", bag},
                        out_dir + "/import.log"),
                  120.0);
  ASSERT_EQ(import_rc, 0) << "rosrun can_tools import failed:\n" << tailOf(out_dir + "/import.log");

  Collected got;
  ros::Subscriber odom_sub = nh.subscribe<nav_msgs::Odometry>(
      "/can_nav/odom", 10000, [&](const nav_msgs::Odometry::ConstPtr& m) {
        std::lock_guard<std::mutex> l(got.mu);
        if (!finiteOdom(*m)) ++got.non_finite;
        got.odom.push_back(m);
      });
  ros::Subscriber status_sub = nh.subscribe<can_msgs::NavStatus>(
      "/can_nav/status", 10, [&](const can_msgs::NavStatus::ConstPtr& m) {
        std::lock_guard<std::mutex> l(got.mu);
        got.status = m;
      });
  // No subscription to a bag topic here: `rosbag play --wait-for-subscribers` waits for one
  // subscriber a topic, and on /owtt this node could be that one, so the bag would start before
  // can_nav's own link was up and its first ranges would never reach the filter (164 of 166
  // once). can_nav subscribes to every topic of the bag, so the bag waits for it alone.

  std::ostringstream origin_lat, origin_lon;
  origin_lat.precision(12);
  origin_lon.precision(12);
  origin_lat << dive.meta.origin_lat_deg;
  origin_lon << dive.meta.origin_lon_deg;
  std::vector<std::string> launch = {
      "roslaunch", "can_bringup", "replay.launch", "bag:=" + bag, "rate:=" + std::to_string(rate),
      "origin_lat:=" + origin_lat.str(), "origin_lon:=" + origin_lon.str(),
      // The shipped prior navigates with its own overlay.
      "nav_overlay:=" + std::string(CAN_NAV_CONFIG_DIR) + "/nav_prior_model.yaml"};
  if (duration > 0.0) launch.push_back("duration:=" + std::to_string(duration));
  const double span = duration > 0.0 ? duration : dive.meta.duration_s;
  const ros::WallTime started = ros::WallTime::now();
  const int launch_rc =
      waitForExit(spawn(launch, out_dir + "/replay_launch.log"), span / rate + 120.0);
  const double wall = (ros::WallTime::now() - started).toSec();
  // replay.launch must end by itself once the bag has played (its player is required).
  ASSERT_NE(launch_rc, -1) << "replay.launch did not end after the bag:\n"
                           << tailOf(out_dir + "/replay_launch.log");
  ros::WallDuration(0.5).sleep();

  std::lock_guard<std::mutex> l(got.mu);
  ASSERT_GT(got.odom.size(), 100u) << tailOf(out_dir + "/replay_launch.log");
  EXPECT_EQ(got.non_finite, 0u);
  ASSERT_TRUE(got.status) << "no /can_nav/status";

  // The offline evaluator, same parameter file and model as the nodelet.
  nc::NavParams p;
  ASSERT_TRUE(
      can_nav::loadNavParams(std::string(CAN_NAV_CONFIG_DIR) + "/nav_default.yaml", &p, &err))
      << err;
  ASSERT_TRUE(can_nav::loadNavParams(std::string(CAN_NAV_CONFIG_DIR) + "/nav_prior_model.yaml", &p,
                                     &err, false))
      << err;
  nc::VehicleModel model;
  ASSERT_TRUE(can_nav::loadVehicleModel(std::string(CAN_NAV_CONFIG_DIR) + "/remus_prior_model.yaml",
                                        &model, &err))
      << err;
  can_tools::RunResult offline;
  ASSERT_TRUE(can_tools::runDive(dive, p, model, 1.0, &offline, &err)) << err;
  // Score the same span of the dive as the replay covered.
  const double t_last = got.odom.back()->header.stamp.toSec();
  while (!offline.rows.empty() && offline.rows.back().t > t_last) offline.rows.pop_back();
  size_t offline_ranges = 0;  // accepted ranges within that span
  for (const auto& f : offline.fixes) offline_ranges += f.t <= t_last + 1.0 ? 1 : 0;

  const can_tools::RunResult replay_all = toRun(got.odom);
  const can_tools::RunResult replay_1hz = atWholeSeconds(got.odom);
  can_tools::Metrics m_off, m_all, m_1hz;
  ASSERT_TRUE(can_tools::scoreRun(dive, offline, p.surface_depth, &m_off, &err)) << err;
  ASSERT_TRUE(can_tools::scoreRun(dive, replay_all, p.surface_depth, &m_all, &err)) << err;
  ASSERT_TRUE(can_tools::scoreRun(dive, replay_1hz, p.surface_depth, &m_1hz, &err)) << err;

  char line[1024];
  std::snprintf(
      line, sizeof(line),
      "[replay] %s at %.1fx, %.0f s of data in %.1f s wall: %zu odometry messages\n"
      "[replay] XY RMSE replay %.3f m (1 Hz, %d samples; all %d samples %.3f m), offline %.3f m "
      "(%d samples), |diff| %.3f m (tolerance %.2f m)\n"
      "[replay] XY max replay %.2f m, offline %.2f m; inside 3 sigma replay %.0f %%, offline "
      "%.0f %%; ranges used replay %u, offline %zu\n",
      dive_name.c_str(), rate, span, wall, got.odom.size(), m_1hz.xy_rmse, m_1hz.samples,
      m_all.samples, m_all.xy_rmse, m_off.xy_rmse, m_off.samples,
      std::abs(m_1hz.xy_rmse - m_off.xy_rmse), tolerance, m_1hz.xy_max, m_off.xy_max,
      100 * m_1hz.inside_3sigma, 100 * m_off.inside_3sigma, got.status->ranges_used,
      offline_ranges);
  std::string summary = line;
  std::snprintf(
      line, sizeof(line),
      "[replay] first output %.1f s after the start of the data, last %.1f s before its end\n",
      got.odom.front()->header.stamp.toSec() - dive.meta.start_utc,
      dive.meta.start_utc + span - t_last);
  summary += line;
  for (const auto& r : got.status->rejection_reasons) summary += "[replay] rejected " + r + "\n";
  // Printed, and attached to every failure below: the test's stdout goes to a rostest log file,
  // the failure text to the results a CI run shows.
  std::fputs(summary.c_str(), stdout);

  EXPECT_NEAR(m_1hz.xy_rmse, m_off.xy_rmse, tolerance) << summary;
  // The last output is the end of the data: the reorder buffer was flushed before the launch
  // went down (the last input is a second or less before the dive's end).
  const double data_end = dive.meta.start_utc + (duration > 0.0 ? duration : dive.meta.duration_s);
  EXPECT_GT(t_last, data_end - 2.0)
      << "the last replayed output is " << data_end - t_last << " s before the end of the data\n"
      << summary;
  // Every range in the bag reached the filter (used or rejected, by its own count) and the same
  // number were used.
  if (duration <= 0.0) {
    EXPECT_EQ(static_cast<long>(got.status->ranges_used + got.status->ranges_rejected),
              static_cast<long>(dive.owtt.rows()))
        << "ranges lost on the way to the filter\n"
        << summary;
  }
  EXPECT_NEAR(static_cast<double>(got.status->ranges_used), static_cast<double>(offline_ranges),
              2.0)
      << summary;
  EXPECT_FALSE(got.status->diverged) << summary;
}

MARINE_IO_ROSTEST_MAIN("test_replay_regression")
