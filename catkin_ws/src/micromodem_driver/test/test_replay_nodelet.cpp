// L2: the vehicle nodelet, loaded in a manager, replays a recorded log (test/data) through the
// same path as the serial port; ranges, rejections and diagnostics are checked.
#include <can_msgs/OwttRange.h>
#include <diagnostic_msgs/DiagnosticArray.h>

#include <functional>
#include <map>
#include <mutex>
#include <set>

#include "marine_io/ros/rostest_main.h"
#include "marine_io/testing/wait_for.h"
#include "micromodem_driver/ros/modem_driver_ros.h"

namespace {

std::mutex g_m;
std::vector<can_msgs::OwttRange> g_ranges;
std::map<std::string, std::string> g_diag;

// The shared wait, with the lock the subscriber callbacks write under.
bool waitFor(const std::function<bool()>& f, double timeout_s) {
  return marine_io::testing::waitFor(
      [&] {
        std::lock_guard<std::mutex> lk(g_m);
        return f();
      },
      timeout_s, 0.05);
}

long diagValue(const std::string& k) {
  auto it = g_diag.find(k);
  return it == g_diag.end() ? -1 : std::stol(it->second);
}

}  // namespace

void checkRanges();
void checkDiagnostics();

TEST(ReplayNodelet, RangesAndCountersFromRecordedLog) {
  ros::NodeHandle nh;
  ros::Subscriber s =
      nh.subscribe<can_msgs::OwttRange>("owtt", 10,
                                        boost::function<void(const can_msgs::OwttRange::ConstPtr&)>(
                                            [](const can_msgs::OwttRange::ConstPtr& m) {
                                              std::lock_guard<std::mutex> lk(g_m);
                                              g_ranges.push_back(*m);
                                            }));
  ros::Subscriber d = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 10,
      boost::function<void(const diagnostic_msgs::DiagnosticArray::ConstPtr&)>(
          [](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
            std::lock_guard<std::mutex> lk(g_m);
            for (const auto& st : m->status) {
              if (st.name.find("replay_modem") == std::string::npos) continue;
              for (const auto& kv : st.values) g_diag[kv.key] = kv.value;
            }
          }));
  ASSERT_TRUE(waitFor([] { return g_ranges.size() >= 3; }, 20.0)) << "no ranges from the nodelet";
  // Let any extra (wrong) range arrive before counting.
  ros::WallDuration(0.5).sleep();
  checkRanges();
  // Bad input is counted in the diagnostics, not fatal.
  checkDiagnostics();
}

void checkRanges() {
  std::lock_guard<std::mutex> lk(g_m);
  ASSERT_EQ(3u, g_ranges.size());
  // Sound speed from T/S/depth (Mackenzie 25 degC, 35, 1000 m = 1550.744 m/s).
  const double c = 1550.744;
  const auto& r1 = g_ranges[0];
  EXPECT_NEAR(c, r1.sound_speed, 0.001);
  EXPECT_NEAR(0.666667, r1.travel_time, 1e-6);
  EXPECT_NEAR(0.666667 * c, r1.range, 2e-3);
  EXPECT_EQ(1797076806u, r1.tol.sec);
  EXPECT_EQ(0u, r1.tol.nsec);
  EXPECT_NEAR(1797076806.666667, r1.header.stamp.toSec(), 1e-6);
  EXPECT_EQ("vehicle_modem", r1.header.frame_id);
  EXPECT_EQ(1, r1.src);
  EXPECT_EQ(255, r1.dest);
  EXPECT_TRUE(r1.range_rate_valid);
  EXPECT_DOUBLE_EQ(-0.5, r1.range_rate);  // modem Doppler +0.5 = closing
  EXPECT_NEAR(39.25, r1.ship_latitude, 1e-7);
  EXPECT_NEAR(-76.5, r1.ship_longitude, 1e-7);
  EXPECT_NEAR(1.5, r1.ship_depth, 1e-9);
  EXPECT_TRUE(r1.ship_position_valid);
  EXPECT_EQ(3, r1.clock_mode);
  EXPECT_DOUBLE_EQ(1.0, r1.range_variance);  // range_sigma 1 m in the test params
  // Second: receiver clock mode 1 (PPS lost) 5 s after its last synced $CACST (host 1797076816.82,
  // for the packet from the wrong source): kept, the variance inflated by the default drift
  // 1e-6 s/s over 5 s (require_pps false in the default YAML).
  const auto& r2 = g_ranges[1];
  EXPECT_EQ(1, r2.clock_mode);
  EXPECT_NEAR(0.6, r2.travel_time, 1e-6);
  const double clock_sd = c * 1e-6 * 5.0;
  EXPECT_NEAR(1.0 + clock_sd * clock_sd, r2.range_variance, 1e-9);
  // Third: v0 CST, clock mode 2 with the modem 17 s off, 1.2 s travel time.
  const auto& r3 = g_ranges[2];
  EXPECT_NEAR(1.2, r3.travel_time, 1e-6);
  EXPECT_NEAR(1.2 * c, r3.range, 2e-3);
  EXPECT_DOUBLE_EQ(1.2, r3.range_rate);
  EXPECT_EQ(2, r3.clock_mode);
  EXPECT_DOUBLE_EQ(1.0, r3.range_variance);  // PPS-synced: not inflated
}

