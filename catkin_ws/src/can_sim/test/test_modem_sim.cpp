#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "can_sim/core/modem_sim.h"
#include "marine_io/nmea.h"
#include "micromodem_driver/protocol/modem_engine.h"

using namespace micromodem_driver::protocol;
namespace ms = can_sim::modem;

namespace {
constexpr double kT0 = 1797076800.0;  // 2026-12-12 12:00:00 UTC

// A ship engine (modem 1) and a vehicle engine (modem 2, ranging from 1) on a SimCore's two
// modems, run over one paper Table 2 cycle in simulated time.
struct EngineChain {
  std::vector<std::pair<std::size_t, std::string>> to_modems;  ///< (modem, line) to hand over
  std::vector<OwttResult> ranges;                              ///< the vehicle's
  std::unique_ptr<ModemEngine> ship, vehicle;

  EngineChain(EngineParams sp, EngineParams vp) {
    sp.role = Role::kShip;
    sp.modem_id = 1;
    vp.role = Role::kVehicle;
    vp.modem_id = 2;
    vp.accepted_src = {1};
    ship.reset(new ModemEngine(
        sp, {[this](const std::string& l) { to_modems.emplace_back(0, l); }, nullptr, nullptr}));
    vehicle.reset(
        new ModemEngine(vp, {[this](const std::string& l) { to_modems.emplace_back(1, l); },
                             [this](const OwttResult& r) { ranges.push_back(r); }, nullptr}));
  }

  /// @param vehicle_slots whether the vehicle's engine is told the TDMA slots too.
  void runCycle(ms::SimCore* sim, const ms::NodeState& ship_state, bool vehicle_slots) {
    const TdmaConfig cfg = paperTable2(1, 2);
    TdmaScheduler sched{TdmaSchedule(cfg)};
    for (double t = kT0 - 0.5; t < kT0 + 30.0; t += 0.01) {
      ship->setShipFix({true, t, ship_state.lat_deg, ship_state.lon_deg});
      if (auto ev = sched.poll(t)) {
        ship->onSlot(cfg.slots[ev->index], *ev, t);
        if (vehicle_slots) vehicle->onSlot(cfg.slots[ev->index], *ev, t);
      }
      for (const auto& e : sim->poll(t)) (e.modem == 0 ? *ship : *vehicle).onLine(e.line, e.due_s);
      for (const auto& m : to_modems) sim->onHostLine(m.first, m.second, t);
      to_modems.clear();
    }
  }
};

// A simulated modem with its id and the defaults otherwise.
ms::SimModemConfig modem(int id) {
  ms::SimModemConfig c;
  c.id = id;
  return c;
}

}  // namespace

TEST(SimChannel, GeometryAndRangeRateSign) {
  ms::NodeState a{true, 39.0, -76.0, 0.0, 0, 0, 0};
  ms::NodeState b{true, 39.0 + 1000.0 / 111194.9, -76.0, 0.0, 0, 0, 0};
  // 1000 m north (1 deg of latitude = 111194.9 m on the 6371008.8 m sphere).
  EXPECT_NEAR(1000.0, ms::slantRange(a, b), 0.01);
  b.vel_north_mps = 1.5;  // b moving away
  EXPECT_NEAR(1.5, ms::rangeRate(a, b), 1e-9);
  b.vel_north_mps = -0.7;
  EXPECT_NEAR(-0.7, ms::rangeRate(a, b), 1e-9);
  b.depth_m = 100.0;
  b.vel_north_mps = 0.0;
  EXPECT_NEAR(std::hypot(1000.0, 100.0), ms::slantRange(a, b), 0.01);
}

