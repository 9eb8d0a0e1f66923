// The vehicle status uplink through the engines: the vehicle's status slot carries its latest
// payload, the ship hands out what its accepted vehicles send, and counts the rest.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "micromodem_driver/protocol/modem_engine.h"
#include "test_util.h"

using namespace micromodem_driver::protocol;
using mmtest::withCs;

namespace {

constexpr double kNoon = 1797076800.0;  // 2026-12-12 12:00:00 UTC

struct Fleet {
  std::vector<std::string> ship_out, veh_out;
  std::vector<UplinkFrame> frames;
  ModemEngine ship, veh;
  TdmaConfig plan;

  static EngineParams shipParams() {
    EngineParams p;
    p.role = Role::kShip;
    p.modem_id = 1;
    p.uplink_accepted_src = {2, 3};
    return p;
  }
  static EngineParams vehParams(int id) {
    EngineParams p;
    p.role = Role::kVehicle;
    p.modem_id = id;
    p.accepted_src = {1};
    p.uplink_max_age_s = 30.0;
    return p;
  }
  explicit Fleet(int veh_id = 3)
      : ship(shipParams(), {[this](const std::string& l) { ship_out.push_back(l); }, nullptr,
                            nullptr, [this](const UplinkFrame& f) { frames.push_back(f); }}),
        veh(vehParams(veh_id),
            {[this](const std::string& l) { veh_out.push_back(l); }, nullptr, nullptr, nullptr}) {
    FleetPlanParams fp;
    fp.vehicle_ids = {2, 3, 4};
    std::string err;
    EXPECT_TRUE(fleetPlan(fp, &plan, &err)) << err;
  }

  // The vehicle's status slot (auv2, modem 3: 20-25 s), its modem asking for a 32-byte frame.
  // @return the data the vehicle hands its modem.
  std::vector<uint8_t> vehicleSlot(double cycle_start_s) {
    const Slot& slot = plan.slots[4];
    EXPECT_EQ(3, slot.src);
    veh_out.clear();
    veh.onSlot(slot, SlotEvent{4, cycle_start_s + 20.0, cycle_start_s + 25.0, cycle_start_s},
               cycle_start_s + 20.002);
    EXPECT_EQ(1u, veh_out.size());
    Sentence s;
    std::string err;
    EXPECT_TRUE(parseLine(veh_out.at(0), &s, &err)) << err;
    const Cyc cyc = std::get<Cyc>(s);
    EXPECT_EQ(3, cyc.src);
    EXPECT_EQ(1, cyc.dest);
    EXPECT_EQ(0, cyc.rate_num);  // the 32-byte frame
    veh.onLine(withCs("$CACYC,0,3,1,0,0,1"), cycle_start_s + 20.05);
    veh.onLine(withCs("$CADRQ,120020,3,1,0," + std::to_string(frameBytesForRate(0)) + ",1"),
               cycle_start_s + 20.1);
    EXPECT_EQ(2u, veh_out.size());
    EXPECT_TRUE(parseLine(veh_out.at(1), &s, &err)) << err;
    const Txd t = std::get<Txd>(s);
    EXPECT_EQ(3, t.src);
    EXPECT_EQ(1, t.dest);
    return t.data;
  }

  // The ship's modem prints what it heard from @p src.
  void shipHears(int src, const std::vector<uint8_t>& data, double host_s, int rate = 0) {
    ship.onLine(withCs("$CACYC,0," + std::to_string(src) + ",1," + std::to_string(rate) + ",0,1"),
                host_s - 0.01);
    ship.onLine(withCs("$CARXD," + std::to_string(src) + ",1,0,1," + toHex(data)), host_s);
  }
};

std::vector<uint8_t> bytes(std::size_t n, uint8_t first) {
  std::vector<uint8_t> b(n);
  for (std::size_t i = 0; i < n; ++i) b[i] = static_cast<uint8_t>(first + i);
  return b;
}

}  // namespace

TEST(Uplink, PayloadGoesInTheSlotAndReachesTheShip) {
  Fleet f;
  const std::vector<uint8_t> payload = bytes(32, 0xA0);  // exactly one rate-0 frame
  f.veh.setUplinkPayload({payload, kNoon + 10.0});
  const std::vector<uint8_t> sent = f.vehicleSlot(kNoon);
  EXPECT_EQ(payload, sent);
  EXPECT_EQ(1u, f.veh.stats().uplink_tx);

  f.shipHears(3, sent, kNoon + 22.5);
  ASSERT_EQ(1u, f.frames.size());
  EXPECT_EQ(3, f.frames[0].src);
  EXPECT_EQ(1, f.frames[0].dest);
  EXPECT_EQ(0, f.frames[0].rate);
  EXPECT_EQ(payload, f.frames[0].data);
  EXPECT_DOUBLE_EQ(kNoon + 22.5, f.frames[0].host_s);
  EXPECT_EQ(1u, f.ship.stats().uplink_rx);
}

