#include <gtest/gtest.h>

#include <can_msgs/ActuatorState.h>
#include <can_msgs/OwttRange.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Imu.h>

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "benchmark_dives.h"
#include "can_tools/ros/dive_to_bag.h"
#include "tiny_dive.h"

using namespace can_tools;

TEST(Import, WritesEveryInputWithTheDiveTimesAndRosConventions) {
  Dive dive;
  std::string err;
  ASSERT_TRUE(readDive(makeDive("import"), false, &dive, &err)) << err;
  const std::string path = std::string(::testing::TempDir()) + "/can_tools_test_import.bag";
  std::map<std::string, size_t> counts;
  ASSERT_TRUE(writeDiveBag(dive, path, BagTopics(), &counts, &err)) << err;
  EXPECT_EQ(counts["/actuators"], 2u);
  EXPECT_EQ(counts["/imu/data"], 1u);
  EXPECT_EQ(counts["/owtt"], 1u);
  EXPECT_EQ(counts.count("/dvl"), 0u);  // the tiny dive has no DVL

  rosbag::Bag bag(path, rosbag::bagmode::Read);
  size_t n = 0;
  for (const rosbag::MessageInstance& mi : rosbag::View(bag)) {
    ++n;
    if (auto imu = mi.instantiate<sensor_msgs::Imu>()) {
      // Heading 90 deg (facing east, NED) is ENU yaw 0: the identity orientation.
      EXPECT_NEAR(std::abs(imu->orientation.w), 1.0, 1e-9);
      EXPECT_NEAR(mi.getTime().toSec(), 1513004400.0, 1e-6);
    }
    if (auto act = mi.instantiate<can_msgs::ActuatorState>()) {
      EXPECT_NEAR(act->fin_top, 1.0 * 3.14159265358979 / 180.0, 1e-9);          // rad
      EXPECT_NEAR(act->prop_speed, 600.0 * 2 * 3.14159265358979 / 60.0, 1e-9);  // rad/s
    }
    if (auto r = mi.instantiate<can_msgs::OwttRange>()) {
      EXPECT_NEAR(r->toa.toSec(), 1513004405.1, 1e-6);
      EXPECT_NEAR(r->tol.toSec(), 1513004405.0, 1e-6);
      EXPECT_NEAR(r->range, 0.1 * 1482.0, 1e-6);
      EXPECT_NEAR(mi.getTime().toSec(), 1513004405.1, 1e-6);  // bag time = time of arrival
    }
  }
  EXPECT_EQ(n, 2u + 1 + 1 + 1 + 1 + 1);
}

TEST(Import, UnwritablePathIsAnError) {
  Dive dive;
  std::string err;
  ASSERT_TRUE(readDive(makeDive("import_bad"), false, &dive, &err)) << err;
  std::map<std::string, size_t> counts;
  EXPECT_FALSE(writeDiveBag(dive, "/nonexistent/dir/x.bag", BagTopics(), &counts, &err));
  EXPECT_NE(err.find("/nonexistent/dir/x.bag"), std::string::npos) << err;
}

TEST(Import, BagReadsBackToTheSameDive) {
  Dive dive;
  std::string err;
  ASSERT_TRUE(readDive(makeDive("roundtrip"), false, &dive, &err)) << err;
  const std::string path = std::string(::testing::TempDir()) + "/can_tools_test_roundtrip.bag";
  std::map<std::string, size_t> counts, skipped;
  ASSERT_TRUE(writeDiveBag(dive, path, BagTopics(), &counts, &err)) << err;
  Dive back;
  ASSERT_TRUE(diveFromBag(path, BagTopics(), "", &back, &skipped, &err)) << err;
  EXPECT_TRUE(skipped.empty());
  const Table* tables[][2] = {{&dive.actuators, &back.actuators},
                              {&dive.ahrs, &back.ahrs},
                              {&dive.depth, &back.depth},
                              {&dive.owtt, &back.owtt},
                              {&dive.ship_gps, &back.ship_gps}};
  for (const auto& pair : tables) {
    ASSERT_EQ(pair[0]->rows(), pair[1]->rows());
    for (const std::string& c : pair[0]->columns) {
      for (size_t i = 0; i < pair[0]->rows(); ++i)
        EXPECT_NEAR(pair[0]->col(c)[i], pair[1]->col(c)[i], 1e-6) << c;
    }
  }
  // No meta.json in a bag: the origin is the first vehicle fix.
  EXPECT_DOUBLE_EQ(back.meta.origin_lat_deg, 38.96);
  EXPECT_DOUBLE_EQ(back.meta.sound_speed_mps, 1482.0);
}

TEST(Import, BagWithoutRangesIsAnError) {
  Dive dive;
  std::string err;
  ASSERT_TRUE(readDive(makeDive("noranges"), false, &dive, &err)) << err;
  dive.owtt.data.assign(dive.owtt.columns.size(), {});
  const std::string path = std::string(::testing::TempDir()) + "/can_tools_test_noranges.bag";
  std::map<std::string, size_t> counts, skipped;
  ASSERT_TRUE(writeDiveBag(dive, path, BagTopics(), &counts, &err)) << err;
  Dive back;
  EXPECT_FALSE(diveFromBag(path, BagTopics(), "", &back, &skipped, &err));
  EXPECT_NE(err.find("/owtt"), std::string::npos) << err;
}

