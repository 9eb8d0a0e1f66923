#include <gtest/gtest.h>

#include <cmath>

#include <cstring>

#include "micromodem_driver/protocol/can_packet.h"

using namespace micromodem_driver::protocol;

TEST(Crc32, StandardCheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(0xCBF43926u, crc32(reinterpret_cast<const uint8_t*>(s), std::strlen(s)));
}

namespace {
CanPacket sample() {
  return makeCanPacket(1, 513, 1797076806.0, 39.2904321, -76.6122222, 1.25,
                       kFlagPositionValid | kFlagPpsSynced | kFlagUtcGood | kFlagDepthValid, 3);
}
}  // namespace

TEST(CanPacket, LayoutMatchesReadme) {
  const std::vector<uint8_t> b = encodeCanPacket(sample());
  ASSERT_EQ(64u, b.size());
  EXPECT_EQ(0xCA, b[0]);
  EXPECT_EQ(1, b[1]);
  EXPECT_EQ(1, b[2]);
  EXPECT_EQ(0x17, b[3]);
  EXPECT_EQ(0x01, b[4]);  // seq 513 little-endian
  EXPECT_EQ(0x02, b[5]);
  EXPECT_EQ(3, b[6]);
  int64_t tol = 0;
  for (int i = 0; i < 8; ++i) tol |= static_cast<int64_t>(b[8 + i]) << (8 * i);
  EXPECT_EQ(1797076806000000LL, tol);
  int32_t lat = 0;
  for (int i = 0; i < 4; ++i) lat |= static_cast<int32_t>(b[16 + i]) << (8 * i);
  EXPECT_EQ(392904321, lat);
  int32_t depth = 0;
  for (int i = 0; i < 4; ++i) depth |= static_cast<int32_t>(b[24 + i]) << (8 * i);
  EXPECT_EQ(1250, depth);
  for (int i = 30; i < 60; ++i) EXPECT_EQ(0, b[i]) << "reserved byte " << i;
  uint32_t crc = 0;
  for (int i = 0; i < 4; ++i) crc |= static_cast<uint32_t>(b[60 + i]) << (8 * i);
  EXPECT_EQ(crc32(b.data(), 60), crc);
}

TEST(CanPacket, RoundTrip) {
  const CanPacket p = sample();
  CanPacket q;
  ASSERT_EQ(CanError::kNone, decodeCanPacket(encodeCanPacket(p), &q));
  EXPECT_EQ(p.seq, q.seq);
  EXPECT_EQ(p.tol_us, q.tol_us);
  EXPECT_DOUBLE_EQ(1797076806.0, q.tolSec());
  EXPECT_NEAR(39.2904321, q.latDeg(), 1e-9);
  EXPECT_NEAR(-76.6122222, q.lonDeg(), 1e-9);
  EXPECT_NEAR(1.25, q.depthM(), 1e-9);
  EXPECT_EQ(p.flags, q.flags);
  EXPECT_EQ(3, q.clock_mode);
}

TEST(CanPacket, EverySingleByteAndBitCorruptionIsCaught) {
  const std::vector<uint8_t> good = encodeCanPacket(sample());
  CanPacket q;
  for (std::size_t i = 0; i < good.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      std::vector<uint8_t> bad = good;
      bad[i] ^= static_cast<uint8_t>(1u << bit);
      EXPECT_NE(CanError::kNone, decodeCanPacket(bad, &q)) << "byte " << i << " bit " << bit;
    }
  }
}

TEST(CanPacket, StructuralRejections) {
  std::vector<uint8_t> b = encodeCanPacket(sample());
  CanPacket q;
  EXPECT_EQ(CanError::kSize, decodeCanPacket(std::vector<uint8_t>(b.begin(), b.end() - 1), &q));
  std::vector<uint8_t> longer = b;
  longer.push_back(0);
  EXPECT_EQ(CanError::kSize, decodeCanPacket(longer, &q));
  EXPECT_EQ(CanError::kSize, decodeCanPacket({}, &q));
  b[0] = 0x00;
  EXPECT_EQ(CanError::kMagic, decodeCanPacket(b, &q));
  CanPacket v2 = sample();
  v2.version = 2;
  EXPECT_EQ(CanError::kVersion, decodeCanPacket(encodeCanPacket(v2), &q));
  // CRC-valid but impossible latitude.
  CanPacket bad_lat = sample();
  bad_lat.lat_e7 = 910000000;
  EXPECT_EQ(CanError::kRange, decodeCanPacket(encodeCanPacket(bad_lat), &q));
}

TEST(CanPacket, NonFinitePositionClearsFlag) {
  const CanPacket p = makeCanPacket(1, 0, 1797076806.0, std::nan(""), 0.0, 1.0,
                                    kFlagPositionValid | kFlagDepthValid, 3);
  EXPECT_EQ(0, p.flags & kFlagPositionValid);
  EXPECT_EQ(0, p.lat_e7);
}
