#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <set>
#include <thread>

#include "marine_io/civil_time.h"
#include "micromodem_driver/protocol/tdma.h"

using namespace micromodem_driver::protocol;

namespace {
constexpr double kNoon = 1797076800.0;      // 2026-12-12 12:00:00 UTC
constexpr double kMidnight = 1797120000.0;  // 2026-12-13 00:00:00 UTC
}  // namespace

TEST(Tdma, PaperTable2Default) {
  const TdmaConfig c = paperTable2(1, 2);
  std::string err;
  ASSERT_TRUE(validateTdma(c, &err)) << err;
  ASSERT_EQ(6u, c.slots.size());
  EXPECT_DOUBLE_EQ(30.0, c.cycle_s);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(5.0 * i, c.slots[i].offset_s);
  EXPECT_EQ(SlotType::kAuvStatus, c.slots[0].type);
  for (std::size_t i = 1; i <= 3; ++i) {
    EXPECT_EQ(SlotType::kCanDownlink, c.slots[i].type);
    EXPECT_EQ(1, c.slots[i].src);
    EXPECT_EQ(1, c.slots[i].rate);  // 64-byte PSK
  }
  EXPECT_EQ(SlotType::kTwttPing, c.slots[4].type);
  EXPECT_EQ(SlotType::kReserved, c.slots[5].type);
}

TEST(Tdma, Validation) {
  TdmaConfig c = paperTable2(1, 2);
  std::string err;
  c.slots[2].offset_s = 7.0;  // overlaps slot 1 (5-10 s)
  EXPECT_FALSE(validateTdma(c, &err));
  c = paperTable2(1, 2);
  c.slots[5].duration_s = 6.0;  // runs past 30 s
  EXPECT_FALSE(validateTdma(c, &err));
  c = paperTable2(1, 2);
  c.slots[1].rate = 9;
  EXPECT_FALSE(validateTdma(c, &err));
  c.slots.clear();
  EXPECT_FALSE(validateTdma(c, &err));
  SlotType t;
  EXPECT_TRUE(slotTypeFromName("can", &t));
  EXPECT_EQ(SlotType::kCanDownlink, t);
  EXPECT_FALSE(slotTypeFromName("bogus", &t));
}

TEST(Tdma, CyclesAlignToUtcHalfMinutes) {
  const TdmaSchedule s(paperTable2(1, 2));
  EXPECT_DOUBLE_EQ(kNoon, s.cycleStart(kNoon + 29.9));
  EXPECT_DOUBLE_EQ(kNoon + 30.0, s.cycleStart(kNoon + 30.0));
  SlotEvent e = s.nextSlotAtOrAfter(kNoon + 7.3);
  EXPECT_EQ(2u, e.index);
  EXPECT_DOUBLE_EQ(kNoon + 10.0, e.start_s);
  EXPECT_DOUBLE_EQ(kNoon + 15.0, e.end_s);
  // Across the cycle boundary.
  e = s.nextSlotAtOrAfter(kNoon + 25.01);
  EXPECT_EQ(0u, e.index);
  EXPECT_DOUBLE_EQ(kNoon + 30.0, e.start_s);
  EXPECT_DOUBLE_EQ(kNoon + 30.0, e.cycle_start_s);
  auto in = s.slotAt(kNoon + 47.0);
  ASSERT_TRUE(in.has_value());
  EXPECT_EQ(3u, in->index);
  EXPECT_DOUBLE_EQ(kNoon + 45.0, in->start_s);
}

