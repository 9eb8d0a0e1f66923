// L1 fake-device tests: the serial transport against a pty, including unplug and reconnect.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <thread>

#include "micromodem_driver/transport/line_transport.h"

using micromodem_driver::transport::ReplayTransport;
using micromodem_driver::transport::SerialTransport;

namespace {

// A pty whose slave is reachable through a symlink, like a USB serial adapter's by-id path.
struct FakePort {
  int master = -1;
  int slave = -1;
  void open(const std::string& link) {
    master = posix_openpt(O_RDWR | O_NOCTTY);
    ASSERT_GE(master, 0);
    ASSERT_EQ(0, grantpt(master));
    ASSERT_EQ(0, unlockpt(master));
    const std::string name = ptsname(master);
    // Hold the slave open in raw mode so nothing is echoed back before the driver opens it.
    slave = ::open(name.c_str(), O_RDWR | O_NOCTTY);
    ASSERT_GE(slave, 0);
    struct termios t;
    tcgetattr(slave, &t);
    cfmakeraw(&t);
    tcsetattr(slave, TCSANOW, &t);
    ::unlink(link.c_str());
    ASSERT_EQ(0, ::symlink(name.c_str(), link.c_str()));
    fcntl(master, F_SETFL, O_NONBLOCK);
  }
  void unplug() {
    ::close(slave);
    ::close(master);
    slave = master = -1;
  }
  void send(const std::string& s) {
    ASSERT_EQ(static_cast<ssize_t>(s.size()), ::write(master, s.data(), s.size()));
  }
  std::string readAll(double wait_sec) {
    std::string out;
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_sec);
    char buf[256];
    while (std::chrono::steady_clock::now() < end) {
      const ssize_t n = ::read(master, buf, sizeof(buf));
      if (n > 0) out.append(buf, static_cast<std::size_t>(n));
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return out;
  }
};

struct Collector {
  std::mutex m;
  std::vector<std::string> lines;
  std::atomic<int> ups{0}, downs{0};
  std::size_t count() {
    std::lock_guard<std::mutex> lk(m);
    return lines.size();
  }
};

bool waitFor(const std::function<bool()>& f, double sec) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(sec);
  while (std::chrono::steady_clock::now() < end) {
    if (f()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return f();
}

std::string linkPath(const char* tag) {
  return "/tmp/mm_test_" + std::string(tag) + "_" + std::to_string(::getpid());
}

}  // namespace

TEST(SerialTransport, ReadsWritesSurvivesGarbageAndReconnects) {
  const std::string link = linkPath("serial");
  FakePort port;
  port.open(link);
  Collector c;
  SerialTransport t(link, 19200, 0.1, 128);
  t.start(
      [&](const std::string& l, double) {
        std::lock_guard<std::mutex> lk(c.m);
        c.lines.push_back(l);
      },
      [&](bool up) { (up ? c.ups : c.downs)++; });
  ASSERT_TRUE(waitFor([&] { return t.stats().connected; }, 3.0));
  port.send("$CACFG,SRC,1*33\r\n");
  port.send(std::string("\x00\xff\x13garbage\r\n", 12));
  port.send("$" + std::string(300, 'X') + "\r\n");
  port.send("$CAREV,120000,AUV,1*1F\r");
  ASSERT_TRUE(waitFor([&] { return c.count() >= 2; }, 3.0));
  EXPECT_EQ("$CACFG,SRC,1*33", c.lines[0]);
  EXPECT_EQ("$CAREV,120000,AUV,1*1F", c.lines[1]);
  EXPECT_EQ(1u, t.stats().framer.oversize);
  EXPECT_EQ(1u, t.stats().framer.binary_garbage);
  EXPECT_TRUE(t.write("$CCCFQ,SRC*3A"));
  EXPECT_EQ("$CCCFQ,SRC*3A\r\n", port.readAll(0.3));

  // Unplug: the reader sees EIO/hang-up, counts it, keeps retrying; lines written meanwhile
  // are refused rather than blocking.
  port.unplug();
  ::unlink(link.c_str());
  ASSERT_TRUE(waitFor([&] { return c.downs.load() >= 1; }, 3.0));
  EXPECT_FALSE(t.write("$CCCFQ,SRC*3A"));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_GE(t.stats().open_failures, 1u);

  // Plug back in (a new pty behind the same path).
  FakePort port2;
  port2.open(link);
  ASSERT_TRUE(waitFor([&] { return c.ups.load() >= 2; }, 3.0));
  port2.send("$CACFG,SRC,1*33\r\n");
  ASSERT_TRUE(waitFor([&] { return c.count() >= 3; }, 3.0));
  EXPECT_EQ(2u, t.stats().connects);
  EXPECT_GE(t.stats().disconnects, 1u);
  t.stop();
  port2.unplug();
  ::unlink(link.c_str());
}

TEST(SerialTransport, MissingDeviceNeverBlocksAndStops) {
  SerialTransport t("/nonexistent/tty_mm", 19200, 0.05, 128);
  const auto t0 = std::chrono::steady_clock::now();
  t.start(nullptr, nullptr);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  t.stop();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2));
  EXPECT_GE(t.stats().open_failures, 2u);
  EXPECT_FALSE(SerialTransport::validBaud(12345));
  EXPECT_TRUE(SerialTransport::validBaud(19200));
}

TEST(ReplayTransport, FeedsLogLinesWithTheirTimestamps) {
  const std::string path = linkPath("replay") + ".log";
  {
    std::ofstream f(path);
    f << "1797076806.500000 $CACFG,SRC,1*33\n";
    f << "$CAREV,120000,AUV,1*1F\n";
    f << "1797076807.250000 \x01\x02 binary\n";
    f << "1797076808.000000 $CACFG,SRC,1*33\n";
  }
  Collector c;
  std::vector<double> stamps;
  ReplayTransport t(path, false, 1.0, 256);
  t.start(
      [&](const std::string& l, double s) {
        std::lock_guard<std::mutex> lk(c.m);
        c.lines.push_back(l);
        stamps.push_back(s);
      },
      nullptr);
  ASSERT_TRUE(waitFor([&] { return t.stats().finished; }, 3.0));
  t.stop();
  ASSERT_EQ(3u, c.lines.size());
  EXPECT_DOUBLE_EQ(1797076806.5, stamps[0]);
  EXPECT_EQ("$CAREV,120000,AUV,1*1F", c.lines[1]);
  EXPECT_DOUBLE_EQ(1797076808.0, stamps[2]);
  EXPECT_EQ(1u, t.stats().framer.binary_garbage);
  ::unlink(path.c_str());
}
