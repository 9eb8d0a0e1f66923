// Units, calibration and frame conversions against independent expectations.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "iver3_interface/core/conversions.h"

using namespace iver3_interface;

TEST(Units, KnotsAndFeet) {
  EXPECT_NEAR(knotsToMps(1.0), 0.514444, 1e-6);
  EXPECT_NEAR(mpsToKnots(knotsToMps(3.7)), 3.7, 1e-12);
  EXPECT_DOUBLE_EQ(feetToM(10.0), 3.048);
  EXPECT_NEAR(mToFeet(1.0), 3.28084, 1e-5);
}

TEST(Frames, HeadingToYaw) {
  EXPECT_NEAR(headingNedToYawEnu(0.0), kPi / 2, 1e-12);      // north
  EXPECT_NEAR(headingNedToYawEnu(kPi / 2), 0.0, 1e-12);      // east
  EXPECT_NEAR(headingNedToYawEnu(kPi), -kPi / 2, 1e-12);     // south
  EXPECT_NEAR(headingNedToYawEnu(3 * kPi / 2), kPi, 1e-12);  // west
  EXPECT_NEAR(yawEnuToHeadingNed(-kPi / 2), kPi, 1e-12);
  for (double h = 0; h < 2 * kPi; h += 0.3) {
    EXPECT_NEAR(yawEnuToHeadingNed(headingNedToYawEnu(h)), h, 1e-12);
  }
}

namespace {
// Independent expectation: ENU/FLU Euler angles are (roll, -pitch, pi/2 - heading), composed
// Z-Y-X into a quaternion.
Quaternion eulerZyx(double r, double p, double y) {
  const double cr = std::cos(r / 2), sr = std::sin(r / 2), cp = std::cos(p / 2),
               sp = std::sin(p / 2), cy = std::cos(y / 2), sy = std::sin(y / 2);
  Quaternion q;
  q.w = cr * cp * cy + sr * sp * sy;
  q.x = sr * cp * cy - cr * sp * sy;
  q.y = cr * sp * cy + sr * cp * sy;
  q.z = cr * cp * sy - sr * sp * cy;
  if (q.w < 0) q = Quaternion{-q.w, -q.x, -q.y, -q.z};
  return q;
}
}  // namespace

TEST(Frames, AttitudeNedFrdToEnuFlu) {
  const double cases[][3] = {{0, 0, 0},        {0.1, 0, 0},      {0, 0.2, 0},     {0, 0, 0.7},
                             {0.3, -0.2, 2.5}, {-0.4, 0.5, 5.9}, {0.05, 0.1, 3.1}};
  for (const auto& c : cases) {
    const Quaternion a = attitudeNedFrdToEnuFlu(c[0], c[1], c[2]);
    const Quaternion b = eulerZyx(c[0], -c[1], kPi / 2 - c[2]);
    const double dot = a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
    EXPECT_NEAR(std::fabs(dot), 1.0, 1e-9) << c[0] << " " << c[1] << " " << c[2];
    EXPECT_NEAR(a.w * a.w + a.x * a.x + a.y * a.y + a.z * a.z, 1.0, 1e-12);
  }
  // Level, heading north: the FLU x axis points north = ENU +y, i.e. yaw +90 deg about z.
  const Quaternion n = attitudeNedFrdToEnuFlu(0, 0, 0);
  EXPECT_NEAR(n.w, std::cos(kPi / 4), 1e-12);
  EXPECT_NEAR(n.z, std::sin(kPi / 4), 1e-12);
}

TEST(Frames, Vectors) {
  auto flu = frdToFlu({1, 2, 3});
  EXPECT_EQ(flu[1], -2);
  EXPECT_EQ(flu[2], -3);
  auto enu = nedToEnu({10, 20, 5});  // north 10, east 20, down 5
  EXPECT_EQ(enu[0], 20);
  EXPECT_EQ(enu[1], 10);
  EXPECT_EQ(enu[2], -5);
  auto ned = enuToNed(enu);
  EXPECT_EQ(ned[0], 10);
  EXPECT_EQ(ned[2], 5);
}

namespace {
const char* kYaml = R"(
max_fin_deg: 15.0
fins:
  top:       {zero_counts: 128, gain_deg_per_count: 0.5, sign: 1}
  bottom:    {zero_counts: 128, gain_deg_per_count: 0.5, sign: -1}
  port:      {zero_counts: 120, gain_deg_per_count: 0.25, sign: 1}
  starboard: {zero_counts: 130, gain_deg_per_count: 0.25, sign: -1}
motor_counts_rpm: [[0, -1000], [118, 0], [138, 0], [255, 1170]]
)";
}  // namespace

