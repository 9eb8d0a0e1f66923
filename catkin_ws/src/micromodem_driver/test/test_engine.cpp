#include <gtest/gtest.h>

#include <cmath>

#include "micromodem_driver/protocol/modem_engine.h"
#include "micromodem_driver/protocol/time_util.h"
#include "test_util.h"

using namespace micromodem_driver::protocol;
using mmtest::withCs;

namespace {

constexpr double kNoon = 1797076800.0;  // 2026-12-12 12:00:00 UTC

struct Harness {
  std::vector<std::string> ship_out, veh_out, status;
  std::vector<OwttResult> ranges;
  ModemEngine ship, veh;

  static EngineParams shipParams() {
    EngineParams p;
    p.role = Role::kShip;
    p.modem_id = 1;
    p.transducer_depth_m = 1.5;
    return p;
  }
  static EngineParams vehParams() {
    EngineParams p;
    p.role = Role::kVehicle;
    p.modem_id = 2;
    p.accepted_src = {1};
    p.sound_speed_mps = 1500.0;
    p.range_sigma_m = 1.0;
    return p;
  }
  explicit Harness(const EngineParams& vp = vehParams())
      : ship(shipParams(),
             {[this](const std::string& l) { ship_out.push_back(l); }, nullptr,
              [this](const std::string&, const std::string& m) { status.push_back(m); }}),
        veh(vp, {[this](const std::string& l) { veh_out.push_back(l); },
                 [this](const OwttResult& r) { ranges.push_back(r); },
                 [this](const std::string&, const std::string& m) { status.push_back(m); }}) {}

  // Ship slot at kNoon + 5 s; returns the CAN packet hex the ship hands its modem. Unless
  // @p first_packet, the ship modem has reported a PPS-synced clock (a previous cycle's
  // $CAXST), so the packet is flagged PPS-synced.
  std::string shipSendsPacket(double lat, double lon, bool first_packet = false) {
    if (!first_packet) {
      ship.onLine(withCs("$CAXST,6,20261212,115936.000000,3,0,200,4000,25000,1,1,0,0,1,1,3,64"),
                  kNoon - 23.8);
    }
    ship.setShipFix({true, kNoon + 4.9, lat, lon});
    const TdmaConfig c = paperTable2(1, 2);
    SlotEvent ev{1, kNoon + 5.0, kNoon + 10.0, kNoon};
    ship.onSlot(c.slots[1], ev, kNoon + 5.003);
    EXPECT_EQ("$CCCYC,0,1,0,1,0,1*58", ship_out.back());
    ship.onLine(withCs("$CACYC,0,1,0,1,0,1"), kNoon + 5.05);
    ship.onLine(withCs("$CADRQ,120005,1,0,0,64,1"), kNoon + 5.1);
    Sentence s;
    std::string err;
    EXPECT_TRUE(parseLine(ship_out.back(), &s, &err)) << err;
    return toHex(std::get<Txd>(s).data);
  }

  // A packet from ship id 1 launched at @p tol (whole second) heard after @p tt: $CARXD read at
  // tol + tt + 0.1, its $CACST (receiver clock @p mode, TOA printed @p toa_offset s off) at
  // tol + tt + 0.12.
  void hear(double tol, double tt, int mode, uint8_t flags, double toa_offset = 0.0) {
    const CanPacket pkt = makeCanPacket(1, 7, tol, 39.0, -76.0, 1.0, flags, 3);
    veh.onLine(withCs("$CARXD,1,0,0,1," + toHex(encodeCanPacket(pkt))), tol + tt + 0.1);
    veh.onLine(cst(tol + tt + toa_offset, mode, 1, "0.0"), tol + tt + 0.12);
  }

  static std::string cst(double toa, int clock_mode, int src, const std::string& dop) {
    return withCs("$CACST,6,0," + formatCompactDateTime(toa) + "," + std::to_string(clock_mode) +
                  ",1500,25,600,150,250,-2,-1,10,4,1," + std::to_string(src) +
                  ",0,0,3,1,0,190,15.5,14.2,0.0,-20.1,0," + dop + ",40,25000,5000");
  }
};

}  // namespace