TEST(Tdma, UtcDayRollover) {
  const TdmaSchedule s(paperTable2(1, 2));
  SlotEvent e = s.nextSlotAtOrAfter(kMidnight - 3.0);
  EXPECT_EQ(0u, e.index);
  EXPECT_DOUBLE_EQ(kMidnight, e.start_s);
  EXPECT_DOUBLE_EQ(kMidnight, e.cycle_start_s);
  e = s.nextSlotAtOrAfter(kMidnight - 5.0);
  EXPECT_EQ(5u, e.index);
  EXPECT_DOUBLE_EQ(kMidnight - 5.0, e.start_s);
  // A cycle that does not divide a day: 7 s cycles restart at midnight, the last one is cut.
  TdmaConfig c;
  c.cycle_s = 7.0;
  c.slots = {{0.0, 3.0, SlotType::kCanDownlink, 1, 0, 1}, {4.0, 3.0, SlotType::kReserved, 1, 0, 1}};
  const TdmaSchedule s7(c);
  // 86400 = 12342 * 7 + 6: the last cycle starts at 86394 s; its second slot at 86398 s.
  e = s7.nextSlotAtOrAfter(kMidnight - 4.0);
  EXPECT_DOUBLE_EQ(kMidnight - 2.0, e.start_s);
  EXPECT_EQ(1u, e.index);
  EXPECT_DOUBLE_EQ(kMidnight, e.end_s);  // cut at midnight
  e = s7.nextSlotAtOrAfter(kMidnight - 1.0);
  EXPECT_DOUBLE_EQ(kMidnight, e.start_s);
  EXPECT_EQ(0u, e.index);
}

TEST(TdmaScheduler, FiresOnScheduleWithScheduledTimes) {
  TdmaScheduler sch{TdmaSchedule(paperTable2(1, 2))};
  EXPECT_FALSE(sch.poll(kMidnight - 61.0).has_value());
  std::vector<SlotEvent> fired;
  // Poll at 10 Hz with jitter across two cycles and the day rollover.
  for (double t = kMidnight - 61.0; t < kMidnight + 2.0; t += 0.1) {
    const double jitter = 0.03 * std::sin(t);
    if (auto e = sch.poll(t + jitter)) fired.push_back(*e);
  }
  ASSERT_EQ(13u, fired.size());
  for (std::size_t i = 0; i < fired.size(); ++i) {
    EXPECT_DOUBLE_EQ(kMidnight - 60.0 + 5.0 * i, fired[i].start_s);
    EXPECT_EQ(i % 6, fired[i].index);
  }
  EXPECT_EQ(0u, sch.stats().resyncs);
}

TEST(TdmaScheduler, SkewGuardResyncsInsteadOfFiringLate) {
  TdmaScheduler sch{TdmaSchedule(paperTable2(1, 2))};
  EXPECT_FALSE(sch.poll(kNoon + 4.0).has_value());
  EXPECT_DOUBLE_EQ(kNoon + 5.0, sch.nextStart());
  // Host clock jumps 2.5 s past the slot start: more than the 2 s guard.
  EXPECT_FALSE(sch.poll(kNoon + 7.5).has_value());
  EXPECT_EQ(1u, sch.stats().resyncs);
  EXPECT_DOUBLE_EQ(kNoon + 10.0, sch.nextStart());
  // 1.5 s late is within the guard: fires, stamped with the scheduled time.
  auto e = sch.poll(kNoon + 11.5);
  ASSERT_TRUE(e.has_value());
  EXPECT_DOUBLE_EQ(kNoon + 10.0, e->start_s);
  // Backwards jump by a minute: re-sync, no burst of stale slots.
  EXPECT_FALSE(sch.poll(kNoon - 60.0).has_value());
  EXPECT_EQ(2u, sch.stats().resyncs);
  EXPECT_DOUBLE_EQ(kNoon - 60.0, sch.nextStart());
}

TEST(TdmaRunner, RunsOnItsOwnThreadAgainstTheClock) {
  TdmaConfig c;
  c.cycle_s = 1.0;
  c.max_skew_s = 0.4;
  c.slots = {{0.0, 0.5, SlotType::kCanDownlink, 1, 0, 1}, {0.5, 0.5, SlotType::kReserved, 1, 0, 1}};
  std::mutex m;
  std::vector<std::pair<double, double>> ev;  // scheduled, actual
  TdmaRunner r(TdmaSchedule(c), marine_io::wallNow, [&](const SlotEvent& e) {
    std::lock_guard<std::mutex> lk(m);
    ev.emplace_back(e.start_s, marine_io::wallNow());
  });
  r.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(1600));
  r.stop();
  r.stop();
  std::lock_guard<std::mutex> lk(m);
  ASSERT_GE(ev.size(), 2u);
  for (const auto& p : ev) {
    EXPECT_NEAR(0.0, std::fmod(p.first, 0.5), 1e-6);
    EXPECT_GE(p.second, p.first - 1e-3);
    EXPECT_LT(p.second - p.first, 0.2);
  }
}

