#include <gtest/gtest.h>

#include <sys/stat.h>

#include <fstream>

#include "can_tools/dataset.h"

using namespace can_tools;

namespace {

// A minimal valid dive folder, written fresh for each test so that one file can be broken.
std::string makeDive(const std::string& name) {
  const std::string dir = std::string(::testing::TempDir()) + "/" + name;
  ::mkdir(dir.c_str(), 0755);
  std::ofstream(dir + "/meta.json")
      << R"({"name": "tiny", "origin": {"lat_deg": 38.96, "lon_deg": -76.42},)"
      << R"( "sound_speed_mps": 1482.0, "tdma": {"cycle_s": 30.0, "ship_to_auv_can_slots_s": [5.0]}})";
  std::ofstream(dir + "/vehicle_actuators.csv")
      << "t,fin_top_deg,fin_bottom_deg,fin_port_deg,fin_stbd_deg,prop_rpm\n"
      << "0.0,1,1,0,0,600\n0.1,1,1,0,0,600\n";
  std::ofstream(dir + "/vehicle_ahrs.csv") << "t,heading_deg,pitch_deg,roll_deg\n0.0,90,0,0\n";
  std::ofstream(dir + "/vehicle_depth.csv") << "t,depth_m\n0.0,0.1\n";
  std::ofstream(dir + "/vehicle_gps.csv") << "t,lat_deg,lon_deg\n0.0,38.96,-76.42\n";
  std::ofstream(dir + "/ship_gps.csv") << "t,lat_deg,lon_deg\n0.0,38.961,-76.42\n";
  std::ofstream(dir + "/owtt.csv")
      << "toa,tol,src,dest,travel_time_s,ship_lat_deg,ship_lon_deg,ship_depth_m,range_rate_mps\n"
      << "5.1,5.0,0,1,0.1,38.961,-76.42,1.0,0.0\n";
  return dir;
}

}  // namespace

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
