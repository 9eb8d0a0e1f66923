#include "moos_bridge/ros/moos_bridge_ros.h"

#include <can_msgs/HelmCommand.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <std_msgs/Empty.h>

#include <cmath>
#include <stdexcept>

#include "marine_io/ros/diagnostics.h"
#include "marine_io/ros/params.h"
#include "moos_bridge/ros/conversions.h"

namespace moos_bridge {
namespace {

using marine_io::ParamReader;
using marine_io::Renamed;

std::string str(XmlRpc::XmlRpcValue& row, const char* key) {
  if (!row.hasMember(key) || row[key].getType() != XmlRpc::XmlRpcValue::TypeString) return "";
  return static_cast<std::string>(row[key]);
}

// A number member of a list row: @p dflt when absent, NaN (refused by the range checks) when it
// is not a number.
double num(XmlRpc::XmlRpcValue& row, const char* key, double dflt) {
  if (!row.hasMember(key)) return dflt;
  double v = NAN;
  return marine_io::xmlNumber(row[key], &v) ? v : NAN;
}

// A list parameter: true with @p list set when it is there and a list; a wrong type is recorded.
bool list(ParamReader* r, const std::string& key, XmlRpc::XmlRpcValue* list) {
  if (!r->handle().getParam(key, *list)) return false;
  return r->check(list->getType() == XmlRpc::XmlRpcValue::TypeArray, key, "must be a list");
}

// check() for member @p i of the list @p key: a "[i]" is no ROS name, so it is added after
// resolving the list's.
bool checkRow(ParamReader* r, bool ok, const std::string& key, int i, const std::string& why) {
  if (!ok) {
    r->fail("parameter " + r->handle().resolveName(key) + "[" + std::to_string(i) + "]: " + why);
  }
  return ok;
}

void topicRules(ParamReader* r, const std::string& key, bool need_interval,
                std::vector<TopicRule>* out) {
  XmlRpc::XmlRpcValue rows;
  if (!list(r, key, &rows)) return;
  for (int i = 0; i < rows.size(); ++i) {
    TopicRule t;
    t.topic = str(rows[i], "topic");
    t.var = str(rows[i], "var");
    const std::string type = str(rows[i], "type");
    t.min_interval_s = num(rows[i], "min_interval_s", 0.0);
    if (!checkRow(r,
                  !t.topic.empty() && !t.var.empty() && (type == "double" || type == "string") &&
                      t.min_interval_s >= 0.0 &&
                      (need_interval || !rows[i].hasMember("min_interval_s")),
                  key, i,
                  "needs topic, var and type (double|string); min_interval_s >= 0 only for "
                  "ros_to_moos")) {
      return;
    }
    t.is_string = type == "string";
    out->push_back(t);
  }
}

void loadClient(ParamReader* r, BridgeParams* p) {
  auto& c = p->client;
  c.host = r->required<std::string>("moos/host");
  c.port = r->required<int>("moos/port");
  c.name = r->required<std::string>("moos/name");
  // Renamed to the unit-suffix convention (CONTRIBUTING.md 3): the old names are still read.
  p->lat_origin_deg = r->required<double>(Renamed{"moos/lat_origin_deg", "moos/lat_origin", {}});
  p->long_origin_deg = r->required<double>(Renamed{"moos/long_origin_deg", "moos/long_origin", {}});
  const std::string grid = r->optional<std::string>("moos/grid", "local");
  const std::string skew = r->optional<std::string>("moos/skew", "auto");
  c.heartbeat_period_s = r->optional("moos/heartbeat_period_s", c.heartbeat_period_s);
  c.link_timeout_s = r->optional("moos/link_timeout_s", c.link_timeout_s);
  c.connect_timeout_s = r->optional("moos/connect_timeout_s", c.connect_timeout_s);
  c.reconnect_min_s = r->optional("moos/reconnect_min_s", c.reconnect_min_s);
  c.reconnect_max_s = r->optional("moos/reconnect_max_s", c.reconnect_max_s);
  const int outbox = r->optional<int>("moos/outbox_limit", static_cast<int>(c.outbox_limit));
  const int max_str =
      r->optional<int>("moos/max_string_bytes", static_cast<int>(c.limits.max_string_bytes));
  r->check(c.port >= 1 && c.port <= 65535, "moos/port", "must be in [1, 65535]");
  r->check(!c.name.empty(), "moos/name", "must not be empty");
  r->check(grid == "local" || grid == "utm", "moos/grid", "must be local or utm");
  p->grid = grid == "utm" ? core::GridKind::kUtm : core::GridKind::kLocalGrid;
  r->check(skew == "auto" || skew == "always" || skew == "never", "moos/skew",
           "must be auto, always or never");
  c.skew_mode = skew == "always"  ? protocol::SkewMode::kAlways
                : skew == "never" ? protocol::SkewMode::kNever
                                  : protocol::SkewMode::kAuto;
  r->check(core::MoosGrid(p->lat_origin_deg, p->long_origin_deg, p->grid).valid(),
           "moos/lat_origin_deg", "with moos/long_origin_deg, out of range for the grid");
  r->check(c.heartbeat_period_s > 0.0 && c.heartbeat_period_s < 5.0, "moos/heartbeat_period_s",
           "must be in (0, 5) (the DB drops clients silent 5 s)");
  r->check(c.link_timeout_s > c.heartbeat_period_s, "moos/link_timeout_s",
           "must exceed moos/heartbeat_period_s");
  r->check(c.connect_timeout_s > 0.0 && c.reconnect_min_s > 0.0 &&
               c.reconnect_max_s >= c.reconnect_min_s,
           "moos/connect_timeout_s",
           "connect_timeout_s, reconnect_min_s > 0 and reconnect_max_s >= reconnect_min_s");
  if (r->check(outbox >= 1 && max_str >= 64, "moos/outbox_limit",
               "outbox_limit >= 1, max_string_bytes >= 64")) {
    c.outbox_limit = static_cast<std::size_t>(outbox);
    c.limits.max_string_bytes = static_cast<std::size_t>(max_str);
  }
}

void loadOutputs(ParamReader* r, BridgeParams* p) {
  XmlRpc::XmlRpcValue outs;
  if (!list(r, "outputs", &outs)) {
    r->fail("required parameter " + r->handle().resolveName("outputs") + " (a list) is missing");
    return;
  }
  for (int i = 0; i < outs.size(); ++i) {
    const std::string var = str(outs[i], "var"), field = str(outs[i], "field");
    const auto f = core::navFieldFromName(field);
    const double iv = num(outs[i], "min_interval_s", 0.0);
    if (!checkRow(r, !var.empty() && f && iv >= 0.0, "outputs", i,
                  "needs var, a known field and min_interval_s >= 0 (got field '" + field + "')")) {
      return;
    }
    p->outputs.push_back({var, *f, iv});
  }
  topicRules(r, "ros_to_moos", true, &p->ros_to_moos);
  topicRules(r, "moos_to_ros", false, &p->moos_to_ros);
}

void loadHelm(ParamReader* r, BridgeParams* p) {
  auto& g = p->gate;
  p->helm_enabled = r->optional("helm/enabled", p->helm_enabled);
  g.heading_var = r->optional("helm/heading_var", g.heading_var);
  g.speed_var = r->optional("helm/speed_var", g.speed_var);
  g.depth_var = r->optional("helm/depth_var", g.depth_var);
  g.state_var = r->optional("helm/state_var", g.state_var);
  XmlRpc::XmlRpcValue states;
  if (list(r, "helm/drive_states", &states)) {
    g.drive_states.clear();
    for (int i = 0; i < states.size(); ++i) {
      if (!r->check(states[i].getType() == XmlRpc::XmlRpcValue::TypeString, "helm/drive_states",
                    "must be a list of strings")) {
        break;
      }
      g.drive_states.insert(static_cast<std::string>(states[i]));
    }
  }
  g.timeout_s = r->optional("helm/timeout_s", g.timeout_s);
  g.forward_period_s = r->optional("helm/forward_period_s", g.forward_period_s);
  p->max_pitch_rad = r->optional("helm/max_pitch_rad", p->max_pitch_rad);
  p->evaluate_period_s = r->optional("helm/evaluate_period_s", p->evaluate_period_s);
  r->check(!g.drive_states.empty(), "helm/drive_states", "must not be empty");
  r->check(g.timeout_s > 0.0 && g.forward_period_s > 0.0 && p->evaluate_period_s > 0.0 &&
               p->max_pitch_rad >= 0.0,
           "helm/timeout_s",
           "timeout_s, forward_period_s, evaluate_period_s > 0, max_pitch_rad >= 0");
}

}  // namespace

bool loadParams(const ros::NodeHandle& pnh, BridgeParams* p, std::string* error) {
  ParamReader r(pnh, "moos_bridge");
  loadClient(&r, p);
  loadOutputs(&r, p);
  loadHelm(&r, p);
  p->fix_topic = r.optional("topics/fix", p->fix_topic);
  p->odom_topic = r.optional("topics/odom", p->odom_topic);
  p->status_topic = r.optional("topics/status", p->status_topic);
  p->helm_command_topic = r.optional("topics/helm_command", p->helm_command_topic);
  p->helm_release_topic = r.optional("topics/helm_release", p->helm_release_topic);
  p->diagnostics_period_s = r.optional("diagnostics_period_s", p->diagnostics_period_s);
  r.check(p->diagnostics_period_s > 0.0, "diagnostics_period_s", "must be > 0");
  return r.finish(error);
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
    pub_helm_ = nh_.advertise<can_msgs::HelmCommand>(p_.helm_command_topic, 10);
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
    can_msgs::HelmCommand::Ptr c(
        new can_msgs::HelmCommand(setpointToHelm(a.setpoint, p_.max_pitch_rad)));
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
  using diagnostic_msgs::DiagnosticStatus;
  const protocol::ClientStatus st = client_->status();
  const double now = protocol::systemUnixTime();
  diagnostic_msgs::DiagnosticArray::Ptr arr(new diagnostic_msgs::DiagnosticArray);
  arr->header.stamp = ros::Time::now();

  marine_io::DiagnosticBuilder link(name_ + ": MOOSDB link",
                                    p_.client.host + ":" + std::to_string(p_.client.port));
  link.level(st.connected ? DiagnosticStatus::OK : DiagnosticStatus::ERROR,
             st.connected ? "connected" : "not connected: " + st.last_error);
  link.add("connected", st.connected)
      .add("community", st.community)
      .add("db_host", st.db_host)
      .add("skew_s", st.skew_s)
      .add("connects", st.connects)
      .add("connect_failures", st.connect_failures)
      .add("disconnects", st.disconnects)
      .add("msgs_in", st.msgs_in)
      .add("msgs_out", st.msgs_out)
      .add("packets_in", st.packets_in)
      .add("packets_out", st.packets_out)
      .add("outbox_dropped", st.outbox_dropped)
      .add("last_rx_age_s", st.last_rx_wall > 0 ? marine_io::diagnosticNumber(now - st.last_rx_wall)
                                                : std::string("never"));
  for (const auto& e : st.errors) link.add("error/" + e.first, e.second);
  arr->status.push_back(link.status());

  marine_io::DiagnosticBuilder helm(name_ + ": helm", "");
  {
    std::lock_guard<std::mutex> lk(mutex_);
    helm.add("fixes_in", fixes_in_)
        .add("odoms_in", odoms_in_)
        .add("bad_fix", bad_fix_)
        .add("bad_odom", bad_odom_);
    for (const auto& r : mapper_->refused()) helm.add("nav_refused/" + r.first, r.second);
    if (!p_.helm_enabled) {
      helm.level(DiagnosticStatus::OK, "helm disabled");
    } else {
      helm.level(DiagnosticStatus::OK,
                 gate_->forwarding() ? "forwarding" : "not forwarding: " + gate_->reason());
      helm.add("forwarding", gate_->forwarding())
          .add("gate_reason", gate_->reason())
          .add("helm_state", gate_->helmState());
      for (const auto& v : {p_.gate.heading_var, p_.gate.speed_var, p_.gate.depth_var}) {
        const double a = gate_->age(v, now);  // negative: never received
        helm.add("age_s/" + v, a < 0 ? std::string("never") : marine_io::diagnosticNumber(a));
      }
      helm.add("helm_commands", helm_commands_)
          .add("helm_releases", helm_releases_)
          .add("last_release_reason", last_release_reason_);
      for (const auto& r : gate_->refusals()) helm.add("refused/" + r.first, r.second);
      if (!gate_->refusals().empty()) helm.raise(DiagnosticStatus::WARN, "");
    }
  }
  arr->status.push_back(helm.status());
  pub_diag_.publish(arr);
}

}  // namespace moos_bridge