TEST(FleetPlan, ThreeVehiclesFitTheThirtySecondCycle) {
  FleetPlanParams p;
  p.vehicle_ids = {2, 3, 4};
  TdmaConfig c;
  std::string err;
  ASSERT_TRUE(fleetPlan(p, &c, &err)) << err;
  ASSERT_TRUE(validateTdma(c, &err)) << err;
  EXPECT_DOUBLE_EQ(30.0, c.cycle_s);
  ASSERT_EQ(6u, c.slots.size());
  // The paper's three CAN broadcasts from the ship, to everyone.
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(SlotType::kCanDownlink, c.slots[i].type);
    EXPECT_EQ(1, c.slots[i].src);
    EXPECT_EQ(0, c.slots[i].dest);
  }
  // One uplink per vehicle, each its own, to the ship, at the 32-byte rate.
  std::set<int> senders;
  for (std::size_t i = 3; i < 6; ++i) {
    EXPECT_EQ(SlotType::kAuvStatus, c.slots[i].type);
    EXPECT_EQ(static_cast<int>(i) - 1, c.slots[i].src);
    EXPECT_EQ(1, c.slots[i].dest);
    EXPECT_EQ(0, c.slots[i].rate);
    senders.insert(c.slots[i].src);
  }
  EXPECT_EQ(3u, senders.size());
  // Back to back and inside the cycle: the slot at any time is exactly one.
  for (std::size_t i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(5.0 * i, c.slots[i].offset_s);
  const TdmaSchedule s(c);
  auto in = s.slotAt(kNoon + 22.0);
  ASSERT_TRUE(in.has_value());
  EXPECT_EQ(4u, in->index);  // auv2's uplink, 20-25 s
}

TEST(FleetPlan, EightVehiclesNeedALongerCycle) {
  FleetPlanParams p;
  p.vehicle_ids = {2, 3, 4, 5, 6, 7, 8, 9};
  TdmaConfig c;
  std::string err;
  // 3 + 8 slots of 5 s = 55 s.
  EXPECT_FALSE(fleetPlan(p, &c, &err));
  EXPECT_NE(std::string::npos, err.find("55 s")) << err;
  EXPECT_NE(std::string::npos, err.find("30 s cycle")) << err;
  EXPECT_TRUE(c.slots.empty());  // untouched
  p.cycle_s = 55.0;
  ASSERT_TRUE(fleetPlan(p, &c, &err)) << err;
  ASSERT_EQ(11u, c.slots.size());
  EXPECT_DOUBLE_EQ(50.0, c.slots.back().offset_s);
  EXPECT_EQ(9, c.slots.back().src);
  p.cycle_s = 60.0;
  ASSERT_TRUE(fleetPlan(p, &c, &err)) << err;
  EXPECT_DOUBLE_EQ(60.0, c.cycle_s);
}

TEST(FleetPlan, RefusesBadFleets) {
  FleetPlanParams p;
  TdmaConfig c;
  std::string err;
  EXPECT_FALSE(fleetPlan(p, &c, &err));  // no vehicle
  EXPECT_NE(std::string::npos, err.find("0 vehicles")) << err;
  p.vehicle_ids = {2, 3, 4, 5, 6, 7, 8, 9, 10};
  p.cycle_s = 120.0;
  EXPECT_FALSE(fleetPlan(p, &c, &err));
  EXPECT_NE(std::string::npos, err.find("9 vehicles")) << err;
  p.vehicle_ids = {2, 3, 2};
  EXPECT_FALSE(fleetPlan(p, &c, &err));
  EXPECT_NE(std::string::npos, err.find("repeats")) << err;
  p.vehicle_ids = {2, 1};
  EXPECT_FALSE(fleetPlan(p, &c, &err));
  EXPECT_NE(std::string::npos, err.find("ship")) << err;
  p.vehicle_ids = {2, 200};
  EXPECT_FALSE(fleetPlan(p, &c, &err));
  p.vehicle_ids = {2};
  p.status_rate = 9;
  EXPECT_FALSE(fleetPlan(p, &c, &err));
  EXPECT_NE(std::string::npos, err.find("rate")) << err;
}