TEST(Engine, StartupLinesConfigureTheModem) {
  EngineParams p;
  p.nvram = {{"SRC", "2"}, {"SNV", "1"}};
  ModemEngine e(p, {});
  const auto l = e.startupLines();
  ASSERT_EQ(3u, l.size());
  EXPECT_EQ("$CCCFG,SNV,1*38", l[1]);
  EXPECT_EQ("$CCCLK,2026,12,12,12,0,1*40", e.clockSetLine(kNoon + 1.0));
  p.mm2 = true;
  ModemEngine e2(p, {});
  EXPECT_EQ("$CCTMS,2026-12-12T12:00:01Z,0*70", e2.clockSetLine(kNoon + 1.0));
}

TEST(Engine, ShipToVehicleRange) {
  Harness h;
  const std::string hex = h.shipSendsPacket(39.25, -76.5);
  CanPacket pkt;
  std::vector<uint8_t> bytes;
  ASSERT_TRUE(fromHex(hex, &bytes));
  ASSERT_EQ(CanError::kNone, decodeCanPacket(bytes, &pkt));
  // SNV launches on the PPS edge after the cycle init: 12:00:06.
  EXPECT_DOUBLE_EQ(kNoon + 6.0, pkt.tolSec());
  EXPECT_NEAR(1.5, pkt.depthM(), 1e-9);
  EXPECT_TRUE(pkt.flags & kFlagPositionValid);
  // The modem reports the launch; matches the prediction, so no mismatch is counted.
  h.ship.onLine(withCs("$CAXST,6,20261212,120006.000000,3,0,200,4000,25000,1,1,0,0,1,1,3,64"),
                kNoon + 6.2);
  EXPECT_EQ(0u, h.ship.stats().tol_mismatch);
  EXPECT_EQ(1u, h.ship.stats().can_tx);

  // 1000 m at 1500 m/s.
  const double tt = 1000.0 / 1500.0;
  h.veh.onLine(withCs("$CACYC,0,1,0,1,0,1"), kNoon + 6.0 + tt + 0.05);
  h.veh.onLine(withCs("$CARXD,1,0,0,1," + hex), kNoon + 6.0 + tt + 0.1);
  h.veh.onLine(Harness::cst(kNoon + 6.0 + tt, 3, 1, "0.5"), kNoon + 6.0 + tt + 0.12);
  ASSERT_EQ(1u, h.ranges.size());
  const OwttResult& r = h.ranges[0];
  EXPECT_NEAR(tt, r.travel_time_s, 1e-6);
  EXPECT_NEAR(1000.0, r.range_m, 1e-3);
  EXPECT_DOUBLE_EQ(kNoon + 6.0, r.tol_s);
  EXPECT_NEAR(kNoon + 6.0 + tt, r.toa_s, 1e-6);
  EXPECT_EQ(1, r.src);
  EXPECT_TRUE(r.range_rate_valid);
  EXPECT_DOUBLE_EQ(-0.5, r.range_rate_mps);  // positive Doppler = closing
  EXPECT_NEAR(39.25, r.ship_lat_deg, 1e-7);
  EXPECT_NEAR(-76.5, r.ship_lon_deg, 1e-7);
  EXPECT_TRUE(r.ship_position_valid);
  EXPECT_DOUBLE_EQ(1.0, r.range_variance);
  EXPECT_EQ(3, r.clock_mode);
  EXPECT_EQ(1u, h.veh.stats().ranges);
}

TEST(Engine, ShipCountsTolMismatch) {
  Harness h;
  h.shipSendsPacket(39.25, -76.5);
  h.ship.onLine(withCs("$CAXST,6,20261212,120007.000000,3,0,200,4000,25000,1,1,0,0,1,1,3,64"),
                kNoon + 7.2);
  EXPECT_EQ(1u, h.ship.stats().tol_mismatch);
  EXPECT_DOUBLE_EQ(1.0, h.ship.stats().last_xst_tol_error_s);
}

