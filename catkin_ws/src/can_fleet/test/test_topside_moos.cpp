// topside_moos.test's checker: fake uplinks for auv1..auv3 into the topside; every NODE_REPORT
// read back from the MOOSDB (through moos_bridge's MoosClient) must parse by NodeRecord's
// rules, and uFldNodeComms must relay each vehicle's as NODE_REPORT_<OTHER>: its ledger
// accepted it.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <can_msgs/ModemData.h>

#include <map>
#include <mutex>
#include <set>

#include "can_fleet/core/status_packet.h"
#include "marine_io/ros/rostest_main.h"
#include "marine_io/testing/wait_for.h"
#include "moos_bridge/protocol/moos_client.h"
#include "node_record_rules.h"

namespace cf = can_fleet::core;
using can_fleet::testing::nodeRecordMissing;
using can_fleet::testing::parseNodeRecord;

namespace {
const char* kNames[] = {"auv1", "auv2", "auv3"};
}

TEST(TopsideMoos, NodeReportsParseAndUFldNodeCommsRelaysThem) {
  ros::NodeHandle nh, pnh("~");
  int port = 0;
  ASSERT_TRUE(pnh.getParam("moos_port", port));
  moos_bridge::protocol::ClientConfig cfg;
  cfg.port = port;
  cfg.name = "can_fleet_topside_checker";
  moos_bridge::protocol::MoosClient client(cfg);
  std::mutex m;
  std::vector<std::string> reports;                      // NODE_REPORT as posted
  std::map<std::string, std::set<std::string>> relayed;  // NODE_REPORT_<X> -> names in it
  std::vector<std::string> relayed_text;
  client.setMailCallback([&](const std::vector<moos_bridge::protocol::MoosMessage>& mail) {
    std::lock_guard<std::mutex> lk(m);
    for (const auto& msg : mail) {
      if (!msg.isString()) continue;
      if (msg.key == "NODE_REPORT") {
        reports.push_back(msg.text);
      } else if (msg.key.rfind("NODE_REPORT_AUV", 0) == 0) {
        const auto r = parseNodeRecord(msg.text);
        if (r.text.count("NAME")) relayed[msg.key].insert(r.text.at("NAME"));
        relayed_text.push_back(msg.text);
      }
    }
  });
  client.subscribe("NODE_REPORT");
  for (const char* n : {"NODE_REPORT_AUV1", "NODE_REPORT_AUV2", "NODE_REPORT_AUV3"}) {
    client.subscribe(n);
  }
  client.start();
  ASSERT_TRUE(marine_io::testing::waitFor([&] { return client.connected(); }, 30.0))
      << "no MOOSDB at localhost:" << port;

  ros::Publisher uplink = nh.advertise<can_msgs::ModemData>("/ship/modem/uplink", 10);
  ASSERT_TRUE(marine_io::testing::waitFor([&] { return uplink.getNumSubscribers() > 0; }, 30.0));
  uint8_t seq = 0;
  auto everyone = [&] {
    std::lock_guard<std::mutex> lk(m);
    for (const char* n : kNames) {
      std::string other = "NODE_REPORT_AUV" + std::string(n[3] == '1' ? "2" : "1");
      if (relayed[other].count(n) == 0) return false;
    }
    return true;
  };
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(40.0);
  while (!everyone() && ros::WallTime::now() < end) {
    for (int k = 0; k < 3; ++k) {
      cf::StatusReport r;
      r.time_s = ros::Time::now().toSec();
      r.position_valid = r.depth_valid = r.heading_valid = r.speed_valid = true;
      r.east_m = 100.0 * (k + 1);
      r.north_m = -50.0 * (k + 1);
      r.depth_m = 5.0 + k;
      r.heading_rad = 0.5 * k;
      r.speed_mps = 1.0;
      r.helm = cf::HelmMode::kMission;
      r.seq = seq;
      cf::StatusBytes b{};
      ASSERT_EQ(cf::encodeStatus(r, &b), cf::StatusError::kNone);
      can_msgs::ModemData d;
      d.header.stamp = ros::Time::now();
      d.src = 2 + k;
      d.rate = 0;
      d.data.assign(b.begin(), b.end());
      uplink.publish(d);
    }
    ++seq;
    ros::WallDuration(0.5).sleep();
  }
  client.stop();
  const bool relayed_all = everyone();
  std::lock_guard<std::mutex> lk(m);
  EXPECT_TRUE(relayed_all) << "relays seen: " << relayed_text.size()
                           << ", reports seen: " << reports.size()
                           << (reports.empty() ? std::string() : ", last: " + reports.back());
  ASSERT_FALSE(reports.empty());
  std::set<std::string> names;
  for (const auto& text : reports) {
    const auto r = parseNodeRecord(text);
    EXPECT_EQ(nodeRecordMissing(r), "") << text;
    EXPECT_TRUE(r.refused.empty()) << text;
    for (const char* k : {"X", "Y", "SPD", "HDG", "DEP", "LAT", "LON", "TIME"}) {
      EXPECT_EQ(r.numbers.count(k), 1u) << k << " in " << text;
    }
    EXPECT_EQ(r.text.at("TYPE"), "UUV");
    EXPECT_EQ(r.text.at("MODE"), "MISSION");
    names.insert(r.text.at("NAME"));
  }
  for (const char* n : kNames) EXPECT_EQ(names.count(n), 1u) << n;
  for (const auto& text : relayed_text) {
    EXPECT_EQ(nodeRecordMissing(parseNodeRecord(text)), "") << text;
  }
}

MARINE_IO_ROSTEST_MAIN("can_fleet_test_topside_moos")
