#pragma once

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <functional>
#include <string>

// A minimal valid dive folder (UTC epoch times), written fresh for each test so that one file
// can be broken.
inline std::string makeDive(const std::string& name) {
  const std::string dir = std::string(::testing::TempDir()) + "/" + name;
  ::mkdir(dir.c_str(), 0755);
  std::ofstream(dir + "/meta.json")
      << R"({"name": "tiny", "origin": {"lat_deg": 38.96, "lon_deg": -76.42},)"
      << R"( "sound_speed_mps": 1482.0, "tdma": {"cycle_s": 30.0, "ship_to_auv_can_slots_s": [5.0]}})";
  std::ofstream(dir + "/vehicle_actuators.csv")
      << "t,fin_top_deg,fin_bottom_deg,fin_port_deg,fin_stbd_deg,prop_rpm\n"
      << "1513004400.0,1,1,0,0,600\n1513004400.1,1,1,0,0,600\n";
  std::ofstream(dir + "/vehicle_ahrs.csv")
      << "t,heading_deg,pitch_deg,roll_deg\n1513004400.0,90,0,0\n";
  std::ofstream(dir + "/vehicle_depth.csv") << "t,depth_m\n1513004400.0,0.1\n";
  std::ofstream(dir + "/vehicle_gps.csv") << "t,lat_deg,lon_deg\n1513004400.0,38.96,-76.42\n";
  std::ofstream(dir + "/ship_gps.csv") << "t,lat_deg,lon_deg\n1513004400.0,38.961,-76.42\n";
  std::ofstream(dir + "/owtt.csv")
      << "toa,tol,src,dest,travel_time_s,ship_lat_deg,ship_lon_deg,ship_depth_m,range_rate_mps\n"
      << "1513004405.1,1513004405.0,0,1,0.1,38.961,-76.42,1.0,0.0\n";
  return dir;
}

// Writes dir/truth.csv at 1 Hz for t = 0..10 s, 3 m deep except at the surface (0.2 m) at t = 7
// and 8. after_depth(t) gives the 13 columns after depth_m (north_m ... current_e_mps).
inline void writeTruth(const std::string& dir, const std::function<std::string(int)>& after_depth) {
  std::ofstream truth(dir + "/truth.csv");
  truth << "t,lat_deg,lon_deg,depth_m,north_m,east_m,roll_deg,pitch_deg,yaw_deg,u_mps,v_mps,"
           "w_mps,p_rps,q_rps,r_rps,current_n_mps,current_e_mps\n";
  for (int t = 0; t <= 10; ++t) {
    const double depth = (t == 7 || t == 8) ? 0.2 : 3.0;
    truth << t << ",38.96,-76.42," << depth << "," << after_depth(t) << "\n";
  }
}
