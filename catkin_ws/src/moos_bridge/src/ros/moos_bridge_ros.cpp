#include "moos_bridge/ros/moos_bridge_ros.h"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <iver3_interface/HelmCommand.h>
#include <std_msgs/Empty.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "marine_io/ros/params.h"
#include "moos_bridge/ros/conversions.h"

namespace moos_bridge {
namespace {

template <typename T>
bool required(const ros::NodeHandle& pnh, const std::string& key, T* v, std::string* error) {
  if (!pnh.getParam(key, *v)) {
    *error = "required parameter " + pnh.resolveName(key) + " is missing or of the wrong type";
    return false;
  }
  return true;
}

// A required key renamed to the unit-suffix convention (CONTRIBUTING.md): the old name is
// still read, with a warning naming the new one.
bool requiredRenamed(const ros::NodeHandle& pnh, const std::string& key, const std::string& old_key,
                     double* v, std::string* error) {
  if (!marine_io::getRenamedParam<double>(pnh, marine_io::Renamed{key, old_key, {}}, v,
                                          "moos_bridge")) {
    *error = "required parameter " + pnh.resolveName(key) + " is missing or of the wrong type";
    return false;
  }
  return true;
}

template <typename T>
void optional(const ros::NodeHandle& pnh, const std::string& key, T* v) {
  pnh.param(key, *v, *v);
  std::ostringstream s;
  s << *v;
  ROS_DEBUG_STREAM("moos_bridge: " << pnh.resolveName(key) << " = " << s.str());
}

std::string str(XmlRpc::XmlRpcValue& row, const char* key) {
  if (!row.hasMember(key) || row[key].getType() != XmlRpc::XmlRpcValue::TypeString) return "";
  return static_cast<std::string>(row[key]);
}

double num(XmlRpc::XmlRpcValue& row, const char* key, double dflt) {
  if (!row.hasMember(key)) return dflt;
  if (row[key].getType() == XmlRpc::XmlRpcValue::TypeDouble) return row[key];
  if (row[key].getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(row[key]);
  return NAN;
}

bool topicRules(const ros::NodeHandle& pnh, const std::string& key, bool need_interval,
                std::vector<TopicRule>* out, std::string* error) {
  XmlRpc::XmlRpcValue list;
  if (!pnh.getParam(key, list)) return true;
  if (list.getType() != XmlRpc::XmlRpcValue::TypeArray) {
    *error = pnh.resolveName(key) + " must be a list";
    return false;
  }
  for (int i = 0; i < list.size(); ++i) {
    TopicRule r;
    r.topic = str(list[i], "topic");
    r.var = str(list[i], "var");
    const std::string type = str(list[i], "type");
    r.min_interval_s = num(list[i], "min_interval_s", 0.0);
    if (r.topic.empty() || r.var.empty() || (type != "double" && type != "string") ||
        !(r.min_interval_s >= 0.0) || (!need_interval && list[i].hasMember("min_interval_s"))) {
      *error = pnh.resolveName(key) + "[" + std::to_string(i) +
               "] needs topic, var and type (double|string); min_interval_s >= 0 only for "
               "ros_to_moos";
      return false;
    }
    r.is_string = type == "string";
    out->push_back(r);
  }
  return true;
}

}  // namespace

bool loadParams(const ros::NodeHandle& pnh, BridgeParams* p, std::string* error) {
  auto& c = p->client;
  if (!required(pnh, "moos/host", &c.host, error)) return false;
  if (!required(pnh, "moos/port", &c.port, error)) return false;
  if (!required(pnh, "moos/name", &c.name, error)) return false;
  if (!requiredRenamed(pnh, "moos/lat_origin_deg", "moos/lat_origin", &p->lat_origin_deg, error)) {
    return false;
  }
  if (!requiredRenamed(pnh, "moos/long_origin_deg", "moos/long_origin", &p->long_origin_deg,
                       error)) {
    return false;
  }
  std::string grid = "local", skew = "auto";
  optional(pnh, "moos/grid", &grid);
  optional(pnh, "moos/skew", &skew);
  optional(pnh, "moos/heartbeat_period_s", &c.heartbeat_period_s);
  optional(pnh, "moos/link_timeout_s", &c.link_timeout_s);
  optional(pnh, "moos/connect_timeout_s", &c.connect_timeout_s);
  optional(pnh, "moos/reconnect_min_s", &c.reconnect_min_s);
  optional(pnh, "moos/reconnect_max_s", &c.reconnect_max_s);
  int outbox = static_cast<int>(c.outbox_limit),
      max_str = static_cast<int>(c.limits.max_string_bytes);
  optional(pnh, "moos/outbox_limit", &outbox);
  optional(pnh, "moos/max_string_bytes", &max_str);
  if (c.port < 1 || c.port > 65535) return *error = "moos/port must be in [1, 65535]", false;
  if (c.name.empty()) return *error = "moos/name must not be empty", false;
  if (grid == "local") {
    p->grid = core::GridKind::kLocalGrid;
  } else if (grid == "utm") {
    p->grid = core::GridKind::kUtm;
  } else {
    return *error = "moos/grid must be local or utm", false;
  }
  if (skew == "auto") {
    c.skew_mode = protocol::SkewMode::kAuto;
  } else if (skew == "always") {
    c.skew_mode = protocol::SkewMode::kAlways;
  } else if (skew == "never") {
    c.skew_mode = protocol::SkewMode::kNever;
  } else {
    return *error = "moos/skew must be auto, always or never", false;
  }
  if (!core::MoosGrid(p->lat_origin_deg, p->long_origin_deg, p->grid).valid()) {
    return *error = "moos/lat_origin_deg, moos/long_origin_deg out of range for the grid", false;
  }
  if (!(c.heartbeat_period_s > 0.0 && c.heartbeat_period_s < 5.0)) {
    return *error = "moos/heartbeat_period_s must be in (0, 5) (the DB drops clients silent 5 s)",
           false;
  }
  if (!(c.link_timeout_s > c.heartbeat_period_s)) {
    return *error = "moos/link_timeout_s must exceed moos/heartbeat_period_s", false;
  }
  if (!(c.connect_timeout_s > 0.0) || !(c.reconnect_min_s > 0.0) ||
      !(c.reconnect_max_s >= c.reconnect_min_s)) {
    return *error =
               "moos/connect_timeout_s, reconnect_min_s > 0 and reconnect_max_s >= "
               "reconnect_min_s",
           false;
  }
  if (outbox < 1 || max_str < 64)
    return *error = "moos/outbox_limit >= 1, max_string_bytes >= 64", false;
  c.outbox_limit = static_cast<std::size_t>(outbox);
  c.limits.max_string_bytes = static_cast<std::size_t>(max_str);

  XmlRpc::XmlRpcValue outs;
  if (!pnh.getParam("outputs", outs) || outs.getType() != XmlRpc::XmlRpcValue::TypeArray) {
    return *error = "required parameter " + pnh.resolveName("outputs") + " (a list) is missing",
           false;
  }
  for (int i = 0; i < outs.size(); ++i) {
    const std::string var = str(outs[i], "var"), field = str(outs[i], "field");
    const auto f = core::navFieldFromName(field);
    const double iv = num(outs[i], "min_interval_s", 0.0);
    if (var.empty() || !f || !(iv >= 0.0)) {
      return *error = pnh.resolveName("outputs") + "[" + std::to_string(i) +
                      "] needs var, a known field and min_interval_s >= 0 (got field '" + field +
                      "')",
             false;
    }
    p->outputs.push_back({var, *f, iv});
  }
  if (!topicRules(pnh, "ros_to_moos", true, &p->ros_to_moos, error)) return false;
  if (!topicRules(pnh, "moos_to_ros", false, &p->moos_to_ros, error)) return false;

  auto& g = p->gate;
  optional(pnh, "helm/enabled", &p->helm_enabled);
  optional(pnh, "helm/heading_var", &g.heading_var);
  optional(pnh, "helm/speed_var", &g.speed_var);
  optional(pnh, "helm/depth_var", &g.depth_var);
  optional(pnh, "helm/state_var", &g.state_var);
  std::vector<std::string> states(g.drive_states.begin(), g.drive_states.end());
  pnh.param("helm/drive_states", states, states);
  g.drive_states = std::set<std::string>(states.begin(), states.end());
  optional(pnh, "helm/timeout_s", &g.timeout_s);
  optional(pnh, "helm/forward_period_s", &g.forward_period_s);
  optional(pnh, "helm/max_pitch_rad", &p->max_pitch_rad);
  optional(pnh, "helm/evaluate_period_s", &p->evaluate_period_s);
  if (g.drive_states.empty()) return *error = "helm/drive_states must not be empty", false;
  if (!(g.timeout_s > 0.0) || !(g.forward_period_s > 0.0) || !(p->evaluate_period_s > 0.0) ||
      !(p->max_pitch_rad >= 0.0)) {
    return *error = "helm/timeout_s, forward_period_s, evaluate_period_s > 0, max_pitch_rad >= 0",
           false;
  }
  optional(pnh, "topics/fix", &p->fix_topic);
  optional(pnh, "topics/odom", &p->odom_topic);
  optional(pnh, "topics/status", &p->status_topic);
  optional(pnh, "topics/helm_command", &p->helm_command_topic);
  optional(pnh, "topics/helm_release", &p->helm_release_topic);
  optional(pnh, "diagnostics_period_s", &p->diagnostics_period_s);
  if (!(p->diagnostics_period_s > 0.0)) return *error = "diagnostics_period_s must be > 0", false;
  return true;
}

MoosBridgeRos::MoosBridgeRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : nh_(nh), pnh_(pnh), name_(name) {
  std::string error;
  if (!loadParams(pnh_, &p_, &error)) throw std::runtime_error(error);
  mapper_.reset(new core::NavMapper(
      p_.outputs, core::MoosGrid(p_.lat_origin_deg, p_.long_origin_deg, p_.grid)));
  gate_.reset(new core::HelmGate(p_.gate));

  pub_diag_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  if (p_.helm_enabled) {
    pub_helm_ = nh_.advertise<iver3_interface::HelmCommand>(p_.helm_command_topic, 10);
    pub_release_ = nh_.advertise<std_msgs::Empty>(p_.helm_release_topic, 10);
  }
  for (const auto& r : p_.moos_to_ros) {
    pub_extra_[r.var] = r.is_string ? nh_.advertise<std_msgs::String>(r.topic, 10)
                                    : nh_.advertise<std_msgs::Float64>(r.topic, 10);
  }

  client_.reset(new protocol::MoosClient(p_.client));
  client_->setMailCallback([this](const std::vector<protocol::MoosMessage>& m) { onMail(m); });
  client_->setLinkCallback([this](bool up, const std::string& why) { onLink(up, why); });
  if (p_.helm_enabled) {
    for (const auto& v : gate_->variables()) client_->subscribe(v, 0.0);
  }
  for (const auto& r : p_.moos_to_ros) client_->subscribe(r.var, 0.0);

  sub_fix_ = nh_.subscribe(p_.fix_topic, 10, &MoosBridgeRos::onFix, this);
  sub_odom_ = nh_.subscribe(p_.odom_topic, 10, &MoosBridgeRos::onOdom, this);
  sub_status_ = nh_.subscribe(p_.status_topic, 2, &MoosBridgeRos::onStatus, this);
  for (const auto& r : p_.ros_to_moos) {
    if (r.is_string) {
      sub_extra_.push_back(nh_.subscribe<std_msgs::String>(
          r.topic, 10, [this, r](const std_msgs::String::ConstPtr& m) {
            std::lock_guard<std::mutex> lk(mutex_);
            if (topic_limiter_.allow(r.var, r.min_interval_s, protocol::systemUnixTime())) {
              client_->notify(r.var, m->data);
            }
          }));
    } else {
      sub_extra_.push_back(nh_.subscribe<std_msgs::Float64>(
          r.topic, 10, [this, r](const std_msgs::Float64::ConstPtr& m) {
            std::lock_guard<std::mutex> lk(mutex_);
            if (!std::isfinite(m->data)) {
              ++bad_fix_;
              return;
            }
            if (topic_limiter_.allow(r.var, r.min_interval_s, protocol::systemUnixTime())) {
              client_->notify(r.var, m->data);
            }
          }));
    }
  }
  // Wall timers: the gate and the link are wall-clock matters, also under sim time.
  if (p_.helm_enabled) {
    eval_timer_ = nh_.createWallTimer(ros::WallDuration(p_.evaluate_period_s),
                                      [this](const ros::WallTimerEvent&) { evaluate(); });
  }
  diag_timer_ = nh_.createWallTimer(ros::WallDuration(p_.diagnostics_period_s),
                                    [this](const ros::WallTimerEvent&) { publishDiagnostics(); });
  client_->start();
  ROS_INFO_STREAM_NAMED(name_,
                        name_ << ": MOOSDB " << p_.client.host << ":" << p_.client.port << " as "
                              << p_.client.name << ", origin " << p_.lat_origin_deg << ", "
                              << p_.long_origin_deg
                              << (p_.grid == core::GridKind::kUtm ? " (UTM)" : " (local grid)"));
}

MoosBridgeRos::~MoosBridgeRos() {
  // Stop the worker before anything it calls back into goes away; publish nothing here.
  if (client_) client_->stop();
  eval_timer_.stop();
  diag_timer_.stop();
}

void MoosBridgeRos::post(const std::vector<core::Posting>& ps) {
  // One time for one message's postings: NAV_X and NAV_Y of a fix must pair up by time.
  const double t = client_->moosTime();
  for (const auto& p : ps) {
    if (p.is_string) {
      client_->notifyAt(p.var, p.text, t);
    } else {
      client_->notifyAt(p.var, p.value, t);
    }
  }
}

void MoosBridgeRos::onFix(const sensor_msgs::NavSatFix::ConstPtr& msg) {
  core::NavFix f;
  std::lock_guard<std::mutex> lk(mutex_);
  if (!fixToCore(*msg, &f)) {
    ++bad_fix_;
    return;
  }
  ++fixes_in_;
  post(mapper_->fromFix(f, health_, protocol::systemUnixTime()));
}

void MoosBridgeRos::onOdom(const nav_msgs::Odometry::ConstPtr& msg) {
  core::NavMotion m;
  std::lock_guard<std::mutex> lk(mutex_);
  if (!odomToCore(*msg, &m)) {
    ++bad_odom_;
    return;
  }
  ++odoms_in_;
  post(mapper_->fromMotion(m, protocol::systemUnixTime()));
}

void MoosBridgeRos::onStatus(const can_msgs::NavStatus::ConstPtr& msg) {
  std::lock_guard<std::mutex> lk(mutex_);
  health_ = statusToCore(*msg);
}

void MoosBridgeRos::onMail(const std::vector<protocol::MoosMessage>& mail) {
  const double now = protocol::systemUnixTime();
  std::lock_guard<std::mutex> lk(mutex_);
  for (const auto& m : mail) {
    gate_->onMail(m, now);
    const auto it = pub_extra_.find(m.key);
    if (it == pub_extra_.end()) continue;
    for (const auto& r : p_.moos_to_ros) {
      if (r.var != m.key) continue;
      if (r.is_string && m.isString()) {
        std_msgs::String s;
        s.data = m.text;
        it->second.publish(s);
      } else if (!r.is_string && m.isDouble() && std::isfinite(m.value)) {
        std_msgs::Float64 d;
        d.data = m.value;
        it->second.publish(d);
      }
    }
  }
}

void MoosBridgeRos::onLink(bool up, const std::string& why) {
  std::lock_guard<std::mutex> lk(mutex_);
  if (up) {
    ROS_INFO_STREAM_NAMED(
        name_, name_ << ": connected to the MOOSDB at " << p_.client.host << ":" << p_.client.port);
  } else {
    ROS_WARN_STREAM_NAMED(name_, name_ << ": MOOSDB link lost (" << why << ")");
  }
  gate_->setLink(up);
  // Release at once on a lost link rather than at the next timer tick.
  if (!up && p_.helm_enabled) apply(gate_->evaluate(protocol::systemUnixTime()));
}

void MoosBridgeRos::evaluate() {
  std::lock_guard<std::mutex> lk(mutex_);
  apply(gate_->evaluate(protocol::systemUnixTime()));
}

void MoosBridgeRos::apply(const core::GateAction& a) {
  if (a.kind == core::GateAction::kForward) {
    iver3_interface::HelmCommand::Ptr c(
        new iver3_interface::HelmCommand(setpointToHelm(a.setpoint, p_.max_pitch_rad)));
    pub_helm_.publish(c);
    ++helm_commands_;
  } else if (a.kind == core::GateAction::kRelease) {
    pub_release_.publish(std_msgs::Empty::Ptr(new std_msgs::Empty));
    ++helm_releases_;
    last_release_reason_ = a.reason;
    ROS_WARN_STREAM_NAMED(name_, name_ << ": helm released (" << a.reason << ")");
  }
}

void MoosBridgeRos::publishDiagnostics() {
  const protocol::ClientStatus st = client_->status();
  const double now = protocol::systemUnixTime();
  diagnostic_msgs::DiagnosticArray::Ptr arr(new diagnostic_msgs::DiagnosticArray);
  arr->header.stamp = ros::Time::now();
  auto kv = [](diagnostic_msgs::DiagnosticStatus* s, const std::string& k, const std::string& v) {
    diagnostic_msgs::KeyValue e;
    e.key = k;
    e.value = v;
    s->values.push_back(e);
  };
  auto num = [](double v) {
    std::ostringstream o;
    o << v;
    return o.str();
  };
  diagnostic_msgs::DiagnosticStatus link;
  link.name = name_ + ": MOOSDB link";
  link.hardware_id = p_.client.host + ":" + std::to_string(p_.client.port);
  link.level = st.connected ? diagnostic_msgs::DiagnosticStatus::OK
                            : diagnostic_msgs::DiagnosticStatus::ERROR;
  link.message = st.connected ? "connected" : "not connected: " + st.last_error;
  kv(&link, "connected", st.connected ? "true" : "false");
  kv(&link, "community", st.community);
  kv(&link, "db_host", st.db_host);
  kv(&link, "skew_s", num(st.skew_s));
  kv(&link, "connects", std::to_string(st.connects));
  kv(&link, "connect_failures", std::to_string(st.connect_failures));
  kv(&link, "disconnects", std::to_string(st.disconnects));
  kv(&link, "msgs_in", std::to_string(st.msgs_in));
  kv(&link, "msgs_out", std::to_string(st.msgs_out));
  kv(&link, "packets_in", std::to_string(st.packets_in));
  kv(&link, "packets_out", std::to_string(st.packets_out));
  kv(&link, "outbox_dropped", std::to_string(st.outbox_dropped));
  kv(&link, "last_rx_age_s", st.last_rx_wall > 0 ? num(now - st.last_rx_wall) : "never");
  for (const auto& e : st.errors) kv(&link, "error/" + e.first, std::to_string(e.second));
  arr->status.push_back(link);

  diagnostic_msgs::DiagnosticStatus helm;
  helm.name = name_ + ": helm";
  {
    std::lock_guard<std::mutex> lk(mutex_);
    kv(&helm, "fixes_in", std::to_string(fixes_in_));
    kv(&helm, "odoms_in", std::to_string(odoms_in_));
    kv(&helm, "bad_fix", std::to_string(bad_fix_));
    kv(&helm, "bad_odom", std::to_string(bad_odom_));
    for (const auto& r : mapper_->refused()) {
      kv(&helm, "nav_refused/" + r.first, std::to_string(r.second));
    }
    helm.level = diagnostic_msgs::DiagnosticStatus::OK;
    if (!p_.helm_enabled) {
      helm.message = "helm disabled";
    } else {
      helm.message = gate_->forwarding() ? "forwarding" : "not forwarding: " + gate_->reason();
      kv(&helm, "forwarding", gate_->forwarding() ? "true" : "false");
      kv(&helm, "gate_reason", gate_->reason());
      kv(&helm, "helm_state", gate_->helmState());
      for (const auto& v : {p_.gate.heading_var, p_.gate.speed_var, p_.gate.depth_var}) {
        const double a = gate_->age(v, now);
        kv(&helm, "age_s/" + v, a < 0 ? "never" : num(a));
      }
      kv(&helm, "helm_commands", std::to_string(helm_commands_));
      kv(&helm, "helm_releases", std::to_string(helm_releases_));
      kv(&helm, "last_release_reason", last_release_reason_);
      for (const auto& r : gate_->refusals()) {
        kv(&helm, "refused/" + r.first, std::to_string(r.second));
      }
      if (!gate_->refusals().empty()) helm.level = diagnostic_msgs::DiagnosticStatus::WARN;
    }
  }
  arr->status.push_back(helm);
  pub_diag_.publish(arr);
}

}  // namespace moos_bridge
