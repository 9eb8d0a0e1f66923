// The driver thread fed by a timestamped log (marine_io's replay): the same path as a serial
// port, with the file's times, and no writes.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <mutex>
#include <thread>

#include "iver3_interface/driver/frontseat_driver.h"
#include "marine_io/replay.h"

using namespace iver3_interface::protocol;
using namespace iver3_interface::driver;

namespace {
bool waitFor(const std::function<bool()>& cond, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (cond()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return cond();
}
}  // namespace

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
