// Frontseat simulator without a pty: protocol answers, autopilot, mission, timeouts. Simulated
// time, so these run in milliseconds.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "can_nav/core/vehicle_model.h"
#include "can_sim/core/can_nav_vehicle_model.h"
#include "can_sim/core/frontseat_sim.h"
#include "can_sim/core/frontseat_sim_setup.h"
#include "iver3_interface/protocol/messages.h"
#include "marine_io/nmea.h"

using namespace iver3_interface;
using namespace iver3_interface::protocol;
using namespace can_sim::frontseat;

namespace {
std::unique_ptr<FrontseatSim> makeSim(SimConfig cfg = SimConfig()) {
  std::string err;
  auto model =
      CanNavVehicleModel::create(can_nav::core::defaultRemusModel(), CanNavModelOptions(), &err);
  EXPECT_TRUE(model) << err;
  return std::make_unique<FrontseatSim>(cfg, std::move(model));
}
std::string oms(double heading_deg, double depth_m, double speed_mps, int timeout) {
  OmsCommand c;
  c.heading_rad = heading_deg * kDegToRad;
  c.depth_m = depth_m;
  c.max_pitch_rad = 20 * kDegToRad;
  c.speed_mps = speed_mps;
  c.timeout_s = timeout;
  return serialize(c, ProtocolOptions());
}
Ack ackOf(const std::string& line) {
  auto r = parseLine(line, ProtocolOptions());
  EXPECT_TRUE(r.ok) << line;
  return std::get<Ack>(r.data);
}
void run(FrontseatSim* s, double* t, double seconds, const std::string& keepalive = "") {
  for (double end = *t + seconds; *t < end; *t += 0.05) {
    if (!keepalive.empty() && std::fmod(*t, 1.0) < 0.05) s->handleLine(keepalive, *t);
    s->step(0.05, *t);
  }
}
}  // namespace

TEST(Sim, AnswersOsdWithRequestedSentencesAndAck) {
  auto s = makeSim();
  auto out = s->handleLine(serialize(OsdRequest{}, ProtocolOptions()), 1000.0);
  ASSERT_EQ(out.size(), 5u);  // GPRMC, OSI, OPI, C, ACK
  std::vector<SentenceType> types;
  for (const auto& l : out) {
    auto r = parseLine(l, ProtocolOptions());
    ASSERT_TRUE(r.ok) << l << " " << r.error;
    types.push_back(r.type);
  }
  EXPECT_EQ(types[0], SentenceType::kGprmc);
  EXPECT_EQ(types[1], SentenceType::kOsi);
  EXPECT_EQ(types[2], SentenceType::kOpi);
  EXPECT_EQ(types[3], SentenceType::kCompass);
  EXPECT_EQ(ackOf(out[4]).msg_type, 8);
  OsdRequest only_state{false, false, true, false, false, false};
  EXPECT_EQ(s->handleLine(serialize(only_state, ProtocolOptions()), 1000.0).size(), 2u);
}

TEST(Sim, AutopilotReachesHeadingDepthAndSpeed) {
  auto s = makeSim();
  double t = 0.0;
  const std::string cmd = oms(90.0, 5.0, 1.5, 5);
  EXPECT_EQ(ackOf(s->handleLine(cmd, t)[0]).status, 0);
  EXPECT_EQ(s->mode(), "N");
  run(s.get(), &t, 90.0, cmd);
  EXPECT_NEAR(s->state().heading_rad, 90 * kDegToRad, 3 * kDegToRad);
  EXPECT_NEAR(s->state().depth_m, 5.0, 0.5);
  EXPECT_NEAR(s->state().u_mps, 1.5, 0.1);
  EXPECT_GT(s->state().east_m, 50.0);
}

TEST(Sim, OmsTimeoutFallsBackAndOmpDrivesActuators) {
  auto s = makeSim();
  double t = 0.0;
  s->handleLine(oms(0, 2, 1, 2), t);
  run(s.get(), &t, 1.0);
  EXPECT_EQ(s->mode(), "N");
  run(s.get(), &t, 1.5);
  EXPECT_EQ(s->mode(), "S");  // timeout expired, no mission: stopped
  OmpCommand p;
  p.fins_raw = {{150, 150, 128, 128}};
  p.motor_raw = 200;
  p.timeout_s = 1;
  EXPECT_EQ(ackOf(s->handleLine(serialize(p, ProtocolOptions()), t)[0]).msg_type, 10);
  s->step(0.05, t);
  EXPECT_EQ(s->mode(), "A");
  EXPECT_NEAR(s->actuators().fins_rad[0], 22 * 0.3529 * kDegToRad, 1e-9);
  EXPECT_GT(s->actuators().prop_radps, 0.0);
}

