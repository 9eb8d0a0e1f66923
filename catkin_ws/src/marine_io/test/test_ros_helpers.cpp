// The glue helpers that need no roscore: guarded seconds -> ros::Time, and the diagnostics
// builder's formats (what rqt_robot_monitor and log reviews read).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "marine_io/ros/diagnostics.h"
#include "marine_io/ros/time.h"

TEST(ToRosTime, RefusesWhatRosTimeCannotHold) {
  ros::Time t(5.0);
  EXPECT_FALSE(marine_io::toRosTime(-0.5, &t));
  EXPECT_FALSE(marine_io::toRosTime(std::nan(""), &t));
  EXPECT_FALSE(marine_io::toRosTime(std::numeric_limits<double>::infinity(), &t));
  EXPECT_FALSE(marine_io::toRosTime(4294967296.0, &t));
  EXPECT_EQ(t, ros::Time(5.0));  // unchanged on refusal
  ASSERT_TRUE(marine_io::toRosTime(1700000000.25, &t));
  EXPECT_EQ(t.sec, 1700000000u);
  EXPECT_EQ(t.nsec, 250000000u);
  EXPECT_EQ(marine_io::toRosTimeOr(-1.0), ros::Time());
  EXPECT_EQ(marine_io::toRosTimeOr(-1.0, ros::Time(3.0)), ros::Time(3.0));
  EXPECT_DOUBLE_EQ(marine_io::toSec(marine_io::toRosTimeOr(12.5)), 12.5);
}

TEST(DiagnosticBuilder, FormatsAndLevels) {
  using diagnostic_msgs::DiagnosticStatus;
  marine_io::DiagnosticBuilder b("/can_nav: filter", "can_nav");
  b.add("ranges_used", uint64_t{12345678901}).add("nis", 1.23456789).add("initialized", true);
  b.add("source", "profile").add("bad", std::nan(""));
  b.raise(DiagnosticStatus::WARN, "stale");
  b.raise(DiagnosticStatus::OK, "fine");  // never lowers
  const DiagnosticStatus& s = b.status();
  EXPECT_EQ(s.name, "can_nav: filter");
  EXPECT_EQ(s.hardware_id, "can_nav");
  EXPECT_EQ(s.level, DiagnosticStatus::WARN);
  EXPECT_EQ(s.message, "stale; fine");
  ASSERT_EQ(s.values.size(), 5u);
  EXPECT_EQ(s.values[0].value, "12345678901");
  EXPECT_EQ(s.values[1].value, "1.23457");
  EXPECT_EQ(s.values[2].value, "true");
  EXPECT_EQ(s.values[3].value, "profile");
  EXPECT_EQ(s.values[4].value, "nan");
  b.level(DiagnosticStatus::ERROR, "diverged");
  EXPECT_EQ(b.status().message, "diverged");
  EXPECT_EQ(b.currentLevel(), DiagnosticStatus::ERROR);
}
