#include "can_tools/ros/dive_to_bag.h"

#include <algorithm>
#include <cmath>

#include <can_msgs/ActuatorState.h>
#include <can_msgs/Depth.h>
#include <can_msgs/Dvl.h>
#include <can_msgs/OwttRange.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>

#include <marine_io/ros/time.h>

#include "can_nav/ros/conversions.h"

namespace can_tools {

namespace cr = can_nav::ros_glue;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

sensor_msgs::NavSatFix fix(const ros::Time& stamp, const std::string& frame, double lat, double lon,
                           double sigma_m) {
  sensor_msgs::NavSatFix f;
  f.header.stamp = stamp;
  f.header.frame_id = frame;
  f.status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
  f.status.service = sensor_msgs::NavSatStatus::SERVICE_GPS;
  f.latitude = lat;
  f.longitude = lon;
  f.altitude = 0.0;
  f.position_covariance[0] = f.position_covariance[4] = sigma_m * sigma_m;
  f.position_covariance[8] = 100.0;  // no vertical information in the dive files
  f.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN;
  return f;
}

using marine_io::stampedMessage;

}  // namespace

bool writeDiveBag(const Dive& dive, const std::string& path, const BagTopics& topics,
                  std::map<std::string, size_t>* counts, std::string* error) {
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    *error = path + ": " + e.what();
    return false;
  }
  counts->clear();
  bool ok = true;
  auto stamp = [&](double t, ros::Time* s) {
    // Bags refuse stamps before ros::TIME_MIN: a dive in relative time cannot become one.
    if (!marine_io::toRosTime(t, s) || *s < ros::TIME_MIN) {
      *error = "time " + std::to_string(t) + " is not a UTC epoch time a bag can hold";
      ok = false;
    }
    return ok;
  };
  auto write = [&](const std::string& topic, const ros::Time& s, const auto& msg) {
    bag.write(topic, s, msg);
    ++(*counts)[topic];
  };
  ros::Time s;
  try {
    const auto& a = dive.actuators;
    for (size_t i = 0; i < a.rows() && stamp(a.col("t")[i], &s); ++i) {
      auto m = stampedMessage<can_msgs::ActuatorState>(s, "base_link");
      m.fin_top = a.col("fin_top_rad")[i];  // already rad: readDive converts
      m.fin_bottom = a.col("fin_bottom_rad")[i];
      m.fin_port = a.col("fin_port_rad")[i];
      m.fin_starboard = a.col("fin_stbd_rad")[i];
      m.prop_speed = a.col("prop_rad_s")[i];  // rad/s
      m.commanded = true;
      write(topics.actuators, s, m);
    }
    const auto& h = dive.ahrs;
    for (size_t i = 0; i < h.rows() && stamp(h.col("t")[i], &s); ++i) {
      auto m = stampedMessage<sensor_msgs::Imu>(s, "base_link");
      const Eigen::Quaterniond q = cr::rpyNedToQuaternionEnu(
          h.col("roll_rad")[i], h.col("pitch_rad")[i], h.col("heading_rad")[i]);
      m.orientation.w = q.w();
      m.orientation.x = q.x();
      m.orientation.y = q.y();
      m.orientation.z = q.z();
      const double var = std::pow(1.0 * kDeg, 2);  // Table 1: 1 deg
      m.orientation_covariance[0] = m.orientation_covariance[4] = m.orientation_covariance[8] = var;
      m.angular_velocity_covariance[0] = -1.0;  // not measured (REP-145)
      m.linear_acceleration_covariance[0] = -1.0;
      write(topics.imu, s, m);
    }
    const auto& d = dive.depth;
    for (size_t i = 0; i < d.rows() && stamp(d.col("t")[i], &s); ++i) {
      auto m = stampedMessage<can_msgs::Depth>(s, "depth_sensor");
      m.depth = d.col("depth_m")[i];
      m.variance = 0.0;
      write(topics.depth, s, m);
    }
    if (dive.has_dvl()) {
      const auto& v = dive.dvl;
      for (size_t i = 0; i < v.rows() && stamp(v.col("t")[i], &s); ++i) {
        auto m = stampedMessage<can_msgs::Dvl>(s, "base_link");
        const Eigen::Vector3d flu =
            cr::frdToFlu(Eigen::Vector3d(v.col("u_mps")[i], v.col("v_mps")[i], v.col("w_mps")[i]));
        m.velocity.x = flu(0);
        m.velocity.y = flu(1);
        m.velocity.z = flu(2);
        m.altitude = -1.0;
        m.valid = true;
        write(topics.dvl, s, m);
      }
    }
    const auto& g = dive.vehicle_gps;
    for (size_t i = 0; i < g.rows() && stamp(g.col("t")[i], &s); ++i)
      write(topics.gps, s, fix(s, "gps", g.col("lat_deg")[i], g.col("lon_deg")[i], 2.0));
    const auto& sh = dive.ship_gps;
    for (size_t i = 0; i < sh.rows() && stamp(sh.col("t")[i], &s); ++i)
      write(topics.ship, s, fix(s, "ship_gps", sh.col("lat_deg")[i], sh.col("lon_deg")[i], 1.5));
    const auto& o = dive.owtt;
    for (size_t i = 0; i < o.rows() && stamp(o.col("toa")[i], &s); ++i) {
      auto m = stampedMessage<can_msgs::OwttRange>(s, "modem");
      ros::Time tol;
      if (!stamp(o.col("tol")[i], &tol)) break;
      m.tol = tol;
      m.toa = s;
      m.src = static_cast<uint8_t>(o.col("src")[i]);
      m.dest = static_cast<uint8_t>(o.col("dest")[i]);
      m.travel_time = o.col("travel_time_s")[i];
      m.sound_speed = dive.meta.sound_speed_mps;
      m.range = m.travel_time * m.sound_speed;
      m.range_rate = o.col("range_rate_mps")[i];
      m.range_rate_valid = true;
      m.ship_latitude = o.col("ship_lat_deg")[i];
      m.ship_longitude = o.col("ship_lon_deg")[i];
      m.ship_depth = o.col("ship_depth_m")[i];
      m.ship_position_valid = true;
      write(topics.owtt, s, m);
    }
  } catch (const rosbag::BagException& e) {
    *error = path + ": " + e.what();
    ok = false;
  }
  bag.close();
  return ok;
}