TEST(Engine, VehicleRejectsAndCounts) {
  Harness h;
  const std::string hex = h.shipSendsPacket(39.25, -76.5);
  const double t = kNoon + 6.5;
  // Receiver clock not PPS-synced (mode 1) and never seen synced: rejected and counted.
  h.veh.onLine(withCs("$CARXD,1,0,0,1," + hex), t + 0.1);
  h.veh.onLine(Harness::cst(t, 1, 1, "0.0"), t + 0.12);
  EXPECT_EQ(0u, h.ranges.size());
  EXPECT_EQ(1u, h.veh.stats().rejected_clock_never_synced);
  EXPECT_EQ(0u, h.veh.stats().rejected_clock);
  // Wrong source id.
  h.veh.onLine(withCs("$CARXD,7,0,0,1," + hex), t + 0.1);
  EXPECT_EQ(1u, h.veh.stats().can_wrong_src);
  // Corrupt payload: CRC error.
  std::string bad = hex;
  bad[20] = bad[20] == '0' ? '1' : '0';
  h.veh.onLine(withCs("$CARXD,1,0,0,1," + bad), t + 0.1);
  EXPECT_EQ(1u, h.veh.stats().can_crc_errors);
  // Bad NMEA checksum and a malformed sentence.
  h.veh.onLine("$CARXD,1,0,0,1," + hex + "*00", t);
  h.veh.onLine(withCs("$CARXD,1,0,0"), t);
  EXPECT_EQ(1u, h.veh.stats().checksum_errors);
  EXPECT_EQ(1u, h.veh.stats().parse_errors);
  // Empty Doppler: range published, range-rate invalid.
  h.veh.onLine(withCs("$CARXD,1,0,0,1," + hex), t + 0.1);
  h.veh.onLine(Harness::cst(t, 3, 1, ""), t + 0.12);
  ASSERT_EQ(1u, h.ranges.size());
  EXPECT_FALSE(h.ranges[0].range_rate_valid);
  EXPECT_DOUBLE_EQ(0.0, h.ranges[0].range_rate_mps);
  // CST for another source does not pair.
  h.veh.onLine(withCs("$CARXD,1,0,0,1," + hex), t + 0.1);
  h.veh.onLine(Harness::cst(t, 3, 5, "0.0"), t + 0.12);
  EXPECT_EQ(1u, h.ranges.size());
}

TEST(Engine, V0CstAcrossMidnightWithPpsOnlyClock) {
  // TOL 23:59:59.000, TOA 00:00:00.4 next day, v0 CST (time of day only), clock mode 2.
  Harness h;
  const double midnight = 1797120000.0;
  const CanPacket pkt =
      makeCanPacket(1, 9, midnight - 1.0, 39.0, -76.0, 1.0, kFlagPositionValid | kFlagPpsSynced, 3);
  const std::string hex = toHex(encodeCanPacket(pkt));
  h.veh.onLine(withCs("$CARXD,1,0,0,1," + hex), midnight + 0.45);
  h.veh.onLine(withCs("$CACST,0,000000.4000,2,1234,30,500,140,250,0,0,100,0,0,1,1,0,1,1,0,180,"
                      "10.5,12.3,0.0,-15.2,200,-1.2,45,10000,2000"),
               midnight + 0.5);
  ASSERT_EQ(1u, h.ranges.size());
  EXPECT_NEAR(1.4, h.ranges[0].travel_time_s, 1e-6);
  EXPECT_NEAR(2100.0, h.ranges[0].range_m, 1e-3);
  EXPECT_DOUBLE_EQ(1.2, h.ranges[0].range_rate_mps);
}

TEST(Engine, SoundSpeedGuard) {
  Harness h;
  EXPECT_TRUE(h.veh.setSoundSpeed(1490.6));
  EXPECT_FALSE(h.veh.setSoundSpeed(std::nan("")));
  EXPECT_FALSE(h.veh.setSoundSpeed(340.0));
  EXPECT_DOUBLE_EQ(1490.6, h.veh.soundSpeed());
}

// Clock faults. Expected variances are the model computed here, not the engine's output:
// base SD^2 + (c * drift * age)^2 per unsynced clock, age = host time of the line reporting the
// unsynced clock minus that of its last synced one.
namespace {
constexpr uint8_t kSenderSynced = kFlagPositionValid | kFlagPpsSynced | kFlagUtcGood;
constexpr uint8_t kSenderUnsynced = kFlagPositionValid | kFlagUtcGood;
constexpr double kTt = 0.5;  // s, 750 m at 1500 m/s

double clockTerm(double age_s, double drift = 1e-6, double c = 1500.0) {
  return (c * drift * age_s) * (c * drift * age_s);
}
}  // namespace