// Ship engine -> virtual modems + channel -> vehicle engine, in simulated time over one paper
// Table 2 cycle. Deterministic: no ptys, no wall clock.
TEST(SimChain, Table2CycleGivesThreeRangesMatchingGeometry) {
  ms::SimModemConfig sc = modem(1);
  ms::SimModemConfig vc = modem(2);
  ms::ChannelParams ch;
  ch.range_noise_sd_m = 1.0;
  ch.seed = 42;
  ms::SimCore sim({sc, vc}, ch);
  const ms::NodeState ship{true, 39.0, -76.0, 1.0, 0.0, 0.0, 0.0};
  // Vehicle about 1.2 km away, closing on the ship at 1.5 m/s along the line of sight.
  ms::NodeState veh{true, 39.008, -76.006, 20.0, 0.0, 0.0, 0.0};
  {
    double n = 0.008 * M_PI / 180 * 6371008.8,
           e = -0.006 * M_PI / 180 * 6371008.8 * std::cos(39.0 * M_PI / 180);
    const double r = std::hypot(n, e);
    veh.vel_north_mps = -1.5 * n / r;
    veh.vel_east_mps = -1.5 * e / r;
  }
  sim.setState(0, ship);
  sim.setState(1, veh);
  const double truth = ms::slantRange(ship, veh);

  EngineParams sp;
  sp.transducer_depth_m = 1.0;
  EngineChain chain(sp, EngineParams());
  chain.runCycle(&sim, ship, true);
  const std::vector<OwttResult>& ranges = chain.ranges;
  const ModemEngine &shipe = *chain.ship, &vehe = *chain.vehicle;
  ASSERT_EQ(3u, ranges.size());
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    const OwttResult& r = ranges[i];
    // CAN slots at 5, 10, 15 s; SNV launches on the next PPS edge.
    EXPECT_DOUBLE_EQ(kT0 + 6.0 + 5.0 * i, r.tol_s);
    EXPECT_NEAR(truth, r.range_m, 5.0);  // 5 sigma of the 1 m TOA noise
    EXPECT_NEAR(39.0, r.ship_lat_deg, 1e-7);
    EXPECT_NEAR(1.0, r.ship_depth_m, 1e-9);
    EXPECT_TRUE(r.range_rate_valid);
    EXPECT_NEAR(-1.5, r.range_rate_mps, 0.051);  // closing; 0.1 m/s modem resolution
  }
  EXPECT_EQ(0u, shipe.stats().tol_mismatch);
  EXPECT_EQ(3u, shipe.stats().can_tx);
  EXPECT_EQ(0u, vehe.stats().parse_errors);
  EXPECT_EQ(0u, shipe.stats().parse_errors);
}

TEST(SimChain, PpsOnlyClockWithWrongSecondsBeyondOneSecond) {
  ms::SimModemConfig sc = modem(1);
  ms::SimModemConfig vc = modem(2);
  vc.clock_mode = 2;          // PPS-synced, UTC bad ...
  vc.clock_offset_s = -17.0;  // ... and 17 s wrong
  vc.cst_version = 0;
  ms::ChannelParams ch;
  ch.range_noise_sd_m = 0.0;
  ms::SimCore sim({sc, vc}, ch);
  const ms::NodeState ship{true, 39.0, -76.0, 1.0, 0, 0, 0};
  const ms::NodeState veh{true, 39.02, -76.0, 1.0, 0, 0, 0};  // ~2.2 km: travel time > 1 s
  sim.setState(0, ship);
  sim.setState(1, veh);
  EngineParams vp;
  vp.owtt.host_rx_latency_s = 0.15;  // matches the simulated processing delay
  EngineChain chain(EngineParams(), vp);
  chain.runCycle(&sim, ship, false);
  const std::vector<OwttResult>& ranges = chain.ranges;
  const ModemEngine& vehe = *chain.vehicle;
  // The ship learns its own clock mode from the $CAXST of its first launch: until then its
  // packet cannot claim PPS sync, and the vehicle refuses a range from a sender it has never
  // seen synced (micromodem_driver README, "Clock faults"). Nothing uplinks here to tell it
  // sooner, so the first of the three launches is refused, and counted.
  EXPECT_EQ(1u, vehe.stats().rejected_clock_never_synced);
  ASSERT_EQ(2u, ranges.size());
  EXPECT_GT(ranges[0].travel_time_s, 1.0);
  EXPECT_NEAR(ms::slantRange(ship, veh), ranges[0].range_m, 0.01);
}

