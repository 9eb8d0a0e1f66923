// The client's link behaviour against a scripted fake DB on loopback.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "fake_moosdb.h"
#include "marine_io/testing/wait_for.h"
#include "moos_bridge/protocol/moos_client.h"

using namespace moos_bridge::protocol;
using marine_io::testing::waitFor;

namespace {

ClientConfig config(int port) {
  ClientConfig c;
  c.host = "127.0.0.1";
  c.port = port;
  c.name = "test_client";
  c.heartbeat_period_s = 0.2;
  c.link_timeout_s = 1.0;
  c.reconnect_min_s = 0.1;
  c.reconnect_max_s = 0.4;
  return c;
}

// Notifications the fake DB has received so far.
int notifications(FakeMoosDb& db) {
  int n = 0;
  for (const auto& r : db.received()) n += r.type == kNotify;
  return n;
}

}  // namespace

TEST(Client, HandshakeRegisterNotifyAndMail) {
  FakeMoosDb db;
  MoosClient c(config(db.port()));
  std::mutex m;
  std::vector<MoosMessage> mail;
  c.setMailCallback([&](const std::vector<MoosMessage>& v) {
    std::lock_guard<std::mutex> lk(m);
    mail.insert(mail.end(), v.begin(), v.end());
  });
  c.subscribe("DESIRED_HEADING");
  c.start();
  ASSERT_TRUE(waitFor([&] { return c.connected(); }, 3.0));
  EXPECT_EQ(db.clientName(), "test_client");
  EXPECT_EQ(c.status().community, "fake");
  EXPECT_TRUE(c.notify("NAV_X", 12.5));
  EXPECT_TRUE(c.notify("BIN", std::string("x\0y", 3)));
  ASSERT_TRUE(waitFor([&] { return notifications(db) >= 2; }, 3.0));
  bool reg = false, timing = false;
  for (const auto& r : db.received()) {
    reg |= r.type == kRegister && r.key == "DESIRED_HEADING";
    timing |= r.type == kTiming;
    if (r.type == kNotify && r.key == "NAV_X") {
      EXPECT_EQ(r.value, 12.5);
      EXPECT_EQ(r.source, "test_client");
      EXPECT_NEAR(r.time_s, c.moosTime(), 5.0);
    }
    if (r.type == kNotify && r.key == "BIN") {
      EXPECT_EQ(r.text, std::string("x\0y", 3));
    }
  }
  EXPECT_TRUE(reg);
  EXPECT_TRUE(timing);  // the heartbeat
  db.send({makeNotify("DESIRED_HEADING", 90.0, 1.0), makeNotify("STATE", "DRIVE", 1.0)});
  ASSERT_TRUE(waitFor(
      [&] {
        std::lock_guard<std::mutex> lk(m);
        return mail.size() >= 2;
      },
      3.0));
  std::lock_guard<std::mutex> lk(m);
  EXPECT_EQ(mail[0].key, "DESIRED_HEADING");
  EXPECT_EQ(mail[0].value, 90.0);
  EXPECT_EQ(mail[1].text, "DRIVE");
}

TEST(Client, PostingsOfOneInstantCarryOneTimeEvenWhenQueuedApart) {
  FakeMoosDb db;
  MoosClient c(config(db.port()));
  c.start();
  ASSERT_TRUE(waitFor([&] { return c.connected(); }, 3.0));
  const double t = c.moosTime();
  EXPECT_TRUE(c.notifyAt("NAV_X", 1.5, t));
  // A preempted bridge: the second posting is queued well after the first.
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  EXPECT_TRUE(c.notifyAt("NAV_Y", -2.5, t));
  EXPECT_TRUE(c.notify("NAV_DEPTH", 3.0));
  ASSERT_TRUE(waitFor([&] { return notifications(db) >= 3; }, 3.0));
  double tx = NAN, ty = NAN, td = NAN;
  for (const auto& r : db.received()) {
    if (r.type != kNotify) continue;
    if (r.key == "NAV_X") tx = r.time_s;
    if (r.key == "NAV_Y") ty = r.time_s;
    if (r.key == "NAV_DEPTH") td = r.time_s;
  }
  EXPECT_EQ(tx, t);
  EXPECT_EQ(ty, t);
  // notify() stamps its own time, 30 ms or more later.
  EXPECT_GE(td - t, 0.025);
}

