// The driver against the simulator over a real pty: poll/response, ACK, timeouts, reconnect,
// watchdog, refused commands, corrupted input. Wall-clock time; each test runs a few seconds.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <thread>

#include "can_nav/core/vehicle_model.h"
#include "can_sim/core/can_nav_vehicle_model.h"
#include "can_sim/core/frontseat_pty_server.h"
#include "iver3_interface/driver/frontseat_driver.h"
#include "marine_io/civil_time.h"
#include "marine_io/serial_port.h"
#include "marine_io/testing/wait_for.h"

using namespace iver3_interface;
using namespace iver3_interface::protocol;
using namespace iver3_interface::driver;
using namespace can_sim::frontseat;

using marine_io::testing::waitFor;

namespace {

class PtySimTest : public ::testing::Test {
 protected:
  void SetUp() override {
    link_ = "/tmp/iver3_pty_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name();
    SimConfig sc;
    sc.max_depth_m = 20.0;  // shallower than the 30 m seabed, to test UVC-side refusals
    std::string err;
    auto model =
        CanNavVehicleModel::create(can_nav::core::defaultRemusModel(), CanNavModelOptions(), &err);
    ASSERT_TRUE(model) << err;
    server_ =
        std::make_unique<PtySimServer>(std::make_unique<FrontseatSim>(sc, std::move(model)), link_);
    ASSERT_TRUE(server_->start(&err)) << err;
  }
  void TearDown() override {
    if (driver_) driver_->stop();
    server_->stop();
  }
  void startDriver(DriverConfig dc) {
    FrontseatDriver::Callbacks cb;
    cb.on_rx = [this](const ParseResult& r, const std::string&, double) {
      std::lock_guard<std::mutex> l(mu_);
      if (r.ok) ++rx_types_[static_cast<int>(r.type)];
    };
    cb.on_event = [this](const LinkEvent& e) {
      std::lock_guard<std::mutex> l(mu_);
      events_.push_back(e.text);
    };
    driver_ = std::make_unique<FrontseatDriver>(
        dc, std::make_unique<marine_io::SerialPort>(link_, marine_io::SerialOptions{19200}),
        [](const HelmRequest&) { return OmpCommand{}; }, cb);
    driver_->start();
  }
  int rx(SentenceType t) {
    std::lock_guard<std::mutex> l(mu_);
    return rx_types_[static_cast<int>(t)];
  }
  bool sawEvent(const std::string& part) {
    std::lock_guard<std::mutex> l(mu_);
    for (const auto& e : events_) {
      if (e.find(part) != std::string::npos) return true;
    }
    return false;
  }
  int simCount(const std::string& prefix) {
    int n = 0;
    for (const auto& l : server_->received()) n += l.rfind(prefix, 0) == 0 ? 1 : 0;
    return n;
  }
  HelmRequest hds(double depth) {
    HelmRequest r;
    r.stamp_s = marine_io::wallNow();
    r.heading_rad = 1.0;
    r.depth_m = depth;
    r.speed_mps = 1.2;
    return r;
  }

  std::string link_;
  std::unique_ptr<PtySimServer> server_;
  std::unique_ptr<FrontseatDriver> driver_;
  std::mutex mu_;
  std::map<int, int> rx_types_;
  std::vector<std::string> events_;
};
}  // namespace

TEST_F(PtySimTest, PollAndResponse) {
  startDriver(DriverConfig());
  ASSERT_TRUE(waitFor([&] { return rx(SentenceType::kOsi) >= 5; }, 5.0));
  EXPECT_GE(rx(SentenceType::kCompass), 4);
  EXPECT_GE(rx(SentenceType::kGprmc), 4);
  EXPECT_GE(rx(SentenceType::kOpi), 4);
  EXPECT_GE(rx(SentenceType::kAck), 4);  // the OSD ACK
  const auto st = driver_->status();
  EXPECT_TRUE(st.connected);
  EXPECT_GE(simCount("$OSD,G,C,S,P,,,,*5F"), 5);
  EXPECT_TRUE(st.rx_errors.empty());
  // 10 Hz poll: about 10 per second, checked loosely on a shared machine.
  const int before = simCount("$OSD");
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const int per_s = simCount("$OSD") - before;
  EXPECT_GE(per_s, 5);
  EXPECT_LE(per_s, 12);
}