namespace {

// Appends one row to a table whose columns were set up front.
void addRow(Table* t, std::initializer_list<double> values) {
  size_t c = 0;
  for (double v : values) t->data[c++].push_back(v);
}

void setColumns(Table* t, const std::string& path, std::vector<std::string> cols) {
  t->path = path;
  t->columns = std::move(cols);
  t->data.assign(t->columns.size(), {});
}

// Bags from the nodes may interleave topics slightly out of stamp order; the tables must not,
// and they must not repeat a stamp (the first one is kept).
void sortByTime(Table* t) {
  if (t->rows() == 0) return;
  std::vector<size_t> idx(t->rows());
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  const auto& time = t->data[0];
  std::stable_sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return time[a] < time[b]; });
  for (auto& col : t->data) {
    std::vector<double> sorted(col.size());
    for (size_t i = 0; i < idx.size(); ++i) sorted[i] = col[idx[i]];
    col.swap(sorted);
  }
  for (size_t i = 1; i < t->rows(); ++i) {
    if (!(t->data[0][i] > t->data[0][i - 1])) {
      // Duplicate stamps: keep the first.
      for (auto& col : t->data) col.erase(col.begin() + static_cast<long>(i));
      --i;
    }
  }
}

}  // namespace

bool diveFromBag(const std::string& path, const BagTopics& topics, const std::string& truth_dir,
                 Dive* dive, std::map<std::string, size_t>* skipped, std::string* error) {
  Dive d;
  d.dir = truth_dir;
  d.meta.name = path.substr(path.find_last_of('/') + 1);
  setColumns(&d.actuators, path,
             {"t", "fin_top_rad", "fin_bottom_rad", "fin_port_rad", "fin_stbd_rad", "prop_rad_s"});
  setColumns(&d.ahrs, path, {"t", "heading_rad", "pitch_rad", "roll_rad"});
  setColumns(&d.depth, path, {"t", "depth_m"});
  setColumns(&d.dvl, path, {"t", "u_mps", "v_mps", "w_mps"});
  setColumns(&d.vehicle_gps, path, {"t", "lat_deg", "lon_deg"});
  setColumns(&d.ship_gps, path, {"t", "lat_deg", "lon_deg"});
  setColumns(&d.owtt, path,
             {"toa", "tol", "src", "dest", "travel_time_s", "ship_lat_deg", "ship_lon_deg",
              "ship_depth_m", "range_rate_mps"});
  skipped->clear();
  bool have_origin = false, have_c = false;
  try {
    rosbag::Bag bag(path, rosbag::bagmode::Read);
    const std::vector<std::string> wanted = {topics.actuators, topics.imu, topics.depth,
                                             topics.dvl,       topics.gps, topics.ship,
                                             topics.owtt};
    for (const rosbag::MessageInstance& mi : rosbag::View(bag, rosbag::TopicQuery(wanted))) {
      const std::string& topic = mi.getTopic();
      // A message that holds no measurement, or a row that is not finite (a Dive holds finite
      // values only, as readCsv keeps them), is skipped and counted.
      auto add = [&](Table* t, std::initializer_list<double> row) {
        if (std::all_of(row.begin(), row.end(), [](double v) { return std::isfinite(v); })) {
          addRow(t, row);
        } else {
          ++(*skipped)[topic];
        }
      };
      can_nav::core::Measurement c;
      if (auto m = mi.instantiate<can_msgs::ActuatorState>()) {
        c = cr::fromActuatorState(*m);
        add(&d.actuators, {c.t, c.input.fin[0], c.input.fin[1], c.input.fin[2], c.input.fin[3],
                           c.input.prop_speed});
      } else if (auto m = mi.instantiate<sensor_msgs::Imu>()) {
        if (!cr::fromImu(*m, &c)) {
          ++(*skipped)[topic];
          continue;
        }
        add(&d.ahrs, {c.t, c.v(2), c.v(1), c.v(0)});  // heading, pitch, roll
      } else if (auto m = mi.instantiate<can_msgs::Depth>()) {
        c = cr::fromDepth(*m);
        add(&d.depth, {c.t, c.v(0)});
      } else if (auto m = mi.instantiate<can_msgs::Dvl>()) {
        if (!cr::fromDvl(*m, &c)) {
          ++(*skipped)[topic];
          continue;
        }
        add(&d.dvl, {c.t, c.v(0), c.v(1), c.v(2)});
      } else if (auto m = mi.instantiate<sensor_msgs::NavSatFix>()) {
        if (!cr::isUsableFix(*m)) {
          ++(*skipped)[topic];
          continue;
        }
        Table* t = topic == topics.ship ? &d.ship_gps : &d.vehicle_gps;
        addRow(t, {m->header.stamp.toSec(), m->latitude, m->longitude});
        if (!have_origin && topic == topics.gps) {
          d.meta.origin_lat_deg = m->latitude;
          d.meta.origin_lon_deg = m->longitude;
          have_origin = true;
        }
      } else if (auto m = mi.instantiate<can_msgs::OwttRange>()) {
        const double toa = m->toa.isZero() ? m->header.stamp.toSec() : m->toa.toSec();
        const double c = m->sound_speed > 0.0 ? m->sound_speed : 1500.0;
        const double tt = m->range > 0.0 ? m->range / c : m->travel_time;
        if (!std::isfinite(toa) || !std::isfinite(tt) || !(tt > 0.0)) {
          ++(*skipped)[topic];
          continue;
        }
        if (!have_c) {
          d.meta.sound_speed_mps = c;
          have_c = true;
        }
        addRow(&d.owtt,
               {toa, m->tol.toSec(), double(m->src), double(m->dest), tt, m->ship_latitude,
                m->ship_longitude, m->ship_depth, m->range_rate_valid ? m->range_rate : 0.0});
      }
    }
  } catch (const rosbag::BagException& e) {
    *error = path + ": " + e.what();
    return false;
  }
  // Truth is scored in its folder's local frame, with its TDMA plan: navigate in that frame.
  if (!truth_dir.empty()) {
    DiveMeta meta;
    if (!readDiveMeta(truth_dir, &meta, error)) return false;
    d.meta.origin_lat_deg = meta.origin_lat_deg;
    d.meta.origin_lon_deg = meta.origin_lon_deg;
    d.meta.can_slots_s = meta.can_slots_s;
    d.meta.cycle_s = meta.cycle_s;
    d.meta.ship_transducer_depth_m = meta.ship_transducer_depth_m;
    have_origin = true;
  }
  if (!have_origin && d.ship_gps.rows() > 0) {
    d.meta.origin_lat_deg = d.ship_gps.data[1][0];
    d.meta.origin_lon_deg = d.ship_gps.data[2][0];
    have_origin = true;
  }
  for (Table* t : {&d.actuators, &d.ahrs, &d.depth, &d.dvl, &d.vehicle_gps, &d.ship_gps, &d.owtt})
    sortByTime(t);
  const std::vector<std::pair<const Table*, std::string>> required = {
      {&d.actuators, topics.actuators}, {&d.ahrs, topics.imu},      {&d.depth, topics.depth},
      {&d.vehicle_gps, topics.gps},     {&d.ship_gps, topics.ship}, {&d.owtt, topics.owtt}};
  for (const auto& r : required) {
    if (r.first->rows() == 0) {
      *error = path + ": no usable messages on " + r.second;
      return false;
    }
  }
  if (!have_origin) {
    *error = path + ": no GPS fix to put the local origin at";
    return false;
  }
  *dive = std::move(d);
  return true;
}

}  // namespace can_tools
