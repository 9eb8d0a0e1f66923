// The transport factory: URL parsing (good and bad), and the transports it makes, opened
// against a pty peer, a log file and a loopback TCP listener (no hardware).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "marine_io/pty.h"
#include "marine_io/testing/wait_for.h"
#include "marine_io/transport_factory.h"

using namespace marine_io;

namespace {

TransportOptions parsed(const std::string& url) {
  TransportOptions o;
  std::string err;
  EXPECT_TRUE(parseTransportUrl(url, &o, &err)) << url << ": " << err;
  return o;
}

std::string parseError(const std::string& url) {
  TransportOptions o;
  std::string err;
  EXPECT_FALSE(parseTransportUrl(url, &o, &err)) << url;
  return err;
}

// Reads from @p t until @p want bytes came or @p timeout_s passed.
std::string readSome(Transport* t, std::size_t want, double timeout_s) {
  std::string out;
  marine_io::testing::waitFor(
      [&] {
        char buf[256];
        std::size_t n = 0;
        if (t->read(buf, sizeof(buf), &n, 0.01) == ReadStatus::kData) out.append(buf, n);
        return out.size() >= want;
      },
      timeout_s, 0.0);
  return out;
}

// Reads from @p t until it reports a loss (the peer went away), for at most 2 s.
bool seesLoss(Transport* t) {
  return marine_io::testing::waitFor(
      [&] {
        char buf[64];
        std::size_t n = 0;
        return t->read(buf, sizeof(buf), &n, 0.01) == ReadStatus::kLost;
      },
      2.0);
}

}  // namespace

TEST(TransportUrl, Serial) {
  const TransportOptions o = parsed("serial:///dev/ttyUSB0?baud=115200&deassert_rts=true");
  EXPECT_EQ(TransportKind::kSerial, o.kind);
  EXPECT_EQ("/dev/ttyUSB0", o.path);
  EXPECT_EQ(115200, o.serial.baud);
  EXPECT_TRUE(o.serial.deassert_rts);
  EXPECT_TRUE(o.serial.flush_on_open);  // not named: the default

  const TransportOptions d = parsed("serial:///dev/tty%20odd");
  EXPECT_EQ("/dev/tty odd", d.path);
  EXPECT_EQ(19200, d.serial.baud);
}

TEST(TransportUrl, OptionsNotNamedKeepTheCallersValues) {
  TransportOptions o;
  o.serial.flush_on_open = false;
  o.serial.deassert_rts = true;
  std::string err;
  ASSERT_TRUE(parseTransportUrl("serial:///dev/ttyS1?baud=9600", &o, &err)) << err;
  EXPECT_FALSE(o.serial.flush_on_open);
  EXPECT_TRUE(o.serial.deassert_rts);
  EXPECT_EQ(9600, o.serial.baud);
}

TEST(TransportUrl, Replay) {
  const TransportOptions o = parsed("replay:///data/dive 3.log?rate=0&start_delay_s=2.5");
  EXPECT_EQ(TransportKind::kReplay, o.kind);
  EXPECT_EQ("/data/dive 3.log", o.path);
  EXPECT_DOUBLE_EQ(0.0, o.replay.rate);
  EXPECT_DOUBLE_EQ(2.5, o.replay.start_delay_s);
  EXPECT_EQ("logs/a.log", parsed("replay://logs/a.log").path);  // relative
}

TEST(TransportUrl, PtyAndTcp) {
  EXPECT_EQ(TransportKind::kPty, parsed("pty://").kind);
  EXPECT_EQ("", parsed("pty://").path);
  EXPECT_EQ("/tmp/sim_modem", parsed("pty:///tmp/sim_modem").path);
  const TransportOptions t = parsed("tcp://localhost:9000?connect_timeout_s=0.5");
  EXPECT_EQ(TransportKind::kTcp, t.kind);
  EXPECT_EQ("localhost", t.tcp.host);
  EXPECT_EQ(9000, t.tcp.port);
  EXPECT_DOUBLE_EQ(0.5, t.tcp.connect_timeout_s);
  const TransportOptions v6 = parsed("tcp://[::1]:9001");
  EXPECT_EQ("::1", v6.tcp.host);
  EXPECT_EQ(9001, v6.tcp.port);
}

