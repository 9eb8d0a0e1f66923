#include <gtest/gtest.h>

#include "micromodem_driver/protocol/nmea.h"

using namespace micromodem_driver::protocol;

// Published NMEA-0183 examples with their checksums (gpsd / NMEA reference documents).
TEST(Nmea, ChecksumMatchesPublishedExamples) {
  EXPECT_EQ(0x6A, nmeaChecksum("GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W"));
  EXPECT_EQ(0x47, nmeaChecksum("GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"));
}

TEST(Nmea, ParseGoodSentence) {
  NmeaSentence s;
  ASSERT_EQ(FrameError::kNone,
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
      FrameError::kNone,
      parseNmea("$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6a\r\n", &s));
}

TEST(Nmea, Rejections) {
  NmeaSentence s;
  EXPECT_EQ(FrameError::kBadChecksum, parseNmea("$CACFG,SRC,1*00", &s));
  EXPECT_EQ(FrameError::kNoChecksum, parseNmea("$CACFG,SRC,1", &s));
  EXPECT_EQ(FrameError::kNone, parseNmea("$CACFG,SRC,1", &s, false));
  EXPECT_EQ(FrameError::kNoStart, parseNmea("CACFG,SRC,1*00", &s));
  EXPECT_EQ(FrameError::kEmpty, parseNmea("   ", &s));
  EXPECT_EQ(FrameError::kMalformed, parseNmea("$CACFG,SRC,1*4", &s));
  EXPECT_EQ(FrameError::kMalformed, parseNmea("$CACFG,SRC,1*4G", &s));
  EXPECT_EQ(FrameError::kMalformed, parseNmea("$CA,1", &s, false));
  EXPECT_EQ(FrameError::kBinaryGarbage, parseNmea(std::string("$CACFG,S\x01RC,1*00"), &s));
}

TEST(Nmea, BuildRoundTrip) {
  const std::string line = buildNmea("CCCFG", {"SRC", "1"});
  NmeaSentence s;
  ASSERT_EQ(FrameError::kNone, parseNmea(line, &s));
  EXPECT_EQ("CCCFG", s.id());
  EXPECT_EQ((std::vector<std::string>{"SRC", "1"}), s.fields);
  EXPECT_EQ("$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6A",
            buildNmea("GPRMC", {"123519", "A", "4807.038", "N", "01131.000", "E", "022.4", "084.4",
                                "230394", "003.1", "W"}));
}

TEST(Framer, SplitsOnCrAndLfAndKeepsPartialAcrossFeeds) {
  LineFramer f;
  std::vector<std::string> out;
  const std::string a = "$CACFG,SRC,1*33\r\n$CAREV,";
  f.feed(a.data(), a.size(), &out);
  ASSERT_EQ(1u, out.size());
  const std::string b = "000000,AUV,1.0*00\r";
  f.feed(b.data(), b.size(), &out);
  ASSERT_EQ(2u, out.size());
  EXPECT_EQ("$CAREV,000000,AUV,1.0*00", out[1]);
  EXPECT_EQ(2u, f.stats().lines);
}

TEST(Framer, GarbageOversizeAndPartialAreCountedNotFatal) {
  LineFramer f(64);
  std::vector<std::string> out;
  std::string junk;
  for (int i = 0; i < 256; ++i) junk.push_back(static_cast<char>(i));
  f.feed(junk.data(), junk.size(), &out);
  const std::string big = "$" + std::string(200, 'A') + "\n";
  f.feed(big.data(), big.size(), &out);
  const std::string partial = "$CACY$CACFG,SRC,1*33\n";
  f.feed(partial.data(), partial.size(), &out);
  ASSERT_EQ(1u, out.size());
  EXPECT_EQ("$CACFG,SRC,1*33", out[0]);
  EXPECT_EQ(1u, f.stats().oversize);
  EXPECT_GE(f.stats().binary_garbage, 1u);
  EXPECT_GE(f.stats().partial, 1u);
}
