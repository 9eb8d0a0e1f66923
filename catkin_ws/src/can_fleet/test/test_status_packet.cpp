// The status packet codec against its documented layout (docs/can_fleet_status_packet.md), the
// CRC's published check value, and each field's quantisation bound.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "can_fleet/core/status_packet.h"

namespace cf = can_fleet::core;

namespace {

constexpr double kPi = 3.14159265358979323846;
// 2026-12-25 12:00:00 UTC
constexpr double kNoon = 1798200000.0;

cf::StatusReport fullReport() {
  cf::StatusReport r;
  r.time_s = kNoon + 1234.5678;
  r.position_valid = true;
  r.east_m = 1234.56;
  r.north_m = -2345.67;
  r.ellipse_valid = true;
  r.sigma_major_m = 3.217;
  r.sigma_minor_m = 1.104;
  r.orientation_rad = 0.7;
  r.depth_valid = true;
  r.depth_m = 12.345;
  r.heading_valid = true;
  r.heading_rad = 4.5;
  r.speed_valid = true;
  r.speed_mps = 1.234;
  r.estimator = cf::Estimator::kCanDyn;
  r.initialized = true;
  r.diverged = false;
  r.ranges_used = 17;
  r.ranges_rejected = 3;
  r.helm = cf::HelmMode::kMission;
  r.backseat_commanding = true;
  r.battery_percent = 73;
  r.fault = cf::faultFromCode("Sle");
  r.seq = 200;
  return r;
}

cf::StatusBytes encode(const cf::StatusReport& r, uint8_t* clamped = nullptr) {
  cf::StatusBytes b{};
  EXPECT_EQ(cf::encodeStatus(r, &b, clamped), cf::StatusError::kNone);
  return b;
}

cf::StatusReport decode(const cf::StatusBytes& b, double ref = kNoon) {
  cf::StatusReport r;
  EXPECT_EQ(cf::decodeStatus(b.data(), b.size(), ref, &r), cf::StatusError::kNone);
  return r;
}

// Re-seal a packet edited by a test, as a sender of that content would.
void reseal(cf::StatusBytes* b) {
  const uint16_t crc = cf::crc16(b->data(), 30);
  (*b)[30] = static_cast<uint8_t>(crc);
  (*b)[31] = static_cast<uint8_t>(crc >> 8);
}

double angleDiff(double a, double b, double period) {
  double d = std::fmod(a - b, period);
  if (d > period / 2) d -= period;
  if (d < -period / 2) d += period;
  return std::abs(d);
}

}  // namespace

TEST(Crc16, PublishedCheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(cf::crc16(reinterpret_cast<const uint8_t*>(s), 9), 0x29B1);
}

TEST(StatusPacket, FitsTheSmallestModemFrame) {
  EXPECT_EQ(cf::kStatusPacketSize, 32u);  // rate 0 FH-FSK, one 32-byte frame (B.3)
  EXPECT_EQ(encode(fullReport()).size(), 32u);
}

TEST(StatusPacket, LayoutAsDocumented) {
  cf::StatusReport r;
  r.time_s = kNoon + 0.25;  // 12:00:00.250 -> 43200250 ms of the day
  r.position_valid = true;
  r.east_m = 1.0;    // 10 steps
  r.north_m = -0.1;  // -1 step: 0xFFFFFF
  r.depth_valid = true;
  r.depth_m = -0.04;  // -2 steps: 0xFFFE
  r.heading_valid = true;
  r.heading_rad = kPi;  // half a turn: 0x8000
  r.speed_valid = true;
  r.speed_mps = 1.0;  // 50 steps
  r.estimator = cf::Estimator::kCanKin;
  r.helm = cf::HelmMode::kNormal;
  r.initialized = true;
  r.ranges_used = 300;  // modulo 256: 44
  r.ranges_rejected = 5;
  r.battery_percent = cf::kBatteryUnknown;
  r.fault = cf::kFaultNone;
  r.seq = 7;
  const auto b = encode(r);
  EXPECT_EQ(b[0], 0xC5);
  EXPECT_EQ(b[1], 1);
  EXPECT_EQ(b[2], 0x01 | 0x04 | 0x08 | 0x10 | 0x20);  // position, depth, heading, speed, init
  EXPECT_EQ(b[3], 0x12);                              // helm N (1) << 4 | can_kin (2)
  const uint32_t ms = b[4] | (b[5] << 8) | (b[6] << 16) | (static_cast<uint32_t>(b[7]) << 24);
  EXPECT_EQ(ms, 43200250u);
  EXPECT_EQ(b[8], 10);
  EXPECT_EQ(b[9], 0);
  EXPECT_EQ(b[10], 0);
  EXPECT_EQ(b[11], 0xFF);
  EXPECT_EQ(b[12], 0xFF);
  EXPECT_EQ(b[13], 0xFF);
  EXPECT_EQ(b[19], 0xFE);
  EXPECT_EQ(b[20], 0xFF);
  EXPECT_EQ(b[21], 0x00);
  EXPECT_EQ(b[22], 0x80);
  EXPECT_EQ(b[23], 50);
  EXPECT_EQ(b[24], 44);
  EXPECT_EQ(b[25], 5);
  EXPECT_EQ(b[26], 255);
  EXPECT_EQ(b[27], 0);
  EXPECT_EQ(b[28], 7);
  EXPECT_EQ(b[29], 0);
  const uint16_t crc = static_cast<uint16_t>(b[30] | (b[31] << 8));
  EXPECT_EQ(crc, cf::crc16(b.data(), 30));
}

