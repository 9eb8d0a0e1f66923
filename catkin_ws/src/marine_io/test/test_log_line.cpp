// The timestamped log format: one rule (log_line.h) for replay and decode_log.
#include <gtest/gtest.h>

#include "marine_io/log_line.h"

using namespace marine_io;
using Kind = LogLine::Kind;

TEST(LogLine, StampedAndBareRecords) {
  auto l = parseLogLine("1797076806.500000 $CACFG,SRC,1*33\r\n");
  EXPECT_EQ(Kind::kSentence, l.kind);
  ASSERT_TRUE(l.stamp_s);
  EXPECT_DOUBLE_EQ(1797076806.5, *l.stamp_s);
  EXPECT_EQ("$CACFG,SRC,1*33", l.text);
  auto tab = parseLogLine("  1559743387\t $C82.8P-3.89R-2.63T20.3D3.2*78 ");
  EXPECT_EQ(Kind::kSentence, tab.kind);
  EXPECT_DOUBLE_EQ(1559743387.0, *tab.stamp_s);
  EXPECT_EQ("$C82.8P-3.89R-2.63T20.3D3.2*78", tab.text);
  auto bare = parseLogLine("$ACK,9,0,0*5C");
  EXPECT_EQ(Kind::kSentence, bare.kind);
  EXPECT_FALSE(bare.stamp_s);
  EXPECT_EQ("$ACK,9,0,0*5C", bare.text);
  // Not a sentence, but a record: the protocol parser rejects it (and counts it).
  auto junk = parseLogLine("\x01\x02 garbage");
  EXPECT_EQ(Kind::kSentence, junk.kind);
  EXPECT_FALSE(junk.stamp_s);
}

TEST(LogLine, BlankCommentAndBadStamps) {
  EXPECT_EQ(Kind::kBlank, parseLogLine(" \r").kind);
  EXPECT_EQ(Kind::kComment, parseLogLine("# recorded by modem_sim").kind);
  for (const char* bad : {"12x3 $CACYC", "1797076806.5", "1797076806.5   ", "9e99 $CACYC",
                          "8000000000 $CACYC", "1797076806.5.1 $CACYC"}) {
    EXPECT_EQ(Kind::kBadStamp, parseLogLine(bad).kind) << bad;
  }
  EXPECT_EQ(Kind::kSentence, parseLogLine("0 $X").kind);
}

TEST(LogLine, FormatReadsBack) {
  const std::string s = formatLogLine(1797076806.123456, "$CACYC,0,1,0,1,0,1*5A");
  EXPECT_EQ("1797076806.123456 $CACYC,0,1,0,1,0,1*5A", s);
  auto l = parseLogLine(s);
  EXPECT_NEAR(1797076806.123456, *l.stamp_s, 1e-6);
  EXPECT_EQ("$CACYC,0,1,0,1,0,1*5A", l.text);
}