TEST(EngineClock, SyncedRangeKeepsTheBaseVariance) {
  Harness h;
  h.hear(kNoon + 10.0, kTt, 3, kSenderSynced);
  ASSERT_EQ(1u, h.ranges.size());
  EXPECT_DOUBLE_EQ(1.0, h.ranges[0].range_variance);
  EXPECT_FALSE(h.ranges[0].clock_degraded);
  EXPECT_EQ(0.0, h.ranges[0].clock_variance);
  EXPECT_EQ(0u, h.veh.stats().ranges_clock_degraded);
}

TEST(EngineClock, DegradedReceiverInflatedByDriftSinceLastSync) {
  Harness h;
  const double tol = kNoon + 60.0;
  const double cst_host = tol + kTt + 0.12;
  // The receiver last reported PPS sync ($CATOA, mode 3) exactly 60 s before the $CACST.
  h.veh.onLine(withCs("$CATOA,120000.6200,3"), cst_host - 60.0);
  EXPECT_DOUBLE_EQ(cst_host - 60.0, h.veh.stats().clock_last_sync_s);
  h.hear(tol, kTt, 1, kSenderSynced);  // mode 1: no PPS, UTC good
  ASSERT_EQ(1u, h.ranges.size());
  EXPECT_NEAR(kTt, h.ranges[0].travel_time_s, 1e-6);
  EXPECT_TRUE(h.ranges[0].clock_degraded);
  EXPECT_NEAR(1.0 + clockTerm(60.0), h.ranges[0].range_variance, 1e-9);
  EXPECT_NEAR(0.0081, h.ranges[0].range_variance - 1.0, 1e-9);  // (1500 m/s x 60 us)^2
  EXPECT_NEAR(clockTerm(60.0), h.ranges[0].clock_variance, 1e-9);
  EXPECT_EQ(1u, h.veh.stats().ranges_clock_degraded);
  EXPECT_EQ(1u, h.veh.stats().ranges);
  // Mode 0 (no PPS, UTC bad), the modem's whole seconds 17 s off: the whole second comes from
  // the host clock and the range is still inflated, 90 s after the sync.
  const double tol2 = kNoon + 90.0;
  h.hear(tol2, kTt, 0, kSenderSynced, 17.0);
  ASSERT_EQ(2u, h.ranges.size());
  EXPECT_NEAR(kTt, h.ranges[1].travel_time_s, 1e-6);
  EXPECT_NEAR(1.0 + clockTerm(90.0), h.ranges[1].range_variance, 1e-9);
  EXPECT_EQ(2u, h.veh.stats().ranges_clock_degraded);
}

TEST(EngineClock, DriftAndSoundSpeedAreTheConfiguredOnes) {
  EngineParams p = Harness::vehParams();
  p.owtt.clock_drift = 5e-6;
  Harness h(p);
  ASSERT_TRUE(h.veh.setSoundSpeed(1480.0));
  const double tol = kNoon + 60.0;
  h.veh.onLine(withCs("$CATOA,120000.6200,3"), tol + kTt + 0.12 - 45.0);
  h.hear(tol, kTt, 1, kSenderSynced);
  ASSERT_EQ(1u, h.ranges.size());
  EXPECT_NEAR(1.0 + clockTerm(45.0, 5e-6, 1480.0), h.ranges[0].range_variance, 1e-9);
}