TEST(Sim, RefusesBadCommandsWithDocumentedErrors) {
  SimConfig cfg;
  cfg.max_depth_m = 20.0;
  auto s = makeSim(cfg);
  Ack a = ackOf(s->handleLine(oms(0, 25, 1, 5), 0)[0]);
  EXPECT_EQ(a.msg_type, 9);
  EXPECT_EQ(a.status, 1);
  EXPECT_EQ(a.err_num, 20);
  a = ackOf(
      s->handleLine(marine_io::frame("OMS,400.0,5.0,10.0,2.0,5"), 0)[0]);  // heading out of range
  EXPECT_EQ(a.err_num, 20);
  a = ackOf(s->handleLine(marine_io::frame("OMP,80808080,00,5"), 0)[0]);
  EXPECT_EQ(a.err_num, 21);
  OmstartCommand st;
  st.mission_name = "nope.mis";
  a = ackOf(s->handleLine(serialize(st, ProtocolOptions()), 0)[0]);
  EXPECT_EQ(a.msg_type, 3);
  EXPECT_EQ(a.err_num, 1);
  EXPECT_TRUE(s->handleLine("$garbage*00", 0).empty());
  EXPECT_TRUE(s->handleLine("no dollar", 0).empty());
  EXPECT_EQ(s->counters().acks_error, 4u);
}

TEST(Sim, WaypointMissionAndJump) {
  SimConfig cfg;
  // Two waypoints 100 m north and then 100 m north-east of the origin.
  const double dlat = 100.0 / 6378137.0 * kRadToDeg;
  cfg.mission = {{cfg.origin_lat_deg + dlat, cfg.origin_lon_deg, 3.0, 1.5},
                 {cfg.origin_lat_deg + 2 * dlat, cfg.origin_lon_deg, 3.0, 1.5}};
  auto s = makeSim(cfg);
  OmstartCommand st;
  st.mission_name = cfg.mission_name;
  EXPECT_EQ(ackOf(s->handleLine(serialize(st, ProtocolOptions()), 0)[0]).status, 0);
  EXPECT_EQ(s->mode(), "W");
  double t = 0;
  run(s.get(), &t, 100.0);
  EXPECT_GE(s->waypointIndex(), 1u);
  EXPECT_EQ(ackOf(s->handleLine(serialize(OjwCommand{5}, ProtocolOptions()), t)[0]).err_num, 19);
  // Where the mission ends, not where the vehicle is later: with the prop stopped the dynamic
  // model glides on for tens of metres.
  double end_north = 0.0;
  for (double end = t + 120.0; t < end && s->missionRunning(); t += 0.05) {
    s->step(0.05, t);
    end_north = s->state().north_m;
  }
  EXPECT_FALSE(s->missionRunning());
  EXPECT_EQ(s->mode(), "S");
  EXPECT_NEAR(end_north, 200.0, cfg.waypoint_radius_m + 1.0);
  run(s.get(), &t, 5.0);
  EXPECT_EQ(s->actuators().prop_radps, 0.0);
  // $OMW adds waypoints, $OMSTOP stops.
  OmwCommand w;
  w.clear = true;
  w.lat_deg = cfg.origin_lat_deg;
  w.lon_deg = cfg.origin_lon_deg;
  w.speed_mps = 1.0;
  EXPECT_EQ(ackOf(s->handleLine(serialize(w, ProtocolOptions()), t)[0]).msg_type, 16);
  EXPECT_EQ(ackOf(s->handleLine(serialize(OmstopCommand{}, ProtocolOptions()), t)[0]).msg_type, 1);
}

TEST(Sim, OsiReportsStateInWireUnits) {
  auto s = makeSim();
  VehicleState st;
  st.depth_m = 3.048;
  st.heading_rad = kPi;
  s->reset(st);
  OsdRequest only_state{false, false, true, false, false, false};
  auto out = s->handleLine(serialize(only_state, ProtocolOptions()), 0);
  auto r = parseLine(out[0], ProtocolOptions());
  ASSERT_TRUE(r.ok);
  const Osi& o = std::get<Osi>(r.data);
  EXPECT_NEAR(o.depth_m, 3.048, 0.01);
  EXPECT_NEAR(o.heading_rad, kPi, 1e-3);
  EXPECT_NEAR(*o.altitude_m, 30.0 - 3.048, 0.05);
  EXPECT_EQ(o.mode, "S");
  EXPECT_EQ(o.fins_raw[0], 128);
}

TEST(Sim, RepliesCarryNoLineEnd) {
  // The pty server is the link and adds CR LF once; a reply that carried its own would reach
  // the driver as an empty extra line.
  auto s = makeSim();
  for (const auto& line : s->handleLine(serialize(OsdRequest{}, ProtocolOptions()), 1000.0)) {
    EXPECT_EQ(line.find_first_of("\r\n"), std::string::npos) << line;
  }
  s->handleLine(oms(90, 2, 1, 5), 1000.0);
  EXPECT_EQ(s->counters().lines, 2u);
  EXPECT_EQ(s->counters().received.at(SentenceType::kOsd), 1u);
  EXPECT_EQ(s->counters().received.at(SentenceType::kOms), 1u);
  EXPECT_EQ(s->counters().acks_ok, 2u);  // the poll's and the set-point's
}

