// Sound-speed equations against published check values, and profiles: readers, rejections and
// the harmonic mean against closed forms worked out by hand.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <string>

#include "marine_io/sound_speed.h"

using namespace marine_io;

namespace {

SoundSpeedProfile profile(const std::vector<double>& z, const std::vector<double>& c) {
  SoundSpeedProfile p;
  std::string error;
  EXPECT_TRUE(makeSoundSpeedProfile(z, c, &p, &error)) << error;
  return p;
}

// Parse expected to fail; returns the message.
std::string parseError(const std::string& text, double lat_deg = 45.0) {
  SoundSpeedProfile p;
  std::string error;
  EXPECT_FALSE(parseSoundSpeedProfile(text, lat_deg, &p, &error)) << text.substr(0, 80);
  EXPECT_TRUE(p.depth_m.empty());  // untouched
  return error;
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace

// modeling_notes.md section 5, recomputed there with independent implementations.
TEST(SoundSpeed, PublishedCheckValues) {
  EXPECT_NEAR(1550.744, soundSpeedMackenzie(25.0, 35.0, 1000.0), 1e-3);
  EXPECT_NEAR(1731.995, soundSpeedUnesco(40.0, 40.0, 10000.0), 1e-3);
  // The Mackenzie column of the gsw cross-comparison table.
  EXPECT_NEAR(1490.619, soundSpeedMackenzie(10.0, 35.0, 50.0), 1e-3);
  EXPECT_NEAR(1515.951, soundSpeedMackenzie(20.0, 30.0, 10.0), 1e-3);
  EXPECT_NEAR(1506.692, soundSpeedMackenzie(15.0, 35.0, 0.0), 1e-3);
  EXPECT_NEAR(1482.955, soundSpeedMackenzie(4.0, 35.0, 1000.0), 1e-3);
}

// The table's UNESCO column takes T68 = 1.00024 T90 and depth -> pressure. Latitude 45 deg
// matches the first four rows to 0.004 m/s (0 deg misses 4 degC/1000 m by 0.04). No single
// latitude matches both 1000 m rows: they need 1010.7 and 1009.3 dbar for the same depth, so the
// 25 degC row was made with some other pressure; at 45 deg it is 0.027 m/s off, hence 0.03.
TEST(SoundSpeed, UnescoDepthAgainstGswTable) {
  EXPECT_NEAR(1490.661, soundSpeedUnescoDepth(10.0, 35.0, 50.0, 45.0), 0.01);
  EXPECT_NEAR(1516.061, soundSpeedUnescoDepth(20.0, 30.0, 10.0, 45.0), 0.01);
  EXPECT_NEAR(1506.675, soundSpeedUnescoDepth(15.0, 35.0, 0.0, 45.0), 0.01);
  EXPECT_NEAR(1483.256, soundSpeedUnescoDepth(4.0, 35.0, 1000.0, 45.0), 0.01);
  EXPECT_NEAR(1551.313, soundSpeedUnescoDepth(25.0, 35.0, 1000.0, 45.0), 0.03);
}

TEST(SoundSpeed, DepthToPressure) {
  EXPECT_NEAR(0.0, depthToPressureDbar(0.0, 45.0), 1e-9);
  // Saunders (1981): about 1 % more dbar than metres at 1 km, more at the poles (gravity).
  EXPECT_NEAR(1010.0, depthToPressureDbar(1000.0, 45.0), 2.0);
  EXPECT_GT(depthToPressureDbar(1000.0, 90.0), depthToPressureDbar(1000.0, 0.0));
  EXPECT_TRUE(std::isfinite(depthToPressureDbar(1e9, 45.0)));  // beyond the formula: no NaN
}

TEST(SoundSpeedProfile, MakeValidates) {
  SoundSpeedProfile p;
  p.source = "stale";
  std::string e;
  EXPECT_TRUE(makeSoundSpeedProfile({0.0, 10.0}, {1500.0, 1501.0}, &p, &e)) << e;
  EXPECT_EQ(2u, p.depth_m.size());
  EXPECT_EQ("", p.source);
  const double nan = std::nan("");
  const double inf = INFINITY;
  struct Bad {
    std::vector<double> z, c;
    const char* part;
  };
  for (const Bad& b : std::vector<Bad>{{{}, {}, "empty"},
                                       {{0.0}, {1500.0, 1501.0}, "1 depths but 2"},
                                       {{0.0, 10.0, 10.0}, {1500, 1500, 1500}, "sample 2"},
                                       {{0.0, 10.0, 5.0}, {1500, 1500, 1500}, "sample 2"},
                                       {{-1.0}, {1500.0}, "sample 0: depth"},
                                       {{12000.5}, {1500.0}, "sample 0: depth"},
                                       {{nan}, {1500.0}, "sample 0: depth"},
                                       {{0.0, inf}, {1500.0, 1500.0}, "sample 1: depth"},
                                       {{0.0}, {1299.0}, "sample 0: sound speed"},
                                       {{0.0}, {1801.0}, "sample 0: sound speed"},
                                       {{0.0}, {nan}, "sample 0: sound speed"}}) {
    SoundSpeedProfile q;
    EXPECT_FALSE(makeSoundSpeedProfile(b.z, b.c, &q, &e)) << b.part;
    EXPECT_TRUE(contains(e, b.part)) << e;
  }
}

TEST(SoundSpeedProfile, ConstantProfile) {
  const auto p = profile({0.0, 50.0, 200.0}, {1500.0, 1500.0, 1500.0});
  for (const auto& zz : std::vector<std::pair<double, double>>{
           {0.0, 200.0}, {10.0, 20.0}, {-30.0, 500.0}, {300.0, 250.0}, {75.0, 75.0}}) {
    EXPECT_NEAR(1500.0, harmonicMeanSoundSpeed(p, zz.first, zz.second), 1e-9);
  }
  const auto one = profile({30.0}, {1490.0});  // one sample: constant everywhere
  EXPECT_NEAR(1490.0, harmonicMeanSoundSpeed(one, 0.0, 100.0), 1e-9);
  EXPECT_NEAR(1490.0, soundSpeedAt(one, 1000.0), 1e-9);
}

// c = c1 + g (z - z1): integral of dz / c = ln(c2 / c1) / g, so the mean is g (z2 - z1) /
// ln(c2/c1).
TEST(SoundSpeedProfile, LinearProfileAnalytic) {
  const double g = 0.04;  // m/s per m
  // Collinear samples, so the segments must join into one straight line.
  const auto p = profile({0.0, 250.0, 400.0, 1000.0}, {1480.0, 1490.0, 1496.0, 1520.0});
  const double z1 = 100.0, z2 = 700.0;
  const double c1 = 1480.0 + g * z1, c2 = 1480.0 + g * z2;
  const double expected = g * (z2 - z1) / std::log(c2 / c1);
  EXPECT_NEAR(expected, harmonicMeanSoundSpeed(p, z1, z2), 1e-9);
  EXPECT_DOUBLE_EQ(harmonicMeanSoundSpeed(p, z1, z2), harmonicMeanSoundSpeed(p, z2, z1));
  // Below the arithmetic mean of the end speeds (1/c is convex), above the lower speed.
  EXPECT_LT(harmonicMeanSoundSpeed(p, z1, z2), 0.5 * (c1 + c2));
  EXPECT_GT(harmonicMeanSoundSpeed(p, z1, z2), c1);
  // Inside one segment.
  EXPECT_NEAR(g * 20.0 / std::log(1492.0 / 1491.2), harmonicMeanSoundSpeed(p, 280.0, 300.0), 1e-9);
}

// A step from 1500 to 1540 m/s at 100 m (two samples 1 mm apart): the time-weighted mean
// H / (h1 / c1 + h2 / c2). The 1 mm ramp moves it by about 1e-4 m/s.
TEST(SoundSpeedProfile, TwoLayers) {
  const auto p = profile({0.0, 100.0, 100.001, 300.0}, {1500.0, 1500.0, 1540.0, 1540.0});
  EXPECT_NEAR(300.0 / (100.0 / 1500.0 + 200.0 / 1540.0), harmonicMeanSoundSpeed(p, 0.0, 300.0),
              1e-3);
  EXPECT_NEAR(100.0 / (50.0 / 1500.0 + 50.0 / 1540.0), harmonicMeanSoundSpeed(p, 150.0, 50.0),
              1e-3);
  EXPECT_NEAR(1500.0, harmonicMeanSoundSpeed(p, 10.0, 99.0), 1e-9);
  EXPECT_NEAR(1540.0, harmonicMeanSoundSpeed(p, 101.0, 250.0), 1e-9);
}

TEST(SoundSpeedProfile, OrderDoesNotMatter) {
  const auto p = profile({0.0, 20.0, 60.0, 150.0}, {1510.0, 1495.0, 1488.0, 1490.0});
  for (const auto& zz : std::vector<std::pair<double, double>>{
           {0.0, 150.0}, {5.0, 70.0}, {-10.0, 30.0}, {100.0, 400.0}, {21.0, 22.0}}) {
    EXPECT_DOUBLE_EQ(harmonicMeanSoundSpeed(p, zz.first, zz.second),
                     harmonicMeanSoundSpeed(p, zz.second, zz.first));
  }
}

TEST(SoundSpeedProfile, ExtrapolationBeyondEnds) {
  const auto p = profile({100.0, 200.0}, {1500.0, 1520.0});
  EXPECT_DOUBLE_EQ(1500.0, soundSpeedAt(p, 0.0));
  EXPECT_DOUBLE_EQ(1500.0, soundSpeedAt(p, -5.0));
  EXPECT_DOUBLE_EQ(1520.0, soundSpeedAt(p, 5000.0));
  EXPECT_DOUBLE_EQ(1510.0, soundSpeedAt(p, 150.0));
  // 100 m at 1500, the linear segment (100 ln(1520/1500) / 20 s), 100 m at 1520.
  const double t = 100.0 / 1500.0 + 100.0 * std::log(1520.0 / 1500.0) / 20.0 + 100.0 / 1520.0;
  EXPECT_NEAR(300.0 / t, harmonicMeanSoundSpeed(p, 0.0, 300.0), 1e-9);
  EXPECT_NEAR(1500.0, harmonicMeanSoundSpeed(p, 0.0, 50.0), 1e-9);
  EXPECT_NEAR(1520.0, harmonicMeanSoundSpeed(p, 400.0, 250.0), 1e-9);
  // Equal depths (within 1e-6 m): c there.
  EXPECT_DOUBLE_EQ(1510.0, harmonicMeanSoundSpeed(p, 150.0, 150.0));
  EXPECT_NEAR(1510.0, harmonicMeanSoundSpeed(p, 150.0, 150.0 + 5e-7), 1e-6);
  // Nothing to compute: NaN, not a throw.
  EXPECT_TRUE(std::isnan(harmonicMeanSoundSpeed(SoundSpeedProfile{}, 0.0, 10.0)));
  EXPECT_TRUE(std::isnan(harmonicMeanSoundSpeed(p, NAN, 10.0)));
  EXPECT_TRUE(std::isnan(soundSpeedAt(SoundSpeedProfile{}, 1.0)));
}

TEST(SoundSpeedProfile, ParsesSpeedColumnsCommentsAndCrlf) {
  const std::string text =
      "\xEF\xBB\xBF# CTD cast 2024-05-01\r\n"
      "\r\n"
      "note, sound_speed_mps ,depth_m\r\n"  // any order, extra columns, spaces
      "a,1510.5,0\r\n"
      "  # a comment between rows\r\n"
      "b, 1500 ,12.5\r\n"
      "c,1495,40";  // no final line end
  SoundSpeedProfile p;
  p.source = "stale";
  std::string e;
  ASSERT_TRUE(parseSoundSpeedProfile(text, 45.0, &p, &e)) << e;
  EXPECT_EQ((std::vector<double>{0.0, 12.5, 40.0}), p.depth_m);
  EXPECT_EQ((std::vector<double>{1510.5, 1500.0, 1495.0}), p.sound_speed_mps);
  EXPECT_EQ("", p.source);
}

// Rows from the gsw table; its UNESCO column (45 deg, see above) is the expectation.
TEST(SoundSpeedProfile, TemperatureSalinityGivesUnesco) {
  const std::string text =
      "depth_m,temperature_c,salinity_psu\n"
      "0,15,35\n"
      "10,20,30\n"
      "50,10,35\n"
      "1000,4,35\n";
  SoundSpeedProfile p;
  std::string e;
  ASSERT_TRUE(parseSoundSpeedProfile(text, 45.0, &p, &e)) << e;
  ASSERT_EQ(4u, p.sound_speed_mps.size());
  EXPECT_NEAR(1506.675, p.sound_speed_mps[0], 0.01);
  EXPECT_NEAR(1516.061, p.sound_speed_mps[1], 0.01);
  EXPECT_NEAR(1490.661, p.sound_speed_mps[2], 0.01);
  EXPECT_NEAR(1483.256, p.sound_speed_mps[3], 0.01);
  // A measured speed wins over T/S when a file has both.
  ASSERT_TRUE(
      parseSoundSpeedProfile("depth_m,temperature_c,salinity_psu,sound_speed_mps\n"
                             "0,15,35,1400\n",
                             45.0, &p, &e))
      << e;
  EXPECT_EQ(1400.0, p.sound_speed_mps[0]);
}

TEST(SoundSpeedProfile, RejectionsNameLineAndColumn) {
  struct Bad {
    std::string text;
    std::vector<std::string> parts;  // all must appear in the message
  };
  const std::string sv = "# c\ndepth_m,sound_speed_mps\n";  // header on line 2
  const std::string ts = "depth_m,temperature_c,salinity_psu\n";
  const std::vector<Bad> cases = {
      {"", {"no header"}},
      {"# only a comment\n\n", {"no header"}},
      {sv, {"line 2", "no data rows"}},
      {"sound_speed_mps\n1500\n", {"line 1", "lacks column depth_m"}},
      {"depth_m,speed\n0,1500\n", {"line 1", "lacks column sound_speed_mps"}},
      {"depth_m,temperature_c\n0,10\n", {"line 1", "lacks column salinity_psu"}},
      {"depth_m,salinity_psu\n0,35\n", {"line 1", "lacks column temperature_c"}},
      {"depth_m,depth_m,sound_speed_mps\n", {"line 1", "depth_m appears twice"}},
      {sv + "0,abc\n", {"line 3", "column sound_speed_mps", "'abc' is not a number"}},
      {sv + "0x1,1500\n", {"line 3", "column depth_m", "not a number"}},
      {sv + "12abc,1500\n", {"line 3", "column depth_m", "not a number"}},
      {sv + "0,nan\n", {"line 3", "column sound_speed_mps", "not a number"}},
      {sv + "0,inf\n", {"line 3", "column sound_speed_mps", "not a number"}},
      {sv + "1e999,1500\n", {"line 3", "column depth_m", "not a number"}},
      {sv + ",1500\n", {"line 3", "column depth_m", "not a number"}},
      {sv + "0,1500,7\n", {"line 3", "3 fields", "header (line 2) has 2"}},
      {sv + "0\n", {"line 3", "1 fields"}},
      {sv + "0,1500\n10,1500\n10,1500\n", {"line 5", "not greater than 10 on line 4"}},
      {sv + "0,1500\n10,1500\n# x\n5,1500\n", {"line 6", "not greater than 10 on line 4"}},
      {sv + "-1,1500\n", {"line 3", "column depth_m", "outside [0, 12000] m"}},
      {sv + "12001,1500\n", {"line 3", "column depth_m", "outside"}},
      {sv + "0,1299\n", {"line 3", "column sound_speed_mps", "outside [1300, 1800] m/s"}},
      {sv + "0,1801\n", {"line 3", "column sound_speed_mps", "outside"}},
      {ts + "0,-3,35\n", {"line 2", "column temperature_c", "outside [-2, 40] degC"}},
      {ts + "0,41,35\n", {"line 2", "column temperature_c", "outside"}},
      {ts + "0,10,-1\n", {"line 2", "column salinity_psu", "outside [0, 42] psu"}},
      {ts + "0,10,43\n", {"line 2", "column salinity_psu", "outside"}},
      {ts + "0,10,\xff\n", {"line 2", "column salinity_psu", "'?' is not a number"}},
      {sv + "0,1500\n" + std::string(4097, '1') + "\n", {"line 4", "longer than 4096"}},
  };
  for (const Bad& b : cases) {
    const std::string e = parseError(b.text);
    for (const auto& part : b.parts) EXPECT_TRUE(contains(e, part)) << "got: " << e;
  }
  // A line of exactly 4096 characters is read (and then fails on its content).
  EXPECT_TRUE(
      contains(parseError(sv + std::string(4091, '1') + ",1500\n"), "line 3: column depth_m"));
  EXPECT_TRUE(contains(parseError(sv + "0,1500\n", NAN), "latitude"));
  EXPECT_TRUE(contains(parseError(sv + "0,1500\n", 91.0), "latitude"));
}

TEST(SoundSpeedProfile, RowLimit) {
  std::string text = "depth_m,sound_speed_mps\n";
  for (std::size_t i = 0; i < kMaxProfileSamples; ++i) text += std::to_string(i * 0.1) + ",1500\n";
  SoundSpeedProfile p;
  std::string e;
  ASSERT_TRUE(parseSoundSpeedProfile(text, 0.0, &p, &e)) << e;
  EXPECT_EQ(kMaxProfileSamples, p.depth_m.size());
  text += "11000,1500\n";
  EXPECT_TRUE(contains(parseError(text), "line 100002: more than 100000 rows"));
}

TEST(SoundSpeedProfile, LoadFile) {
  char path[] = "/tmp/marine_io_ssp_XXXXXX";
  const int fd = mkstemp(path);
  ASSERT_GE(fd, 0);
  const std::string text = "depth_m,sound_speed_mps\n0,1500\n100,1510\n";
  ASSERT_EQ(static_cast<ssize_t>(text.size()), write(fd, text.data(), text.size()));
  close(fd);
  SoundSpeedProfile p;
  std::string e;
  ASSERT_TRUE(loadSoundSpeedProfile(path, 45.0, &p, &e)) << e;
  EXPECT_EQ(path, p.source);
  EXPECT_NEAR(1505.0, soundSpeedAt(p, 50.0), 1e-9);

  FILE* f = std::fopen(path, "a");
  std::fputs("50,1500\n", f);
  std::fclose(f);
  SoundSpeedProfile q;
  EXPECT_FALSE(loadSoundSpeedProfile(path, 45.0, &q, &e));
  EXPECT_EQ(std::string(path) + ": line 4: depth_m 50 not greater than 100 on line 3" +
                " (depths must increase)",
            e);
  EXPECT_TRUE(q.source.empty());
  std::remove(path);

  EXPECT_FALSE(loadSoundSpeedProfile("/nonexistent/ssp.csv", 45.0, &q, &e));
  EXPECT_EQ("/nonexistent/ssp.csv: cannot open: No such file or directory", e);
  EXPECT_FALSE(loadSoundSpeedProfile("/tmp", 45.0, &q, &e));
  EXPECT_TRUE(contains(e, "/tmp: ")) << e;
}
