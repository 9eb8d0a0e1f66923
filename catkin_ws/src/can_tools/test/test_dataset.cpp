#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "can_tools/dataset.h"

using namespace can_tools;

#include "tiny_dive.h"

TEST(Dataset, ReadsAValidDiveAndConvertsUnits) {
  Dive d;
  std::string err;
  ASSERT_TRUE(readDive(makeDive("valid"), false, &d, &err)) << err;
  EXPECT_NEAR(d.meta.sound_speed_mps, 1482.0, 1e-12);
  EXPECT_NEAR(d.ahrs.col("heading_rad")[0], 3.14159265358979 / 2, 1e-9);  // now radians
  EXPECT_NEAR(d.actuators.col("prop_rad_s")[0], 600 * 2 * 3.14159265358979 / 60, 1e-9);  // rad/s
  // Named for what they hold once loaded: no column keeps the file's unit.
  for (const Table* t : {&d.ahrs, &d.actuators})
    for (const std::string& c : t->columns)
      EXPECT_TRUE(c.find("_deg") == std::string::npos && c.find("rpm") == std::string::npos) << c;
  EXPECT_EQ(d.actuators.columns,
            (std::vector<std::string>{"t", "fin_top_rad", "fin_bottom_rad", "fin_port_rad",
                                      "fin_stbd_rad", "prop_rad_s"}));
  EXPECT_FALSE(d.has_dvl());
}

TEST(Dataset, NoDvlEstimatorNeverOpensTheDvlFile) {
  // The folder has no vehicle_dvl.csv at all.
  Dive d;
  std::string err;
  EXPECT_TRUE(readDive(makeDive("nodvl"), false, &d, &err)) << err;
  EXPECT_FALSE(readDive(makeDive("nodvl"), true, &d, &err));
  EXPECT_NE(err.find("vehicle_dvl.csv"), std::string::npos) << err;
}

TEST(Dataset, MissingColumnIsAnError) {
  const std::string dir = makeDive("missing_col");
  std::ofstream(dir + "/vehicle_depth.csv") << "t,depth\n0.0,0.1\n";
  Dive d;
  std::string err;
  EXPECT_FALSE(readDive(dir, false, &d, &err));
  EXPECT_NE(err.find("missing column 'depth_m'"), std::string::npos) << err;
}

TEST(Dataset, UnsortedTimeIsAnError) {
  const std::string dir = makeDive("unsorted");
  std::ofstream(dir + "/vehicle_ahrs.csv")
      << "t,heading_deg,pitch_deg,roll_deg\n1.0,90,0,0\n0.5,90,0,0\n";
  Dive d;
  std::string err;
  EXPECT_FALSE(readDive(dir, false, &d, &err));
  EXPECT_NE(err.find("vehicle_ahrs.csv:3"), std::string::npos) << err;
  EXPECT_NE(err.find("not increasing"), std::string::npos) << err;
}

TEST(Dataset, EmptyFileAndNanAreErrors) {
  std::string dir = makeDive("empty");
  std::ofstream(dir + "/ship_gps.csv") << "";
  Dive d;
  std::string err;
  EXPECT_FALSE(readDive(dir, false, &d, &err));
  EXPECT_NE(err.find("empty"), std::string::npos) << err;
  dir = makeDive("header_only");
  std::ofstream(dir + "/ship_gps.csv") << "t,lat_deg,lon_deg\n";
  EXPECT_FALSE(readDive(dir, false, &d, &err));
  EXPECT_NE(err.find("no data rows"), std::string::npos) << err;
  dir = makeDive("nan");
  std::ofstream(dir + "/vehicle_depth.csv") << "t,depth_m\n0.0,nan\n";
  EXPECT_FALSE(readDive(dir, false, &d, &err));
  EXPECT_NE(err.find("not a finite number"), std::string::npos) << err;
  dir = makeDive("short_row");
  std::ofstream(dir + "/vehicle_depth.csv") << "t,depth_m\n0.0\n";
  EXPECT_FALSE(readDive(dir, false, &d, &err));
}

TEST(Dataset, MissingFolderOrMetaIsAnError) {
  Dive d;
  std::string err;
  EXPECT_FALSE(readDive("/nonexistent/dive", false, &d, &err));
  EXPECT_NE(err.find("meta.json"), std::string::npos) << err;
}