TEST(SimChannel, PacketLossAndMaxRange) {
  ms::SimModemConfig a = modem(1);
  a.snv = false;
  ms::SimModemConfig b = modem(2);
  ms::ChannelParams ch;
  ch.loss_probability = 0.5;
  ch.seed = 3;
  ms::SimCore sim({a, b}, ch);
  sim.setState(0, {true, 39.0, -76.0, 1.0, 0, 0, 0});
  sim.setState(1, {true, 39.005, -76.0, 1.0, 0, 0, 0});
  int received = 0;
  const std::string hex(128, 'A');
  for (int k = 0; k < 200; ++k) {
    const double t = kT0 + 10.0 * k;
    sim.onHostLine(0, "$CCCYC,0,1,0,1,0,1*58", t);
    sim.onHostLine(0, marine_io::frame("CCTXD,1,0,0," + hex), t + 0.1);
    for (const auto& e : sim.poll(t + 5.0)) {
      if (e.modem == 1 && e.line.rfind("$CARXD", 0) == 0) ++received;
    }
  }
  EXPECT_EQ(200u, sim.stats().packets_sent);
  EXPECT_EQ(static_cast<uint64_t>(received), sim.stats().packets_delivered);
  EXPECT_EQ(200u, sim.stats().packets_delivered + sim.stats().packets_lost);
  EXPECT_NEAR(100, received, 30);  // binomial(200, 0.5): 30 is > 4 sigma
  // Out of range: nothing heard.
  ms::ChannelParams far;
  far.max_range_m = 100.0;
  ms::SimCore sim2({a, b}, far);
  sim2.setState(0, {true, 39.0, -76.0, 1.0, 0, 0, 0});
  sim2.setState(1, {true, 39.005, -76.0, 1.0, 0, 0, 0});
  sim2.onHostLine(0, "$CCCYC,0,1,0,1,0,1*58", kT0);
  sim2.onHostLine(0, "$CCMPC,1,2*5D", kT0);
  for (const auto& e : sim2.poll(kT0 + 10.0)) EXPECT_NE(1u, e.modem) << e.line;
}

// The fleet plan's cycle through the channel: one ship and three vehicle engines. Every CAN
// broadcast reaches every vehicle at its own range; every vehicle's status payload reaches the
// ship's engine as a frame from that vehicle.
TEST(SimFleet, BroadcastReachesEveryVehicleAndEachUplinkTheShip) {
  FleetPlanParams fp;
  fp.vehicle_ids = {2, 3, 4};
  TdmaConfig plan;
  std::string err;
  ASSERT_TRUE(fleetPlan(fp, &plan, &err)) << err;
  ms::ChannelParams ch;
  ch.range_noise_sd_m = 1.0;
  ch.seed = 9;
  ms::SimCore sim({modem(1), modem(2), modem(3), modem(4)}, ch);
  const ms::NodeState ship{true, 39.0, -76.0, 1.0, 0, 0, 0};
  const std::vector<ms::NodeState> veh = {{true, 39.004, -76.0, 5.0, 0, 0, 0},
                                          {true, 39.0, -76.01, 5.0, 0, 0, 0},
                                          {true, 38.99, -75.99, 5.0, 0, 0, 0}};
  sim.setState(0, ship);
  for (std::size_t k = 0; k < veh.size(); ++k) sim.setState(k + 1, veh[k]);

  std::vector<std::pair<std::size_t, std::string>> to_modems;
  std::vector<UplinkFrame> frames;
  std::vector<std::vector<OwttResult>> ranges(3);
  std::vector<std::unique_ptr<ModemEngine>> engines;
  EngineParams sp;
  sp.role = Role::kShip;
  sp.modem_id = 1;
  sp.uplink_accepted_src = {2, 3, 4};
  engines.emplace_back(
      new ModemEngine(sp, {[&](const std::string& l) { to_modems.emplace_back(0, l); }, nullptr,
                           nullptr, [&](const UplinkFrame& f) { frames.push_back(f); }}));
  for (std::size_t k = 0; k < 3; ++k) {
    EngineParams vp;
    vp.modem_id = static_cast<int>(k) + 2;
    vp.accepted_src = {1};
    engines.emplace_back(
        new ModemEngine(vp, {[&, k](const std::string& l) { to_modems.emplace_back(k + 1, l); },
                             [&, k](const OwttResult& r) { ranges[k].push_back(r); }, nullptr}));
    // Each vehicle's payload names it, so the ship's frames can be told apart.
    engines.back()->setUplinkPayload(
        {std::vector<uint8_t>(32, static_cast<uint8_t>(0x10 + k)), kT0});
  }
  // Two cycles, scored on the second: the ship's modem learns its clock mode from its first
  // launch's $CAXST, so its very first packet cannot claim PPS sync yet.
  TdmaScheduler sched{TdmaSchedule(plan)};
  for (double t = kT0 - 30.5; t < kT0 + 30.0; t += 0.01) {
    engines[0]->setShipFix({true, t, ship.lat_deg, ship.lon_deg});
    if (auto ev = sched.poll(t)) {
      for (auto& e : engines) e->onSlot(plan.slots[ev->index], *ev, t);
    }
    for (const auto& e : sim.poll(t)) engines[e.modem]->onLine(e.line, e.due_s);
    for (const auto& m : to_modems) sim.onHostLine(m.first, m.second, t);
    to_modems.clear();
  }
  for (std::size_t k = 0; k < 3; ++k) {
    std::size_t second_cycle = 0;
    for (const OwttResult& r : ranges[k]) {
      EXPECT_NEAR(ms::slantRange(ship, veh[k]), r.range_m, 5.0);  // 5 sigma of the TOA noise
      second_cycle += r.tol_s >= kT0;
    }
    EXPECT_EQ(3u, second_cycle) << "vehicle " << k;
    EXPECT_EQ(2u, engines[k + 1]->stats().uplink_tx);      // once per cycle
    EXPECT_EQ(0u, engines[k + 1]->stats().can_wrong_src);  // others' uplinks are not CAN
  }
  ASSERT_EQ(6u, frames.size());
  for (std::size_t i = 3; i < 6; ++i) {
    const std::size_t k = i - 3;
    EXPECT_EQ(static_cast<int>(k) + 2, frames[i].src);
    EXPECT_EQ(0, frames[i].rate);
    EXPECT_EQ(std::vector<uint8_t>(32, static_cast<uint8_t>(0x10 + k)), frames[i].data);
    // Heard inside the sender's own slot (15 + 5k to 20 + 5k s).
    EXPECT_GE(frames[i].host_s, kT0 + 15.0 + 5.0 * k);
    EXPECT_LT(frames[i].host_s, kT0 + 20.0 + 5.0 * k);
  }
  EXPECT_EQ(0u, engines[0]->stats().uplink_foreign);
}