TEST(EngineClock, NeverSyncedAndStaleAreRefusedAndCounted) {
  Harness h;
  h.hear(kNoon + 10.0, kTt, 1, kSenderSynced);
  EXPECT_EQ(0u, h.ranges.size());
  EXPECT_EQ(1u, h.veh.stats().rejected_clock_never_synced);
  ASSERT_FALSE(h.status.empty());
  EXPECT_EQ("ping rejected: receiver clock never PPS-synced", h.status.back());
  // Synced at kNoon + 20; the next $CACST is 600.62 s later, past max_unsynced_age_s 600.
  h.veh.onLine(withCs("$CATOA,120020.0000,3"), kNoon + 20.0);
  h.hear(kNoon + 620.0, kTt, 1, kSenderSynced);
  EXPECT_EQ(0u, h.ranges.size());
  EXPECT_EQ(1u, h.veh.stats().rejected_clock_stale);
  EXPECT_EQ("ping rejected: receiver clock unsynced for too long", h.status.back());
  // Only the clock counters moved.
  EXPECT_EQ(0u, h.veh.stats().rejected_clock);
  EXPECT_EQ(0u, h.veh.stats().rejected_other);
  // Within the limit it is kept: sync at kNoon + 21, $CACST 599.62 s later.
  h.veh.onLine(withCs("$CATOA,120021.0000,3"), kNoon + 21.0);
  h.hear(kNoon + 620.0, kTt, 1, kSenderSynced);
  ASSERT_EQ(1u, h.ranges.size());
  EXPECT_NEAR(1.0 + clockTerm(599.62), h.ranges[0].range_variance, 1e-8);
}

TEST(EngineClock, ResyncResetsTheAge) {
  Harness h;
  h.hear(kNoon + 700.0, kTt, 3, kSenderSynced);  // synced: the receiver's last sync
  h.hear(kNoon + 730.0, kTt, 1, kSenderSynced);  // 30 s later, lost
  h.hear(kNoon + 760.0, kTt, 3, kSenderSynced);  // synced again
  h.hear(kNoon + 770.0, kTt, 1, kSenderSynced);  // 10 s after the resync, not 70 s
  ASSERT_EQ(4u, h.ranges.size());
  EXPECT_DOUBLE_EQ(1.0, h.ranges[0].range_variance);
  EXPECT_NEAR(1.0 + clockTerm(30.0), h.ranges[1].range_variance, 1e-9);
  EXPECT_DOUBLE_EQ(1.0, h.ranges[2].range_variance);
  EXPECT_NEAR(1.0 + clockTerm(10.0), h.ranges[3].range_variance, 1e-9);
  EXPECT_EQ(2u, h.veh.stats().ranges_clock_degraded);
}

TEST(EngineClock, SenderDegradedAddsItsOwnTerm) {
  Harness h;
  // Sender flagged synced in the packet read at kNoon + 10.6 (tol + tt + 0.1).
  h.hear(kNoon + 10.0, kTt, 3, kSenderSynced);
  EXPECT_DOUBLE_EQ(kNoon + 10.6, h.veh.stats().sender_clock_last_sync_s.at(1));
  // 60 s later the sender says not synced; the receiver is synced.
  h.hear(kNoon + 70.0, kTt, 3, kSenderUnsynced);
  ASSERT_EQ(2u, h.ranges.size());
  EXPECT_TRUE(h.ranges[1].clock_degraded);
  EXPECT_NEAR(1.0 + clockTerm(60.0), h.ranges[1].range_variance, 1e-9);
  // Both unsynced: receiver 30 s since its $CACST at kNoon + 70.62, sender 90 s: the sum.
  h.hear(kNoon + 100.0, kTt, 1, kSenderUnsynced);
  ASSERT_EQ(3u, h.ranges.size());
  EXPECT_NEAR(1.0 + clockTerm(30.0) + clockTerm(90.0), h.ranges[2].range_variance, 1e-9);
  EXPECT_EQ(2u, h.veh.stats().ranges_clock_degraded);
  // The sender unsynced 690 s: stale.
  h.hear(kNoon + 700.0, kTt, 3, kSenderUnsynced);
  EXPECT_EQ(3u, h.ranges.size());
  EXPECT_EQ(1u, h.veh.stats().rejected_clock_stale);
  EXPECT_EQ("ping rejected: sender clock unsynced for too long", h.status.back());
}

TEST(EngineClock, SenderNeverSynced) {
  Harness h;
  h.hear(kNoon + 10.0, kTt, 3, kSenderUnsynced);
  EXPECT_EQ(0u, h.ranges.size());
  EXPECT_EQ(1u, h.veh.stats().rejected_clock_never_synced);
  EXPECT_EQ("ping rejected: sender clock never PPS-synced", h.status.back());
}