TEST_F(PtySimTest, CommandIsForwardedAndAcknowledged) {
  startDriver(DriverConfig());
  ASSERT_TRUE(waitFor([&] { return driver_->lastOsi().has_value(); }, 5.0));
  auto d = driver_->submit(hds(4.0));
  ASSERT_TRUE(d.accepted) << d.reason;
  ASSERT_TRUE(
      waitFor([&] { return driver_->status().link.acks_ok >= 1 && simCount("$OMS") >= 1; }, 3.0));
  std::string mode;
  ASSERT_TRUE(waitFor(
      [&] {
        server_->withSim([&](FrontseatSim& s) { mode = s.mode(); });
        return mode == "N";
      },
      2.0));
  EXPECT_TRUE(driver_->status().commanding);
  EXPECT_EQ(driver_->status().link.ack_timeouts, 0u);
}

TEST_F(PtySimTest, RefusedCommandsNeverReachTheUvc) {
  startDriver(DriverConfig());
  ASSERT_TRUE(waitFor([&] { return driver_->lastOsi().has_value(); }, 5.0));
  auto bad = hds(60.0);  // deeper than max_depth_m (50)
  EXPECT_EQ(driver_->submit(bad).reason, "depth_below_max");
  auto nan = hds(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(driver_->submit(nan).reason, "nan");
  auto old = hds(3.0);
  old.stamp_s -= 10.0;
  EXPECT_EQ(driver_->submit(old).reason, "stale_command");
  // Sim seabed 30 m, min altitude 2 m: 29 m is into the seabed margin.
  EXPECT_EQ(driver_->submit(hds(29.0)).reason, "seabed_clearance");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(simCount("$OMS"), 0);
  EXPECT_EQ(driver_->status().link.commands_refused, 4u);
  EXPECT_TRUE(sawEvent("refused helm command: seabed_clearance"));
}

TEST_F(PtySimTest, UvcNackReleasesTheSetpoint) {
  DriverConfig dc;
  startDriver(dc);
  ASSERT_TRUE(waitFor([&] { return driver_->lastOsi().has_value(); }, 5.0));
  // Within the backseat limits (50 m, seabed at 30 m) but beyond the UVC's own 20 m.
  const auto d = driver_->submit(hds(25.0));
  ASSERT_TRUE(d.accepted) << d.reason;
  ASSERT_TRUE(waitFor([&] { return !driver_->status().commanding; }, 3.0));
  EXPECT_EQ(driver_->status().last_release_reason, "nack_20");
  EXPECT_GE(driver_->status().link.acks_error, 1u);
  EXPECT_TRUE(sawEvent("UVC refused OMS: error 20 (OMS: bad values)"));
}

TEST_F(PtySimTest, WatchdogStopsSendingWhenCommandsGoStale) {
  DriverConfig dc;
  dc.link.limits.command_timeout_s = 1.0;
  dc.link.resend_period_s = 0.3;
  startDriver(dc);
  ASSERT_TRUE(waitFor([&] { return driver_->lastOsi().has_value(); }, 5.0));
  ASSERT_TRUE(driver_->submit(hds(3.0)).accepted);
  ASSERT_TRUE(waitFor([&] { return !driver_->status().commanding; }, 3.0));
  EXPECT_EQ(driver_->status().last_release_reason, "watchdog: command_stale");
  const int sent = simCount("$OMS");
  EXPECT_GE(sent, 2);  // first send plus keep-alives while fresh
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  EXPECT_EQ(simCount("$OMS"), sent);  // nothing after the watchdog
}

TEST_F(PtySimTest, SilentUvcGivesTimeoutsRetriesAndNavWatchdog) {
  DriverConfig dc;
  dc.link.ack_timeout_s = 0.4;
  dc.link.max_retries = 1;
  dc.link.limits.nav_timeout_s = 1.0;
  dc.silence_reconnect_s = 0.0;
  startDriver(dc);
  ASSERT_TRUE(waitFor([&] { return driver_->lastOsi().has_value(); }, 5.0));
  ASSERT_TRUE(driver_->submit(hds(3.0)).accepted);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  server_->setMute(true);
  ASSERT_TRUE(driver_->submit(hds(3.5)).accepted);
  ASSERT_TRUE(waitFor([&] { return !driver_->status().commanding; }, 3.0));
  const auto st = driver_->status();
  EXPECT_GE(st.link.ack_timeouts, 1u);
  EXPECT_TRUE(st.last_release_reason == "watchdog: nav_stale" ||
              st.last_release_reason == "watchdog: no_ack")
      << st.last_release_reason;
  // With no navigation, new commands are refused.
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  EXPECT_EQ(driver_->submit(hds(3.0)).reason, "nav_stale");
}

TEST_F(PtySimTest, ReconnectsAfterHangup) {
  DriverConfig dc;
  dc.reconnect_period_s = 0.2;
  startDriver(dc);
  ASSERT_TRUE(waitFor([&] { return rx(SentenceType::kOsi) >= 2; }, 5.0));
  std::string err;
  ASSERT_TRUE(server_->hangup(&err)) << err;
  ASSERT_TRUE(waitFor([&] { return driver_->status().reconnects >= 1; }, 3.0));
  const int before = rx(SentenceType::kOsi);
  ASSERT_TRUE(waitFor([&] { return rx(SentenceType::kOsi) >= before + 3; }, 5.0));
  EXPECT_TRUE(driver_->status().connected);
  EXPECT_TRUE(sawEvent("lost, reopening"));
}

TEST_F(PtySimTest, ReconnectsAfterSilence) {
  DriverConfig dc;
  dc.reconnect_period_s = 0.1;
  dc.silence_reconnect_s = 0.5;
  startDriver(dc);
  ASSERT_TRUE(waitFor([&] { return rx(SentenceType::kOsi) >= 2; }, 5.0));
  server_->setMute(true);
  ASSERT_TRUE(waitFor([&] { return driver_->status().reconnects >= 1; }, 3.0));
  server_->setMute(false);
  const int before = rx(SentenceType::kOsi);
  ASSERT_TRUE(waitFor([&] { return rx(SentenceType::kOsi) > before; }, 3.0));
}

TEST_F(PtySimTest, CorruptAndGarbageInputIsCountedNotFatal) {
  DriverConfig dc;
  dc.silence_reconnect_s = 0.0;
  startDriver(dc);
  ASSERT_TRUE(waitFor([&] { return rx(SentenceType::kOsi) >= 1; }, 5.0));
  server_->setCorruptChecksums(true);
  server_->inject("\x01\x02garbage$OSI,broken\r\n$" + std::string(3000, 'X') + "\r\n");
  ASSERT_TRUE(waitFor(
      [&] {
        auto st = driver_->status();
        return st.rx_errors.count("checksum_mismatch") && st.rx_errors["checksum_mismatch"] > 10;
      },
      3.0));
  const auto st = driver_->status();
  EXPECT_GE(st.rx_errors.count("osi_too_few_fields"), 1u);
  EXPECT_GE(st.framer_overflow_lines, 1u);
  EXPECT_GE(st.framer_garbage_bytes, 9u);
  EXPECT_TRUE(st.connected);
  server_->setCorruptChecksums(false);
  const int before = rx(SentenceType::kOsi);
  ASSERT_TRUE(waitFor([&] { return rx(SentenceType::kOsi) > before; }, 3.0));
}