TEST(Calibration, FinsBothWays) {
  Calibration cal;
  std::string err;
  ASSERT_TRUE(parseCalibrationYaml(kYaml, &cal, &err)) << err;
  EXPECT_NEAR(finCountsToRad(cal, kFinTop, 148) * kRadToDeg, 10.0, 1e-9);
  EXPECT_NEAR(finCountsToRad(cal, kFinBottom, 148) * kRadToDeg, -10.0, 1e-9);
  EXPECT_NEAR(finCountsToRad(cal, kFinPort, 120) * kRadToDeg, 0.0, 1e-9);
  EXPECT_NEAR(finCountsToRad(cal, kFinStarboard, 110) * kRadToDeg, 5.0, 1e-9);
  bool sat = true;
  EXPECT_EQ(finRadToCounts(cal, kFinStarboard, 5.0 * kDegToRad, &sat), 110);
  EXPECT_FALSE(sat);
  EXPECT_EQ(finRadToCounts(cal, kFinTop, 100.0 * kDegToRad, &sat), 255);
  EXPECT_TRUE(sat);
  EXPECT_EQ(finRadToCounts(cal, kFinTop, NAN, &sat), 128);  // NaN never reaches the wire
  for (int c = 0; c < 256; c += 5) {
    const auto b = static_cast<uint8_t>(c);
    EXPECT_EQ(finRadToCounts(cal, kFinPort, finCountsToRad(cal, kFinPort, b), nullptr), b);
  }
}

TEST(Calibration, MotorTableWithDeadBand) {
  Calibration cal;
  std::string err;
  ASSERT_TRUE(parseCalibrationYaml(kYaml, &cal, &err)) << err;
  EXPECT_NEAR(motorCountsToRadPerSec(cal, 128), 0.0, 1e-12);
  EXPECT_NEAR(motorCountsToRadPerSec(cal, 255) / kRpmToRadPerSec, 1170.0, 1e-9);
  EXPECT_NEAR(motorCountsToRadPerSec(cal, 59) / kRpmToRadPerSec, -500.0, 1e-9);
  EXPECT_EQ(motorRadPerSecToCounts(cal, 0.0, nullptr), 128);  // middle of the dead band
  EXPECT_EQ(motorRadPerSecToCounts(cal, 585.0 * kRpmToRadPerSec, nullptr), 197);
  bool sat = false;
  EXPECT_EQ(motorRadPerSecToCounts(cal, 5000.0, &sat), 255);
  EXPECT_TRUE(sat);
}

TEST(Calibration, RejectsBadFiles) {
  Calibration cal;
  std::string err;
  EXPECT_FALSE(parseCalibrationYaml("fins: {}", &cal, &err));
  EXPECT_FALSE(parseCalibrationYaml("[unclosed", &cal, &err));
  std::string bad_sign = kYaml;
  bad_sign.replace(bad_sign.find("sign: -1"), 8, "sign: 2 ");
  EXPECT_FALSE(parseCalibrationYaml(bad_sign, &cal, &err));
  EXPECT_NE(err.find("sign"), std::string::npos);
  std::string bad_gain = kYaml;
  bad_gain.replace(bad_gain.find("0.5"), 3, "0.0");
  EXPECT_FALSE(parseCalibrationYaml(bad_gain, &cal, &err));
  std::string bad_motor = kYaml;
  bad_motor.replace(bad_motor.find("[255, 1170]"), 11, "[100, 1170]");
  EXPECT_FALSE(parseCalibrationYaml(bad_motor, &cal, &err));
  EXPECT_FALSE(loadCalibrationFile("/nonexistent/cal.yaml", &cal, &err));
}

TEST(Calibration, ShippedDefaultLoads) {
  Calibration cal;
  std::string err;
  ASSERT_TRUE(loadCalibrationFile(CONFIG_DIR "/calibration_default.yaml", &cal, &err)) << err;
  EXPECT_NEAR(finCountsToRad(cal, kFinTop, 128), 0.0, 1e-12);
  EXPECT_NEAR(motorCountsToRadPerSec(cal, 128), 0.0, 1e-12);
}
