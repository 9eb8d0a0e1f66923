// Fake-device tests: the serial port and the line link against a pty (unplug and reconnect
// included), the replay transport against log files, its clock and its start rules.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <functional>
#include <mutex>
#include <thread>

#include "marine_io/civil_time.h"
#include "marine_io/line_link.h"
#include "marine_io/pty.h"
#include "marine_io/replay.h"
#include "marine_io/serial_port.h"
#include "marine_io/testing/wait_for.h"

using namespace marine_io;
using marine_io::testing::waitFor;

namespace {

struct Collector {
  std::mutex m;
  std::vector<std::string> lines;
  std::vector<double> stamps;
  std::atomic<int> ups{0}, downs{0}, open_failures{0};
  LineLink::Callbacks callbacks() {
    LineLink::Callbacks cb;
    cb.on_line = [this](const std::string& l, double t) {
      std::lock_guard<std::mutex> lk(m);
      lines.push_back(l);
      stamps.push_back(t);
    };
    cb.on_link = [this](LinkEvent e, const std::string&) {
      if (e == LinkEvent::kConnected) ++ups;
      if (e == LinkEvent::kLost) ++downs;
      if (e == LinkEvent::kOpenFailed) ++open_failures;
    };
    return cb;
  }
  std::size_t count() {
    std::lock_guard<std::mutex> lk(m);
    return lines.size();
  }
};

std::string tmpPath(const char* tag) {
  return "/tmp/marine_io_test_" + std::string(tag) + "_" + std::to_string(::getpid());
}

std::string readAll(PtyPair* p, double wait_s) {
  std::string out;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  char buf[256];
  while (std::chrono::steady_clock::now() < end) {
    const long n = p->readMaster(buf, sizeof(buf));
    if (n > 0) out.append(buf, static_cast<std::size_t>(n));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return out;
}

std::unique_ptr<LineLink> serialLink(const std::string& path, std::size_t max_line) {
  SerialOptions so;
  so.baud = 19200;
  so.flush_on_open = false;
  LineLinkOptions lo;
  lo.reconnect_period_s = 0.1;
  lo.max_line_length = max_line;
  return std::make_unique<LineLink>(std::make_unique<SerialPort>(path, so), lo);
}

// A fake device behind a pty and a started link to it.
struct PtyRig {
  PtyPair pty;
  Collector c;
  std::unique_ptr<LineLink> t;
  std::string link;
  explicit PtyRig(const char* tag) : link(tmpPath(tag)) {}
  ::testing::AssertionResult start() {
    std::string err;
    if (!pty.open(link, &err)) return ::testing::AssertionFailure() << err;
    t = serialLink(link, 128);
    t->start(c.callbacks());
    if (!waitFor([&] { return c.ups.load() == 1 && t->stats().connected; }, 3.0)) {
      return ::testing::AssertionFailure() << "link never connected";
    }
    return ::testing::AssertionSuccess();
  }
};

}  // namespace

TEST(SerialPort, BaudTable) {
  for (int b : {4800, 9600, 19200, 38400, 57600, 115200, 230400})
    EXPECT_TRUE(SerialPort::validBaud(b));
  for (int b : {0, 1200, 12345, 460800}) EXPECT_FALSE(SerialPort::validBaud(b));
  SerialPort p("/dev/null", SerialOptions{12345});
  std::string err;
  EXPECT_FALSE(p.open(&err));
  EXPECT_NE(std::string::npos, err.find("12345")) << err;
}

TEST(LineLink, SerialReadsWritesSurvivesGarbageAndReconnects) {
  PtyRig rig("serial");
  ASSERT_TRUE(rig.start());
  PtyPair& pty = rig.pty;
  Collector& c = rig.c;
  LineLink* t = rig.t.get();
  const std::string& link = rig.link;
  std::string err;
  ASSERT_TRUE(t->stats().connected);
  ASSERT_TRUE(pty.writeMaster("$CACFG,SRC,1*33\r\n"));
  ASSERT_TRUE(pty.writeMaster(std::string("\x00\xff\x13garbage\r\n", 12)));
  ASSERT_TRUE(pty.writeMaster("$" + std::string(300, 'X') + "\r\n"));
  ASSERT_TRUE(pty.writeMaster("$CAREV,120000,AUV,1*1F\r"));
  ASSERT_TRUE(waitFor([&] { return c.count() >= 2; }, 3.0));
  EXPECT_EQ("$CACFG,SRC,1*33", c.lines[0]);
  EXPECT_EQ("$CAREV,120000,AUV,1*1F", c.lines[1]);
  EXPECT_NEAR(wallNow(), c.stamps[0], 3.0);  // a live port stamps with the wall clock
  EXPECT_EQ(1u, t->stats().framer.overflow_lines);
  EXPECT_EQ(10u, t->stats().framer.garbage_bytes);
  EXPECT_TRUE(t->writeLine("$CCCFQ,SRC*3A"));
  EXPECT_EQ("$CCCFQ,SRC*3A\r\n", readAll(&pty, 0.3));
  EXPECT_EQ(1u, t->stats().lines_tx);

  // Unplug: the link sees EIO/hang-up, counts it and keeps retrying; writes meanwhile are
  // refused rather than blocking.
  pty.close();
  ASSERT_TRUE(waitFor([&] { return c.downs.load() >= 1; }, 3.0));
  EXPECT_FALSE(t->writeLine("$CCCFQ,SRC*3A"));
  ASSERT_TRUE(waitFor([&] { return t->stats().open_failures >= 1; }, 3.0));

  // Plug back in: a new pty behind the same path.
  PtyPair pty2;
  ASSERT_TRUE(pty2.open(link, &err)) << err;
  ASSERT_TRUE(waitFor([&] { return c.ups.load() >= 2; }, 3.0));
  ASSERT_TRUE(pty2.writeMaster("$CACFG,SRC,1*33\r\n"));
  ASSERT_TRUE(waitFor([&] { return c.count() >= 3; }, 3.0));
  const LinkStats s = t->stats();
  EXPECT_EQ(2u, s.connects);
  EXPECT_GE(s.disconnects, 1u);
  EXPECT_GE(s.write_failures, 1u);
  t->stop();
  EXPECT_FALSE(t->stats().connected);
}

TEST(LineLink, ReconnectOnRequest) {
  PtyRig rig("request");
  ASSERT_TRUE(rig.start());
  Collector& c = rig.c;
  LineLink* t = rig.t.get();
  t->reconnect("silent");
  ASSERT_TRUE(waitFor([&] { return c.ups.load() == 2; }, 3.0));
  EXPECT_EQ(1, c.downs.load());
  EXPECT_EQ("silent", t->stats().last_error);
}

TEST(LineLink, MissingDeviceNeverBlocksAndStops) {
  auto t = serialLink("/nonexistent/tty_marine_io", 128);
  Collector c;
  const auto t0 = std::chrono::steady_clock::now();
  t->start(c.callbacks());
  std::this_thread::sleep_for(std::chrono::milliseconds(350));
  t->stop();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2));
  EXPECT_GE(t->stats().open_failures, 2u);
  EXPECT_EQ(static_cast<int>(t->stats().open_failures), c.open_failures.load());
  EXPECT_FALSE(t->writeLine("$CCCFQ,SRC*3A"));
}