// evaluate links no ROS and becomes evaluate_bag (beside it) for a bag: the whole path, as a
// user runs it, on the benchmark dive imported into a bag, scored against the dive's truth.
TEST(Import, EvaluateReadsABagThroughItsRosSibling) {
  Dive dive;
  std::string err;
  const std::string dir = benchmarkDive("lawnmower_a");
  ASSERT_TRUE(readDive(dir, false, &dive, &err)) << err;
  const std::string tmp = std::string(::testing::TempDir()) + "/can_tools_test_evaluate_bag";
  ASSERT_EQ(std::system(("rm -rf '" + tmp + "' && mkdir -p '" + tmp + "'").c_str()), 0);
  std::map<std::string, size_t> counts;
  ASSERT_TRUE(writeDiveBag(dive, tmp + "/dive.bag", BagTopics(), &counts, &err)) << err;
  // The XY RMSE evaluate writes to OUT/metrics.json, or -1.
  auto run = [&](const std::string& input, const std::string& out) {
    const std::string cmd = std::string(CAN_TOOLS_EVALUATE) + " " + input +
                            " --estimator can_kin --no-figures --out " + tmp + "/" + out + " 2>" +
                            tmp + "/" + out + ".log";
    const int status = std::system(cmd.c_str());
    std::stringstream log, metrics;
    log << std::ifstream(tmp + "/" + out + ".log").rdbuf();
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << log.str();
    metrics << std::ifstream(tmp + "/" + out + "/metrics.json").rdbuf();
    const std::string key = "\"xy_rmse_m\": ";
    const size_t at = metrics.str().find(key);
    return at == std::string::npos ? -1.0
                                   : std::strtod(metrics.str().c_str() + at + key.size(), nullptr);
  };
  const double from_bag = run("--bag " + tmp + "/dive.bag --truth " + dir, "bag");
  const double from_folder = run("--dataset " + dir, "folder");
  ASSERT_GT(from_folder, 0.0);
  EXPECT_NEAR(from_bag, from_folder, 0.01) << "the same filter on the same data";
  std::ifstream est(tmp + "/bag/estimate.csv");
  size_t rows = 0;
  for (std::string line; std::getline(est, line);) ++rows;
  EXPECT_GT(rows, 1500u) << "lawnmower_a is 1713 s long, one row a second";
}

// evaluate links no OpenCV either: a run with figures becomes evaluate_figures (beside it), one
// with --no-figures stays itself. Both give the same scores; only the first draws.
TEST(Import, EvaluateDrawsThroughItsFiguresSiblingAndLoadsNoOpenCvWithout) {
  const std::string dir = benchmarkDive("lawnmower_a");
  const std::string tmp = std::string(::testing::TempDir()) + "/can_tools_test_evaluate_figures";
  ASSERT_EQ(std::system(("rm -rf '" + tmp + "' && mkdir -p '" + tmp + "'").c_str()), 0);
  auto run = [&](const std::string& flags, const std::string& out) {
    const std::string cmd = std::string(CAN_TOOLS_EVALUATE) + " --dataset " + dir +
                            " --estimator can_kin " + flags + " --out " + tmp + "/" + out + " > " +
                            tmp + "/" + out + ".log 2>&1";
    const int status = std::system(cmd.c_str());
    std::stringstream log;
    log << std::ifstream(tmp + "/" + out + ".log").rdbuf();
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << log.str();
    std::stringstream metrics;
    metrics << std::ifstream(tmp + "/" + out + "/metrics.json").rdbuf();
    return metrics.str().substr(0, metrics.str().find("\"wall_time_s\""));
  };
  const std::string with = run("", "with"), without = run("--no-figures", "without");
  EXPECT_FALSE(with.empty());
  EXPECT_EQ(with, without) << "the same run, drawn or not";
  for (const char* png : {"track.png", "velocity.png", "consistency.png", "error.png"}) {
    EXPECT_GT(std::ifstream(tmp + "/with/" + png).peek(), -1) << png;
    EXPECT_EQ(std::ifstream(tmp + "/without/" + png).peek(), -1) << png << " drawn anyway";
  }
  // The dynamic loader's view of evaluate itself: no OpenCV among its libraries.
  const std::string ldd = "ldd " + std::string(CAN_TOOLS_EVALUATE) + " > " + tmp + "/ldd.txt";
  ASSERT_EQ(std::system(ldd.c_str()), 0);
  std::stringstream libs;
  libs << std::ifstream(tmp + "/ldd.txt").rdbuf();
  EXPECT_EQ(libs.str().find("opencv"), std::string::npos) << libs.str();
  EXPECT_NE(libs.str().find("can_nav_core"), std::string::npos) << libs.str();
}
