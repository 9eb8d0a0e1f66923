// The ROS-free modem driver: a recorded log through the replay transport, and a fake modem
// behind a pty (start-up configuration, clock set, TDMA slots, reboot, keep-alive, bad lines).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "marine_io/civil_time.h"
#include "marine_io/nmea.h"
#include "marine_io/pty.h"
#include "marine_io/sound_speed.h"
#include "marine_io/testing/wait_for.h"
#include "micromodem_driver/driver/modem_driver.h"
#include "micromodem_driver/protocol/sentences.h"
#include "test_util.h"

using namespace micromodem_driver;
using marine_io::testing::waitFor;

namespace {

struct Events {
  std::mutex m;
  std::vector<protocol::OwttResult> ranges;
  std::vector<std::string> rx, tx, status;
  int ups = 0, downs = 0;

  template <typename T>
  void push(std::vector<T>* to, T x) {
    std::lock_guard<std::mutex> l(m);
    to->push_back(std::move(x));
  }
  driver::ModemDriver::Callbacks callbacks() {
    driver::ModemDriver::Callbacks cb;
    cb.on_range = [this](const protocol::OwttResult& r) { push(&ranges, r); };
    cb.on_status = [this](const std::string& lv, const std::string& t) { push(&status, lv + t); };
    cb.on_rx = [this](const std::string& line, double) { push(&rx, line); };
    cb.on_tx = [this](const std::string& line, double) { push(&tx, line); };
    cb.on_link = [this](bool up, const std::string&) {
      std::lock_guard<std::mutex> l(m);
      ++(up ? ups : downs);
    };
    return cb;
  }
};

// The modem's side of the serial line: what the driver wrote, line by line.
class FakeModem {
 public:
  FakeModem() : link_("/tmp/micromodem_driver_test_" + std::to_string(::getpid())) {}
  bool open(std::string* err) { return pty_.open(link_, err); }
  const std::string& path() const { return link_; }
  void say(const std::string& line) { ASSERT_TRUE(pty_.writeMaster(line + "\r\n")); }
  // Lines received so far that start with @p prefix.
  std::size_t count(const std::string& prefix) {
    drain();
    std::size_t n = 0;
    for (const auto& l : lines_) n += l.compare(0, prefix.size(), prefix) == 0;
    return n;
  }
  bool waitCount(const std::string& prefix, std::size_t n, double timeout_s) {
    return waitFor([&] { return count(prefix) >= n; }, timeout_s);
  }
  std::vector<std::string> lines() {
    drain();
    return lines_;
  }

 private:
  void drain() {
    char buf[512];
    long n;
    while ((n = pty_.readMaster(buf, sizeof buf)) > 0) partial_.append(buf, n);
    std::size_t eol;
    while ((eol = partial_.find("\r\n")) != std::string::npos) {
      lines_.push_back(partial_.substr(0, eol));
      partial_.erase(0, eol + 2);
    }
  }
  std::string link_;
  marine_io::PtyPair pty_;
  std::string partial_;
  std::vector<std::string> lines_;
};

driver::ModemDriverOptions shipOptions(const std::string& port) {
  driver::ModemDriverOptions o;
  std::string err;
  EXPECT_TRUE(marine_io::parseTransportUrl("serial://" + port, &o.transport, &err)) << err;
  o.engine.role = protocol::Role::kShip;
  o.engine.modem_id = 1;
  o.engine.nvram = {{"SRC", "1"}, {"SNV", "1"}};
  o.reconnect_period_s = 0.1;
  // A 2 s cycle with one CAN slot of this ship: a slot fires within 2 s of starting.
  o.tdma.cycle_s = 2.0;
  o.tdma.max_skew_s = 0.5;
  o.tdma.slots = {protocol::Slot{0.0, 1.0, protocol::SlotType::kCanDownlink, 1, 0, 1}};
  return o;
}

std::unique_ptr<driver::ModemDriver> make(const driver::ModemDriverOptions& o, Events* ev) {
  std::string err;
  auto d = driver::ModemDriver::create(o, ev->callbacks(), &err);
  EXPECT_TRUE(d) << err;
  return d;
}

}  // namespace

TEST(ModemDriver, TheModemNeedsItsQueuedBannerAndRtsCleared) {
  const marine_io::TransportOptions t = driver::modemTransportDefaults();
  EXPECT_EQ(marine_io::TransportKind::kSerial, t.kind);
  EXPECT_FALSE(t.serial.flush_on_open);
  EXPECT_TRUE(t.serial.deassert_rts);
  driver::ModemDriverOptions o;
  std::string err;
  ASSERT_TRUE(marine_io::parseTransportUrl("serial:///dev/ttyS3?baud=9600", &o.transport, &err));
  EXPECT_TRUE(o.transport.serial.deassert_rts);  // kept under a URL that does not name it
}