TEST(StatusPacket, RoundTripKeepsEveryField) {
  const cf::StatusReport in = fullReport();
  const cf::StatusReport out = decode(encode(in));
  EXPECT_TRUE(out.position_valid && out.ellipse_valid && out.depth_valid && out.heading_valid &&
              out.speed_valid);
  EXPECT_EQ(out.estimator, in.estimator);
  EXPECT_EQ(out.initialized, in.initialized);
  EXPECT_EQ(out.diverged, in.diverged);
  EXPECT_EQ(out.ranges_used, in.ranges_used);
  EXPECT_EQ(out.ranges_rejected, in.ranges_rejected);
  EXPECT_EQ(out.helm, in.helm);
  EXPECT_EQ(out.backseat_commanding, in.backseat_commanding);
  EXPECT_EQ(out.battery_percent, in.battery_percent);
  EXPECT_STREQ(cf::faultCode(out.fault), "Sle");
  EXPECT_EQ(out.seq, in.seq);
  EXPECT_EQ(out.clamped, 0);
}

// Every value inside its range comes back within half a step.
TEST(StatusPacket, QuantisationWithinHalfAStep) {
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> pos(-30000.0, 30000.0), sig(0.0, 600.0), ang(-10.0, 10.0),
      dep(-600.0, 600.0), spd(0.0, 5.0), tod(0.0, 86399.999);
  for (int i = 0; i < 5000; ++i) {
    cf::StatusReport r = fullReport();
    r.time_s = std::floor(kNoon / 86400.0) * 86400.0 + tod(rng);
    r.east_m = pos(rng);
    r.north_m = pos(rng);
    r.sigma_major_m = sig(rng);
    r.sigma_minor_m = r.sigma_major_m * std::uniform_real_distribution<double>(0, 1)(rng);
    r.orientation_rad = ang(rng);
    r.depth_m = dep(rng);
    r.heading_rad = ang(rng);
    r.speed_mps = spd(rng);
    const cf::StatusReport o = decode(encode(r), r.time_s);
    const double e = 1e-9;
    ASSERT_LE(std::abs(o.time_s - r.time_s), cf::kTimeStepS / 2 + 1e-6);
    ASSERT_LE(std::abs(o.east_m - r.east_m), cf::kPositionStepM / 2 + e);
    ASSERT_LE(std::abs(o.north_m - r.north_m), cf::kPositionStepM / 2 + e);
    ASSERT_LE(std::abs(o.sigma_major_m - r.sigma_major_m), cf::kSigmaStepM / 2 + e);
    ASSERT_LE(std::abs(o.sigma_minor_m - r.sigma_minor_m), cf::kSigmaStepM / 2 + e);
    ASSERT_LE(o.sigma_minor_m, o.sigma_major_m);
    // The axis is a line: orientation is modulo pi.
    ASSERT_LE(angleDiff(o.orientation_rad, r.orientation_rad, kPi),
              cf::kOrientationStepRad / 2 + e);
    ASSERT_GE(o.orientation_rad, 0.0);
    ASSERT_LT(o.orientation_rad, kPi);
    ASSERT_LE(std::abs(o.depth_m - r.depth_m), cf::kDepthStepM / 2 + e);
    ASSERT_LE(angleDiff(o.heading_rad, r.heading_rad, 2 * kPi), cf::kHeadingStepRad / 2 + e);
    ASSERT_LE(std::abs(o.speed_mps - r.speed_mps), cf::kSpeedStepMps / 2 + e);
  }
}