TEST(EngineClock, StrictModesKeepRejecting) {
  EngineParams p = Harness::vehParams();
  p.owtt.require_pps = true;
  p.require_sender_sync = true;
  Harness h(p);
  h.hear(kNoon + 10.0, kTt, 3, kSenderSynced);
  ASSERT_EQ(1u, h.ranges.size());
  h.hear(kNoon + 20.0, kTt, 1, kSenderSynced);    // receiver unsynced 10 s: strict reject
  h.hear(kNoon + 30.0, kTt, 3, kSenderUnsynced);  // sender unsynced: dropped at the packet
  EXPECT_EQ(1u, h.ranges.size());
  EXPECT_EQ(2u, h.veh.stats().rejected_clock);
  EXPECT_EQ(0u, h.veh.stats().rejected_clock_stale);
  EXPECT_EQ(0u, h.veh.stats().rejected_clock_never_synced);
  EXPECT_EQ(0u, h.veh.stats().ranges_clock_degraded);
}

TEST(EngineClock, UnsyncedBaseWhenTheEstimatorDefaultIsUsed) {
  EngineParams p = Harness::vehParams();
  p.range_sigma_m = 0.0;  // synced ranges: variance 0 = the estimator's own
  p.unsynced_range_sigma_m = 1.5;
  Harness h(p);
  h.hear(kNoon + 10.0, kTt, 3, kSenderSynced);
  h.hear(kNoon + 70.0, kTt, 1, kSenderSynced);
  ASSERT_EQ(2u, h.ranges.size());
  EXPECT_EQ(0.0, h.ranges[0].range_variance);
  // 0 + drift would claim more confidence than the estimator's default: the base is 1.5 m.
  EXPECT_NEAR(1.5 * 1.5 + clockTerm(60.0), h.ranges[1].range_variance, 1e-9);
}

TEST(EngineClock, RebootAndUnsyncedClockSetForgetTheSync) {
  Harness h;
  h.veh.onLine(withCs("$CATOA,120000.0000,3"), kNoon);
  h.veh.onLine(withCs("$CAREV,120001,INIT,0.93.0.30"), kNoon + 1.0);
  EXPECT_EQ(0.0, h.veh.stats().clock_last_sync_s);
  h.hear(kNoon + 10.0, kTt, 1, kSenderSynced);
  EXPECT_EQ(1u, h.veh.stats().rejected_clock_never_synced);
  // A clock set while synced lands on a PPS edge: the sync holds.
  h.veh.onLine(withCs("$CATOA,120020.0000,3"), kNoon + 20.0);
  h.veh.onClockSetSent();
  h.hear(kNoon + 40.0, kTt, 1, kSenderSynced);
  ASSERT_EQ(1u, h.ranges.size());
  EXPECT_NEAR(1.0 + clockTerm(40.62 - 20.0), h.ranges[0].range_variance, 1e-9);
  // Last seen unsynced: the set comes from the host's timing and the sync is forgotten.
  h.veh.onClockSetSent();
  h.hear(kNoon + 50.0, kTt, 1, kSenderSynced);
  EXPECT_EQ(1u, h.ranges.size());
  EXPECT_EQ(2u, h.veh.stats().rejected_clock_never_synced);
}

TEST(EngineClock, ShipFlagsItsClockFromAnyReport) {
  Harness h;
  // No $CAXST yet, but a $CACST (the vehicle's status uplink) says the ship modem is synced.
  h.ship.onLine(Harness::cst(kNoon + 0.3, 3, 2, "0.0"), kNoon + 0.4);
  const std::string hex = h.shipSendsPacket(39.25, -76.5, true);
  std::vector<uint8_t> bytes;
  ASSERT_TRUE(fromHex(hex, &bytes));
  CanPacket pkt;
  ASSERT_EQ(CanError::kNone, decodeCanPacket(bytes, &pkt));
  EXPECT_TRUE(pkt.flags & kFlagPpsSynced);
  EXPECT_DOUBLE_EQ(kNoon + 0.4, h.ship.stats().clock_last_sync_s);
  // Without any report the first packet cannot claim sync.
  Harness h2;
  ASSERT_TRUE(fromHex(h2.shipSendsPacket(39.25, -76.5, true), &bytes));
  ASSERT_EQ(CanError::kNone, decodeCanPacket(bytes, &pkt));
  EXPECT_FALSE(pkt.flags & kFlagPpsSynced);
}