TEST(Uplink, OtherVehiclesSlotsAndShipSlotsSendNothing) {
  Fleet f;
  f.veh.setUplinkPayload({bytes(8, 1), kNoon});
  // auv1's slot (modem 2) and the CAN slots are not modem 3's.
  for (std::size_t i : {0u, 1u, 2u, 3u, 5u}) {
    f.veh.onSlot(f.plan.slots[i], SlotEvent{i, kNoon + 5.0 * i, kNoon + 5.0 * i + 5.0, kNoon},
                 kNoon + 5.0 * i);
  }
  EXPECT_TRUE(f.veh_out.empty());
}

TEST(Uplink, StaleMissingAndOversizePayloadsSendAnEmptyFrame) {
  Fleet f;
  EXPECT_TRUE(f.vehicleSlot(kNoon).empty());
  EXPECT_EQ(1u, f.veh.stats().uplink_none);
  // Made 30.2 s before the DRQ: older than one cycle.
  f.veh.setUplinkPayload({bytes(20, 0), kNoon + 30.0 + 20.1 - 30.2});
  EXPECT_TRUE(f.vehicleSlot(kNoon + 30.0).empty());
  EXPECT_EQ(1u, f.veh.stats().uplink_stale);
  // One byte more than the 32-byte frame.
  f.veh.setUplinkPayload({bytes(33, 0), kNoon + 60.0});
  EXPECT_TRUE(f.vehicleSlot(kNoon + 60.0).empty());
  EXPECT_EQ(1u, f.veh.stats().uplink_too_big);
  // Fresh and fitting again: sent, and the earlier failures stay counted once.
  f.veh.setUplinkPayload({bytes(20, 7), kNoon + 95.0});
  EXPECT_EQ(bytes(20, 7), f.vehicleSlot(kNoon + 90.0));
  EXPECT_EQ(1u, f.veh.stats().uplink_tx);
  EXPECT_EQ(1u, f.veh.stats().uplink_stale);
  EXPECT_EQ(1u, f.veh.stats().uplink_too_big);
}

TEST(Uplink, ShipDropsForeignBadAndEmptyFrames) {
  Fleet f;
  f.shipHears(9, bytes(10, 0), kNoon + 21.0);  // not in the accepted list
  EXPECT_EQ(1u, f.ship.stats().uplink_foreign);
  f.shipHears(2, {}, kNoon + 16.0);  // a vehicle with nothing to report
  EXPECT_EQ(1u, f.ship.stats().uplink_empty);
  f.shipHears(2, bytes(40, 0), kNoon + 16.0);                  // more than a rate-0 frame holds
  f.ship.onLine(withCs("$CARXD,2,1,0,1,ZZ12"), kNoon + 16.1);  // not hex
  EXPECT_EQ(2u, f.ship.stats().uplink_bad);
  // A packet addressed to another modem is not the ship's to hand out, nor to count.
  f.ship.onLine(withCs("$CARXD,2,5,0,1,0102"), kNoon + 17.0);
  EXPECT_TRUE(f.frames.empty());
  EXPECT_EQ(0u, f.ship.stats().uplink_rx);
  // The same sender's good frame still goes out.
  f.shipHears(2, bytes(5, 3), kNoon + 17.5, 1);
  ASSERT_EQ(1u, f.frames.size());
  EXPECT_EQ(1, f.frames[0].rate);
  // Without a $CACYC announcing it the rate is unknown.
  f.ship.onLine(withCs("$CARXD,2,1,0,1,0102"), kNoon + 47.0);
  ASSERT_EQ(2u, f.frames.size());
  EXPECT_EQ(-1, f.frames[1].rate);
}

TEST(Uplink, VehicleIgnoresOtherVehiclesUplinks) {
  Fleet f;
  // auv1's uplink to the ship, heard by auv2: neither a range nor a wrong-source CAN packet.
  f.veh.onLine(withCs("$CARXD,2,1,0,1,0102"), kNoon + 16.0);
  EXPECT_EQ(0u, f.veh.stats().can_wrong_src);
  EXPECT_EQ(0u, f.veh.stats().can_other_errors);
}