TEST(Replay, FeedsRecordsWithTheirStampsThroughTheLink) {
  const std::string path = tmpPath("replay") + ".log";
  {
    std::ofstream f(path);
    f << "# a comment\n";
    f << "1797076806.500000 $CACFG,SRC,1*33\n";
    f << "$CAREV,120000,AUV,1*1F\n";  // no stamp: the previous one
    f << "\n";
    f << "12x3 $CACYC\n";  // bad stamp: skipped, counted
    f << "1797076807.250000 \x01\x02 binary\n";
    f << "1797076808.000000 $CACFG,SRC,1*33\n";
  }
  ReplayOptions ro;
  ro.rate = 0.0;
  auto replay = std::make_unique<ReplayTransport>(path, ro);
  ReplayTransport* raw = replay.get();
  LineLink t(std::move(replay), LineLinkOptions{});
  Collector c;
  t.start(c.callbacks());
  ASSERT_TRUE(waitFor([&] { return t.stats().finished; }, 3.0));
  EXPECT_TRUE(t.stats().connected);           // the end of a replay is not a loss
  EXPECT_TRUE(t.writeLine("$CCCFQ,SRC*3A"));  // accepted and dropped
  t.stop();
  ASSERT_EQ(3u, c.lines.size());
  EXPECT_EQ("$CACFG,SRC,1*33", c.lines[0]);
  EXPECT_DOUBLE_EQ(1797076806.5, c.stamps[0]);
  EXPECT_EQ("$CAREV,120000,AUV,1*1F", c.lines[1]);
  EXPECT_DOUBLE_EQ(1797076806.5, c.stamps[1]);
  EXPECT_DOUBLE_EQ(1797076808.0, c.stamps[2]);
  EXPECT_EQ(4u, raw->linesReplayed());
  EXPECT_EQ(1u, raw->badStampLines());
  EXPECT_EQ(9u, t.stats().framer.garbage_bytes);  // "\x01\x02 binary"
  ::unlink(path.c_str());
}