TEST(Client, ReconnectsAndReRegistersAfterTheDbDropsIt) {
  FakeMoosDb db;
  MoosClient c(config(db.port()));
  std::atomic<int> ups{0}, downs{0};
  c.setLinkCallback([&](bool up, const std::string&) { (up ? ups : downs)++; });
  c.subscribe("IVPHELM_STATE");
  c.start();
  ASSERT_TRUE(waitFor([&] { return c.connected(); }, 3.0));
  db.dropClient();
  ASSERT_TRUE(waitFor([&] { return db.accepted() >= 2 && c.connected(); }, 5.0));
  EXPECT_GE(downs.load(), 1);
  EXPECT_GE(ups.load(), 2);
  int regs = 0;
  for (const auto& r : db.received()) regs += r.type == kRegister && r.key == "IVPHELM_STATE";
  EXPECT_GE(regs, 2);  // once per session
  EXPECT_GE(c.status().disconnects, 1u);
}

TEST(Client, DbVanishingMidPacketIsCountedNotDelivered) {
  FakeMoosDb db(FakeMoosDb::Mode::kVanishMidPacket);
  MoosClient c(config(db.port()));
  std::atomic<int> mail{0};
  c.setMailCallback([&](const std::vector<MoosMessage>& v) { mail += v.size(); });
  c.start();
  ASSERT_TRUE(waitFor([&] { return c.status().errors.count("truncated_packet") > 0; }, 5.0));
  EXPECT_EQ(mail.load(), 0);
  // It keeps trying, with backoff.
  ASSERT_TRUE(waitFor([&] { return db.accepted() >= 3; }, 5.0));
  c.stop();
  EXPECT_FALSE(c.connected());
}

TEST(Client, SilentDbIsDroppedAfterTheLinkTimeout) {
  FakeMoosDb db(FakeMoosDb::Mode::kSilent);
  MoosClient c(config(db.port()));
  std::atomic<bool> down{false};
  c.setLinkCallback([&](bool up, const std::string&) {
    if (!up) down = true;
  });
  c.start();
  ASSERT_TRUE(waitFor([&] { return c.connected(); }, 3.0));
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(waitFor([&] { return down.load(); }, 4.0));
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GT(dt, 0.7);  // link_timeout_s 1.0, counted from the welcome
  EXPECT_LT(dt, 2.0);
  EXPECT_GE(c.status().errors.at("link_silent"), 1u);
}

TEST(Client, PoisonedHandshakeFailsAndRetries) {
  FakeMoosDb db(FakeMoosDb::Mode::kPoison);
  MoosClient c(config(db.port()));
  c.start();
  ASSERT_TRUE(waitFor([&] { return c.status().connect_failures >= 2; }, 5.0));
  EXPECT_FALSE(c.connected());
  EXPECT_GE(c.status().errors.at("poisoned"), 2u);
}

TEST(Client, NoDbMeansRefusedNotificationsAndNoCrash) {
  // A port nothing listens on: bind one, close it.
  int port;
  {
    FakeMoosDb tmp;
    port = tmp.port();
  }
  MoosClient c(config(port));
  c.start();
  EXPECT_FALSE(c.notify("NAV_X", 1.0));
  ASSERT_TRUE(waitFor([&] { return c.status().connect_failures >= 2; }, 5.0));
  EXPECT_GE(c.status().errors.at("notify_while_disconnected"), 1u);
}

TEST(Client, OutboxIsBounded) {
  FakeMoosDb db;
  ClientConfig cfg = config(db.port());
  cfg.outbox_limit = 4;
  MoosClient c(cfg);
  c.start();
  ASSERT_TRUE(waitFor([&] { return c.connected(); }, 3.0));
  // Faster than the worker's 20 ms poll can drain: some must be dropped, none lost silently.
  for (int i = 0; i < 2000; ++i) c.notify("FLOOD", static_cast<double>(i));
  ASSERT_TRUE(waitFor(
      [&] {
        int n = 0;
        for (const auto& r : db.received()) n += r.key == "FLOOD";
        return static_cast<uint64_t>(n) + c.status().outbox_dropped == 2000u;
      },
      5.0));
  EXPECT_GT(c.status().outbox_dropped, 0u);
  // The newest survives.
  double last = -1;
  for (const auto& r : db.received()) {
    if (r.key == "FLOOD") last = r.value;
  }
  EXPECT_EQ(last, 1999.0);
}
