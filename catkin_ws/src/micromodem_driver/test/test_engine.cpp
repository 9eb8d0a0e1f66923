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
  Harness()
      : ship(shipParams(),
             {[this](const std::string& l) { ship_out.push_back(l); }, nullptr,
              [this](const std::string&, const std::string& m) { status.push_back(m); }}),
        veh(vehParams(),
            {[this](const std::string& l) { veh_out.push_back(l); },
             [this](const OwttResult& r) { ranges.push_back(r); },
             [this](const std::string&, const std::string& m) { status.push_back(m); }}) {}

  // Ship slot at kNoon + 5 s; returns the CAN packet hex the ship hands its modem.
  std::string shipSendsPacket(double lat, double lon) {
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
  EXPECT_NEAR(tt, r.travel_time_sec, 1e-6);
  EXPECT_NEAR(1000.0, r.range_m, 1e-3);
  EXPECT_DOUBLE_EQ(kNoon + 6.0, r.tol_sec);
  EXPECT_NEAR(kNoon + 6.0 + tt, r.toa_sec, 1e-6);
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
  EXPECT_DOUBLE_EQ(1.0, h.ship.stats().last_xst_tol_error_sec);
}

TEST(Engine, VehicleRejectsAndCounts) {
  Harness h;
  const std::string hex = h.shipSendsPacket(39.25, -76.5);
  const double t = kNoon + 6.5;
  // Receiver clock not PPS-synced (mode 1): rejected and counted.
  h.veh.onLine(withCs("$CARXD,1,0,0,1," + hex), t + 0.1);
  h.veh.onLine(Harness::cst(t, 1, 1, "0.0"), t + 0.12);
  EXPECT_EQ(0u, h.ranges.size());
  EXPECT_EQ(1u, h.veh.stats().rejected_clock);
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
      makeCanPacket(1, 9, midnight - 1.0, 39.0, -76.0, 1.0, kFlagPositionValid, 3);
  const std::string hex = toHex(encodeCanPacket(pkt));
  h.veh.onLine(withCs("$CARXD,1,0,0,1," + hex), midnight + 0.45);
  h.veh.onLine(withCs("$CACST,0,000000.4000,2,1234,30,500,140,250,0,0,100,0,0,1,1,0,1,1,0,180,"
                      "10.5,12.3,0.0,-15.2,200,-1.2,45,10000,2000"),
               midnight + 0.5);
  ASSERT_EQ(1u, h.ranges.size());
  EXPECT_NEAR(1.4, h.ranges[0].travel_time_sec, 1e-6);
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
