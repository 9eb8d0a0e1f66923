// The line framer against hand-counted byte streams.
#include <gtest/gtest.h>

#include "marine_io/line_framer.h"

using namespace marine_io;

TEST(LineFramer, ReassemblesSplitLinesOnCrOrLf) {
  LineFramer fr;
  std::vector<std::string> out;
  const std::string a = "$CACFG,SRC,1*33\r\n$CAREV,";
  fr.push(a.data(), a.size(), &out);
  ASSERT_EQ(1u, out.size());
  EXPECT_EQ("$CACFG,SRC,1*33", out[0]);
  const std::string b = "000000,AUV,1.0*00\r";
  fr.push(b.data(), b.size(), &out);
  ASSERT_EQ(2u, out.size());
  EXPECT_EQ("$CAREV,000000,AUV,1.0*00", out[1]);
  EXPECT_EQ(2u, fr.stats().lines);
  EXPECT_EQ(a.size() + b.size(), fr.stats().bytes);
}

TEST(LineFramer, BytesOutsideALineAreGarbage) {
  LineFramer fr;
  std::vector<std::string> out;
  const std::string a = "xx\x01$ACK,9,0,0*5C\r\n\r\nnoise\n";
  fr.push(a.data(), a.size(), &out);
  ASSERT_EQ(1u, out.size());
  EXPECT_EQ("$ACK,9,0,0*5C", out[0]);
  EXPECT_EQ(3u + 5u, fr.stats().garbage_bytes);  // "xx\x01" and "noise"; line ends not counted
}

TEST(LineFramer, DollarRestartsALine) {
  LineFramer fr;
  std::vector<std::string> out;
  const std::string a = "$OSI,8080$ACK,9,0,0*5C\n";
  fr.push(a.data(), a.size(), &out);
  ASSERT_EQ(1u, out.size());
  EXPECT_EQ("$ACK,9,0,0*5C", out[0]);
  EXPECT_EQ(1u, fr.stats().restarted_lines);
}

TEST(LineFramer, OverlongLinesAreDroppedAndCounted) {
  LineFramer fr(16);
  std::vector<std::string> out;
  // 16 bytes ('$' included) pass, 17 do not; an overlong line cut by '$' counts as overlong.
  const std::string a = "$" + std::string(15, 'A') + "\n$" + std::string(16, 'B') + "\n$" +
                        std::string(40, 'C') + "$ACK*00\n";
  fr.push(a.data(), a.size(), &out);
  ASSERT_EQ(2u, out.size());
  EXPECT_EQ("$" + std::string(15, 'A'), out[0]);
  EXPECT_EQ("$ACK*00", out[1]);
  EXPECT_EQ(2u, fr.stats().overflow_lines);
  EXPECT_EQ(0u, fr.stats().restarted_lines);
}

TEST(LineFramer, ResetDropsThePartialLine) {
  LineFramer fr;
  std::vector<std::string> out;
  fr.push("$CAREV,12", 9, &out);
  fr.reset();
  fr.push("\n", 1, &out);
  EXPECT_TRUE(out.empty());
}

TEST(LineFramer, EveryByteValueIsSurvivable) {
  LineFramer fr(64);
  std::vector<std::string> out;
  std::string junk;
  for (int i = 0; i < 256; ++i) junk.push_back(static_cast<char>(i));
  fr.push(junk.data(), junk.size(), &out);
  const std::string good = "\n$CACFG,SRC,1*33\n";
  fr.push(good.data(), good.size(), &out);
  ASSERT_EQ(1u, out.size());
  EXPECT_EQ("$CACFG,SRC,1*33", out[0]);
  // Bytes 0-35 before the first "$" minus CR and LF are garbage; "$" (36) opens a line far
  // over 64 bytes that no line end closes before the next one.
  EXPECT_EQ(34u, fr.stats().garbage_bytes);
  EXPECT_EQ(1u, fr.stats().overflow_lines);
}
