// The simulator's can_nav vehicle model: file loading and its errors, actuator signs and units
// checked against world-frame motion, current and depth bounds, and the simulator's autopilot
// flying it. Simulated time, except the frontseat_sim exit-code tests.
#include <gtest/gtest.h>
#include <ros/package.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "can_nav/core/vehicle_model.h"
#include "can_sim/core/can_nav_vehicle_model.h"
#include "can_sim/core/frontseat_sim.h"
#include "can_sim/core/frontseat_sim_setup.h"
#include "iver3_interface/protocol/messages.h"

using namespace iver3_interface;
using namespace iver3_interface::protocol;
using namespace can_sim::frontseat;

namespace {
std::string shippedModelFile() {
  const std::string p = ros::package::getPath("can_nav");
  return p.empty() ? std::string() : p + "/config/remus_prior_model.yaml";
}

std::unique_ptr<CanNavVehicleModel> prior(const CanNavModelOptions& opt = CanNavModelOptions()) {
  std::string err;
  auto m = CanNavVehicleModel::create(can_nav::core::defaultRemusModel(), opt, &err);
  EXPECT_TRUE(m) << err;
  return m;
}

void fly(VehicleModel* m, const ActuatorInput& in, double seconds) {
  for (double t = 0; t < seconds; t += 0.05) m->step(in, 0.05);
}

// Files written by writeTemp, removed when the test binary exits.
struct TempFiles {
  std::vector<std::string> paths;
  ~TempFiles() {
    for (const auto& p : paths) std::remove(p.c_str());
  }
};
TempFiles& tempFiles() {
  static TempFiles files;
  return files;
}

std::string writeTemp(const std::string& name, const std::string& text) {
  // The pid keeps parallel runs in other workspaces apart.
  const std::string path = ::testing::TempDir() + "/" + std::to_string(::getpid()) + "_" + name;
  std::ofstream(path) << text;
  tempFiles().paths.push_back(path);
  return path;
}

/** Runs frontseat_sim; @return its exit status, stderr in @p err. */
int runSim(const std::string& args, std::string* err) {
  FILE* p = popen((std::string(FRONTSEAT_SIM_BIN) + " " + args + " 2>&1").c_str(), "r");
  if (!p) return -1;
  char buf[1024];
  err->clear();
  while (std::fgets(buf, sizeof(buf), p)) *err += buf;
  const int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

bool has(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}
}  // namespace

TEST(CanNavModel, LoadsTheShippedModelFile) {
  const std::string path = shippedModelFile();
  ASSERT_FALSE(path.empty()) << "can_nav not on ROS_PACKAGE_PATH";
  std::string err;
  auto m = CanNavVehicleModel::fromFile(path, CanNavModelOptions(), &err);
  ASSERT_TRUE(m) << err;
  EXPECT_EQ(m->state().depth_m, 0.0);
  EXPECT_DOUBLE_EQ(m->altitudeM(), 30.0);
}

TEST(CanNavModel, MissingOrMalformedFileIsAClearError) {
  std::string err;
  EXPECT_FALSE(CanNavVehicleModel::fromFile("/nonexistent/model.yaml", {}, &err));
  EXPECT_TRUE(has(err, "/nonexistent/model.yaml")) << err;
  const std::string garbage = writeTemp("garbage_model.yaml", "geometry: [1, 2\n");
  EXPECT_FALSE(CanNavVehicleModel::fromFile(garbage, {}, &err));
  EXPECT_TRUE(has(err, "cannot load vehicle model")) << err;
  // The shipped file without one coefficient: the error names it.
  std::ifstream in(shippedModelFile());
  ASSERT_TRUE(in.good());
  std::string text, line;
  while (std::getline(in, line)) {
    if (line.find("thrust_coeff:") == std::string::npos) text += line + "\n";
  }
  const std::string incomplete = writeTemp("incomplete_model.yaml", text);
  EXPECT_FALSE(CanNavVehicleModel::fromFile(incomplete, {}, &err));
  EXPECT_TRUE(has(err, "thrust_coeff")) << err;
}

TEST(CanNavModel, RejectsFinsThatAreNotTheIver3Four) {
  std::string err;
  auto model = can_nav::core::defaultRemusModel();
  model.geometry.fins[1].name = "top";  // two tops, no bottom
  EXPECT_FALSE(CanNavVehicleModel::create(model, {}, &err));
  EXPECT_TRUE(has(err, "fin")) << err;
  model = can_nav::core::defaultRemusModel();
  model.geometry.fins.pop_back();
  EXPECT_FALSE(CanNavVehicleModel::create(model, {}, &err));
  CanNavModelOptions bad;
  bad.water_depth_m = 0.0;
  EXPECT_FALSE(CanNavVehicleModel::create(can_nav::core::defaultRemusModel(), bad, &err));
}

TEST(CanNavModel, FinsAreMatchedByNameNotFileOrder) {
  auto model = can_nav::core::defaultRemusModel();
  std::swap(model.geometry.fins[0], model.geometry.fins[2]);  // file order: port, bottom, top, ...
  std::string err;
  auto swapped = CanNavVehicleModel::create(model, {}, &err);
  ASSERT_TRUE(swapped) << err;
  auto normal = prior();
  VehicleState st;
  st.depth_m = 10.0;
  st.u_mps = 1.3;
  ActuatorInput in;
  in.prop_radps = 81.7;
  in.fins_rad = {{0.1, 0.1, 0.05, 0.05}};
  for (CanNavVehicleModel* m : {swapped.get(), normal.get()}) {
    m->reset(st);
    fly(m, in, 5.0);
  }
  EXPECT_NEAR(swapped->state().heading_rad, normal->state().heading_rad, 1e-9);
  EXPECT_NEAR(swapped->state().depth_m, normal->state().depth_m, 1e-9);
}

// The shipped prior balances thrust and drag at 780 rpm and 1.3 m/s: prop speed reaches the
// model in rad/s, not rpm.
TEST(CanNavModel, CruisePropSpeedGivesTheModelsCruiseSpeed) {
  auto m = prior();
  VehicleState st;
  st.depth_m = 10.0;
  m->reset(st);
  ActuatorInput in;
  in.prop_radps = 780.0 * kRpmToRadPerSec;
  fly(m.get(), in, 60.0);
  EXPECT_NEAR(m->state().u_mps, 1.3, 0.02);
  EXPECT_NEAR(m->state().heading_rad, 0.0, 1e-6);
  EXPECT_NEAR(m->state().depth_m, 10.0, 0.05);
  EXPECT_NEAR(m->state().north_m, 1.3 * 60.0, 6.0);
  EXPECT_NEAR(m->state().east_m, 0.0, 1e-6);
}

namespace {

// The prior, cruising at 1.3 m/s 10 m deep, after `seconds` with these fins (rad: top, bottom,
// port, starboard) and the cruise propeller speed.
std::unique_ptr<CanNavVehicleModel> cruiseWithFins(const std::array<double, 4>& fins,
                                                   double seconds) {
  auto m = prior();
  VehicleState st;
  st.depth_m = 10.0;
  st.u_mps = 1.3;
  m->reset(st);
  ActuatorInput in;
  in.prop_radps = 81.7;
  in.fins_rad = fins;
  fly(m.get(), in, seconds);
  return m;
}

}  // namespace

// FORMAT.md: + rudder turns to starboard. Heading north, starboard is east, and a starboard turn
// makes the compass heading grow: checked on position and heading, not on the model's r.
TEST(CanNavModel, PositiveRudderTurnsToStarboard) {
  for (const double rudder : {0.1, -0.1}) {
    auto m = cruiseWithFins({{rudder, rudder, 0.0, 0.0}}, 5.0);
    const double side = rudder > 0 ? 1.0 : -1.0;
    EXPECT_GT(side * m->state().east_m, 1.0) << "rudder " << rudder;
    EXPECT_GT(side * wrapPi(m->state().heading_rad), 10.0 * kDegToRad) << "rudder " << rudder;
    EXPECT_LT(std::fabs(wrapPi(m->state().heading_rad)), 150.0 * kDegToRad);
  }
}

// FORMAT.md: + elevator pitches the nose down, so the vehicle goes deeper.
TEST(CanNavModel, PositiveElevatorPitchesNoseDown) {
  for (const double elevator : {0.1, -0.1}) {
    auto m = cruiseWithFins({{0.0, 0.0, elevator, elevator}}, 3.0);
    const double side = elevator > 0 ? 1.0 : -1.0;
    EXPECT_LT(side * m->state().pitch_rad, -2.0 * kDegToRad) << "elevator " << elevator;
    EXPECT_GT(side * (m->state().depth_m - 10.0), 0.2) << "elevator " << elevator;
  }
}

TEST(CanNavModel, CurrentCarriesTheVehicle) {
  CanNavModelOptions opt;
  opt.current_n_mps = -0.1;
  opt.current_e_mps = 0.2;
  auto m = prior(opt);
  VehicleState st;
  st.depth_m = 10.0;
  m->reset(st);
  fly(m.get(), ActuatorInput(), 10.0);
  EXPECT_NEAR(m->state().north_m, -1.0, 0.01);
  EXPECT_NEAR(m->state().east_m, 2.0, 0.01);
  EXPECT_NEAR(m->state().u_mps, 0.0, 1e-6);  // at rest relative to the water
}

TEST(CanNavModel, SurfaceAndSeabedBoundTheDepth) {
  CanNavModelOptions opt;
  opt.water_depth_m = 12.0;
  auto m = prior(opt);
  ActuatorInput in;
  in.prop_radps = 81.7;
  for (const double pitch_deg : {30.0, -30.0}) {
    VehicleState st;
    st.depth_m = pitch_deg > 0 ? 0.5 : 11.0;  // heading for the surface, or for the seabed
    st.pitch_rad = pitch_deg * kDegToRad;
    st.u_mps = 1.3;
    m->reset(st);
    double lo = st.depth_m, hi = st.depth_m, min_altitude = m->altitudeM();
    for (int k = 0; k < 100; ++k) {
      m->step(in, 0.05);
      lo = std::min(lo, m->state().depth_m);
      hi = std::max(hi, m->state().depth_m);
      min_altitude = std::min(min_altitude, m->altitudeM());
    }
    if (pitch_deg > 0) {
      EXPECT_EQ(lo, 0.0);
    } else {
      EXPECT_EQ(hi, 12.0);
      EXPECT_EQ(min_altitude, 0.0);
    }
    EXPECT_GE(lo, 0.0);
    EXPECT_LE(hi, 12.0);
  }
}

namespace {
std::string oms(double heading_deg, double depth_m, double speed_mps) {
  OmsCommand c;
  c.heading_rad = heading_deg * kDegToRad;
  c.depth_m = depth_m;
  c.max_pitch_rad = 20 * kDegToRad;
  c.speed_mps = speed_mps;
  c.timeout_s = 5;
  return serialize(c, ProtocolOptions());
}
}  // namespace

// The simulator's own autopilot on the can_nav model: each goal is reached from the previous
// one and then held.
TEST(CanNavSim, AutopilotReachesHeadingDepthAndSpeed) {
  FrontseatSim s(SimConfig(), prior());
  struct Goal {
    double heading_deg, depth_m, speed_mps;
  };
  double t = 0.0;
  for (const Goal g : {Goal{90, 5, 1.5}, Goal{300, 12, 1.0}, Goal{180, 2, 2.0}, Goal{10, 0, 1.3}}) {
    const std::string cmd = oms(g.heading_deg, g.depth_m, g.speed_mps);
    // $OMS carries knots with one decimal: the autopilot sees the decoded speed.
    const double speed = std::get<OmsCommand>(parseLine(cmd, ProtocolOptions()).data).speed_mps;
    double worst_heading = 0, worst_depth = 0, worst_speed = 0, worst_roll = 0;
    for (int k = 0; k < 1800; ++k, t += 0.05) {
      if (k % 20 == 0) {
        EXPECT_EQ(s.handleLine(cmd, t).size(), 1u);
      }
      s.step(0.05, t);
      if (k < 1200) continue;  // 60 s to get there, then 30 s held
      const auto& st = s.state();
      worst_heading =
          std::max(worst_heading, std::fabs(wrapPi(st.heading_rad - g.heading_deg * kDegToRad)));
      worst_depth = std::max(worst_depth, std::fabs(st.depth_m - g.depth_m));
      worst_speed = std::max(worst_speed, std::fabs(st.u_mps - speed));
      worst_roll = std::max(worst_roll, std::fabs(st.roll_rad));
    }
    EXPECT_EQ(s.mode(), "N");
    EXPECT_LT(worst_heading, 1.0 * kDegToRad) << "goal heading " << g.heading_deg;
    EXPECT_LT(worst_depth, 0.2) << "goal depth " << g.depth_m;
    EXPECT_LT(worst_speed, 0.05) << "goal speed " << g.speed_mps;
    EXPECT_LT(worst_roll, 2.0 * kDegToRad);
  }
}

// The same starboard turn end to end: $OMP counts above neutral on the rudders, through the
// default calibration (sign +1) and the simulator, heading north from rest.
TEST(CanNavSim, OmpPositiveRudderCountsTurnToStarboard) {
  FrontseatSim s(SimConfig(), prior());
  VehicleState st;
  st.depth_m = 5.0;
  s.reset(st);
  OmpCommand p;
  p.fins_raw = {{150, 150, 128, 128}};
  p.motor_raw = 200;
  p.timeout_s = 5;
  const std::string cmd = serialize(p, ProtocolOptions());
  double t = 0.0;
  for (int k = 0; k < 100; ++k, t += 0.05) {
    if (k % 20 == 0) s.handleLine(cmd, t);
    s.step(0.05, t);
  }
  EXPECT_EQ(s.mode(), "A");
  EXPECT_GT(s.actuators().fins_rad[0], 0.0);
  EXPECT_GT(s.state().east_m, 0.3);  // from rest: still slow
  const double heading = wrapPi(s.state().heading_rad);
  EXPECT_GT(heading, 20.0 * kDegToRad);
  EXPECT_LT(heading, 170.0 * kDegToRad);
}

// Found by the fuzzer: "$OMS,90.0,5.0,20.0,0808080,..." asks for 808080 kn and blew the model
// up to NaN within a step. The motor saturates instead.
TEST(CanNavSim, AbsurdSpeedSetPointSaturatesTheMotor) {
  SimConfig cfg;
  FrontseatSim s(cfg, prior());
  const std::string cmd = oms(90, 5, 1e5);
  EXPECT_EQ(s.handleLine(cmd, 0.0).size(), 1u);
  for (int k = 0; k < 80; ++k) s.step(0.05, k * 0.05);  // inside the 5 s $OMS timeout
  EXPECT_EQ(s.mode(), "N");
  EXPECT_DOUBLE_EQ(s.actuators().prop_radps, 1500 * kRpmToRadPerSec);
  EXPECT_TRUE(std::isfinite(s.state().depth_m));
  EXPECT_TRUE(std::isfinite(s.state().heading_rad));
  EXPECT_LT(s.state().u_mps, 3.0);
}

TEST(FrontseatSimMain, BadModelFileExitsNonZeroWithTheReason) {
  const std::string link = "--link " + ::testing::TempDir() + "/iver3_never_served";
  std::string err;
  EXPECT_EQ(runSim(link + " --model /nonexistent/model.yaml", &err), 1);
  EXPECT_TRUE(has(err, "frontseat_sim: cannot load vehicle model")) << err;
  EXPECT_TRUE(has(err, "/nonexistent/model.yaml")) << err;
  const std::string garbage = writeTemp("main_garbage_model.yaml", "coefficients: {m_11: x}\n");
  EXPECT_EQ(runSim(link + " --model " + garbage, &err), 1);
  EXPECT_TRUE(has(err, garbage)) << err;
}

TEST(SimSetup, TruthIsOverGroundAndAtTheReportedPosition) {
  // Facing east at 1 m/s through the water in a 0.5 m/s northward current: over ground the
  // body moves 1 m/s forward and 0.5 m/s to port (starboard points south), i.e. FRD y = -0.5.
  CanNavModelOptions opt;
  opt.current_n_mps = 0.5;
  SimConfig cfg;
  FrontseatSim s(cfg, prior(opt));
  VehicleState st;
  st.north_m = 120.0;
  st.east_m = -40.0;
  st.depth_m = 3.0;
  st.heading_rad = M_PI / 2;
  st.u_mps = 1.0;
  s.reset(st);
  const SimTruth t = simTruth(s, opt.current_n_mps, opt.current_e_mps);
  EXPECT_NEAR(t.vel_ground_frd[0], 1.0, 1e-12);
  EXPECT_NEAR(t.vel_ground_frd[1], -0.5, 1e-12);
  EXPECT_NEAR(t.vel_ground_frd[2], 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(t.depth_m, 3.0);
  EXPECT_DOUBLE_EQ(t.heading_rad, M_PI / 2);
  // The position is the one the simulator reports on the wire: 120 m north is about
  // 120 / 111 km of latitude.
  EXPECT_DOUBLE_EQ(t.lat_deg, s.latLon().first);
  EXPECT_DOUBLE_EQ(t.lon_deg, s.latLon().second);
  EXPECT_NEAR((t.lat_deg - cfg.origin_lat_deg) * 111.2e3, 120.0, 0.5);
}

TEST(SimSetup, CommandLine) {
  const char* ok[] = {"sim",   "--link",     "/tmp/x",    "--model",       "m.yaml", "--autostart",
                      "false", "__name:=fs", "truth:=/t", "--remote-helm", "4"};
  SimCommandLine cl;
  ASSERT_TRUE(parseSimCommandLine(11, ok, &cl));
  EXPECT_EQ(cl.link, "/tmp/x");
  EXPECT_EQ(cl.model_file, "m.yaml");
  EXPECT_FALSE(cl.autostart);
  EXPECT_EQ(cl.remote_helm, 4);
  const char* bare[] = {"sim", "--autostart"};
  SimCommandLine c2;
  ASSERT_TRUE(parseSimCommandLine(2, bare, &c2));
  EXPECT_TRUE(c2.autostart);
  const char* bad[] = {"sim", "--bogus"};
  EXPECT_FALSE(parseSimCommandLine(2, bad, &c2));
  const char* incomplete[] = {"sim", "--link"};
  EXPECT_FALSE(parseSimCommandLine(2, incomplete, &c2));
}

TEST(SimSetup, BuildsFromTheShippedFilesAndAutostarts) {
  SimCommandLine cl;
  cl.config = std::string(CONFIG_DIR) + "/frontseat_sim_default.yaml";
  cl.calibration = std::string(IVER3_CONFIG_DIR) + "/calibration_default.yaml";
  cl.model_file = shippedModelFile();
  ASSERT_FALSE(cl.model_file.empty());
  cl.autostart = true;
  CanNavModelOptions mo;
  std::string err;
  auto s = makeFrontseatSim(cl, &mo, &err);
  ASSERT_TRUE(s) << err;
  EXPECT_TRUE(s->missionRunning());
  EXPECT_EQ(s->config().mission.size(), 4u);
  EXPECT_DOUBLE_EQ(s->config().origin_lat_deg, 41.5);
  EXPECT_DOUBLE_EQ(mo.water_depth_m, 30.0);
  cl.config = "/nonexistent/sim.yaml";
  EXPECT_FALSE(makeFrontseatSim(cl, &mo, &err));
  EXPECT_TRUE(has(err, "/nonexistent/sim.yaml")) << err;
}
