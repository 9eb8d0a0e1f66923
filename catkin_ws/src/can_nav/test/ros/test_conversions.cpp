// Conversions between ROS messages (ENU/FLU) and the core (NED/FRD). Expectations are worked out
// by hand from the frame definitions, not by calling the inverse function.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "can_nav/core/process_model.h"
#include "can_nav/core/state.h"
#include "can_nav/ros/conversions.h"
#include "can_nav/ros/nav_diagnostics.h"
#include "can_nav/ros/nav_markers.h"
#include "can_nav/ros/nav_params.h"

namespace cr = can_nav::ros_glue;
namespace core = can_nav::core;

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

Eigen::Vector3d rotate(const Eigen::Quaterniond& q, const Eigen::Vector3d& v) {
  return q * v;
}

void expectVec(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol = 1e-12) {
  EXPECT_NEAR(a.x(), b.x(), tol);
  EXPECT_NEAR(a.y(), b.y(), tol);
  EXPECT_NEAR(a.z(), b.z(), tol);
}

}  // namespace

TEST(Conversions, VectorFrames) {
  expectVec(cr::nedToEnu({1, 2, 3}), {2, 1, -3});
  expectVec(cr::enuToNed({2, 1, -3}), {1, 2, 3});
  expectVec(cr::frdToFlu({1, 2, 3}), {1, -2, -3});
  expectVec(cr::fluToFrd({1, -2, -3}), {1, 2, 3});
}

TEST(Conversions, HeadingEastIsEnuYawZero) {
  const Eigen::Quaterniond q = cr::rpyNedToQuaternionEnu(0, 0, 90 * kDeg);
  EXPECT_NEAR(std::abs(q.w()), 1.0, 1e-12);
  EXPECT_NEAR(q.z(), 0.0, 1e-12);
  expectVec(rotate(q, Eigen::Vector3d::UnitX()), {1, 0, 0});  // nose points east
}