TEST(Replay, MissingFileIsAnOpenFailure) {
  ReplayTransport r("/nonexistent/replay.log", ReplayOptions{});
  std::string err;
  EXPECT_FALSE(r.open(&err));
  EXPECT_NE(std::string::npos, err.find("/nonexistent/replay.log"));
  EXPECT_FALSE(r.writable());
}

TEST(ReplayClock, ScalesLogTimeFromTheFirstStamp) {
  ReplayClock c(2.0);
  c.start(100.0);
  EXPECT_DOUBLE_EQ(100.0, c.due(5000.0));
  EXPECT_DOUBLE_EQ(105.0, c.due(5010.0));
  ReplayClock fast(0.0);
  fast.start(100.0);
  EXPECT_DOUBLE_EQ(100.0, fast.due(5010.0));
}

namespace {
// Reads a replay until it finishes; returns the wall time each line came out at.
std::vector<double> pace(ReplayTransport* r, std::vector<double>* stamps) {
  std::vector<double> walls;
  char buf[256];
  std::size_t n = 0;
  for (int i = 0; i < 1000; ++i) {
    const ReadStatus s = r->read(buf, sizeof(buf), &n, 0.05);
    if (s == ReadStatus::kFinished) break;
    if (s == ReadStatus::kData) {
      walls.push_back(wallNow());
      stamps->push_back(r->now());
    }
  }
  return walls;
}
}  // namespace

TEST(Replay, PacedByRateAfterTheStartDelay) {
  const std::string path = tmpPath("pace") + ".log";
  {
    std::ofstream f(path);
    f << "1000.0 $A*41\n1001.0 $A*41\n1002.0 $A*41\n";
  }
  ReplayOptions ro;
  ro.rate = 5.0;  // 1 s of log = 0.2 s of wall time
  ro.start_delay_s = 0.3;
  ReplayTransport r(path, ro);
  std::string err;
  const double t0 = wallNow();
  ASSERT_TRUE(r.open(&err)) << err;
  std::vector<double> stamps;
  const auto walls = pace(&r, &stamps);
  ASSERT_EQ(3u, walls.size());
  EXPECT_NEAR(0.3, walls[0] - t0, 0.1);
  EXPECT_NEAR(0.2, walls[1] - walls[0], 0.08);
  EXPECT_NEAR(0.2, walls[2] - walls[1], 0.08);
  EXPECT_EQ((std::vector<double>{1000.0, 1001.0, 1002.0}), stamps);
  ::unlink(path.c_str());
}

TEST(Replay, WaitsForTheGateButNotPastItsTimeout) {
  const std::string path = tmpPath("gate") + ".log";
  {
    std::ofstream f(path);
    f << "1000.0 $A*41\n";
  }
  std::atomic<bool> open_gate{false};
  ReplayOptions ro;
  ro.rate = 0.0;
  ro.start_gate = [&] { return open_gate.load(); };
  ro.gate_timeout_s = 5.0;
  ReplayTransport r(path, ro);
  std::string err;
  ASSERT_TRUE(r.open(&err));
  char buf[64];
  std::size_t n = 0;
  for (int i = 0; i < 5; ++i) EXPECT_EQ(ReadStatus::kTimeout, r.read(buf, sizeof(buf), &n, 0.02));
  open_gate = true;
  EXPECT_EQ(ReadStatus::kData, r.read(buf, sizeof(buf), &n, 0.02));

  ro.start_gate = [] { return false; };
  ro.gate_timeout_s = 0.2;
  ReplayTransport never(path, ro);
  ASSERT_TRUE(never.open(&err));
  const double t0 = wallNow();
  ReadStatus s = ReadStatus::kTimeout;
  while (s == ReadStatus::kTimeout && wallNow() - t0 < 2.0)
    s = never.read(buf, sizeof(buf), &n, 0.02);
  EXPECT_EQ(ReadStatus::kData, s);
  EXPECT_NEAR(0.2, wallNow() - t0, 0.1);
  ::unlink(path.c_str());
}
