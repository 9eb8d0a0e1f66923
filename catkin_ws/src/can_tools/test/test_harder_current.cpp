// harder_dive.py current on a dive whose geometry makes every expectation a line of arithmetic:
// the vehicle runs due east at 1.3 m/s, level, 3 m deep, with the ship 200 m north of it
// steaming east at 1 m/s; the added current is a steady 0.2 m/s toward north. Then the truth moves
// north by 0.2 t, the body-frame current is -0.2 m/s along starboard (starboard points south), and
// each range is the distance from the ship to the moved vehicle at its arrival.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <string>

#include "can_nav/core/local_frame.h"
#include "can_tools/dataset.h"
#include "tiny_dive.h"

using namespace can_tools;

namespace {

constexpr double kT0 = 1513004400.0, kDuration = 300.0, kSpeed = 1.3, kSound = 1482.0;
constexpr double kLat0 = 38.96, kLon0 = -76.42, kShipN = 200.0, kShipDepth = 1.0;
constexpr double kDepth = 3.0, kShipSpeedE = 1.0;

Eigen::Vector3d shipAt(double t) {
  return Eigen::Vector3d(kShipN, kShipSpeedE * (t - kT0), kShipDepth);
}

Eigen::Vector3d vehicleAt(double t, double current_n) {
  return Eigen::Vector3d(current_n * (t - kT0), kSpeed * (t - kT0), kDepth);
}

// A straight eastward dive in the FORMAT.md layout (only the files the script touches matter).
std::string writeEastwardDive(const std::string& name) {
  const std::string dir = makeDive(name);
  const can_nav::core::LocalFrame frame(kLat0, kLon0);
  std::ofstream(dir + "/meta.json")
      << R"({"name": "east", "origin": {"lat_deg": 38.96, "lon_deg": -76.42},)"
      << R"( "sound_speed_mps": 1482.0, "tdma": {"cycle_s": 30.0, "ship_to_auv_can_slots_s": [5.0]},)"
      << R"( "packets": {"sent": 1, "received": 1, "multipath_outliers": 0}})";
  std::ofstream tr(dir + "/truth.csv");
  tr << "t,lat_deg,lon_deg,depth_m,north_m,east_m,roll_deg,pitch_deg,yaw_deg,u_mps,v_mps,w_mps,"
        "p_rps,q_rps,r_rps,current_n_mps,current_e_mps\n"
     << std::fixed << std::setprecision(9);
  for (int k = 0; k <= static_cast<int>(kDuration * 10); ++k) {
    const double t = kT0 + 0.1 * k;
    const Eigen::Vector3d p = vehicleAt(t, 0.0);
    double lat, lon, depth;
    frame.toGeodetic(p, &lat, &lon, &depth);
    tr << t << ',' << lat << ',' << lon << ',' << kDepth << ',' << p(0) << ',' << p(1) << ",0,0,90,"
       << kSpeed << ",0,0,0,0,0,0,0\n";
  }
  std::ofstream dvl(dir + "/vehicle_dvl.csv");
  dvl << "t,u_mps,v_mps,w_mps,altitude_m\n" << std::fixed << std::setprecision(6);
  for (int k = 0; k <= static_cast<int>(kDuration * 5); ++k)
    dvl << kT0 + 0.2 * k << ',' << kSpeed << ",0,0,10\n";
  std::ofstream gps(dir + "/vehicle_gps.csv");
  gps << "t,lat_deg,lon_deg\n" << std::fixed << std::setprecision(9);
  for (int k = 0; k <= static_cast<int>(kDuration); k += 10) {
    double lat, lon, depth;
    frame.toGeodetic(vehicleAt(kT0 + k, 0.0), &lat, &lon, &depth);
    gps << kT0 + k << ',' << lat << ',' << lon << '\n';
  }
  double ship_lat, ship_lon, depth;
  std::ofstream ship_gps(dir + "/ship_gps.csv");
  ship_gps << "t,lat_deg,lon_deg\n" << std::fixed << std::setprecision(9);
  for (int k = 0; k <= static_cast<int>(kDuration); ++k) {
    const Eigen::Vector3d s = shipAt(kT0 + k);
    frame.toGeodetic(Eigen::Vector3d(s(0), s(1), 0.0), &ship_lat, &ship_lon, &depth);
    ship_gps << kT0 + k << ',' << ship_lat << ',' << ship_lon << '\n';
  }
  std::ofstream ow(dir + "/owtt.csv");
  ow << "toa,tol,src,dest,travel_time_s,ship_lat_deg,ship_lon_deg,ship_depth_m,range_rate_mps\n"
     << std::fixed << std::setprecision(9);
  // As a packet is built: the ship's position at launch (encoded in it), the vehicle's at
  // arrival, the relative velocity along that line of sight.
  for (double tol = kT0 + 5.0; tol < kT0 + kDuration - 10.0; tol += 10.0) {
    const Eigen::Vector3d ship = shipAt(tol);
    frame.toGeodetic(Eigen::Vector3d(ship(0), ship(1), 0.0), &ship_lat, &ship_lon, &depth);
    double tau = 0.0;
    for (int i = 0; i < 6; ++i) tau = (vehicleAt(tol + tau, 0.0) - ship).norm() / kSound;
    const Eigen::Vector3d los = vehicleAt(tol + tau, 0.0) - ship;
    const double rr = los.dot(Eigen::Vector3d(0.0, kSpeed - kShipSpeedE, 0.0)) / los.norm();
    ow << tol + tau << ',' << tol << ",0,1," << tau << ',' << ship_lat << ',' << ship_lon << ','
       << kShipDepth << ',' << rr << '\n';
  }
  return dir;
}

}  // namespace

