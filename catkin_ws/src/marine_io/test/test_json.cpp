#include <gtest/gtest.h>

#include <cmath>

#include "marine_io/json_writer.h"

using namespace marine_io;

TEST(Json, EscapesAndNeverPrintsNan) {
  JsonObject j;
  j.add("s", std::string("a\"b\\c\x01\xff")).add("n", std::nan("")).add("i", HUGE_VAL);
  EXPECT_EQ("{\"s\":\"a\\\"b\\\\c\\u0001\\u00ff\",\"n\":null,\"i\":null}", j.str());
}

TEST(Json, TypesInInsertionOrder) {
  JsonObject j;
  j.add("ok", true).add("n", 42).add("l", 7000000000L).add("x", 0.1).add("c", "C");
  j.addFixed("t", 1797076806.5, 6).add("none", std::optional<double>()).addRaw("a", "[1,2]");
  JsonObject tail;
  tail.add("z", false);
  j.merge(tail).merge(JsonObject());
  EXPECT_EQ(
      "{\"ok\":true,\"n\":42,\"l\":7000000000,\"x\":0.1,\"c\":\"C\",\"t\":1797076806.500000,"
      "\"none\":null,\"a\":[1,2],\"z\":false}",
      j.str());
  EXPECT_EQ("{}", JsonObject().str());
}
