// The driver thread fed by a timestamped log (marine_io's replay): the same path as a serial
// port, with the file's times, and no writes.
#include <gtest/gtest.h>

#include <mutex>

#include "iver3_interface/driver/frontseat_driver.h"
#include "marine_io/replay.h"
#include "marine_io/testing/wait_for.h"

using namespace iver3_interface::protocol;
using namespace iver3_interface::driver;

using marine_io::testing::waitFor;

TEST(Replay, TimestampedFileGoesThroughTheSamePath) {
  std::vector<std::pair<double, SentenceType>> got;
  std::mutex mu;
  FrontseatDriver::Callbacks cb;
  cb.on_rx = [&](const ParseResult& r, const std::string&, double t) {
    std::lock_guard<std::mutex> l(mu);
    got.emplace_back(t, r.type);
  };
  DriverConfig dc;
  dc.silence_reconnect_s = 0.0;
  marine_io::ReplayOptions ro;
  ro.rate = 0.0;  // as fast as possible
  FrontseatDriver d(
      dc, std::make_unique<marine_io::ReplayTransport>(TEST_DATA_DIR "/replay_sample.txt", ro),
      [](const HelmRequest&) { return OmpCommand{}; }, cb);
  d.start();
  ASSERT_TRUE(waitFor([&] { return d.status().finished; }, 5.0));
  d.stop();
  // 9 lines, but "garbage line" has no '$': the byte framer drops it, as on a serial line.
  ASSERT_EQ(got.size(), 8u);
  EXPECT_DOUBLE_EQ(got[0].first, 1559743387.00);
  EXPECT_EQ(got[0].second, SentenceType::kOsi);
  EXPECT_DOUBLE_EQ(got[1].first, 1559743387.02);
  EXPECT_EQ(got[1].second, SentenceType::kCompass);
  const auto st = d.status();
  EXPECT_EQ(st.tx_lines, 0u);  // replay never writes
  EXPECT_GE(st.framer_garbage_bytes, 12u);
  EXPECT_EQ(st.rx_errors.at("checksum_mismatch"), 1u);
  HelmRequest r;
  EXPECT_EQ(d.submit(r).reason, "transport_read_only");
}

// The same log opened through the transport factory, as the glue opens it.
TEST(Replay, OpenedFromAUrlThroughTheFactory) {
  std::mutex mu;
  std::vector<double> stamps;
  FrontseatDriver::Callbacks cb;
  cb.on_rx = [&](const ParseResult&, const std::string&, double t) {
    std::lock_guard<std::mutex> l(mu);
    stamps.push_back(t);
  };
  DriverConfig dc;
  dc.silence_reconnect_s = 0.0;
  std::string err;
  ASSERT_TRUE(marine_io::parseTransportUrl("replay://" TEST_DATA_DIR "/replay_sample.txt?rate=0",
                                           &dc.transport, &err))
      << err;
  auto d = FrontseatDriver::create(
      dc, [](const HelmRequest&) { return OmpCommand{}; }, cb, &err);
  ASSERT_TRUE(d) << err;
  EXPECT_EQ("replay:" TEST_DATA_DIR "/replay_sample.txt", d->status().transport);
  d->start();
  ASSERT_TRUE(waitFor([&] { return d->status().finished; }, 5.0));
  d->stop();
  std::lock_guard<std::mutex> l(mu);
  ASSERT_EQ(8u, stamps.size());
  EXPECT_DOUBLE_EQ(1559743387.00, stamps[0]);

  dc.transport = marine_io::TransportOptions();  // serial without a device
  EXPECT_FALSE(FrontseatDriver::create(
      dc, [](const HelmRequest&) { return OmpCommand{}; }, cb, &err));
  EXPECT_NE(std::string::npos, err.find("device path")) << err;
}