TEST(HarderCurrent, SteadyNorthCurrentMovesEverythingAsKinematicsSays) {
  const std::string src = writeEastwardDive("harder_current_src");
  const std::string dst = std::string(::testing::TempDir()) + "/harder_current_dst";
  const std::string cmd = std::string("python3 ") + CAN_TOOLS_SCRIPTS_DIR +
                          "/harder_dive.py current " + src + " " + dst +
                          " --seed 1 --profile turning --from 0.2 --to 0.2 --dir-deg 0 "
                          "--turn-deg 0 >/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const double cn = 0.2;
  std::string err;
  Table truth;
  ASSERT_TRUE(readTruth(dst, &truth, &err)) << err;
  for (size_t i = 0; i < truth.rows(); i += 250) {
    const double t = truth.col("t")[i];
    const Eigen::Vector3d p = vehicleAt(t, cn);
    EXPECT_NEAR(truth.col("north_m")[i], p(0), 1e-3) << t;
    EXPECT_NEAR(truth.col("east_m")[i], p(1), 1e-6) << t;
    EXPECT_NEAR(truth.col("current_n_mps")[i], cn, 1e-6);
    EXPECT_NEAR(truth.col("current_e_mps")[i], 0.0, 1e-6);
    EXPECT_NEAR(truth.col("u_mps")[i], kSpeed, 1e-6);
    EXPECT_NEAR(truth.col("v_mps")[i], -cn, 1e-6);  // starboard of east is south
    EXPECT_NEAR(truth.col("w_mps")[i], 0.0, 1e-6);
  }
  Table dvl;
  ASSERT_TRUE(readCsv(dst + "/vehicle_dvl.csv", {"t", "u_mps", "v_mps", "w_mps"}, &dvl, &err))
      << err;
  for (size_t i = 0; i < dvl.rows(); i += 100) {
    EXPECT_NEAR(dvl.col("u_mps")[i], kSpeed, 1e-6);
    EXPECT_NEAR(dvl.col("v_mps")[i], -cn, 1e-6);
  }
  // GPS fixes moved north by the displacement, checked in the project's own local frame.
  const can_nav::core::LocalFrame frame(kLat0, kLon0);
  Table gps;
  ASSERT_TRUE(readCsv(dst + "/vehicle_gps.csv", {"t", "lat_deg", "lon_deg"}, &gps, &err)) << err;
  ASSERT_GT(gps.rows(), 10u);
  for (size_t i = 0; i < gps.rows(); ++i) {
    const double t = gps.col("t")[i];
    const Eigen::Vector3d p = frame.toNed(gps.col("lat_deg")[i], gps.col("lon_deg")[i]);
    EXPECT_NEAR(p(0), cn * (t - kT0), 0.01) << t;
    EXPECT_NEAR(p(1), kSpeed * (t - kT0), 0.01) << t;
  }
  // Each packet keeps its launch time; its travel time is the moved range over the sound speed,
  // and its range rate gains the current along the line of sight.
  Table ow;
  ASSERT_TRUE(
      readCsv(dst + "/owtt.csv", {"toa", "tol", "travel_time_s", "range_rate_mps"}, &ow, &err))
      << err;
  ASSERT_GT(ow.rows(), 20u);
  for (size_t i = 0; i < ow.rows(); ++i) {
    const double tol = ow.col("tol")[i];
    const Eigen::Vector3d ship = shipAt(tol);
    EXPECT_NEAR(std::fmod(tol - kT0 - 5.0, 10.0), 0.0, 1e-6);
    double tau = 0.0;
    for (int k = 0; k < 6; ++k) tau = (vehicleAt(tol + tau, cn) - ship).norm() / kSound;
    EXPECT_NEAR(ow.col("travel_time_s")[i] * kSound, tau * kSound, 0.01) << tol;
    EXPECT_NEAR(ow.col("toa")[i], tol + tau, 1e-5);
    const Eigen::Vector3d los = vehicleAt(tol + tau, cn) - ship;
    const double rr = los.dot(Eigen::Vector3d(cn, kSpeed - kShipSpeedE, 0.0)) / los.norm();
    EXPECT_NEAR(ow.col("range_rate_mps")[i], rr, 2e-3) << tol;
  }
}

TEST(HarderCurrent, MissingSourceIsAClearError) {
  const std::string cmd = std::string("python3 ") + CAN_TOOLS_SCRIPTS_DIR +
                          "/harder_dive.py current /nonexistent_dive " + ::testing::TempDir() +
                          "/never --seed 1 --profile tide 2>/dev/null";
  EXPECT_NE(std::system(cmd.c_str()), 0);
}