void checkDiagnostics() {
  ASSERT_TRUE(waitFor([] { return diagValue("ranges") == 3; }, 10.0));
  std::lock_guard<std::mutex> lk(g_m);
  EXPECT_EQ(1, diagValue("checksum_errors"));
  EXPECT_EQ(1, diagValue("frame_errors"));    // the oversize line
  EXPECT_EQ(11, diagValue("garbage_bytes"));  // "\x01\x02\x7f garbage": no '$', not a line
  EXPECT_EQ(1, diagValue("parse_errors"));
  EXPECT_EQ(1, diagValue("can_crc_errors"));
  EXPECT_EQ(1, diagValue("can_wrong_src"));
  EXPECT_EQ(0, diagValue("rejected_clock_mode"));  // strict require_pps is off by default
  EXPECT_EQ(1, diagValue("ranges_clock_degraded"));
  EXPECT_EQ(0, diagValue("rejected_clock_never_synced"));
  EXPECT_EQ(0, diagValue("rejected_clock_stale"));
  EXPECT_EQ("true", g_diag["connected"]);
}

// Parameter loading against a live parameter server: YAML slots, required keys, range checks.
TEST(LoadParams, SlotsRequiredKeysAndRanges) {
  using micromodem_driver::loadParams;
  namespace mp = micromodem_driver::protocol;
  ros::NodeHandle pnh("/load_params_test");
  micromodem_driver::GlueParams p;
  mp::EngineParams& e = p.driver.engine;
  mp::TdmaConfig& t = p.driver.tdma;
  std::string err;
  EXPECT_FALSE(loadParams(pnh, "test", &p, &err));
  EXPECT_NE(std::string::npos, err.find("role")) << err;
  pnh.setParam("role", "vehicle");
  pnh.setParam("modem_id", 2);
  ASSERT_TRUE(loadParams(pnh, "test", &p, &err)) << err;
  EXPECT_EQ(6u, t.slots.size());  // paper Table 2 default
  EXPECT_EQ(std::set<int>{1}, e.accepted_src);
  EXPECT_FALSE(e.owtt.require_pps);
  EXPECT_DOUBLE_EQ(1e-6, e.owtt.clock_drift);
  EXPECT_DOUBLE_EQ(600.0, e.owtt.max_unsynced_age_s);
  EXPECT_DOUBLE_EQ(1.0, e.unsynced_range_sigma_m);
  pnh.setParam("vehicle/clock_drift", -1e-6);
  EXPECT_FALSE(loadParams(pnh, "test", &p, &err));
  EXPECT_NE(std::string::npos, err.find("clock_drift")) << err;
  pnh.setParam("vehicle/clock_drift", 1e-4);  // x 600 s: too much for the whole second
  EXPECT_FALSE(loadParams(pnh, "test", &p, &err));
  pnh.setParam("vehicle/max_unsynced_age_s", 60);  // 1e-4 x 60 s = 6 ms: fine
  ASSERT_TRUE(loadParams(pnh, "test", &p, &err)) << err;
  EXPECT_DOUBLE_EQ(60.0, e.owtt.max_unsynced_age_s);
  pnh.setParam("vehicle/unsynced_range_sigma_m", 0.0);
  EXPECT_FALSE(loadParams(pnh, "test", &p, &err));
  pnh.deleteParam("vehicle/unsynced_range_sigma_m");
  e = mp::EngineParams();  // loadParams defaults to what *e holds
  pnh.setParam("vehicle/require_pps", true);
  ASSERT_TRUE(loadParams(pnh, "test", &p, &err)) << err;
  EXPECT_TRUE(e.owtt.require_pps);
  XmlRpc::XmlRpcValue slots;
  slots.setSize(2);
  slots[0]["offset_s"] = 0.0;
  slots[0]["duration_s"] = 2;
  slots[0]["type"] = std::string("can");
  slots[0]["src"] = 3;
  slots[0]["rate"] = 1;
  slots[1]["offset_s"] = 2.0;
  slots[1]["duration_s"] = 2.0;
  slots[1]["type"] = std::string("ping");
  slots[1]["src"] = 2;
  slots[1]["dest"] = 3;
  pnh.setParam("tdma/slots", slots);
  pnh.setParam("tdma/cycle_s", 4.0);
  pnh.setParam("sound_speed/source", "ts");
  pnh.setParam("sound_speed/formula", "unesco");
  pnh.setParam("sound_speed/temperature_c", 15.0);
  pnh.setParam("sound_speed/depth_m", 0.0);
  ASSERT_TRUE(loadParams(pnh, "test", &p, &err)) << err;
  ASSERT_EQ(2u, t.slots.size());
  EXPECT_EQ(mp::SlotType::kCanDownlink, t.slots[0].type);
  EXPECT_EQ(3, t.slots[0].src);
  EXPECT_EQ(mp::SlotType::kTwttPing, t.slots[1].type);
  EXPECT_EQ(3, t.slots[1].dest);
  EXPECT_DOUBLE_EQ(4.0, t.cycle_s);
  EXPECT_NEAR(1506.675, e.sound_speed_mps, 0.002);  // UNESCO, 15 degC, 35, surface
  slots[1]["offset_s"] = 1.0;                       // overlaps slot 0
  pnh.setParam("tdma/slots", slots);
  EXPECT_FALSE(loadParams(pnh, "test", &p, &err));
  EXPECT_NE(std::string::npos, err.find("overlaps")) << err;
  slots[1]["offset_s"] = 2.0;
  slots[1]["type"] = std::string("bogus");
  pnh.setParam("tdma/slots", slots);
  EXPECT_FALSE(loadParams(pnh, "test", &p, &err));
  pnh.deleteParam("tdma/slots");
  pnh.setParam("vehicle/max_host_error_s", 0.7);  // must be < 0.5 s
  EXPECT_FALSE(loadParams(pnh, "test", &p, &err));
  pnh.setParam("vehicle/max_host_error_s", 0.45);
  pnh.setParam("baud", 12345);
  EXPECT_FALSE(loadParams(pnh, "test", &p, &err));
  pnh.deleteParam("/load_params_test");
}

