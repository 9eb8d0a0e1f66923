// End to end over ptys: ship driver -> modem_sim (two virtual modems + acoustic channel) ->
// vehicle driver (nodelet) -> can_msgs/OwttRange, compared with the geometry.
#include <can_msgs/OwttRange.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <sensor_msgs/NavSatFix.h>

#include <cmath>
#include <map>
#include <mutex>

#include "marine_io/ros/rostest_main.h"

namespace {

constexpr double kShipLat = 39.0, kShipLon = -76.0, kShipDepth = 1.0;
constexpr double kVehLat = 39.006, kVehLon = -76.005, kVehDepth = 25.0;
constexpr double kR = 6371008.8;  // sphere the simulator uses

double truthRange() {
  const double n = (kVehLat - kShipLat) * M_PI / 180.0 * kR;
  const double e = (kVehLon - kShipLon) * M_PI / 180.0 * kR * std::cos(kShipLat * M_PI / 180.0);
  const double d = kVehDepth - kShipDepth;
  return std::sqrt(n * n + e * e + d * d);
}

sensor_msgs::NavSatFix fix(double lat, double lon, double depth) {
  sensor_msgs::NavSatFix f;
  f.header.stamp = ros::Time::now();
  f.header.frame_id = "gps";
  f.status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
  f.latitude = lat;
  f.longitude = lon;
  f.altitude = -depth;
  return f;
}

}  // namespace

TEST(EndToEndPty, ShipSimVehicleGivesRangesMatchingGeometry) {
  ros::NodeHandle nh;
  std::mutex m;
  std::vector<can_msgs::OwttRange> ranges;
  std::map<std::string, std::string> ship_diag;
  ros::Subscriber s =
      nh.subscribe<can_msgs::OwttRange>("/vehicle/owtt", 10,
                                        boost::function<void(const can_msgs::OwttRange::ConstPtr&)>(
                                            [&](const can_msgs::OwttRange::ConstPtr& r) {
                                              std::lock_guard<std::mutex> lk(m);
                                              ranges.push_back(*r);
                                            }));
  ros::Subscriber d = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 10,
      boost::function<void(const diagnostic_msgs::DiagnosticArray::ConstPtr&)>(
          [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& a) {
            std::lock_guard<std::mutex> lk(m);
            for (const auto& st : a->status) {
              if (st.name.find("ship_modem") == std::string::npos) continue;
              for (const auto& kv : st.values) ship_diag[kv.key] = kv.value;
            }
          }));
  ros::Publisher ship_fix = nh.advertise<sensor_msgs::NavSatFix>("/ship/gps/fix", 5);
  ros::Publisher sim_ship = nh.advertise<sensor_msgs::NavSatFix>("/sim/modem_1/fix", 5);
  ros::Publisher sim_veh = nh.advertise<sensor_msgs::NavSatFix>("/sim/modem_2/fix", 5);
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(50.0);
  while (ros::ok() && ros::WallTime::now() < end) {
    ship_fix.publish(fix(kShipLat, kShipLon, kShipDepth));
    sim_ship.publish(fix(kShipLat, kShipLon, kShipDepth));
    sim_veh.publish(fix(kVehLat, kVehLon, kVehDepth));
    {
      // The first packet can go out before the ship driver has its first fix (then flagged
      // invalid); wait for three with a valid ship position.
      std::lock_guard<std::mutex> lk(m);
      std::size_t valid = 0;
      for (const auto& r : ranges) valid += r.ship_position_valid ? 1 : 0;
      if (valid >= 3) break;
    }
    ros::WallDuration(0.2).sleep();
  }
  std::lock_guard<std::mutex> lk(m);
  std::size_t valid = 0;
  for (const auto& r : ranges) valid += r.ship_position_valid ? 1 : 0;
  ASSERT_GE(valid, 3u) << "fewer than 3 ranges with a ship position in 50 s (" << ranges.size()
                       << " ranges)";
  const double truth = truthRange();
  for (const auto& r : ranges) {
    // The channel adds 1 m SD of TOA noise; 5 m is 5 sigma.
    EXPECT_NEAR(truth, r.range, 5.0);
    EXPECT_NEAR(r.range / 1500.0, r.travel_time, 1e-9);
    if (r.ship_position_valid) {
      EXPECT_NEAR(kShipLat, r.ship_latitude, 1e-7);
      EXPECT_NEAR(kShipLon, r.ship_longitude, 1e-7);
    } else {
      EXPECT_EQ(0.0, r.ship_latitude);  // no fix yet: zeros, flagged invalid
    }
    EXPECT_EQ(1, r.src);
    EXPECT_EQ(3, r.clock_mode);
    // SNV: launch on a whole second; TOL is exact in the packet.
    EXPECT_EQ(0u, r.tol.nsec);
    EXPECT_NEAR((r.toa - r.tol).toSec(), r.travel_time, 1e-6);
    EXPECT_TRUE(r.range_rate_valid);
    EXPECT_NEAR(0.0, r.range_rate, 0.15);  // static geometry
  }
  EXPECT_EQ("0", ship_diag["tol_mismatch"]);
  EXPECT_EQ("true", ship_diag["connected"]);
}

MARINE_IO_ROSTEST_MAIN("test_e2e_pty")