TEST(Dataset, InterpolatesInsideAndRefusesOutside) {
  Table t;
  t.columns = {"t", "y"};
  t.data = {{0.0, 1.0, 2.0}, {0.0, 10.0, 30.0}};
  double v;
  ASSERT_TRUE(interpolate(t, "y", 1.5, &v));
  EXPECT_DOUBLE_EQ(v, 20.0);
  EXPECT_FALSE(interpolate(t, "y", 2.5, &v));
}

// Corrupt rows (issue 13): skipped, counted and named by default, refused by strict reading.
namespace {

std::string writeFile(const std::string& name, const std::string& text) {
  const std::string path = std::string(::testing::TempDir()) + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string depthCsv(const std::string& rows) {
  return "t,depth_m\n" + rows;
}

ReadOptions lenient() {
  return ReadOptions();
}

ReadOptions strictRead() {
  ReadOptions o;
  o.strict = true;
  return o;
}

}  // namespace

TEST(CorruptRows, EachKindIsSkippedAndCounted) {
  // Line 1 is the header. Lines 3 (NaN), 5 (inf), 7 (text), 9 (short), 11 (long), 13 (empty
  // field) and 15 (trailing junk) are corrupt; the other rows must come through unchanged.
  const std::string path = writeFile("corrupt_kinds.csv", depthCsv("0,1.0\n"
                                                                   "1,nan\n"
                                                                   "2,2.0\n"
                                                                   "3,-inf\n"
                                                                   "4,4.0\n"
                                                                   "5,deep\n"
                                                                   "6,6.0\n"
                                                                   "7\n"
                                                                   "8,8.0\n"
                                                                   "9,9.0,1\n"
                                                                   "10,10.0\n"
                                                                   "11,\n"
                                                                   "12,12.0\n"
                                                                   "13,13.0x\n"
                                                                   "14, 14.0 \r\n"
                                                                   "15,15.0\n"
                                                                   "16,16.0\n"));
  Table t;
  SkippedRows sk;
  std::string err;
  ASSERT_TRUE(readCsv(path, {"t", "depth_m"}, lenient(), &t, &sk, &err)) << err;
  EXPECT_EQ(sk.rows, 17u);
  EXPECT_EQ(sk.skipped, 7u);
  EXPECT_EQ(sk.not_finite, 2u);
  EXPECT_EQ(sk.not_a_number, 3u);
  EXPECT_EQ(sk.wrong_fields, 2u);
  EXPECT_EQ(sk.time_order, 0u);
  EXPECT_EQ(sk.first_line, 3u);
  EXPECT_NE(sk.first_why.find("'depth_m' is not a finite number"), std::string::npos)
      << sk.first_why;
  const std::vector<double> kept_t = {0, 2, 4, 6, 8, 10, 12, 14, 15, 16};
  EXPECT_EQ(t.col("t"), kept_t);
  for (size_t i = 0; i < t.rows(); ++i)
    EXPECT_EQ(t.col("depth_m")[i], t.col("t")[i] == 0 ? 1.0 : t.col("t")[i]);
  const std::string d = sk.describe();
  EXPECT_NE(d.find("skipped 7 of 17 rows"), std::string::npos) << d;
  EXPECT_NE(d.find("first at line 3"), std::string::npos) << d;
  EXPECT_NE(d.find("corrupt_kinds.csv"), std::string::npos) << d;
}

TEST(CorruptRows, ATrailingCommaOnEveryLineIsNoField) {
  const std::string path = writeFile("trailing_comma.csv", "t,depth_m,\n0,1,\n1,2,\r\n2,3\n");
  Table t;
  SkippedRows sk;
  std::string err;
  ASSERT_TRUE(readCsv(path, {"t", "depth_m"}, strictRead(), &t, &sk, &err)) << err;
  EXPECT_EQ(t.columns.size(), 2u);
  EXPECT_EQ(t.col("depth_m"), (std::vector<double>{1, 2, 3}));
  // Without the header's comma, a trailing comma is an extra field.
  const std::string extra = writeFile("extra_comma.csv", "t,depth_m\n0,1\n1,2,\n2,3\n");
  ASSERT_TRUE(readCsv(extra, {"t", "depth_m"}, lenient(), &t, &sk, &err)) << err;
  EXPECT_EQ(sk.wrong_fields, 1u);
  EXPECT_EQ(sk.first_line, 3u);
}

TEST(CorruptRows, StrictRefusesAtTheFirstCorruptRow) {
  const std::string path = writeFile("corrupt_strict.csv", depthCsv("0,1\n1,2\n2,abc\n3,nan\n"));
  Table t;
  std::string err;
  EXPECT_FALSE(readCsv(path, {"t", "depth_m"}, strictRead(), &t, nullptr, &err));
  EXPECT_NE(err.find("corrupt_strict.csv:4: column 'depth_m' is not a number"), std::string::npos)
      << err;
  // The old overload is strict.
  EXPECT_FALSE(readCsv(path, {"t", "depth_m"}, &t, &err));
  EXPECT_NE(err.find("corrupt_strict.csv:4"), std::string::npos) << err;
  // Strict time order: the old message at the first row that is not after its predecessor.
  const std::string unsorted = writeFile("strict_time.csv", depthCsv("0,1\n1,1\n1,1\n2,1\n"));
  EXPECT_FALSE(readCsv(unsorted, {"t", "depth_m"}, strictRead(), &t, nullptr, &err));
  EXPECT_NE(err.find("strict_time.csv:4: time is not increasing"), std::string::npos) << err;
}

TEST(CorruptRows, TimeBackwardsAndDuplicatesAreCorrupt) {
  // A duplicate time (line 4) and a step back (line 7): the later row of each goes.
  const std::string path =
      writeFile("time_dup.csv", depthCsv("0,0\n1,1\n1,1.5\n2,2\n3,3\n2.5,9\n4,4\n5,5\n6,6\n"));
  Table t;
  SkippedRows sk;
  std::string err;
  ASSERT_TRUE(readCsv(path, {"t", "depth_m"}, lenient(), &t, &sk, &err)) << err;
  EXPECT_EQ(sk.skipped, 2u);
  EXPECT_EQ(sk.time_order, 2u);
  EXPECT_EQ(sk.first_line, 4u);
  EXPECT_NE(sk.first_why.find("duplicate time"), std::string::npos) << sk.first_why;
  EXPECT_EQ(t.col("t"), (std::vector<double>{0, 1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(t.col("depth_m")[1], 1.0);  // the first of the duplicates is kept
  // A row behind the rows kept before it is named as going backwards.
  const std::string back = writeFile("time_back.csv", depthCsv("0,0\n1,1\n2,2\n1.5,9\n3,3\n"));
  ASSERT_TRUE(readCsv(back, {"t", "depth_m"}, lenient(), &t, &sk, &err)) << err;
  EXPECT_EQ(sk.first_line, 5u);
  EXPECT_NE(sk.first_why.find("time goes backwards"), std::string::npos) << sk.first_why;
  EXPECT_EQ(t.col("t"), (std::vector<double>{0, 1, 2, 3}));
}

TEST(CorruptRows, OneTimeFarAheadCostsOneRowNotTheRest) {
  // A digit flipped in one timestamp (line 4): comparing each row with the last one kept would
  // drop every row after it; only that row is out of order.
  const std::string path =
      writeFile("time_ahead.csv", depthCsv("10,0\n11,1\n9999,2\n13,3\n14,4\n15,5\n16,6\n17,7\n"));
  Table t;
  SkippedRows sk;
  std::string err;
  ASSERT_TRUE(readCsv(path, {"t", "depth_m"}, lenient(), &t, &sk, &err)) << err;
  EXPECT_EQ(sk.skipped, 1u);
  EXPECT_EQ(sk.first_line, 4u);
  EXPECT_NE(sk.first_why.find("ahead of the rows after it"), std::string::npos) << sk.first_why;
  EXPECT_EQ(t.col("t"), (std::vector<double>{10, 11, 13, 14, 15, 16, 17}));
  // The same at the first row.
  const std::string first =
      writeFile("time_ahead_first.csv", depthCsv("9999,0\n11,1\n12,2\n13,3\n"));
  ASSERT_TRUE(readCsv(first, {"t", "depth_m"}, lenient(), &t, &sk, &err)) << err;
  EXPECT_EQ(sk.skipped, 1u);
  EXPECT_EQ(sk.first_line, 2u);
  EXPECT_EQ(t.col("t"), (std::vector<double>{11, 12, 13}));
}

TEST(CorruptRows, EqualTimesWhereAllowedAreNotCorrupt) {
  // owtt.csv: two packets may arrive at the same time; a time going back is still corrupt.
  const std::string path = writeFile("equal_ok.csv", depthCsv("0,0\n1,1\n1,2\n2,2\n1.5,3\n3,3\n"));
  Table t;
  SkippedRows sk;
  std::string err;
  ASSERT_TRUE(readCsv(path, {"t", "depth_m"}, lenient(), &t, &sk, &err, true)) << err;
  EXPECT_EQ(sk.skipped, 1u);
  EXPECT_EQ(sk.first_line, 6u);
  EXPECT_EQ(t.col("t"), (std::vector<double>{0, 1, 1, 2, 3}));
}

TEST(CorruptRows, UnusableFilesAreRefused) {
  Table t;
  SkippedRows sk;
  std::string err;
  const std::vector<std::string> cols = {"t", "depth_m"};
  // More than half of the rows corrupt: refused, with the count and the first bad line.
  const std::string most = writeFile("most_bad.csv", depthCsv("0,0\n1,nan\n2,nan\n3,3\n4,x\n"));
  EXPECT_FALSE(readCsv(most, cols, lenient(), &t, &sk, &err));
  EXPECT_NE(err.find("3 of 5 rows corrupt"), std::string::npos) << err;
  EXPECT_NE(err.find("first at line 3"), std::string::npos) << err;
  // Exactly half: still read.
  const std::string half = writeFile("half_bad.csv", depthCsv("0,0\n1,nan\n2,2\n3,nan\n"));
  EXPECT_TRUE(readCsv(half, cols, lenient(), &t, &sk, &err)) << err;
  EXPECT_EQ(t.rows(), 2u);
  EXPECT_EQ(sk.skipped, 2u);
  // No valid row at all.
  const std::string none = writeFile("none_valid.csv", depthCsv("0,nan\n"));
  EXPECT_FALSE(readCsv(none, cols, lenient(), &t, &sk, &err));
  EXPECT_NE(err.find("no valid data rows"), std::string::npos) << err;
  // Missing, no header, a required column missing, no rows: refused whatever the mode.
  for (const ReadOptions& o : {lenient(), strictRead()}) {
    EXPECT_FALSE(readCsv("/nonexistent/x.csv", cols, o, &t, &sk, &err));
    EXPECT_NE(err.find("cannot open"), std::string::npos) << err;
    EXPECT_FALSE(readCsv(writeFile("no_header.csv", ""), cols, o, &t, &sk, &err));
    EXPECT_NE(err.find("no header"), std::string::npos) << err;
    EXPECT_FALSE(readCsv(writeFile("wrong_cols.csv", "t,depth\n0,1\n"), cols, o, &t, &sk, &err));
    EXPECT_NE(err.find("missing column 'depth_m'"), std::string::npos) << err;
    EXPECT_FALSE(readCsv(writeFile("no_rows.csv", "t,depth_m\n\n"), cols, o, &t, &sk, &err));
    EXPECT_NE(err.find("no data rows"), std::string::npos) << err;
  }
  // A stricter threshold is honoured.
  ReadOptions tight;
  tight.max_corrupt_fraction = 0.2;
  EXPECT_FALSE(readCsv(half, cols, tight, &t, &sk, &err));
}

TEST(CorruptRows, ReadDiveSkipsAndReportsPerFile) {
  const std::string dir = makeDive("corrupt_dive");
  std::ofstream(dir + "/vehicle_ahrs.csv") << "t,heading_deg,pitch_deg,roll_deg\n"
                                           << "1513004400.0,90,0,0\n"
                                           << "1513004400.25,nan,0,0\n"
                                           << "1513004400.5,91,0,0\n"
                                           << "1513004400.5,92,0,0\n"
                                           << "1513004400.75,93,0,0\n";
  std::ofstream(dir + "/vehicle_depth.csv") << "t,depth_m\n"
                                            << "1513004400.0,0.1\n"
                                            << "1513004400.25,0.2\n"
                                            << "1513004400.5,inf\n";
  Dive d;
  std::vector<SkippedRows> skipped;
  std::string err;
  ASSERT_TRUE(readDive(dir, false, ReadOptions(), &d, &skipped, &err)) << err;
  ASSERT_EQ(skipped.size(), 2u);
  // In the order the files are read: actuators, ahrs, depth, ...
  EXPECT_NE(skipped[0].path.find("vehicle_ahrs.csv"), std::string::npos);
  EXPECT_EQ(skipped[0].skipped, 2u);
  EXPECT_EQ(skipped[0].first_line, 3u);
  EXPECT_NE(skipped[1].path.find("vehicle_depth.csv"), std::string::npos);
  EXPECT_EQ(skipped[1].skipped, 1u);
  EXPECT_EQ(skipped[1].first_line, 4u);
  // What is kept is finite, time-ordered, and converted as usual.
  ASSERT_EQ(d.ahrs.rows(), 3u);
  EXPECT_NEAR(d.ahrs.col("heading_rad")[2], 93.0 * 3.14159265358979 / 180.0, 1e-9);
  for (const Table* tab : {&d.actuators, &d.ahrs, &d.depth, &d.vehicle_gps, &d.ship_gps, &d.owtt})
    for (const auto& c : tab->data)
      for (double v : c) EXPECT_TRUE(std::isfinite(v));
  // Strict, and the old overload: refused at the first corrupt row, naming file and line.
  EXPECT_FALSE(readDive(dir, false, strictRead(), &d, &skipped, &err));
  EXPECT_NE(err.find("vehicle_ahrs.csv:3"), std::string::npos) << err;
  EXPECT_FALSE(readDive(dir, false, &d, &err));
  EXPECT_NE(err.find("vehicle_ahrs.csv:3"), std::string::npos) << err;
  // A clean dive reports nothing.
  ASSERT_TRUE(readDive(makeDive("clean_dive"), false, ReadOptions(), &d, &skipped, &err)) << err;
  EXPECT_TRUE(skipped.empty());
}

TEST(CorruptRows, NonFiniteMetaIsRefused) {
  const std::string dir = makeDive("nan_meta");
  std::ofstream(dir + "/meta.json")
      << R"({"name": "tiny", "origin": {"lat_deg": .nan, "lon_deg": -76.42},)"
      << R"( "sound_speed_mps": 1482.0})";
  Dive d;
  std::vector<SkippedRows> skipped;
  std::string err;
  EXPECT_FALSE(readDive(dir, false, ReadOptions(), &d, &skipped, &err));
  EXPECT_NE(err.find("not a finite number"), std::string::npos) << err;
}

TEST(Dataset, ParseNumberIsFromCharsBitForBit) {
  // The fast path must give std::from_chars's value and end on everything a log may hold.
  std::vector<std::string> cases = {"0",
                                    "-0",
                                    "0.0",
                                    "-0.000",
                                    "1513004400.000000",
                                    "1513004407.100000",
                                    "38.961200",
                                    "-76.423009",
                                    "780.000000",
                                    "0.1",
                                    "0.3",
                                    ".5",
                                    "-.5",
                                    "5.",
                                    "-5.",
                                    "123456789012345678",
                                    "9007199254740991",
                                    "9007199254740993",
                                    "0.12345678901234567890123",
                                    "1e5",
                                    "1.5E3",
                                    "1.5e",
                                    "-",
                                    ".",
                                    "",
                                    "nan",
                                    "inf",
                                    "-inf",
                                    "12abc",
                                    "0x1p3",
                                    "1.2.3",
                                    "00012.50",
                                    "1" + std::string(25, '0'),
                                    "0." + std::string(21, '0') + "1",
                                    "0." + std::string(23, '0') + "1"};
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> len(1, 18), digit(0, 9), pt(0, 20), sign(0, 3);
  for (int i = 0; i < 20000; ++i) {
    std::string s = sign(rng) == 0 ? "-" : "";
    const int n = len(rng), at = pt(rng);
    for (int d = 0; d < n; ++d) {
      if (d == at) s += '.';
      s += static_cast<char>('0' + digit(rng));
    }
    cases.push_back(s);
  }
  for (const auto& s : cases) {
    double a = -1.0, b = -1.0;
    const auto ra = parseNumber(s.data(), s.data() + s.size(), &a);
    const auto rb = std::from_chars(s.data(), s.data() + s.size(), b);
    ASSERT_EQ(ra.ec, rb.ec) << "'" << s << "'";
    ASSERT_EQ(ra.ptr, rb.ptr) << "'" << s << "'";
    if (rb.ec == std::errc()) {
      ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0) << "'" << s << "': " << a << " vs " << b;
    }
  }
}
