#include <gtest/gtest.h>

#include <cmath>

#include "micromodem_driver/ros/conversions.h"

using namespace micromodem_driver;

// Stamps go through marine_io::toRosTimeOr: a bad time is a zero stamp, never a throw.
TEST(Conversions, RangeStampsAreGuarded) {
  protocol::OwttResult r;
  r.toa_s = 1797076806.666667;
  r.tol_s = std::nan("");
  const can_msgs::OwttRange m = toMsg(r, "x");
  EXPECT_EQ(1797076806u, m.header.stamp.sec);
  EXPECT_NEAR(666667000u, m.header.stamp.nsec, 1000u);
  EXPECT_TRUE(m.tol.isZero());
  r.toa_s = -5.0;
  EXPECT_TRUE(toMsg(r, "x").header.stamp.isZero());
  EXPECT_TRUE(toMsg(r, "x").toa.isZero());
}

TEST(Conversions, OwttResultToMsg) {
  protocol::OwttResult r;
  r.tol_s = 1797076806.0;
  r.toa_s = 1797076806.5;
  r.src = 1;
  r.dest = 0;
  r.travel_time_s = 0.5;
  r.sound_speed_mps = 1500.0;
  r.range_m = 750.0;
  r.range_variance = 1.0;
  r.range_rate_mps = -0.5;
  r.range_rate_valid = true;
  r.ship_lat_deg = 39.25;
  r.ship_lon_deg = -76.5;
  r.ship_depth_m = 1.5;
  r.ship_position_valid = true;
  r.clock_mode = 3;
  const can_msgs::OwttRange m = toMsg(r, "vehicle_modem");
  EXPECT_EQ("vehicle_modem", m.header.frame_id);
  EXPECT_NEAR(1797076806.5, m.header.stamp.toSec(), 1e-6);
  EXPECT_EQ(m.header.stamp, m.toa);
  EXPECT_EQ(1797076806u, m.tol.sec);
  EXPECT_EQ(255, m.dest);  // modem broadcast 0 -> message broadcast 255
  EXPECT_DOUBLE_EQ(750.0, m.range);
  EXPECT_DOUBLE_EQ(-0.5, m.range_rate);
  EXPECT_DOUBLE_EQ(1.5, m.ship_depth);  // positive down in both
  EXPECT_EQ(3, m.clock_mode);
  EXPECT_TRUE(allFinite(m));
  r.dest = 2;
  EXPECT_EQ(2, toMsg(r, "x").dest);
  r.range_m = std::nan("");
  EXPECT_FALSE(allFinite(toMsg(r, "x")));
}

TEST(Conversions, NavSatFixToShipFix) {
  sensor_msgs::NavSatFix f;
  f.header.stamp = ros::Time(1797076805, 0);
  f.status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
  f.latitude = 39.25;
  f.longitude = -76.5;
  protocol::ShipFix s = fromNavSatFix(f, 1.0);
  EXPECT_TRUE(s.valid);
  EXPECT_DOUBLE_EQ(1797076805.0, s.stamp_s);
  EXPECT_DOUBLE_EQ(39.25, s.lat_deg);
  f.status.status = sensor_msgs::NavSatStatus::STATUS_NO_FIX;
  EXPECT_FALSE(fromNavSatFix(f, 1.0).valid);
  f.status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
  f.latitude = std::nan("");
  EXPECT_FALSE(fromNavSatFix(f, 1.0).valid);
  f.latitude = 39.0;
  f.header.stamp = ros::Time(0);
  EXPECT_DOUBLE_EQ(42.0, fromNavSatFix(f, 42.0).stamp_s);
}