// The loss and noise of one link are its own: adding vehicles leaves the ship -> modem 2 link's
// outcomes exactly as they were, and two links with the same geometry do not share outcomes.
TEST(SimFleet, EachLinkHasItsOwnRandomStream) {
  auto heard = [](std::size_t n_modems) {
    ms::SimModemConfig a = modem(1);
    a.snv = false;
    std::vector<ms::SimModemConfig> cfgs = {a};
    for (std::size_t k = 2; k <= n_modems; ++k) cfgs.push_back(modem(static_cast<int>(k)));
    ms::ChannelParams ch;
    ch.loss_probability = 0.5;
    ch.range_noise_sd_m = 1.0;
    ch.seed = 5;
    ms::SimCore sim(cfgs, ch);
    sim.setState(0, {true, 39.0, -76.0, 1.0, 0, 0, 0});
    for (std::size_t k = 1; k < n_modems; ++k) sim.setState(k, {true, 39.005, -76.0, 1.0, 0, 0, 0});
    // Per receiver: the $CACST time of each packet heard, or 0 when lost.
    std::vector<std::vector<double>> out(n_modems);
    const std::string hex(64, 'B');
    for (int p = 0; p < 100; ++p) {
      const double t = kT0 + 10.0 * p;
      sim.onHostLine(0, "$CCCYC,0,1,0,1,0,1*58", t);
      sim.onHostLine(0, marine_io::frame("CCTXD,1,0,0," + hex), t + 0.1);
      for (auto& o : out) o.push_back(0.0);
      for (const auto& e : sim.poll(t + 5.0)) {
        if (e.line.rfind("$CARXD", 0) == 0) out[e.modem].back() = e.due_s;
      }
    }
    return out;
  };
  const auto two = heard(2), four = heard(4);
  EXPECT_EQ(two[1], four[1]);   // the ship -> 2 link, with or without modems 3 and 4
  EXPECT_NE(four[2], four[3]);  // same range, own losses and noise
  int both = 0;
  for (std::size_t p = 0; p < 100; ++p) both += four[2][p] > 0.0 && four[3][p] > 0.0;
  EXPECT_NEAR(25, both, 20);  // independent halves: binomial(100, 0.25), > 4 sigma
}