namespace {
std::string writeConfig(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}
}  // namespace

TEST(SimConfigFile, DeclinationInRadiansAndTheOldDegreesKey) {
  SimConfig c;
  CanNavModelOptions mo;
  std::string err;
  std::vector<std::string> warnings;
  ASSERT_TRUE(
      loadSimConfigFile(writeConfig("fs_new.yaml", "magdec_rad: 0.1\n"), &c, &mo, &err, &warnings))
      << err;
  EXPECT_DOUBLE_EQ(c.magdec_rad, 0.1);
  EXPECT_TRUE(warnings.empty());
  // The old key in degrees is converted, and warns naming the new one.
  ASSERT_TRUE(loadSimConfigFile(writeConfig("fs_old.yaml", "magdec_deg: -14.5\n"), &c, &mo, &err,
                                &warnings))
      << err;
  EXPECT_NEAR(c.magdec_rad, -0.25307274153917776, 1e-12);  // -14.5 * pi / 180
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("magdec_rad"), std::string::npos) << warnings[0];
  // Both set: the old one wins (it comes from a user's file over the defaults).
  warnings.clear();
  ASSERT_TRUE(loadSimConfigFile(writeConfig("fs_both.yaml", "magdec_rad: 0.1\nmagdec_deg: 10.0\n"),
                                &c, &mo, &err, &warnings))
      << err;
  EXPECT_NEAR(c.magdec_rad, 0.17453292519943295, 1e-12);
  EXPECT_EQ(warnings.size(), 1u);
}

TEST(Sim, ReportsTheDeclinationInDegreesOnTheWire) {
  SimConfig cfg;
  cfg.magdec_rad = -0.25307274153917776;  // -14.5 deg
  auto s = makeSim(cfg);
  OsdRequest only_state{false, false, true, false, false, false};
  const auto out = s->handleLine(serialize(only_state, ProtocolOptions()), 0);
  ASSERT_FALSE(out.empty());
  EXPECT_NE(out[0].find(",-14.5,"), std::string::npos) << out[0];
  const auto osi = parseLine(out[0], ProtocolOptions());
  ASSERT_TRUE(osi.ok) << osi.error;
  EXPECT_NEAR(*std::get<Osi>(osi.data).magdec_rad, cfg.magdec_rad, 1e-9);
}

// WGS-84 meridian and prime-vertical radii at @p lat_deg: metres per radian north and east.
static void wgs84Radii(double lat_deg, double* m_north, double* m_east) {
  const double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2.0 - f);
  const double s = std::sin(lat_deg * M_PI / 180.0);
  const double w = 1.0 - e2 * s * s;
  *m_north = a * (1.0 - e2) / std::pow(w, 1.5);
  *m_east = a / std::sqrt(w) * std::cos(lat_deg * M_PI / 180.0);
}

TEST(SimConfigShift, MovesStartAndEveryWaypointByTheOffset) {
  SimConfig c;
  c.origin_lat_deg = 41.5;
  c.origin_lon_deg = -70.6;
  c.mission = {{41.5009, -70.6, 3.0, 1.3}, {41.5, -70.5988, 3.0, 1.3}};
  const SimConfig before = c;
  shiftSimConfig(-40.0, 300.0, &c);
  auto check = [](double lat0, double lon0, double lat1, double lon1) {
    double mn, me;
    wgs84Radii(lat0, &mn, &me);
    // Over 300 m the radii change by far less than the centimetre asked for.
    EXPECT_NEAR(-40.0, (lat1 - lat0) * M_PI / 180.0 * mn, 0.01);
    EXPECT_NEAR(300.0, (lon1 - lon0) * M_PI / 180.0 * me, 0.01);
  };
  check(before.origin_lat_deg, before.origin_lon_deg, c.origin_lat_deg, c.origin_lon_deg);
  for (std::size_t i = 0; i < c.mission.size(); ++i) {
    check(before.mission[i].lat_deg, before.mission[i].lon_deg, c.mission[i].lat_deg,
          c.mission[i].lon_deg);
    EXPECT_DOUBLE_EQ(before.mission[i].depth_m, c.mission[i].depth_m);
  }
}

TEST(SimCommandLineOffsets, ParsedAndRefusedWhenNotNumbers) {
  const char* ok[] = {"sim", "--offset-north-m", "12.5", "--offset-east-m", "-300"};
  SimCommandLine cl;
  ASSERT_TRUE(parseSimCommandLine(5, ok, &cl));
  EXPECT_DOUBLE_EQ(12.5, cl.offset_north_m);
  EXPECT_DOUBLE_EQ(-300.0, cl.offset_east_m);
  const char* bad[] = {"sim", "--offset-east-m", "150m"};
  EXPECT_FALSE(parseSimCommandLine(3, bad, &cl));
}