TEST(TransportUrl, BadUrlsSayWhatIsWrong) {
  struct Case {
    const char* url;
    const char* says;
  };
  const Case cases[] = {
      {"/dev/ttyUSB0", "no scheme"},
      {"usb:///dev/ttyUSB0", "unknown scheme 'usb'"},
      {"serial://", "serial needs a path"},
      {"replay://?rate=2", "replay needs a path"},
      {"serial:///dev/ttyUSB0?baud=12345", "unsupported baud rate 12345"},
      {"serial:///dev/ttyUSB0?baud=fast", "option baud: 'fast' is not an integer"},
      {"serial:///dev/ttyUSB0?parity=even", "unknown option 'parity' for serial"},
      {"serial:///dev/ttyUSB0?deassert_rts=maybe", "'maybe' is not true or false"},
      {"serial:///dev/ttyUSB0?baud", "option 'baud' is not key=value"},
      {"replay:///a.log?rate=-1", "rate must be >= 0"},
      {"replay:///a.log?rate=1x", "option rate: '1x' is not a number"},
      {"replay:///a.log?baud=9600", "unknown option 'baud' for replay"},
      {"pty:///tmp/x?rate=1", "unknown option 'rate' for pty (known: none)"},
      {"tcp://localhost", "tcp needs host:port"},
      {"tcp://:9000", "tcp needs a host"},
      {"tcp://localhost:http", "tcp port 'http' is not an integer"},
      {"tcp://localhost:70000", "tcp port 70000 out of range"},
      {"serial:///dev/tty%zz", "bad %-escape"},
  };
  for (const auto& c : cases) {
    const std::string err = parseError(c.url);
    EXPECT_NE(std::string::npos, err.find(c.says)) << c.url << " -> " << err;
    EXPECT_NE(std::string::npos, err.find(c.url)) << "names the URL: " << err;
  }
}

TEST(TransportUrl, BadUrlLeavesTheOptionsAlone) {
  TransportOptions o;
  o.path = "/dev/keep";
  std::string err;
  EXPECT_FALSE(parseTransportUrl("serial:///dev/ttyUSB0?baud=1", &o, &err));
  EXPECT_EQ("/dev/keep", o.path);
  EXPECT_EQ(19200, o.serial.baud);
}

TEST(TransportUrl, RoundTripsThroughTransportUrl) {
  for (const char* url : {"serial:///dev/ttyUSB1?baud=57600&flush_on_open=false",
                          "replay:///x.log?rate=4&start_delay_s=0.25", "pty:///tmp/p",
                          "tcp://10.0.0.2:9000?write_timeout_s=1.5"}) {
    const TransportOptions a = parsed(url);
    const TransportOptions b = parsed(transportUrl(a));
    EXPECT_EQ(transportUrl(a), transportUrl(b)) << url;
    EXPECT_EQ(a.path, b.path);
  }
}

TEST(TransportFactory, OptionsAreValidatedToo) {
  TransportOptions o;
  o.kind = TransportKind::kSerial;
  EXPECT_FALSE(makeTransport(o).ok());
  EXPECT_EQ("serial needs a device path", makeTransport(o).error);
  o.kind = TransportKind::kReplay;
  o.path = "/a.log";
  o.replay.rate = -2;
  EXPECT_NE(std::string::npos, makeTransport(o).error.find("rate"));
  EXPECT_FALSE(makeTransport("bogus").ok());
  EXPECT_NE(std::string::npos, makeTransport("bogus").error.find("no scheme"));
}

