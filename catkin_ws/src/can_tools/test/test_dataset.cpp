#include <gtest/gtest.h>

#include <fstream>

#include "can_tools/dataset.h"

using namespace can_tools;

#include "tiny_dive.h"

TEST(Dataset, ReadsAValidDiveAndConvertsUnits) {
  Dive d;
  std::string err;
  ASSERT_TRUE(readDive(makeDive("valid"), false, &d, &err)) << err;
  EXPECT_NEAR(d.meta.sound_speed_mps, 1482.0, 1e-12);
  EXPECT_NEAR(d.ahrs.col("heading_deg")[0], 3.14159265358979 / 2, 1e-9);  // now radians
  EXPECT_NEAR(d.actuators.col("prop_rpm")[0], 600 * 2 * 3.14159265358979 / 60, 1e-9);  // rad/s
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