TEST(ModemDriver, BadOptionsAreRefusedWithTheirName) {
  Events ev;
  std::string err;
  driver::ModemDriverOptions o;
  o.transport.serial.baud = 1234;
  EXPECT_FALSE(driver::ModemDriver::create(o, ev.callbacks(), &err));
  EXPECT_NE(std::string::npos, err.find("baud rate 1234")) << err;
  o = driver::ModemDriverOptions();
  o.reconnect_period_s = 0.0;
  EXPECT_FALSE(driver::ModemDriver::create(o, ev.callbacks(), &err));
  EXPECT_NE(std::string::npos, err.find("reconnect_period_s")) << err;
  o = driver::ModemDriverOptions();
  o.tdma.slots.clear();
  o.tdma.cycle_s = 0.5;
  EXPECT_FALSE(driver::ModemDriver::create(o, ev.callbacks(), &err));
  EXPECT_NE(std::string::npos, err.find("tdma")) << err;
}

// The log of the rostest (test/data/vehicle_replay.log), without ROS: three ranges, and each
// bad line counted under its reason.
TEST(ModemDriver, ReplayDecodesRangesAndCountsBadLines) {
  driver::ModemDriverOptions o;
  std::string err;
  ASSERT_TRUE(marine_io::parseTransportUrl(
      std::string("replay://") + MM_TEST_DATA + "/vehicle_replay.log?rate=0", &o.transport, &err))
      << err;
  o.engine.role = protocol::Role::kVehicle;
  o.engine.modem_id = 2;
  o.engine.accepted_src = {1};
  o.engine.range_sigma_m = 1.0;
  o.engine.owtt.host_rx_latency_s = 0.1;
  o.engine.sound_speed_mps = marine_io::soundSpeedMackenzie(25.0, 35.0, 1000.0);
  Events ev;
  auto d = make(o, &ev);
  ASSERT_TRUE(d);
  EXPECT_FALSE(d->live());
  d->start();
  ASSERT_TRUE(waitFor([&] { return d->status().link.finished; }, 10.0));
  d->stop();
  const driver::ModemDriverStatus s = d->status();
  ASSERT_EQ(3u, ev.ranges.size());
  EXPECT_NEAR(0.666667, ev.ranges[0].travel_time_s, 1e-6);
  EXPECT_NEAR(1797076806.666667, ev.ranges[0].toa_s, 1e-6);
  EXPECT_DOUBLE_EQ(1797076806.0, ev.ranges[0].tol_s);
  EXPECT_EQ(1, ev.ranges[0].src);
  EXPECT_NEAR(0.6, ev.ranges[1].travel_time_s, 1e-6);
  EXPECT_NEAR(1.2, ev.ranges[2].travel_time_s, 1e-6);
  EXPECT_NEAR(1.2 * 1550.744, ev.ranges[2].range_m, 2e-3);
  EXPECT_EQ(3u, s.engine.ranges);
  EXPECT_EQ(1u, s.engine.checksum_errors);
  EXPECT_EQ(1u, s.engine.parse_errors);
  EXPECT_EQ(1u, s.engine.can_crc_errors);
  EXPECT_EQ(1u, s.engine.can_wrong_src);
  EXPECT_EQ(1u, s.link.framer.overflow_lines);
  EXPECT_EQ(11u, s.link.framer.garbage_bytes);
  // A replay writes nothing: no start-up lines, no clock set, no keep-alive, no TDMA.
  EXPECT_EQ(0u, s.engine.tx_lines);
  EXPECT_TRUE(ev.tx.empty());
  EXPECT_EQ(0u, s.startup_configs);
  EXPECT_EQ(0u, s.tdma.fired);
  EXPECT_EQ(13u, ev.rx.size());  // every framed line, bad ones included
}

