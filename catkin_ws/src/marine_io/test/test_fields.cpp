#include <gtest/gtest.h>

#include "marine_io/fields.h"

using namespace marine_io;

TEST(Fields, SplitKeepsEmptyFields) {
  auto f = splitFields("OSD,G,,S,,");
  ASSERT_EQ(6u, f.size());
  EXPECT_EQ("OSD", f[0]);
  EXPECT_EQ("", f[2]);
  EXPECT_EQ("", f[5]);
  EXPECT_EQ((std::vector<std::string>{""}), splitFields(""));
  EXPECT_EQ((std::vector<std::string>{"1", "2", "2024"}), splitFields("1/2/2024", '/'));
}

TEST(Fields, Trim) {
  EXPECT_EQ("a b", trim(" \t a b\r\n"));
  EXPECT_EQ("", trim(" \r\n\t"));
}

TEST(Fields, StrictNumbers) {
  EXPECT_DOUBLE_EQ(-3.89, *parseDouble("-3.89"));
  EXPECT_DOUBLE_EQ(100.0, *parseDouble("1e2"));
  EXPECT_DOUBLE_EQ(0.5, *parseDouble("+.5"));
  for (const char* bad : {"", "12abc", "nan", "inf", "1e999", "0x10", " 1", "1 ", ".", "-"}) {
    EXPECT_FALSE(parseDouble(bad)) << bad;
  }
  EXPECT_EQ(42, *parseInt("42"));
  EXPECT_EQ(-7, *parseInt("-7"));
  EXPECT_EQ(7, *parseInt("+7"));
  for (const char* bad : {"", "4.2", "99999999999999999999", "-", "1-", " 1", "0x1"}) {
    EXPECT_FALSE(parseInt(bad)) << bad;
  }
}
