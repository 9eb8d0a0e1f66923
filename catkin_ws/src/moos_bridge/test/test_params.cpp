// rostest: loadParams() through marine_io's ParamReader: the shipped defaults load, the old
// origin names are still read, and every refusal names its key.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <set>
#include <string>

#include "marine_io/ros/rostest_main.h"
#include "moos_bridge/ros/moos_bridge_ros.h"

using moos_bridge::BridgeParams;
using moos_bridge::loadParams;

namespace {

XmlRpc::XmlRpcValue row(const std::string& a, const std::string& va, const std::string& b,
                        const std::string& vb) {
  XmlRpc::XmlRpcValue r;
  r[a] = va;
  r[b] = vb;
  return r;
}

// The smallest valid set, under the old origin names.
ros::NodeHandle minimal(const std::string& ns) {
  ros::NodeHandle p("~" + ns);
  p.setParam("moos/host", "db.local");
  p.setParam("moos/port", 9001);
  p.setParam("moos/name", "bridge");
  p.setParam("moos/lat_origin", 41.5);
  p.setParam("moos/long_origin", -70.6);
  XmlRpc::XmlRpcValue outs;
  outs[0] = row("var", "NAV_X", "field", "nav_x");
  p.setParam("outputs", outs);
  return p;
}

// loadParams() on @p p fails, naming @p key.
void expectRefused(const ros::NodeHandle& p, const std::string& key) {
  BridgeParams bp;
  std::string err;
  EXPECT_FALSE(loadParams(p, &bp, &err)) << key;
  EXPECT_NE(err.find(key), std::string::npos) << "error '" << err << "' does not name " << key;
}

}  // namespace

TEST(LoadParams, ShippedDefaultsLoad) {
  BridgeParams bp;
  std::string err;
  ASSERT_TRUE(loadParams(ros::NodeHandle("~defaults"), &bp, &err)) << err;
  EXPECT_EQ(bp.client.host, "localhost");
  EXPECT_EQ(bp.client.port, 9000);
  EXPECT_EQ(bp.client.name, "can_dyn_bridge");
  EXPECT_EQ(bp.grid, moos_bridge::core::GridKind::kLocalGrid);
  EXPECT_EQ(bp.client.skew_mode, moos_bridge::protocol::SkewMode::kAuto);
  EXPECT_EQ(bp.client.outbox_limit, 1024u);
  EXPECT_EQ(bp.client.limits.max_string_bytes, 65536u);
  EXPECT_EQ(bp.outputs.size(), 9u);
  EXPECT_TRUE(bp.ros_to_moos.empty());
  EXPECT_EQ(bp.gate.drive_states, std::set<std::string>{"DRIVE"});
  EXPECT_DOUBLE_EQ(bp.gate.timeout_s, 3.0);
  EXPECT_EQ(bp.helm_command_topic, "helm/command");
}

TEST(LoadParams, OldOriginNamesAndListsAreRead) {
  ros::NodeHandle p = minimal("lists");
  p.setParam("moos/grid", "utm");
  p.setParam("moos/skew", "never");
  XmlRpc::XmlRpcValue states;
  states[0] = "DRIVE";
  states[1] = "SURVEY";
  p.setParam("helm/drive_states", states);
  XmlRpc::XmlRpcValue extra;
  extra[0] = row("topic", "battery", "var", "BATTERY");
  extra[0]["type"] = "double";
  extra[0]["min_interval_s"] = 2;  // an int is a number too
  p.setParam("ros_to_moos", extra);
  BridgeParams bp;
  std::string err;
  ASSERT_TRUE(loadParams(p, &bp, &err)) << err;
  EXPECT_DOUBLE_EQ(bp.lat_origin_deg, 41.5);
  EXPECT_DOUBLE_EQ(bp.long_origin_deg, -70.6);
  EXPECT_EQ(bp.client.port, 9001);
  EXPECT_EQ(bp.grid, moos_bridge::core::GridKind::kUtm);
  EXPECT_EQ(bp.client.skew_mode, moos_bridge::protocol::SkewMode::kNever);
  EXPECT_EQ(bp.gate.drive_states, (std::set<std::string>{"DRIVE", "SURVEY"}));
  ASSERT_EQ(bp.ros_to_moos.size(), 1u);
  EXPECT_EQ(bp.ros_to_moos[0].var, "BATTERY");
  EXPECT_DOUBLE_EQ(bp.ros_to_moos[0].min_interval_s, 2.0);
}

TEST(LoadParams, RefusalsNameTheirKey) {
  expectRefused(ros::NodeHandle("~nothing"), "moos/host");
  ros::NodeHandle p = minimal("bad_port");
  p.setParam("moos/port", 70000);
  expectRefused(p, "moos/port");
  p = minimal("bad_grid");
  p.setParam("moos/grid", "mercator");
  expectRefused(p, "moos/grid");
  p = minimal("bad_heartbeat");
  p.setParam("moos/heartbeat_period_s", 6.0);
  expectRefused(p, "moos/heartbeat_period_s");
  p = minimal("no_states");
  XmlRpc::XmlRpcValue none;
  none.setSize(0);
  p.setParam("helm/drive_states", none);
  expectRefused(p, "helm/drive_states");
  p = minimal("bad_row");
  XmlRpc::XmlRpcValue rows;
  rows[0] = row("topic", "battery", "type", "double");  // no var
  p.setParam("ros_to_moos", rows);
  expectRefused(p, "ros_to_moos[0]");
  p = minimal("interval_in");
  rows[0] = row("var", "X", "topic", "x");
  rows[0]["type"] = "double";
  rows[0]["min_interval_s"] = 1.0;  // only for ros_to_moos
  p.setParam("moos_to_ros", rows);
  expectRefused(p, "moos_to_ros[0]");
  p = minimal("no_outputs");
  p.deleteParam("outputs");
  expectRefused(p, "outputs");
  p = minimal("bad_output");
  XmlRpc::XmlRpcValue outs;
  outs[0] = row("var", "NAV_Q", "field", "nav_quality");  // no such field
  p.setParam("outputs", outs);
  expectRefused(p, "outputs[0]");
  p = minimal("bad_period");
  p.setParam("diagnostics_period_s", 0.0);
  expectRefused(p, "diagnostics_period_s");
}

MARINE_IO_ROSTEST_MAIN("test_moos_bridge_params")