TEST(StatusPacket, SizeRefusals) {
  const auto b = encode(fullReport());
  cf::StatusReport out;
  EXPECT_EQ(cf::decodeStatus(b.data(), 31, kNoon, &out), cf::StatusError::kTruncated);
  EXPECT_EQ(cf::decodeStatus(b.data(), 0, kNoon, &out), cf::StatusError::kTruncated);
  uint8_t longer[33] = {};
  std::memcpy(longer, b.data(), 32);
  EXPECT_EQ(cf::decodeStatus(longer, 33, kNoon, &out), cf::StatusError::kOversize);
}

TEST(StatusPacket, ForeignMagicAndVersionRefused) {
  auto b = encode(fullReport());
  b[0] = 0xCA;  // a CAN packet's magic
  reseal(&b);
  cf::StatusReport out;
  EXPECT_EQ(cf::decodeStatus(b.data(), 32, kNoon, &out), cf::StatusError::kMagic);
  b = encode(fullReport());
  b[1] = 2;
  reseal(&b);
  EXPECT_EQ(cf::decodeStatus(b.data(), 32, kNoon, &out), cf::StatusError::kVersion);
}

// A CRC-16 detects every single-bit error (its generator has more than one term).
TEST(StatusPacket, EverySingleBitErrorRefused) {
  const auto good = encode(fullReport());
  cf::StatusReport out;
  out.seq = 99;
  for (std::size_t byte = 2; byte < 32; ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      auto b = good;
      b[byte] ^= static_cast<uint8_t>(1u << bit);
      ASSERT_EQ(cf::decodeStatus(b.data(), 32, kNoon, &out), cf::StatusError::kCrc)
          << byte << ":" << bit;
    }
  }
  EXPECT_EQ(out.seq, 99);  // nothing written on a refusal
}

TEST(StatusPacket, CrcValidButOutOfRangeRefused) {
  cf::StatusReport out;
  auto b = encode(fullReport());
  const uint32_t day_ms = 86400000u;
  for (int i = 0; i < 4; ++i) b[4 + i] = static_cast<uint8_t>(day_ms >> (8 * i));
  reseal(&b);
  EXPECT_EQ(cf::decodeStatus(b.data(), 32, kNoon, &out), cf::StatusError::kRange);
  b = encode(fullReport());
  b[16] = 0xFF;  // minor > major
  b[17] = 0xFF;
  reseal(&b);
  EXPECT_EQ(cf::decodeStatus(b.data(), 32, kNoon, &out), cf::StatusError::kRange);
  b = encode(fullReport());
  b[26] = 101;  // battery
  reseal(&b);
  EXPECT_EQ(cf::decodeStatus(b.data(), 32, kNoon, &out), cf::StatusError::kRange);
}

TEST(StatusPacket, OutOfRangeValuesSaturatedAndFlagged) {
  cf::StatusReport r = fullReport();
  r.sigma_major_m = 1000.0;
  r.sigma_minor_m = 800.0;
  r.depth_m = 1000.0;
  r.speed_mps = 9.0;
  r.battery_percent = 150;
  uint8_t clamped = 0;
  const cf::StatusReport o = decode(encode(r, &clamped));
  EXPECT_EQ(clamped, cf::kClampSigma | cf::kClampDepth | cf::kClampSpeed | cf::kClampBattery);
  EXPECT_EQ(o.clamped, clamped);
  EXPECT_NEAR(o.sigma_major_m, cf::kSigmaMaxM, 1e-9);
  EXPECT_NEAR(o.sigma_minor_m, cf::kSigmaMaxM, 1e-9);
  EXPECT_NEAR(o.depth_m, cf::kDepthMaxM, 1e-9);
  EXPECT_NEAR(o.speed_mps, cf::kSpeedMaxMps, 1e-9);
  EXPECT_EQ(o.battery_percent, 100);
  r = fullReport();
  r.speed_mps = -0.5;
  EXPECT_EQ(decode(encode(r, &clamped)).speed_mps, 0.0);
  EXPECT_EQ(clamped, cf::kClampSpeed);
}

TEST(StatusPacket, PositionBeyondRangeSentAsNotValid) {
  cf::StatusReport r = fullReport();
  r.east_m = cf::kPositionMaxM + 1.0;
  uint8_t clamped = 0;
  const auto b = encode(r, &clamped);
  const cf::StatusReport o = decode(b);
  EXPECT_FALSE(o.position_valid);
  EXPECT_EQ(clamped, cf::kClampPosition);
  for (int i = 8; i < 14; ++i) EXPECT_EQ(b[i], 0) << i;
  r.east_m = cf::kPositionMaxM - 0.01;  // the largest carried
  EXPECT_TRUE(decode(encode(r)).position_valid);
}