// A vehicle outside its fleet plan would never get a status slot: refused, naming the key.
TEST(LoadParams, VehicleOutsideItsFleetIsRefused) {
  using micromodem_driver::loadParams;
  ros::NodeHandle pnh("/load_params_fleet_test");
  micromodem_driver::GlueParams p;
  std::string err;
  pnh.setParam("role", "vehicle");
  pnh.setParam("modem_id", 5);
  pnh.setParam("tdma/vehicle_ids", std::vector<int>{2, 3, 4});
  EXPECT_FALSE(loadParams(pnh, "test", &p, &err));
  EXPECT_NE(std::string::npos, err.find("vehicle_ids")) << err;
  EXPECT_NE(std::string::npos, err.find("modem_id 5")) << err;
  pnh.setParam("modem_id", 3);
  p = micromodem_driver::GlueParams();
  ASSERT_TRUE(loadParams(pnh, "test", &p, &err)) << err;
  // The ship is in no vehicle list.
  pnh.setParam("role", "ship");
  pnh.setParam("modem_id", 1);
  p = micromodem_driver::GlueParams();
  EXPECT_TRUE(loadParams(pnh, "test", &p, &err)) << err;
  pnh.deleteParam("/load_params_fleet_test");
}

// Keys renamed to the unit-suffix convention (CONTRIBUTING.md) still work under their old
// names, slot members included: launch files written before the rename keep their meaning.
TEST(LoadParams, OldKeyNamesAreStillRead) {
  using micromodem_driver::loadParams;
  namespace mp = micromodem_driver::protocol;
  ros::NodeHandle pnh("/load_params_old_names");
  pnh.setParam("role", "vehicle");
  pnh.setParam("modem_id", 2);
  XmlRpc::XmlRpcValue slots;
  slots.setSize(2);
  slots[0]["offset"] = 0.0;
  slots[0]["duration"] = 3;
  slots[0]["type"] = std::string("can");
  slots[0]["src"] = 1;
  slots[1]["offset"] = 3.0;
  slots[1]["duration_s"] = 3.0;  // old and new member names may be mixed
  slots[1]["type"] = std::string("ping");
  slots[1]["src"] = 2;
  pnh.setParam("tdma/slots", slots);
  pnh.setParam("tdma/cycle", 6.0);
  pnh.setParam("keepalive_period", 7.0);
  pnh.setParam("vehicle/max_travel_time", 5.0);
  pnh.setParam("vehicle/range_sigma", 2.5);
  pnh.setParam("ship/transducer_depth", 3.0);    // a user's overlay over the defaults:
  pnh.setParam("ship/transducer_depth_m", 4.0);  // the old name wins
  pnh.setParam("sound_speed/value", 1480);       // an int is a number too
  micromodem_driver::GlueParams p;
  mp::EngineParams& e = p.driver.engine;
  mp::TdmaConfig& t = p.driver.tdma;
  micromodem_driver::driver::ModemDriverOptions& o = p.driver;
  std::string err;
  ASSERT_TRUE(loadParams(pnh, "test", &p, &err)) << err;
  ASSERT_EQ(2u, t.slots.size());
  EXPECT_DOUBLE_EQ(3.0, t.slots[0].duration_s);
  EXPECT_DOUBLE_EQ(3.0, t.slots[1].offset_s);
  EXPECT_DOUBLE_EQ(6.0, t.cycle_s);
  EXPECT_DOUBLE_EQ(7.0, o.keepalive_period_s);
  EXPECT_DOUBLE_EQ(5.0, e.owtt.max_travel_time_s);
  EXPECT_DOUBLE_EQ(2.5, e.range_sigma_m);
  EXPECT_DOUBLE_EQ(3.0, e.transducer_depth_m);
  EXPECT_DOUBLE_EQ(1480.0, e.sound_speed_mps);
  pnh.setParam("vehicle/max_host_error", 0.7);  // range checks apply to an old name too
  EXPECT_FALSE(loadParams(pnh, "test", &p, &err));
  pnh.deleteParam("/load_params_old_names");
}