TEST(Conversions, HeadingNorthIsEnuYaw90) {
  const Eigen::Quaterniond q = cr::rpyNedToQuaternionEnu(0, 0, 0);
  // Yaw +90 deg about ENU z: w = z = sqrt(1/2) (up to the quaternion sign).
  const double s = q.w() < 0 ? -1.0 : 1.0;
  EXPECT_NEAR(s * q.w(), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(s * q.z(), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(q.x(), 0.0, 1e-12);
  EXPECT_NEAR(q.y(), 0.0, 1e-12);
  expectVec(rotate(q, Eigen::Vector3d::UnitX()), {0, 1, 0});   // nose north
  expectVec(rotate(q, Eigen::Vector3d::UnitY()), {-1, 0, 0});  // port side points west
}

TEST(Conversions, PitchNoseUpAndRollStarboardDown) {
  // Facing east, nose up 10 deg: FLU x points east and up.
  const Eigen::Quaterniond up = cr::rpyNedToQuaternionEnu(0, 10 * kDeg, 90 * kDeg);
  expectVec(rotate(up, Eigen::Vector3d::UnitX()), {std::cos(10 * kDeg), 0, std::sin(10 * kDeg)});
  // Facing east, starboard (south side) down 10 deg: the port axis tilts from north towards up.
  const Eigen::Quaterniond roll = cr::rpyNedToQuaternionEnu(10 * kDeg, 0, 90 * kDeg);
  expectVec(rotate(roll, Eigen::Vector3d::UnitY()), {0, std::cos(10 * kDeg), std::sin(10 * kDeg)});
}

TEST(Conversions, KnownQuaternionToHeading) {
  // ENU yaw +45 deg (facing north-east) = heading 45 deg clockwise from north.
  const Eigen::Quaterniond q(std::cos(22.5 * kDeg), 0, 0, std::sin(22.5 * kDeg));
  double r, p, h;
  cr::quaternionEnuToRpyNed(q, &r, &p, &h);
  EXPECT_NEAR(h, 45 * kDeg, 1e-12);
  EXPECT_NEAR(r, 0.0, 1e-12);
  EXPECT_NEAR(p, 0.0, 1e-12);
  // ENU yaw 180 deg (facing west) = heading 270 deg = -90 deg.
  cr::quaternionEnuToRpyNed(Eigen::Quaterniond(0, 0, 0, 1), &r, &p, &h);
  EXPECT_NEAR(h, -90 * kDeg, 1e-12);
}

TEST(Conversions, EulerRoundTrip) {
  for (double roll : {-0.3, 0.0, 0.2})
    for (double pitch : {-0.5, 0.0, 0.4})
      for (double heading : {-3.0, -1.0, 0.0, 1.5, 3.0}) {
        double r, p, h;
        cr::quaternionEnuToRpyNed(cr::rpyNedToQuaternionEnu(roll, pitch, heading), &r, &p, &h);
        EXPECT_NEAR(r, roll, 1e-12);
        EXPECT_NEAR(p, pitch, 1e-12);
        EXPECT_NEAR(h, heading, 1e-12);
      }
}

TEST(Conversions, PositionCovariance) {
  Eigen::Matrix3d c;
  c << 1, 0.5, 0.1, 0.5, 4, 0.2, 0.1, 0.2, 9;  // n, e, d
  const Eigen::Matrix3d e = cr::nedToEnuCovariance(c);
  EXPECT_DOUBLE_EQ(e(0, 0), 4);     // var(east)
  EXPECT_DOUBLE_EQ(e(1, 1), 1);     // var(north)
  EXPECT_DOUBLE_EQ(e(2, 2), 9);     // var(up) = var(down)
  EXPECT_DOUBLE_EQ(e(0, 1), 0.5);   // cov(e, n)
  EXPECT_DOUBLE_EQ(e(1, 2), -0.1);  // cov(n, up) = -cov(n, d)
  EXPECT_DOUBLE_EQ(e(0, 2), -0.2);  // cov(e, up) = -cov(e, d)
}

TEST(Conversions, PoseCovarianceSigns) {
  cr::Matrix6d c = cr::Matrix6d::Identity();
  c(0, 5) = c(5, 0) = 0.3;  // cov(north, heading)
  c(2, 4) = c(4, 2) = 0.2;  // cov(down, pitch)
  c(1, 3) = c(3, 1) = 0.1;  // cov(east, roll)
  const cr::Matrix6d e = cr::poseCovarianceNedToEnu(c);
  EXPECT_DOUBLE_EQ(e(1, 5), -0.3);  // y = north, ENU yaw = pi/2 - heading
  EXPECT_DOUBLE_EQ(e(2, 4), 0.2);   // z = -down, FLU pitch = -pitch
  EXPECT_DOUBLE_EQ(e(0, 3), 0.1);   // x = east, roll unchanged
  EXPECT_DOUBLE_EQ(e(5, 5), 1.0);
}

TEST(Conversions, ImuInputs) {
  sensor_msgs::Imu imu;
  imu.header.stamp = ros::Time(1700000001.5);
  imu.orientation.w = 1.0;  // ENU identity: facing east, level
  core::Measurement m;
  ASSERT_TRUE(cr::fromImu(imu, &m));
  EXPECT_EQ(m.sensor, core::Sensor::kAttitude);
  EXPECT_NEAR(m.t, 1700000001.5, 1e-6);
  EXPECT_NEAR(m.v(2), 90 * kDeg, 1e-12);
  imu.orientation_covariance[0] = -1.0;
  EXPECT_FALSE(cr::fromImu(imu, &m));
  imu.orientation_covariance[0] = 0.0;
  imu.orientation.x = kNan;
  EXPECT_FALSE(cr::fromImu(imu, &m));
  imu.orientation.x = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(cr::fromImu(imu, &m));
  sensor_msgs::Imu zero;
  zero.orientation.w = 0.0;
  EXPECT_FALSE(cr::fromImu(zero, &m));
}

// Values the conversions pass on unchecked: the core's entry checks refuse them, once.
core::Navigator checkingNavigator() {
  core::NavParams p;
  p.use_dvl = true;
  return core::Navigator(p, core::VehicleModel());
}

TEST(Conversions, OtherInputs) {
  core::Navigator nav = checkingNavigator();
  can_msgs::Dvl dvl;
  dvl.header.stamp = ros::Time(1700000002.0);
  dvl.velocity.x = 1.0;
  dvl.velocity.y = 0.5;  // to port
  dvl.velocity.z = -0.2;
  dvl.valid = true;
  core::Measurement m;
  ASSERT_TRUE(cr::fromDvl(dvl, &m));
  EXPECT_EQ(m.sensor, core::Sensor::kDvl);
  EXPECT_NEAR(m.t, 1700000002.0, 1e-6);
  expectVec(m.v, {1.0, -0.5, 0.2});
  dvl.valid = false;
  EXPECT_FALSE(cr::fromDvl(dvl, &m));

  can_msgs::ActuatorState a;
  a.header.stamp = ros::Time(1700000003.0);
  a.fin_top = 0.1;
  a.fin_bottom = 0.2;
  a.fin_port = 0.3;
  a.fin_starboard = 0.4;
  a.prop_speed = 100.0;
  m = cr::fromActuatorState(a);
  EXPECT_EQ(m.sensor, core::Sensor::kActuators);
  EXPECT_NEAR(m.t, 1700000003.0, 1e-6);
  EXPECT_EQ(m.input.fin[0], 0.1);
  EXPECT_EQ(m.input.fin[3], 0.4);
  EXPECT_EQ(m.input.prop_speed, 100.0);
  a.fin_port = kNan;
  EXPECT_FALSE(nav.add(cr::fromActuatorState(a)));
  EXPECT_EQ(nav.rejections().at("nan:actuators"), 1u);

  can_msgs::Depth d;
  d.header.stamp = ros::Time(1700000004.0);
  d.depth = 12.5;
  m = cr::fromDepth(d);
  EXPECT_EQ(m.sensor, core::Sensor::kDepth);
  EXPECT_EQ(m.v(0), 12.5);
  d.depth = kNan;
  EXPECT_FALSE(nav.add(cr::fromDepth(d)));
  EXPECT_EQ(nav.rejections().at("nan:depth"), 1u);
}

TEST(Conversions, NavSatFixToLocal) {
  const core::LocalFrame frame(41.5, -70.6);
  sensor_msgs::NavSatFix fix;
  fix.header.stamp = ros::Time(1700000005.0);
  fix.status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
  fix.latitude = 41.501;  // 0.001 deg north: about 111 m
  fix.longitude = -70.6;
  core::Measurement m;
  ASSERT_TRUE(cr::fromNavSatFix(fix, frame, core::Sensor::kShipGps, &m));
  EXPECT_EQ(m.sensor, core::Sensor::kShipGps);
  EXPECT_NEAR(m.t, 1700000005.0, 1e-6);
  EXPECT_NEAR(m.v(0), 111.1, 0.5);
  EXPECT_NEAR(m.v(1), 0.0, 1e-6);
  ASSERT_TRUE(cr::fromNavSatFix(fix, frame, core::Sensor::kVehicleGps, &m));
  EXPECT_EQ(m.sensor, core::Sensor::kVehicleGps);
  fix.status.status = sensor_msgs::NavSatStatus::STATUS_NO_FIX;
  EXPECT_FALSE(cr::fromNavSatFix(fix, frame, core::Sensor::kVehicleGps, &m));
  fix.status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
  fix.latitude = kNan;
  EXPECT_FALSE(cr::fromNavSatFix(fix, frame, core::Sensor::kVehicleGps, &m));
}

TEST(Conversions, OwttRange) {
  const core::LocalFrame frame(41.5, -70.6);
  can_msgs::OwttRange m;
  m.header.stamp = ros::Time(1700000015.1);
  m.tol = ros::Time(1700000015.0);
  m.range = 150.0;
  m.range_rate_valid = false;
  m.ship_position_valid = true;
  m.ship_latitude = 41.5;
  m.ship_longitude = -70.6;
  m.ship_depth = 2.0;
  core::Measurement out = cr::fromOwttRange(m, &frame, false);
  const core::RangeMeasurement& r = out.range;
  EXPECT_EQ(out.sensor, core::Sensor::kRange);
  EXPECT_NEAR(out.t, 1700000015.1, 1e-6);
  EXPECT_NEAR(r.toa, 1700000015.1, 1e-6);  // toa zero: the header stamp
  EXPECT_NEAR(r.tol, 1700000015.0, 1e-6);
  EXPECT_FALSE(r.has_range_rate);
  EXPECT_FALSE(r.range_rate_scaled);
  EXPECT_TRUE(r.has_ship_position);
  EXPECT_NEAR(r.ship_n, 0.0, 1e-6);
  EXPECT_EQ(r.ship_depth, 2.0);
  EXPECT_FALSE(cr::fromOwttRange(m, nullptr).range.has_ship_position);
  m.ship_latitude = kNan;
  EXPECT_FALSE(cr::fromOwttRange(m, &frame).range.has_ship_position);
  // Ranges the core must refuse.
  core::Navigator nav = checkingNavigator();
  m.range = kNan;
  EXPECT_FALSE(nav.add(cr::fromOwttRange(m, &frame)));
  EXPECT_EQ(nav.rejections().at("nan:range"), 1u);
  m.range = -1.0;
  EXPECT_FALSE(nav.add(cr::fromOwttRange(m, &frame)));
  EXPECT_EQ(nav.rejections().at("out_of_range:range"), 1u);
}

TEST(Conversions, EstimateToOdometryAndFix) {
  core::Estimate est;
  est.time = 1700000020.5;
  est.position = {10, 20, 5};  // 10 m north, 20 m east, 5 m deep
  est.attitude = {0, 0, 90 * kDeg};
  est.velocity_ground = {1.0, 0.1, 0.2};
  est.rates = {0.0, 0.0, 0.05};  // turning to starboard
  est.position_cov = Eigen::Vector3d(1, 2, 3).asDiagonal();
  cr::Matrix6d pose = cr::Matrix6d::Identity();
  pose.topLeftCorner<3, 3>() = est.position_cov;
  const cr::Frames frames;
  nav_msgs::Odometry o;
  ASSERT_TRUE(cr::toOdometry(est, pose, cr::Matrix6d::Identity(), frames, &o));
  EXPECT_EQ(o.header.frame_id, "map");
  EXPECT_EQ(o.child_frame_id, "base_link");
  EXPECT_NEAR(o.header.stamp.toSec(), est.time, 1e-6);
  EXPECT_DOUBLE_EQ(o.pose.pose.position.x, 20);
  EXPECT_DOUBLE_EQ(o.pose.pose.position.y, 10);
  EXPECT_DOUBLE_EQ(o.pose.pose.position.z, -5);
  EXPECT_NEAR(std::abs(o.pose.pose.orientation.w), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(o.pose.covariance[0], 2);   // var(x = east)
  EXPECT_DOUBLE_EQ(o.pose.covariance[7], 1);   // var(y = north)
  EXPECT_DOUBLE_EQ(o.pose.covariance[14], 3);  // var(z)
  EXPECT_DOUBLE_EQ(o.twist.twist.linear.y, -0.1);
  EXPECT_DOUBLE_EQ(o.twist.twist.linear.z, -0.2);
  EXPECT_DOUBLE_EQ(o.twist.twist.angular.z, -0.05);  // starboard turn = negative FLU yaw rate
  EXPECT_TRUE(cr::isFinite(o));
  o.pose.covariance[20] = kNan;
  EXPECT_FALSE(cr::isFinite(o));

  const core::LocalFrame frame(41.5, -70.6);
  sensor_msgs::NavSatFix fix;
  ASSERT_TRUE(cr::toNavSatFix(est, frame, "base_link", &fix));
  EXPECT_GT(fix.latitude, 41.5);
  EXPECT_GT(fix.longitude, -70.6);
  EXPECT_NEAR(fix.altitude, -5.0, 1e-3);
  EXPECT_DOUBLE_EQ(fix.position_covariance[0], 2);  // ENU: east first
  EXPECT_EQ(fix.position_covariance_type, sensor_msgs::NavSatFix::COVARIANCE_TYPE_KNOWN);
  EXPECT_TRUE(cr::isFinite(fix));

  est.ship << 100, 50, 1.0, -0.5;  // n, e, v_n, v_e
  Eigen::Matrix4d sc = Eigen::Vector4d(1, 2, 3, 4).asDiagonal();
  nav_msgs::Odometry s;
  ASSERT_TRUE(cr::toShipOdometry(est, sc, frames, &s));
  EXPECT_EQ(s.child_frame_id, "ship");
  EXPECT_DOUBLE_EQ(s.pose.pose.position.x, 50);
  EXPECT_DOUBLE_EQ(s.pose.pose.position.y, 100);
  EXPECT_DOUBLE_EQ(s.twist.twist.linear.x, -0.5);
  EXPECT_DOUBLE_EQ(s.twist.twist.linear.y, 1.0);
  EXPECT_DOUBLE_EQ(s.pose.covariance[0], 2);
  EXPECT_DOUBLE_EQ(s.twist.covariance[0], 4);
  EXPECT_DOUBLE_EQ(s.pose.covariance[35], cr::kUnknownVariance);
}

TEST(Conversions, LineStripMarkerIsEnu) {
  cr::MarkerStyle st;
  st.ns = "track";
  st.id = 3;
  st.width = 0.5;
  st.frame_id = "map";
  visualization_msgs::Marker m;
  ASSERT_TRUE(cr::toLineStrip({Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(4, 5, 6)}, 100.5, st, &m));
  EXPECT_EQ(m.header.frame_id, "map");
  EXPECT_DOUBLE_EQ(m.header.stamp.toSec(), 100.5);
  EXPECT_EQ(m.ns, "track");
  EXPECT_EQ(m.id, 3);
  EXPECT_EQ(m.type, visualization_msgs::Marker::LINE_STRIP);
  EXPECT_EQ(m.action, visualization_msgs::Marker::ADD);
  EXPECT_DOUBLE_EQ(m.pose.orientation.w, 1.0);
  EXPECT_DOUBLE_EQ(m.scale.x, 0.5);
  ASSERT_EQ(m.points.size(), 2u);
  EXPECT_DOUBLE_EQ(m.points[0].x, 2);   // east
  EXPECT_DOUBLE_EQ(m.points[0].y, 1);   // north
  EXPECT_DOUBLE_EQ(m.points[0].z, -3);  // up = -depth
  EXPECT_TRUE(cr::isFinite(m));
  EXPECT_FALSE(cr::toLineStrip({Eigen::Vector3d(1, 2, 3)}, 100.5, st, &m));  // one point
  EXPECT_FALSE(
      cr::toLineStrip({Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(kNan, 5, 6)}, 100.5, st, &m));
  EXPECT_FALSE(cr::toLineStrip({Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(4, 5, 6)}, kNan, st, &m));
}

TEST(Conversions, EllipseAndCircleMarkers) {
  cr::MarkerStyle st;
  st.frame_id = "map";
  visualization_msgs::Marker m;
  Eigen::Matrix2d P;
  P << 4, 0, 0, 1;  // NED: sigma 2 m north, 1 m east
  ASSERT_TRUE(cr::toEllipseMarker(Eigen::Vector2d(100, 50), 2.0, P, 10.0, st, 4, &m));
  ASSERT_EQ(m.points.size(), 5u);
  EXPECT_NEAR(m.points[0].x, 50.0, 1e-9);  // 6 m north of the centre, in ENU
  EXPECT_NEAR(m.points[0].y, 106.0, 1e-9);
  EXPECT_NEAR(m.points[0].z, -2.0, 1e-12);
  EXPECT_NEAR(m.points[1].x, 53.0, 1e-9);  // 3 m east
  EXPECT_NEAR(m.points[1].y, 100.0, 1e-9);
  EXPECT_TRUE(cr::isFinite(m));
  // Degenerate covariances still draw (a point, a segment); broken ones never emit NaN.
  EXPECT_TRUE(
      cr::toEllipseMarker(Eigen::Vector2d(0, 0), 0.0, Eigen::Matrix2d::Zero(), 10.0, st, 36, &m));
  EXPECT_TRUE(cr::isFinite(m));
  P << 1, 1, 1, 1;
  EXPECT_TRUE(cr::toEllipseMarker(Eigen::Vector2d(0, 0), 0.0, P, 10.0, st, 36, &m));
  EXPECT_TRUE(cr::isFinite(m));
  for (const Eigen::Matrix2d& bad :
       {Eigen::Matrix2d(Eigen::Matrix2d::Constant(kNan)),
        Eigen::Matrix2d(Eigen::Vector2d(-1.0, 1.0).asDiagonal()),
        Eigen::Matrix2d(
            Eigen::Vector2d(std::numeric_limits<double>::infinity(), 1.0).asDiagonal())})
    EXPECT_FALSE(cr::toEllipseMarker(Eigen::Vector2d(0, 0), 0.0, bad, 10.0, st, 36, &m));
  EXPECT_FALSE(cr::toEllipseMarker(Eigen::Vector2d(kNan, 0), 0.0, Eigen::Matrix2d::Identity(), 10.0,
                                   st, 36, &m));
  EXPECT_FALSE(cr::toEllipseMarker(Eigen::Vector2d(0, 0), kNan, Eigen::Matrix2d::Identity(), 10.0,
                                   st, 36, &m));

  ASSERT_TRUE(cr::toCircleMarker(Eigen::Vector2d(10, 20), 1.0, 5.0, 10.0, st, 8, &m));
  ASSERT_EQ(m.points.size(), 9u);
  for (const auto& p : m.points) EXPECT_NEAR(std::hypot(p.x - 20.0, p.y - 10.0), 5.0, 1e-9);
  EXPECT_FALSE(cr::toCircleMarker(Eigen::Vector2d(10, 20), 1.0, kNan, 10.0, st, 8, &m));
  EXPECT_FALSE(cr::toCircleMarker(Eigen::Vector2d(10, 20), 1.0, -1.0, 10.0, st, 8, &m));
}

// ~nav as the parameter server holds it (an XmlRpc map) goes through the offline tools' YAML
// parser: values of every type arrive, and a typo'd key or a wrong type is refused by name.
TEST(NavParams, FromXmlRpcThroughTheYamlParser) {
  XmlRpc::XmlRpcValue nav;
  nav["estimator"] = std::string("can_dyn");
  nav["sigma_range"] = 2.5;
  nav["nis_window"] = 7;
  nav["estimate_model_error"] = true;
  nav["tol_slots"][0] = 1.0;
  nav["tol_slots"][1] = 6.5;
  core::NavParams p;
  std::string error;
  std::vector<std::string> renamed;  // sigma_range and tol_slots are the old names
  ASSERT_TRUE(cr::navParamsFromXmlRpc(nav, &p, &error, &renamed)) << error;
  ASSERT_EQ(renamed.size(), 2u);
  EXPECT_NE(renamed[0].find("is now"), std::string::npos) << renamed[0];
  EXPECT_EQ(p.variant, core::Variant::kCanDyn);
  EXPECT_DOUBLE_EQ(p.sigma_range, 2.5);
  EXPECT_EQ(p.nis_window, 7);
  EXPECT_TRUE(p.estimate_model_error);
  ASSERT_EQ(p.tol_slots.size(), 2u);
  EXPECT_DOUBLE_EQ(p.tol_slots[1], 6.5);

  XmlRpc::XmlRpcValue typo = nav;
  typo["sigma_rnage"] = 1.0;
  core::NavParams q;
  EXPECT_FALSE(cr::navParamsFromXmlRpc(typo, &q, &error));
  EXPECT_NE(error.find("sigma_rnage"), std::string::npos) << error;

  XmlRpc::XmlRpcValue wrong = nav;
  wrong["sigma_range"] = std::string("two");
  EXPECT_FALSE(cr::navParamsFromXmlRpc(wrong, &q, &error));
  EXPECT_NE(error.find("sigma_range"), std::string::npos) << error;

  XmlRpc::XmlRpcValue not_a_map(3.0);
  EXPECT_FALSE(cr::navParamsFromXmlRpc(not_a_map, &q, &error));
  EXPECT_NE(error.find("~nav must be a map"), std::string::npos) << error;
}

TEST(NavParams, NodeParamsAreChecked) {
  cr::NodeParams p;
  EXPECT_EQ(cr::validateNodeParams(p), "");
  p.queue_size = 0;
  EXPECT_NE(cr::validateNodeParams(p).find("queue_size"), std::string::npos);
  p = cr::NodeParams();
  p.track_max_points = 1;
  EXPECT_NE(cr::validateNodeParams(p).find("track_max_points"), std::string::npos);
  p = cr::NodeParams();
  p.output_period = std::nan("");
  EXPECT_NE(cr::validateNodeParams(p).find("output_period"), std::string::npos);
}

namespace {
std::string valueOf(const diagnostic_msgs::DiagnosticStatus& s, const std::string& key) {
  for (const auto& kv : s.values)
    if (kv.key == key) return kv.value;
  return "<missing>";
}
}  // namespace

// The filter's /diagnostics entry: its level follows the filter's health, and what an operator
// reads there is what the filter reported.
TEST(NavDiagnostics, FilterStatusLevelsAndValues) {
  cr::FilterReport r;
  r.node_name = "/can_nav";
  r.estimator = "can_dyn";
  EXPECT_EQ(cr::filterDiagnostics(r).level, diagnostic_msgs::DiagnosticStatus::WARN);
  EXPECT_EQ(cr::filterDiagnostics(r).name, "can_nav: filter");
  r.initialized = true;
  r.ranges_used = 12;
  r.hypothesis_names = {"changing", "steady", "none"};
  r.hypothesis_weights = {0.04, 0.95, 0.01};
  r.latency_p99 = 0.00095;
  r.rejections = {{"gate:range", 3}};
  r.ship_manoeuvres = 4;
  const diagnostic_msgs::DiagnosticStatus ok = cr::filterDiagnostics(r);
  EXPECT_EQ(ok.level, diagnostic_msgs::DiagnosticStatus::OK);
  EXPECT_EQ(valueOf(ok, "ranges_used"), "12");
  EXPECT_EQ(valueOf(ok, "ship_manoeuvres"), "4");
  EXPECT_EQ(valueOf(ok, "current_hypotheses"), "changing 0.04 steady 0.95 none 0.01");
  EXPECT_EQ(valueOf(ok, "range_to_odom_latency_p99_ms"), "0.95");
  EXPECT_EQ(valueOf(ok, "rejected/gate:range"), "3");
  r.diverged = true;
  r.range_nis_window_mean = 7.5;
  const diagnostic_msgs::DiagnosticStatus bad = cr::filterDiagnostics(r);
  EXPECT_EQ(bad.level, diagnostic_msgs::DiagnosticStatus::ERROR);
  EXPECT_NE(bad.message.find("7.5"), std::string::npos) << bad.message;
}

TEST(NavDiagnostics, InputsWarnOnlyWhenRequiredAndStale) {
  using S = diagnostic_msgs::DiagnosticStatus;
  EXPECT_EQ(cr::inputDiagnostics("n", "imu", "/imu", 0, 0, -1.0, 0, true, 5.0).level, S::WARN);
  EXPECT_EQ(cr::inputDiagnostics("n", "imu", "/imu", 0, 0, -1.0, 0, true, 5.0).message,
            "no messages");
  EXPECT_EQ(cr::inputDiagnostics("n", "imu", "/imu", 9, 4, 6.0, 0, true, 5.0).message, "stale");
  EXPECT_EQ(cr::inputDiagnostics("n", "imu", "/imu", 9, 4, 6.0, 0, true, 5.0).level, S::WARN);
  EXPECT_EQ(cr::inputDiagnostics("n", "gps", "/gps", 9, 0, 60.0, 0, false, 5.0).level, S::OK);
  const S fresh = cr::inputDiagnostics("n", "imu", "/imu", 40, 10, 0.05, 1.5e9, true, 5.0);
  EXPECT_EQ(fresh.level, S::OK);
  EXPECT_EQ(fresh.name, "n: input imu");
  EXPECT_EQ(valueOf(fresh, "rate_hz"), "10");
  EXPECT_EQ(valueOf(fresh, "topic"), "/imu");
}

namespace {
int countNs(const visualization_msgs::MarkerArray& a, const std::string& ns) {
  int n = 0;
  for (const auto& m : a.markers) n += m.ns == ns;
  return n;
}
core::Estimate estimateAt(double t, double north) {
  core::Estimate e;
  e.time = t;
  e.position = Eigen::Vector3d(north, 0.0, 5.0);
  e.position_cov = Eigen::Matrix3d::Identity() * 4.0;
  e.ship = Eigen::Vector4d(north, 300.0, 0.0, 0.0);
  e.ship_position_cov = Eigen::Matrix2d::Identity();
  return e;
}
}  // namespace

// ~markers without a roscore: what is drawn, how much of it is kept, a reset clears rviz, and a
// non-finite number never goes out.
TEST(NavMarkers, DrawsKeepsClearsAndSkipsNan) {
  cr::NodeParams p;
  p.marker_ellipses = 3;
  p.marker_range_circles = 2;
  cr::NavMarkers markers(p);
  EXPECT_FALSE(markers.dirty());
  for (int i = 0; i < 10; ++i) markers.addEstimate(estimateAt(100.0 + 10 * i, 10.0 * i), true);
  core::Navigator::RangeGeometry g;
  g.have_ship = true;
  g.ship_ne = Eigen::Vector2d(0.0, 300.0);
  g.horizontal_range = 250.0;
  g.position_ne = Eigen::Vector2d(90.0, 0.0);
  g.position_cov = Eigen::Matrix2d::Identity() * 9.0;
  for (int i = 0; i < 5; ++i) markers.addRange(200.0 + i, g, true);
  markers.addRange(210.0, g, false);
  core::Navigator::RangeGeometry no_clone = g;
  no_clone.have_ship = false;
  markers.addRange(211.0, no_clone, false);
  EXPECT_TRUE(markers.dirty());
  const visualization_msgs::MarkerArray a = markers.build(estimateAt(200.0, 95.0), true, true);
  EXPECT_FALSE(markers.dirty());
  EXPECT_EQ(countNs(a, "vehicle_track"), 1);
  EXPECT_EQ(countNs(a, "ship_track"), 1);
  EXPECT_EQ(countNs(a, "update_ellipses"), 3);  // the newest marker_ellipses
  EXPECT_EQ(countNs(a, "ranges_accepted"), 2);  // the newest marker_range_circles
  EXPECT_EQ(countNs(a, "ranges_rejected"), 1);
  EXPECT_EQ(countNs(a, "vehicle_ellipse"), 1);
  EXPECT_EQ(countNs(a, "ship_ellipse"), 1);
  EXPECT_EQ(markers.rangesWithoutClone(), 1u);
  for (const auto& m : a.markers) EXPECT_EQ(m.header.frame_id, p.frames.map);
  // Without a ship fix there is no ship to draw.
  EXPECT_EQ(countNs(markers.build(estimateAt(200.0, 95.0), true, false), "ship_ellipse"), 0);

  markers.clear();
  const visualization_msgs::MarkerArray c = markers.build(estimateAt(300.0, 0.0), false, false);
  ASSERT_FALSE(c.markers.empty());
  EXPECT_EQ(c.markers.front().action, visualization_msgs::Marker::DELETEALL);
  EXPECT_EQ(countNs(c, "update_ellipses"), 0);

  core::Estimate bad = estimateAt(400.0, 0.0);
  bad.position_cov(0, 0) = std::nan("");
  const uint64_t nan_before = markers.nanMarkers();
  const visualization_msgs::MarkerArray b = markers.build(bad, true, false);
  EXPECT_EQ(countNs(b, "vehicle_ellipse"), 0);
  EXPECT_GT(markers.nanMarkers(), nan_before);
}

// One TOA rule for the queue's ordering and the range itself: the modem's TOA when it has one,
// else the message stamp.
TEST(Conversions, ToaIsTheModemsElseTheStamp) {
  can_msgs::OwttRange msg;
  msg.header.stamp = ros::Time(1500000000.25);
  EXPECT_DOUBLE_EQ(cr::toaOf(msg), 1500000000.25);
  msg.toa = ros::Time(1499999999.5);
  EXPECT_DOUBLE_EQ(cr::toaOf(msg), 1499999999.5);
}
