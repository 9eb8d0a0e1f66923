// Checksum, framing and unframing. Expected checksums are published ones (the NMEA-0183
// reference's $GPRMC/$GPGGA examples) or protocols.md examples checked by hand with XOR.
#include <gtest/gtest.h>

#include "marine_io/nmea.h"

using namespace marine_io;

TEST(Checksum, MatchesPublishedExamples) {
  EXPECT_EQ(0x6A, checksum("GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W"));
  EXPECT_EQ(0x47, checksum("GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"));
  EXPECT_EQ(0x5F, checksum("OSD,G,C,S,P,,,,"));
  EXPECT_EQ(0x78, checksum("C82.8P-3.89R-2.63T20.3D3.2"));
  EXPECT_EQ(0x5C, checksum("ACK,9,0,0"));
  EXPECT_EQ(0, checksum(""));
}

TEST(Frame, UpperCaseChecksumNoLineEnd) {
  EXPECT_EQ("$OSD,G,C,S,P,,,,*5F", frame("OSD,G,C,S,P,,,,"));
  EXPECT_EQ("$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6A",
            frame("GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W"));
  // A checksum below 0x10 keeps its leading zero.
  EXPECT_EQ("$OPI,87.0,500.0,-45.0,24.50,-1.80,300,D,0*0E",
            frame("OPI,87.0,500.0,-45.0,24.50,-1.80,300,D,0"));
}

TEST(Unframe, AcceptsGoodLowerCaseHexAndSurroundingWhitespace) {
  auto u = unframe("$ACK,9,0,0*5C\r\n", true);
  EXPECT_EQ(FrameError::kOk, u.error);
  EXPECT_EQ("ACK,9,0,0", u.body);
  EXPECT_TRUE(u.had_checksum);
  EXPECT_EQ(FrameError::kOk, unframe("  $OSD,G,C,S,P,,,,*5f  ", true).error);
  auto bare = unframe("$ACK,9,0,0", false);
  EXPECT_EQ(FrameError::kOk, bare.error);
  EXPECT_FALSE(bare.had_checksum);
  EXPECT_EQ("ACK,9,0,0", bare.body);
}

TEST(Unframe, EveryErrorHasItsOwnStableName) {
  EXPECT_EQ(FrameError::kEmpty, unframe(" \r\n", false).error);
  EXPECT_EQ(FrameError::kNoDollar, unframe("ACK,9,0,0*5C", false).error);
  EXPECT_EQ(FrameError::kChecksumMismatch, unframe("$ACK,9,0,0*5D", false).error);
  EXPECT_EQ(FrameError::kBadChecksumField, unframe("$ACK,9,0,0*5", false).error);
  EXPECT_EQ(FrameError::kBadChecksumField, unframe("$ACK,9,0,0*5CX", false).error);
  EXPECT_EQ(FrameError::kBadChecksumField, unframe("$ACK,9,0,0*4G", false).error);
  EXPECT_EQ(FrameError::kMissingChecksum, unframe("$ACK,9,0,0", true).error);
  EXPECT_EQ(FrameError::kBadCharacter, unframe(std::string("$ACK,9\x01,0,0"), false).error);
  EXPECT_EQ(FrameError::kBadCharacter, unframe("$ACK,9,\xC3\xA9,0", false).error);
  EXPECT_EQ(FrameError::kBadCharacter, unframe("$CACY$CACFG,SRC,1", false).error);
  EXPECT_EQ(FrameError::kTooLong,
            unframe("$" + std::string(kDefaultMaxLineLength, 'A'), false).error);
  EXPECT_EQ(FrameError::kOk,
            unframe("$" + std::string(kDefaultMaxLineLength - 1, 'A'), false).error);
  EXPECT_EQ(FrameError::kTooLong, unframe("$ABCDEFGH", false, 8).error);

  EXPECT_STREQ("ok", frameErrorName(FrameError::kOk));
  EXPECT_STREQ("empty", frameErrorName(FrameError::kEmpty));
  EXPECT_STREQ("no_dollar", frameErrorName(FrameError::kNoDollar));
  EXPECT_STREQ("too_long", frameErrorName(FrameError::kTooLong));
  EXPECT_STREQ("bad_checksum_field", frameErrorName(FrameError::kBadChecksumField));
  EXPECT_STREQ("checksum_mismatch", frameErrorName(FrameError::kChecksumMismatch));
  EXPECT_STREQ("missing_checksum", frameErrorName(FrameError::kMissingChecksum));
  EXPECT_STREQ("bad_character", frameErrorName(FrameError::kBadCharacter));
  EXPECT_STREQ("bad_identifier", frameErrorName(FrameError::kBadIdentifier));
}

TEST(Hex, RoundTripAndRejects) {
  EXPECT_EQ(0, hexValue('0'));
  EXPECT_EQ(10, hexValue('a'));
  EXPECT_EQ(15, hexValue('F'));
  EXPECT_EQ(-1, hexValue('G'));
  const std::vector<uint8_t> b = {0x00, 0x7F, 0x80, 0xCA, 0xFF};
  EXPECT_EQ("007F80CAFF", toHex(b));
  std::vector<uint8_t> back;
  ASSERT_TRUE(fromHex("007f80caFF", &back));
  EXPECT_EQ(b, back);
  EXPECT_FALSE(fromHex("ABC", &back));
  EXPECT_FALSE(fromHex("0G", &back));
  ASSERT_TRUE(fromHex("", &back));
  EXPECT_TRUE(back.empty());
}
