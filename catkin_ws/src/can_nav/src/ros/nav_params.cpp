#include "can_nav/ros/nav_params.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include <marine_io/ros/params.h>

#include "can_nav/config_io.h"

namespace can_nav {
namespace ros_glue {
namespace {

// The filter parameters live on the parameter server as a map. Writing it back out as YAML
// keeps one parser (loadNavParamsFromYaml), so a typo'd key fails here exactly as it does for
// the offline evaluator.
bool xmlRpcToYaml(const XmlRpc::XmlRpcValue& v, std::ostringstream* out) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      *out << (static_cast<bool>(v) ? "true" : "false");
      return true;
    case XmlRpc::XmlRpcValue::TypeInt:
      *out << static_cast<int>(v);
      return true;
    case XmlRpc::XmlRpcValue::TypeDouble:
      *out << std::setprecision(17) << static_cast<double>(v);
      return true;
    case XmlRpc::XmlRpcValue::TypeString: {
      *out << '"';
      for (char c : static_cast<std::string>(v)) {
        if (c == '"' || c == '\\') *out << '\\';
        *out << c;
      }
      *out << '"';
      return true;
    }
    case XmlRpc::XmlRpcValue::TypeArray: {
      *out << '[';
      for (int i = 0; i < v.size(); ++i) {
        if (i) *out << ", ";
        if (!xmlRpcToYaml(v[i], out)) return false;
      }
      *out << ']';
      return true;
    }
    case XmlRpc::XmlRpcValue::TypeStruct: {
      *out << '{';
      bool first = true;
      for (auto it = v.begin(); it != v.end(); ++it) {
        if (!first) *out << ", ";
        first = false;
        *out << '"' << it->first << "\": ";
        if (!xmlRpcToYaml(it->second, out)) return false;
      }
      *out << '}';
      return true;
    }
    default:
      return false;
  }
}

}  // namespace

bool navParamsFromXmlRpc(const XmlRpc::XmlRpcValue& v, core::NavParams* params, std::string* error,
                         std::vector<std::string>* warnings) {
  std::ostringstream yaml;
  if (v.getType() != XmlRpc::XmlRpcValue::TypeStruct || !xmlRpcToYaml(v, &yaml)) {
    *error = "~nav must be a map of filter parameters";
    return false;
  }
  return loadNavParamsFromYaml(yaml.str(), "~nav", params, error, true, warnings);
}

namespace {

void loadSoundSpeedProfileParams(marine_io::ParamReader* r, NodeParams* p) {
  const ::ros::NodeHandle& pnh = r->handle();
  const std::string file = r->optional<std::string>("sound_speed_profile_file", "");
  const std::string depth_key = "sound_speed_profile/depth_m";
  const std::string speed_key = "sound_speed_profile/sound_speed_mps";
  // A list has no default to log: each is read only when it is set.
  std::vector<double> depth, speed;
  const bool listed = pnh.hasParam(depth_key) || pnh.hasParam(speed_key);
  if (pnh.hasParam(depth_key)) depth = r->required<std::vector<double>>(depth_key);
  if (pnh.hasParam(speed_key)) speed = r->required<std::vector<double>>(speed_key);
  marine_io::SoundSpeedProfile profile;
  std::string why;
  bool ok = true;
  if (!file.empty()) {
    ok = marine_io::loadSoundSpeedProfile(file, p->sound_speed_profile_latitude, &profile, &why);
  } else if (listed) {
    ok = marine_io::makeSoundSpeedProfile(depth, speed, &profile, &why);
    profile.source = pnh.resolveName("sound_speed_profile");
    if (!ok) why = pnh.resolveName("sound_speed_profile") + ": " + why;
  } else {
    return;  // none: the ranges' own speed
  }
  if (!ok) {
    // A profile at sea comes from a cast that may be missing or garbled: navigate without it.
    p->sound_speed_profile_error = why;
    ROS_WARN_NAMED(r->logName(),
                   "sound-speed profile unusable (%s): the ranges keep their own sound speed, "
                   "with the wider prior of a constant",
                   why.c_str());
    return;
  }
  p->sound_speed_profile = profile;
  ROS_INFO_NAMED(r->logName(), "sound-speed profile %s: %zu depths, %.1f-%.1f m",
                 profile.source.c_str(), profile.depth_m.size(), profile.depth_m.front(),
                 profile.depth_m.back());
}

}  // namespace

