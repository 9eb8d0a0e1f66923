// The ship's fleet tracker: the vehicle list, foreign and malformed packets, duplicates,
// missed cycles, staleness and the range counters between reports.
#include <gtest/gtest.h>

#include "can_fleet/core/fleet_tracker.h"

namespace cf = can_fleet::core;

namespace {

constexpr double kT0 = 1798200000.0;

std::vector<cf::VehicleId> fleet() {
  std::vector<cf::VehicleId> v;
  std::string error;
  EXPECT_TRUE(cf::parseVehicleList("auv1:2,auv2:3,auv3:4", &v, &error)) << error;
  return v;
}

cf::StatusBytes packet(uint8_t seq, double t, uint32_t used = 0, uint32_t rejected = 0) {
  cf::StatusReport r;
  r.time_s = t;
  r.position_valid = true;
  r.east_m = 10.0 * seq;
  r.seq = seq;
  r.ranges_used = used;
  r.ranges_rejected = rejected;
  cf::StatusBytes b{};
  EXPECT_EQ(cf::encodeStatus(r, &b), cf::StatusError::kNone);
  return b;
}

}  // namespace

TEST(VehicleList, Parses) {
  std::vector<cf::VehicleId> v;
  std::string error;
  ASSERT_TRUE(cf::parseVehicleList(" auv1:2 , auv_2 : 3", &v, &error)) << error;
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].name, "auv1");
  EXPECT_EQ(v[0].modem_id, 2);
  EXPECT_EQ(v[1].name, "auv_2");
  EXPECT_EQ(v[1].modem_id, 3);
}

TEST(VehicleList, RefusesWithAReason) {
  std::vector<cf::VehicleId> v;
  for (const char* bad : {"", "auv1", "auv1:x", "auv1:256", "auv1:-1", "1auv:2", "a,b:2",
                          "auv1:2,auv1:3", "auv1:2,auv2:2", "au v:2", "auv1:2.5"}) {
    std::string error;
    EXPECT_FALSE(cf::parseVehicleList(bad, &v, &error)) << bad;
    EXPECT_FALSE(error.empty()) << bad;
  }
  EXPECT_TRUE(v.empty());
}

TEST(FleetTracker, ForeignAndMalformedAreCountedAndChangeNothing) {
  cf::FleetTracker t(fleet(), 30.0, 2, kT0);
  const auto good = packet(1, kT0);
  EXPECT_EQ(t.onUplink(9, good.data(), good.size(), kT0).kind, cf::UplinkOutcome::kForeign);
  auto bad = good;
  bad[9] ^= 0x01;
  const auto o = t.onUplink(2, bad.data(), bad.size(), kT0);
  EXPECT_EQ(o.kind, cf::UplinkOutcome::kMalformed);
  EXPECT_EQ(o.error, cf::StatusError::kCrc);
  EXPECT_EQ(t.onUplink(2, good.data(), 20, kT0).error, cf::StatusError::kTruncated);
  EXPECT_EQ(t.foreign(), 1u);
  EXPECT_EQ(t.dropped().at("foreign_src"), 1u);
  EXPECT_EQ(t.dropped().at("crc"), 1u);
  EXPECT_EQ(t.dropped().at("truncated"), 1u);
  const auto& v = t.vehicles()[0];
  EXPECT_FALSE(v.received);
  EXPECT_EQ(v.packets_bad, 2u);
  EXPECT_EQ(v.bad_reasons.at("crc"), 1u);
  EXPECT_EQ(t.rxAge(0, kT0), -1.0);
}

TEST(FleetTracker, AcceptsDropsDuplicatesAndCountsMissedCycles) {
  cf::FleetTracker t(fleet(), 30.0, 2, kT0);
  const auto p1 = packet(1, kT0, 250, 1);
  ASSERT_EQ(t.onUplink(3, p1.data(), p1.size(), kT0 + 1).kind, cf::UplinkOutcome::kAccepted);
  EXPECT_EQ(t.onUplink(3, p1.data(), p1.size(), kT0 + 31).kind, cf::UplinkOutcome::kDuplicate);
  // Three cycles later: two cycles with nothing accepted between.
  const auto p2 = packet(2, kT0 + 90, 4, 3);
  ASSERT_EQ(t.onUplink(3, p2.data(), p2.size(), kT0 + 91).kind, cf::UplinkOutcome::kAccepted);
  const auto& v = t.vehicles()[1];
  EXPECT_EQ(v.id.name, "auv2");
  EXPECT_EQ(v.packets_ok, 2u);
  EXPECT_EQ(v.duplicates, 1u);
  EXPECT_EQ(v.missed_cycles, 2u);
  EXPECT_EQ(v.ranges_used_since, 10u);  // 250 -> 4 across the modulo-256 wrap
  EXPECT_EQ(v.ranges_rejected_since, 2u);
  EXPECT_EQ(v.ranges_used_total, 10u);
  EXPECT_NEAR(v.last.east_m, 20.0, 1e-9);
  EXPECT_NEAR(v.last.time_s, kT0 + 90, 1e-6);
  EXPECT_NEAR(t.rxAge(1, kT0 + 100), 9.0, 1e-9);
}

TEST(FleetTracker, StaleAfterTheConfiguredCycles) {
  cf::FleetTracker t(fleet(), 10.0, 3, kT0);
  EXPECT_DOUBLE_EQ(t.staleAfterS(), 30.0);
  EXPECT_FALSE(t.stale(0, kT0 + 29.0));  // never heard from, counted from the start
  EXPECT_TRUE(t.stale(0, kT0 + 31.0));
  const auto p = packet(1, kT0 + 40);
  t.onUplink(2, p.data(), p.size(), kT0 + 41);
  EXPECT_FALSE(t.stale(0, kT0 + 70.0));
  EXPECT_TRUE(t.stale(0, kT0 + 71.5));
  EXPECT_TRUE(t.stale(1, kT0 + 71.5));
}
