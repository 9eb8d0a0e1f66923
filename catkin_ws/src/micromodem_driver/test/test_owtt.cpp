#include <gtest/gtest.h>

#include <cmath>

#include "micromodem_driver/protocol/owtt.h"

using namespace micromodem_driver::protocol;

namespace {
constexpr double kTol = 1797076806.0;  // a whole UTC second, as SNV launches
const ClockStatus kSynced{true, true};
const ClockStatus kPpsOnly{true, false};
const ClockStatus kNoPps{false, true};
}  // namespace

TEST(ClockMode, LegacyAndBitfield) {
  EXPECT_FALSE(decodeClockMode(0, ClockModeFormat::kLegacy).pps_synced);
  EXPECT_TRUE(decodeClockMode(1, ClockModeFormat::kLegacy).utc_good);
  EXPECT_FALSE(decodeClockMode(1, ClockModeFormat::kLegacy).pps_synced);
  EXPECT_TRUE(decodeClockMode(2, ClockModeFormat::kLegacy).pps_synced);
  EXPECT_FALSE(decodeClockMode(2, ClockModeFormat::kLegacy).utc_good);
  EXPECT_TRUE(decodeClockMode(3, ClockModeFormat::kLegacy).pps_synced);
  EXPECT_TRUE(decodeClockMode(3, ClockModeFormat::kLegacy).utc_good);
  // MM2 bit field: PPS source EXT (3) in bits 2-4, RTC source user command (2) in bits 0-1.
  const ClockStatus b = decodeClockMode((3 << 2) | 2, ClockModeFormat::kBitfield);
  EXPECT_TRUE(b.pps_synced);
  EXPECT_TRUE(b.utc_good);
  EXPECT_FALSE(decodeClockMode((1 << 2) | 1, ClockModeFormat::kBitfield).pps_synced);
  EXPECT_FALSE(decodeClockMode((3 << 2) | 1, ClockModeFormat::kBitfield).utc_good);
  EXPECT_FALSE(decodeClockMode(-1, ClockModeFormat::kLegacy).pps_synced);
}

TEST(Owtt, DirectWhenUtcGood) {
  double tt = 0;
  OwttParams p;
  ASSERT_EQ(OwttError::kNone, resolveTravelTime(kTol, kTol + 0.6667, kTol + 0.8, kSynced, p, &tt));
  EXPECT_NEAR(0.6667, tt, 1e-6);
}

TEST(Owtt, WholeSecondFromHostWhenModemUtcBad) {
  OwttParams p;
  p.host_rx_latency_s = 0.1;
  double tt = 0;
  // Modem whole seconds are 37 s wrong (clock mode 2), fraction is PPS-true.
  ASSERT_EQ(OwttError::kNone,
            resolveTravelTime(kTol, kTol + 37.0 + 0.6667, kTol + 0.6667 + 0.12, kPpsOnly, p, &tt));
  EXPECT_NEAR(0.6667, tt, 1e-6);
  // Beyond one second (range > 1500 m): goby's fractional-only answer would be 0.3.
  ASSERT_EQ(OwttError::kNone,
            resolveTravelTime(kTol, kTol - 5.0 + 2.3, kTol + 2.3 + 0.1, kPpsOnly, p, &tt));
  EXPECT_NEAR(2.3, tt, 1e-6);
  // Host 0.4 s late still resolves; 0.5 s late lands between candidates and is refused.
  ASSERT_EQ(OwttError::kNone,
            resolveTravelTime(kTol, kTol + 2.3, kTol + 2.3 + 0.1 + 0.4, kPpsOnly, p, &tt));
  EXPECT_NEAR(2.3, tt, 1e-6);
  EXPECT_EQ(OwttError::kAmbiguous,
            resolveTravelTime(kTol, kTol + 2.3, kTol + 2.3 + 0.1 + 0.5, kPpsOnly, p, &tt));
  // Fraction near the second boundary: 0.999 s and 1.001 s must not be confused.
  ASSERT_EQ(OwttError::kNone,
            resolveTravelTime(kTol, kTol + 0.999, kTol + 1.001 + 0.1, kPpsOnly, p, &tt));
  EXPECT_NEAR(0.999, tt, 1e-6);
  ASSERT_EQ(OwttError::kNone,
            resolveTravelTime(kTol, kTol + 1.001, kTol + 0.999 + 0.1, kPpsOnly, p, &tt));
  EXPECT_NEAR(1.001, tt, 1e-6);
}

TEST(Owtt, ClockModeRejectionAndLimits) {
  OwttParams p;
  double tt = 0;
  // Not strict by default: an unsynced receiver is the engine's to inflate (test_clock_sync).
  EXPECT_FALSE(p.require_pps);
  p.require_pps = true;
  EXPECT_EQ(OwttError::kNotPpsSynced,
            resolveTravelTime(kTol, kTol + 0.5, kTol + 0.6, kNoPps, p, &tt));
  p.require_utc_good = true;
  EXPECT_EQ(OwttError::kUtcBad, resolveTravelTime(kTol, kTol + 0.5, kTol + 0.6, kPpsOnly, p, &tt));
  p.require_utc_good = false;
  EXPECT_EQ(OwttError::kOutOfRange,
            resolveTravelTime(kTol, kTol - 0.2, kTol - 0.1, kSynced, p, &tt));
  EXPECT_EQ(OwttError::kOutOfRange,
            resolveTravelTime(kTol, kTol + 8.0, kTol + 8.1, kSynced, p, &tt));
  EXPECT_EQ(OwttError::kNotFinite,
            resolveTravelTime(std::nan(""), kTol + 0.5, kTol + 0.6, kSynced, p, &tt));
  p.require_pps = false;
  EXPECT_EQ(OwttError::kNone, resolveTravelTime(kTol, kTol + 0.5, kTol + 0.6, kNoPps, p, &tt));
}

TEST(Doppler, SignConvention) {
  // Default: positive modem Doppler = closing = range shrinking = negative range-rate.
  EXPECT_DOUBLE_EQ(-1.2, dopplerToRangeRate(1.2, true));
  EXPECT_DOUBLE_EQ(0.7, dopplerToRangeRate(-0.7, true));
  EXPECT_DOUBLE_EQ(1.2, dopplerToRangeRate(1.2, false));
}