bool loadNodeParams(const ::ros::NodeHandle& pnh, const std::string& name, NodeParams* node,
                    core::NavParams* nav, core::VehicleModel* model, std::string* error) {
  marine_io::ParamReader r(pnh, name);
  NodeParams& p = *node;
  p.frames.map = r.optional<std::string>("map_frame_id", p.frames.map);
  p.frames.base = r.optional<std::string>("base_frame_id", p.frames.base);
  p.frames.ship = r.optional<std::string>("ship_frame_id", p.frames.ship);
  p.publish_tf = r.optional("publish_tf", p.publish_tf);
  p.origin_from_first_fix = r.optional("origin/from_first_fix", p.origin_from_first_fix);
  if (!p.origin_from_first_fix) {
    // Required only without the first fix to take it from.
    p.origin_latitude =
        r.required<double>(marine_io::Renamed{"origin/latitude_deg", "origin/latitude", {}});
    p.origin_longitude =
        r.required<double>(marine_io::Renamed{"origin/longitude_deg", "origin/longitude", {}});
    p.origin_height = r.renamed("origin/height_m", "origin/height", p.origin_height);
    std::ostringstream s;
    s << "origin out of range: " << p.origin_latitude << ", " << p.origin_longitude << ", "
      << p.origin_height;
    if (r.ok() &&
        r.check(std::abs(p.origin_latitude) < 90.0 && std::abs(p.origin_longitude) <= 360.0 &&
                    std::isfinite(p.origin_height),
                "origin", s.str())) {
      ROS_INFO_NAMED(name, "origin %.8f, %.8f, %.2f m", p.origin_latitude, p.origin_longitude,
                     p.origin_height);
    }
  }
  p.output_period = r.renamed("output_period_s", "output_period", p.output_period);
  p.time_jump_threshold =
      r.renamed("time_jump_threshold_s", "time_jump_threshold", p.time_jump_threshold);
  p.idle_flush_timeout =
      r.renamed("idle_flush_timeout_s", "idle_flush_timeout", p.idle_flush_timeout);
  p.diagnostics_period =
      r.renamed("diagnostics_period_s", "diagnostics_period", p.diagnostics_period);
  p.input_timeout = r.renamed("input_timeout_s", "input_timeout", p.input_timeout);
  p.queue_size = r.optional("queue_size", p.queue_size);
  p.max_queue = r.optional("max_queue", p.max_queue);
  p.publish_markers = r.optional("publish_markers", p.publish_markers);
  p.marker_period = r.renamed("marker_period_s", "marker_period", p.marker_period);
  p.marker_ellipses = r.optional("marker_ellipses", p.marker_ellipses);
  p.marker_range_circles = r.optional("marker_range_circles", p.marker_range_circles);
  p.track_period = r.renamed("track_period_s", "track_period", p.track_period);
  p.track_min_distance =
      r.renamed("track_min_distance_m", "track_min_distance", p.track_min_distance);
  p.track_max_points = r.optional("track_max_points", p.track_max_points);
  p.range_rate_from_doppler = r.optional("range_rate_from_doppler", p.range_rate_from_doppler);
  p.sound_speed_profile_latitude =
      r.optional("sound_speed_profile_latitude_deg",
                 p.origin_from_first_fix ? p.sound_speed_profile_latitude : p.origin_latitude);
  loadSoundSpeedProfileParams(&r, &p);
  const std::string invalid = validateNodeParams(p);
  if (!invalid.empty()) r.fail(invalid);

  r.check(pnh.hasParam("nav"), "nav", "is required (load config/nav_default.yaml into it)");
  const XmlRpc::XmlRpcValue nav_value = r.required<XmlRpc::XmlRpcValue>("nav");
  const std::string model_file = r.optional<std::string>("model_file", "");
  if (!r.finish(error)) return false;

  std::vector<std::string> renamed;
  if (!navParamsFromXmlRpc(nav_value, nav, error, &renamed)) return false;
  for (const std::string& w : renamed) ROS_WARN_NAMED(name, "%s", w.c_str());
  const std::string diff = diffNavParams(*nav, core::NavParams());
  ROS_INFO_NAMED(name, "estimator %s; differs from the core defaults in: %s",
                 core::variantName(nav->variant).c_str(), diff.empty() ? "-" : diff.c_str());

  if (nav->dynamic_model) {
    if (model_file.empty()) {
      *error = pnh.resolveName("model_file") + " is required by estimator " +
               core::variantName(nav->variant);
      return false;
    }
    if (!loadVehicleModel(model_file, model, error)) {
      *error = "model_file: " + *error;
      return false;
    }
    ROS_INFO_NAMED(name, "vehicle model %s", model_file.c_str());
  } else if (!model_file.empty()) {
    ROS_INFO_NAMED(name, "model_file %s unused by estimator %s", model_file.c_str(),
                   core::variantName(nav->variant).c_str());
  }
  return true;
}

std::string validateNodeParams(const NodeParams& p) {
  if (!(p.output_period >= 0.0) || !(p.time_jump_threshold > 0.0) ||
      !(p.idle_flush_timeout > 0.0) || !(p.diagnostics_period > 0.0) || !(p.input_timeout > 0.0) ||
      p.queue_size < 1 || p.max_queue < 1)
    return "output_period_s must be >= 0; time_jump_threshold_s, idle_flush_timeout_s, "
           "diagnostics_period_s, input_timeout_s > 0; queue_size, max_queue >= 1";
  if (!(p.marker_period > 0.0) || p.marker_ellipses < 0 || p.marker_range_circles < 0 ||
      !(p.track_period >= 0.0) || !(p.track_min_distance >= 0.0) || p.track_max_points < 2)
    return "marker_period_s must be > 0; marker_ellipses, marker_range_circles, track_period_s, "
           "track_min_distance_m >= 0; track_max_points >= 2";
  return "";
}

}  // namespace ros_glue
}  // namespace can_nav