TEST(TransportFactory, PtyPeerTalksToASerialPort) {
  TransportResult dev = makeTransport("pty://");
  ASSERT_TRUE(dev.ok()) << dev.error;
  ASSERT_FALSE(dev.peer.empty());
  EXPECT_EQ("pty:" + dev.peer, dev.transport->describe());
  std::string err;
  ASSERT_TRUE(dev.transport->open(&err)) << err;

  TransportResult host = makeTransport("serial://" + dev.peer + "?flush_on_open=false");
  ASSERT_TRUE(host.ok()) << host.error;
  ASSERT_TRUE(host.transport->open(&err)) << err;
  ASSERT_TRUE(dev.transport->write("$CAREV,1*00\r\n"));
  EXPECT_EQ("$CAREV,1*00\r\n", readSome(host.transport.get(), 13, 2.0));
  ASSERT_TRUE(host.transport->write("$CCCLK*00\r\n"));
  EXPECT_EQ("$CCCLK*00\r\n", readSome(dev.transport.get(), 11, 2.0));

  // Closing the device side removes the link: the host sees a loss.
  dev.transport->close();
  EXPECT_FALSE(dev.transport->isOpen());
  EXPECT_NE(0, ::access(dev.peer.c_str(), F_OK));
  EXPECT_TRUE(seesLoss(host.transport.get()));
}

TEST(TransportFactory, TwoPtysGetTwoPeers) {
  const TransportResult a = makeTransport("pty://");
  const TransportResult b = makeTransport("pty://");
  EXPECT_NE(a.peer, b.peer);
  EXPECT_EQ("/tmp/given", makeTransport("pty:///tmp/given").peer);
  EXPECT_EQ("", makeTransport("replay:///x.log").peer);
}

TEST(TransportFactory, ReplayFromUrl) {
  const std::string path = "/tmp/marine_io_factory_" + std::to_string(::getpid()) + ".log";
  {
    std::ofstream f(path);
    f << "1000.0 $A*41\n1000.5 $B*42\n";
  }
  TransportResult r = makeTransport("replay://" + path + "?rate=0");
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_FALSE(r.transport->writable());
  EXPECT_EQ("replay:" + path, r.transport->describe());
  std::string err;
  ASSERT_TRUE(r.transport->open(&err)) << err;
  EXPECT_EQ("$A*41\r\n$B*42\r\n", readSome(r.transport.get(), 14, 2.0));
  EXPECT_DOUBLE_EQ(1000.5, r.transport->now());
  ::unlink(path.c_str());

  TransportResult missing = makeTransport("replay:///nonexistent/x.log");
  ASSERT_TRUE(missing.ok());  // made, but opening fails with the file's name
  EXPECT_FALSE(missing.transport->open(&err));
  EXPECT_NE(std::string::npos, err.find("/nonexistent/x.log"));
}

TEST(TransportFactory, TcpToALoopbackListener) {
  const int ls = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(ls, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(0, ::bind(ls, reinterpret_cast<sockaddr*>(&a), sizeof a));
  ASSERT_EQ(0, ::listen(ls, 1));
  socklen_t len = sizeof a;
  ASSERT_EQ(0, ::getsockname(ls, reinterpret_cast<sockaddr*>(&a), &len));
  const int port = ntohs(a.sin_port);

  TransportResult r = makeTransport("tcp://127.0.0.1:" + std::to_string(port));
  ASSERT_TRUE(r.ok()) << r.error;
  std::string err;
  ASSERT_TRUE(r.transport->open(&err)) << err;
  const int peer = ::accept(ls, nullptr, nullptr);
  ASSERT_GE(peer, 0);
  ASSERT_TRUE(r.transport->write("hello"));
  char buf[16] = {};
  ASSERT_EQ(5, ::recv(peer, buf, sizeof buf, 0));
  EXPECT_EQ("hello", std::string(buf, 5));
  ASSERT_EQ(3, ::send(peer, "abc", 3, 0));
  EXPECT_EQ("abc", readSome(r.transport.get(), 3, 2.0));
  ::close(peer);
  EXPECT_TRUE(seesLoss(r.transport.get()));
  EXPECT_EQ("peer closed the connection",
            static_cast<TcpTransport*>(r.transport.get())->lastError());
  ::close(ls);

  // Nobody listening any more: open fails and says where.
  TransportResult gone = makeTransport("tcp://127.0.0.1:" + std::to_string(port));
  EXPECT_FALSE(gone.transport->open(&err));
  EXPECT_NE(std::string::npos, err.find("tcp:127.0.0.1:" + std::to_string(port))) << err;
}