// ~url replaces ~transport, ~port, ~baud and ~replay/*; the modem's serial defaults stay.
TEST(LoadParams, UrlReplacesTheTransportKeys) {
  using micromodem_driver::loadParams;
  ros::NodeHandle pnh("/load_params_url");
  pnh.setParam("role", "vehicle");
  pnh.setParam("modem_id", 2);
  pnh.setParam("transport", "replay");  // ignored under a URL
  pnh.setParam("url", "serial:///dev/ttyS7?baud=9600");
  micromodem_driver::GlueParams p;
  std::string err;
  ASSERT_TRUE(loadParams(pnh, "test", &p, &err)) << err;
  EXPECT_EQ(marine_io::TransportKind::kSerial, p.driver.transport.kind);
  EXPECT_EQ("/dev/ttyS7", p.driver.transport.path);
  EXPECT_EQ(9600, p.driver.transport.serial.baud);
  EXPECT_TRUE(p.driver.transport.serial.deassert_rts);
  EXPECT_FALSE(p.driver.transport.serial.flush_on_open);
  pnh.setParam("url", "replay:///tmp/dive.log?rate=0");
  ASSERT_TRUE(loadParams(pnh, "test", &p, &err)) << err;
  EXPECT_EQ(marine_io::TransportKind::kReplay, p.driver.transport.kind);
  EXPECT_DOUBLE_EQ(0.0, p.driver.transport.replay.rate);
  pnh.setParam("url", "serial:///dev/ttyS7?baud=12345");
  EXPECT_FALSE(loadParams(pnh, "test", &p, &err));
  EXPECT_NE(std::string::npos, err.find("url")) << err;
  EXPECT_NE(std::string::npos, err.find("12345")) << err;
  pnh.deleteParam("/load_params_url");
}

MARINE_IO_ROSTEST_MAIN("test_replay_nodelet")