TEST(StatusPacket, NotFiniteNeverEncodedAsANumber) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  cf::StatusReport r = fullReport();
  r.east_m = nan;
  r.sigma_minor_m = inf;
  r.depth_m = nan;
  r.heading_rad = -inf;
  r.speed_mps = nan;
  const auto b = encode(r);
  const cf::StatusReport o = decode(b);
  EXPECT_FALSE(o.position_valid);
  EXPECT_FALSE(o.ellipse_valid);
  EXPECT_FALSE(o.depth_valid);
  EXPECT_FALSE(o.heading_valid);
  EXPECT_FALSE(o.speed_valid);
  for (int i = 8; i < 24; ++i) EXPECT_EQ(b[i], 0) << i;
  EXPECT_EQ(b[2] & 0x1F, 0);
  // The health is still carried.
  EXPECT_TRUE(o.initialized);
  EXPECT_EQ(o.ranges_used, 17u);
  // A report's time is what the packet refers to: without one there is no packet.
  cf::StatusBytes untouched{};
  untouched[0] = 42;
  r.time_s = nan;
  EXPECT_EQ(cf::encodeStatus(r, &untouched), cf::StatusError::kBadTime);
  r.time_s = -1.0;
  EXPECT_EQ(cf::encodeStatus(r, &untouched), cf::StatusError::kBadTime);
  EXPECT_EQ(untouched[0], 42);
}

TEST(StatusPacket, MinorAboveMajorIsNoEllipse) {
  cf::StatusReport r = fullReport();
  r.sigma_minor_m = r.sigma_major_m + 1.0;
  EXPECT_FALSE(decode(encode(r)).ellipse_valid);
}

TEST(TimeOfDay, NearestDayToTheReceiver) {
  const double midnight = std::floor(kNoon / 86400.0) * 86400.0 + 86400.0;
  // Sent 0.1 s before midnight, received 10 s after: yesterday's time of day.
  EXPECT_NEAR(cf::resolveTimeOfDay(86399.9, midnight + 10.0), midnight - 0.1, 1e-6);
  // Sent 5 s after midnight, received (by a fast receiver clock) 1 s before it.
  EXPECT_NEAR(cf::resolveTimeOfDay(5.0, midnight - 1.0), midnight + 5.0, 1e-6);
  EXPECT_NEAR(cf::resolveTimeOfDay(43200.0, kNoon + 3600.0), kNoon, 1e-6);
  // Through the codec, across midnight.
  cf::StatusReport r = fullReport();
  r.time_s = midnight - 0.25;
  EXPECT_NEAR(decode(encode(r), midnight + 20.0).time_s, midnight - 0.25, 1e-6);
  // 0.0004 s before midnight rounds to the next day's 00:00:00.000.
  r.time_s = midnight - 0.0004;
  EXPECT_NEAR(decode(encode(r), midnight).time_s, midnight, 1e-6);
}

TEST(Ranges, CountsBetweenReportsAcrossTheWrap) {
  EXPECT_EQ(cf::rangesSince(250, 4), 10u);
  EXPECT_EQ(cf::rangesSince(4, 4), 0u);
  EXPECT_EQ(cf::rangesSince(0, 255), 255u);
}

TEST(Names, RoundTripAndUnknowns) {
  for (const char* n : {"can_dyn", "can_kin", "can_kin_dvl", "can_dyn_dvl", "dr"}) {
    EXPECT_STREQ(cf::estimatorName(cf::estimatorFromName(n)), n);
  }
  EXPECT_EQ(cf::estimatorFromName("ekf9"), cf::Estimator::kUnknown);
  for (const char* c : {"N", "S", "P", "M", "mP", "A", "W"}) {
    EXPECT_STREQ(cf::helmModeCode(cf::helmModeFromCode(c)), c);
  }
  EXPECT_EQ(cf::helmModeFromCode("Mp"), cf::HelmMode::kManualParking);
  EXPECT_EQ(cf::helmModeFromCode("Z"), cf::HelmMode::kOther);
  EXPECT_EQ(cf::helmModeFromCode(""), cf::HelmMode::kUnknown);
  for (const char* c : {"N", "Sop", "Stl", "Sle", "Sfp", "Sed", "Sup", "Srp", "Snd", "Snc", "Spw",
                        "Sti", "E", "Stf"}) {
    EXPECT_STREQ(cf::faultCode(cf::faultFromCode(c)), c);
  }
  EXPECT_EQ(cf::faultFromCode("Sxx"), cf::kFaultOther);
  EXPECT_STREQ(cf::faultCode(cf::faultFromCode("")), "");
  EXPECT_STREQ(cf::statusErrorName(cf::StatusError::kCrc), "crc");
}