TEST(Conversions, DiagnosticLevels) {
  DiagInput in;
  in.name = "m";
  in.vehicle = true;
  in.now_s = 1000.0;
  in.link.connected = false;
  EXPECT_EQ(diagnostic_msgs::DiagnosticStatus::ERROR, toDiagnostic(in).level);
  in.link.connected = true;
  EXPECT_EQ(diagnostic_msgs::DiagnosticStatus::WARN, toDiagnostic(in).level);  // no TOA yet
  in.engine.last_toa_host_s = 990.0;
  in.engine.checksum_errors = 4;
  const auto d = toDiagnostic(in);
  EXPECT_EQ(diagnostic_msgs::DiagnosticStatus::OK, d.level);
  bool found = false, found_age = false;
  for (const auto& kv : d.values) {
    if (kv.key == "checksum_errors") {
      EXPECT_EQ("4", kv.value);
      found = true;
    }
    if (kv.key == "last_toa_age_sec") {
      EXPECT_EQ("10", kv.value);
      found_age = true;
    }
  }
  EXPECT_TRUE(found);
  EXPECT_TRUE(found_age);
  auto value = [](const diagnostic_msgs::DiagnosticStatus& st, const std::string& k) {
    for (const auto& kv : st.values) {
      if (kv.key == k) return kv.value;
    }
    return std::string("missing");
  };
  EXPECT_EQ("-1", value(d, "clock_sync_age_sec"));  // never seen synced
  in.engine.clock_last_sync_s = 970.0;
  in.engine.sender_clock_last_sync_s[1] = 995.0;
  in.engine.ranges_clock_degraded = 2;
  in.engine.rejected_clock_never_synced = 3;
  in.engine.rejected_clock_stale = 4;
  const auto d2 = toDiagnostic(in);
  EXPECT_EQ("30", value(d2, "clock_sync_age_sec"));
  EXPECT_EQ("5", value(d2, "sender_clock_sync_age_sec/1"));
  EXPECT_EQ("2", value(d2, "ranges_clock_degraded"));
  EXPECT_EQ("3", value(d2, "rejected_clock_never_synced"));
  EXPECT_EQ("4", value(d2, "rejected_clock_stale"));
  in.vehicle = false;
  in.engine.last_toa_host_s = 0.0;
  EXPECT_EQ(diagnostic_msgs::DiagnosticStatus::OK, toDiagnostic(in).level);  // ship: no TOA needed
}

TEST(Conversions, UplinkFramesAndPayloads) {
  protocol::UplinkFrame f;
  f.src = 3;
  f.dest = 1;
  f.rate = 0;
  f.data = {0x01, 0xFE, 0x00};
  f.host_s = 1797076822.25;
  const can_msgs::ModemData m = toMsg(f, "ship_modem");
  EXPECT_EQ(1797076822u, m.header.stamp.sec);
  EXPECT_NEAR(250000000u, m.header.stamp.nsec, 1000u);
  EXPECT_EQ("ship_modem", m.header.frame_id);
  EXPECT_EQ(3, m.src);
  EXPECT_EQ(1, m.dest);
  EXPECT_EQ(0, m.rate);
  EXPECT_EQ(f.data, m.data);
  f.host_s = std::nan("");
  EXPECT_TRUE(toMsg(f, "x").header.stamp.isZero());

  can_msgs::ModemData in;
  in.data = {9, 8, 7};
  EXPECT_DOUBLE_EQ(50.0, fromModemData(in, 50.0).stamp_s);  // unstamped: receive time
  in.header.stamp = ros::Time(40.5);
  const protocol::UplinkPayload p = fromModemData(in, 50.0);
  EXPECT_DOUBLE_EQ(40.5, p.stamp_s);
  EXPECT_EQ(in.data, p.data);

  DiagInput d;
  d.engine.uplink_tx = 5;
  d.engine.uplink_stale = 2;
  d.engine.uplink_foreign = 7;
  int seen = 0;
  for (const auto& kv : toDiagnostic(d).values) {
    if (kv.key == "uplink_tx") seen += kv.value == "5";
    if (kv.key == "uplink_stale") seen += kv.value == "2";
    if (kv.key == "uplink_foreign") seen += kv.value == "7";
  }
  EXPECT_EQ(3, seen);
}
