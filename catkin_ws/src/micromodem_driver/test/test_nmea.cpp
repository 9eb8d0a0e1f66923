// The Micro-Modem sentence split on top of marine_io's framing (whose checksum, error names and
// line framer are tested in marine_io).
#include <gtest/gtest.h>

#include "micromodem_driver/protocol/nmea.h"

using namespace micromodem_driver::protocol;
using marine_io::FrameError;

TEST(Nmea, ParseGoodSentence) {
  NmeaSentence s;
  ASSERT_EQ(FrameError::kOk,
            parseNmea("$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6A", &s));
  EXPECT_EQ("GP", s.talker);
  EXPECT_EQ("RMC", s.type);
  ASSERT_EQ(11u, s.fields.size());
  EXPECT_EQ("123519", s.fields[0]);
  EXPECT_EQ("W", s.fields[10]);
  EXPECT_TRUE(s.had_checksum);
}

TEST(Nmea, LowerCaseChecksumAndTrailingWhitespaceAccepted) {
  NmeaSentence s;
  EXPECT_EQ(
      FrameError::kOk,
      parseNmea("$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6a\r\n", &s));
}

TEST(Nmea, Rejections) {
  NmeaSentence s;
  EXPECT_EQ(FrameError::kChecksumMismatch, parseNmea("$CACFG,SRC,1*00", &s));
  EXPECT_EQ(FrameError::kMissingChecksum, parseNmea("$CACFG,SRC,1", &s));
  EXPECT_EQ(FrameError::kOk, parseNmea("$CACFG,SRC,1", &s, false));
  EXPECT_EQ(FrameError::kNoDollar, parseNmea("CACFG,SRC,1*00", &s));
  EXPECT_EQ(FrameError::kEmpty, parseNmea("   ", &s));
  EXPECT_EQ(FrameError::kBadChecksumField, parseNmea("$CACFG,SRC,1*4", &s));
  EXPECT_EQ(FrameError::kBadChecksumField, parseNmea("$CACFG,SRC,1*4G", &s));
  EXPECT_EQ(FrameError::kBadCharacter, parseNmea(std::string("$CACFG,S\x01RC,1*00"), &s));
  EXPECT_EQ(FrameError::kTooLong, parseNmea("$CACFG,SRC,1", &s, false, 8));
  // The identifier rule is the modem's: 2 + 3..6 upper-case letters.
  EXPECT_EQ(FrameError::kBadIdentifier, parseNmea("$CA,1", &s, false));
  EXPECT_EQ(FrameError::kBadIdentifier, parseNmea("$CAcfg,1", &s, false));
  EXPECT_EQ(FrameError::kBadIdentifier, parseNmea("$CACFGXYZW,1", &s, false));
  EXPECT_EQ(FrameError::kBadIdentifier, parseNmea("$C82.8P-3.89R-2.63T20.3D3.2*78", &s));
}

TEST(Nmea, BuildRoundTrip) {
  const std::string line = buildNmea("CCCFG", {"SRC", "1"});
  NmeaSentence s;
  ASSERT_EQ(FrameError::kOk, parseNmea(line, &s));
  EXPECT_EQ("CCCFG", s.id());
  EXPECT_EQ((std::vector<std::string>{"SRC", "1"}), s.fields);
  EXPECT_EQ("$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6A",
            buildNmea("GPRMC", {"123519", "A", "4807.038", "N", "01131.000", "E", "022.4", "084.4",
                                "230394", "003.1", "W"}));
}
