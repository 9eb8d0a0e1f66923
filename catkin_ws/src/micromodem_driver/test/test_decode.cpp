#include <gtest/gtest.h>

#include "micromodem_driver/protocol/can_packet.h"
#include "micromodem_driver/protocol/decode.h"
#include "test_util.h"

using namespace micromodem_driver::protocol;
using mmtest::withCs;

TEST(Decode, CstV6WithPyacommsNames) {
  const std::string line = withCs(
      "$CACST,6,0,20261212120006.123456,3,1500,25,600,150,250,-2,-1,10,4,1,1,0,0,3,1,0,190,15.5,"
      "14.2,0.0,-20.1,0,0.5,40,25000,5000");
  const std::string j = decodeLineToJson(line, DecodeOptions{});
  EXPECT_NE(std::string::npos, j.find("\"ok\":true")) << j;
  EXPECT_NE(std::string::npos, j.find("\"sentence\":\"CACST\""));
  EXPECT_NE(std::string::npos, j.find("\"version_number\":6"));
  EXPECT_NE(std::string::npos, j.find("\"toa\":1797076806.123456"));
  EXPECT_NE(std::string::npos, j.find("\"toa_mode\":3"));
  EXPECT_NE(std::string::npos, j.find("\"src\":1,\"dest\":0"));
  EXPECT_NE(std::string::npos, j.find("\"dop\":0.5"));
  EXPECT_NE(std::string::npos, j.find("\"bad_frames_num\":0"));
}

TEST(Decode, TimestampPrefixDatesTimeOfDayFields) {
  const std::string line = "1797076810.5 " + withCs("$CADRQ,120005,1,0,0,64,1");
  const std::string j = decodeLineToJson(line, DecodeOptions{});
  EXPECT_NE(std::string::npos, j.find("\"log_time\":1797076810.500000")) << j;
  EXPECT_NE(std::string::npos, j.find("\"time\":1797076805.000000")) << j;
  const std::string nodate = decodeLineToJson(withCs("$CADRQ,120005,1,0,0,64,1"), DecodeOptions{});
  EXPECT_NE(std::string::npos, nodate.find("\"time\":43205.000000")) << nodate;
  EXPECT_NE(std::string::npos, nodate.find("\"time_date_unknown\":true"));
}

TEST(Decode, XstTimeAndErrors) {
  const std::string x = decodeLineToJson(
      withCs("$CAXST,6,20261212,120006.250000,3,0,200,4000,25000,1,1,0,0,1,1,3,64"),
      DecodeOptions{});
  EXPECT_NE(std::string::npos, x.find("\"time\":1797076806.250000")) << x;
  const std::string bad = decodeLineToJson("$CACYC,0,1,0,1,0,1*00", DecodeOptions{});
  EXPECT_EQ("{\"ok\":false,\"error\":\"checksum_mismatch\"}", bad);
  const std::string count = decodeLineToJson(withCs("$CACYC,0,1,0,1,0"), DecodeOptions{});
  EXPECT_NE(std::string::npos, count.find("\"ok\":false")) << count;
  EXPECT_NE(std::string::npos, count.find("wrong field count")) << count;
  const std::string garbage = decodeLineToJson("\x01\x02\xff", DecodeOptions{});
  EXPECT_NE(std::string::npos, garbage.find("\"ok\":false")) << garbage;
  const std::string ts = decodeLineToJson("12x3 $CACYC", DecodeOptions{});
  EXPECT_EQ("{\"ok\":false,\"error\":\"bad_timestamp\"}", ts);
  // A stamped line that fails keeps its stamp.
  const std::string stamped =
      decodeLineToJson("1797076810.5 $CACYC,0,1,0,1,0,1*00", DecodeOptions{});
  EXPECT_EQ("{\"ok\":false,\"log_time\":1797076810.500000,\"error\":\"checksum_mismatch\"}",
            stamped);
}

TEST(Decode, UnknownPassThrough) {
  const std::string j = decodeLineToJson(
      "$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6A", DecodeOptions{});
  EXPECT_NE(std::string::npos, j.find("\"sentence\":\"GPRMC\",\"passthrough\":true")) << j;
}

TEST(Decode, CanPacketInsideRxdAndOversize) {
  const CanPacket p = makeCanPacket(1, 7, 1797076806.0, 39.25, -76.5, 1.5, kFlagPositionValid, 3);
  const std::string j =
      decodeLineToJson(withCs("$CARXD,1,0,0,1," + toHex(encodeCanPacket(p))), DecodeOptions{});
  EXPECT_NE(std::string::npos, j.find("\"can\":{\"version\":1,\"src\":1,\"seq\":7,"
                                      "\"tol\":1797076806.000000,\"lat\":39.2500000"))
      << j;
  const std::string plain = decodeLineToJson(withCs("$CARXD,1,0,0,1,CA01"), DecodeOptions{});
  EXPECT_EQ(std::string::npos, plain.find("\"can\"")) << plain;
  const std::string big = decodeLineToJson("$" + std::string(2000, 'A'), DecodeOptions{});
  EXPECT_EQ("{\"ok\":false,\"error\":\"too_long\"}", big);
}