TEST(ModemDriver, LiveConfiguresSetsTheClockRunsTdmaAndRecoversFromAReboot) {
  FakeModem modem;
  std::string err;
  ASSERT_TRUE(modem.open(&err)) << err;
  Events ev;
  auto d = make(shipOptions(modem.path()), &ev);
  ASSERT_TRUE(d);
  EXPECT_TRUE(d->live());
  d->start();

  // Connect: NVRAM, then the keep-alive query; the clock set follows on a second boundary.
  ASSERT_TRUE(modem.waitCount("$CCCFQ", 1, 3.0));
  const auto lines = modem.lines();
  ASSERT_GE(lines.size(), 3u);
  EXPECT_EQ(marine_io::frame("CCCFG,SRC,1"), lines[0]);
  EXPECT_EQ(marine_io::frame("CCCFG,SNV,1"), lines[1]);
  ASSERT_TRUE(modem.waitCount("$CCCLK", 1, 3.0));

  // A clock reply far from the host's time: set again.
  protocol::Clk reply;
  reply.from_modem = true;
  reply.time = std::floor(marine_io::wallNow()) - 100.0;
  modem.say(protocol::serialize(reply));
  ASSERT_TRUE(modem.waitCount("$CCCLK", 2, 3.0));
  EXPECT_TRUE(waitFor([&] { return std::fabs(d->status().engine.modem_clock_skew_s) > 90; }, 1));

  // TDMA: the ship's CAN slot starts a cycle.
  ASSERT_TRUE(modem.waitCount("$CCCYC", 1, 4.0));
  EXPECT_GE(d->status().tdma.fired, 1u);

  // Bad lines are counted, not fatal.
  modem.say(mmtest::corruptCs(mmtest::withCs("$CAREV,120000,AUV,0.93.0.30")));
  modem.say("$CAXYZ,garbage");
  ASSERT_TRUE(waitFor([&] { return d->status().engine.checksum_errors >= 1; }, 2.0));

  // Reboot: the configuration goes out again, and the clock is set again.
  const std::size_t clk_before = modem.count("$CCCLK");
  modem.say(mmtest::withCs("$CAREV,120001,INIT,0.93.0.30"));
  ASSERT_TRUE(modem.waitCount("$CCCFG,SRC", 2, 3.0));
  ASSERT_TRUE(modem.waitCount("$CCCLK", clk_before + 1, 3.0));
  const driver::ModemDriverStatus s = d->status();
  EXPECT_EQ(1u, s.engine.reboots);
  EXPECT_EQ(2u, s.startup_configs);
  EXPECT_GE(s.clock_sets, 3u);
  d->stop();
  // Everything written was handed to on_tx, and counted.
  std::lock_guard<std::mutex> l(ev.m);
  EXPECT_EQ(d->status().engine.tx_lines, ev.tx.size());
  EXPECT_EQ(modem.lines().size(), ev.tx.size());
  EXPECT_EQ(1, ev.ups);
}

TEST(ModemDriver, KeepAliveAndReconnectAfterUnplug) {
  auto modem = std::make_unique<FakeModem>();
  std::string err;
  ASSERT_TRUE(modem->open(&err)) << err;
  Events ev;
  driver::ModemDriverOptions o = shipOptions(modem->path());
  o.tdma_enabled = false;
  o.set_clock = false;
  o.keepalive_period_s = 0.3;
  auto d = make(o, &ev);
  ASSERT_TRUE(d);
  d->start();
  // One query in the start-up lines, then one every 0.3 s.
  ASSERT_TRUE(modem->waitCount("$CCCFQ", 4, 3.0));
  EXPECT_EQ(0u, modem->count("$CCCLK"));
  EXPECT_EQ(0u, modem->count("$CCCYC"));
  EXPECT_GE(d->status().keepalives, 3u);

  // Unplug and plug back in: the link reopens and the modem is configured again.
  modem.reset();
  ASSERT_TRUE(waitFor(
      [&] {
        std::lock_guard<std::mutex> l(ev.m);
        return ev.downs >= 1;
      },
      3.0));
  FakeModem again;
  ASSERT_TRUE(again.open(&err)) << err;
  ASSERT_TRUE(again.waitCount("$CCCFG,SRC", 1, 3.0));
  EXPECT_EQ(2u, d->status().startup_configs);
  d->stop();
}

TEST(ModemDriver, SoundSpeedReachesTheEngineAndAMissingLogIsRetried) {
  driver::ModemDriverOptions o;
  std::string err;
  ASSERT_TRUE(marine_io::parseTransportUrl("replay:///nonexistent/x.log", &o.transport, &err));
  Events ev;
  auto d = make(o, &ev);
  ASSERT_TRUE(d);
  EXPECT_TRUE(d->setSoundSpeed(1490.0));
  EXPECT_FALSE(d->setSoundSpeed(2000.0));
  EXPECT_DOUBLE_EQ(1490.0, d->status().sound_speed_mps);
  d->start();
  ASSERT_TRUE(waitFor([&] { return d->status().link.open_failures >= 1; }, 3.0));
  EXPECT_FALSE(d->status().link.connected);
  d->stop();
  d->stop();  // idempotent
}
