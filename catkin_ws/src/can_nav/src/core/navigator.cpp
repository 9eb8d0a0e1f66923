// Navigator: its inputs, their buffer and checkpoints (re-filtering of late inputs), processing in
// time order, initialization, and the estimate. Prediction, the clone set and the updates are
// in navigator_{predict,clones,update}.cpp.
#include "can_nav/core/navigator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "can_nav/core/geometry.h"

namespace can_nav {
namespace core {
namespace {

// A vehicle GPS fix older than this (s) does not start the filter: the vehicle has moved on.
constexpr double kInitGpsMaxAge = 5.0;
// A DVL velocity older than this (s) does not initialize the velocity states.
constexpr double kInitDvlMaxAge = 1.0;
// The ship's position before its first fix (m, 1 sigma): anywhere within acoustic range.
constexpr double kShipPriorSigma = 1000.0;

bool finite(double v) {
  return std::isfinite(v);
}

ShipManoeuvreDetector::Config detectorConfig(const NavParams& p) {
  ShipManoeuvreDetector::Config c;
  c.q_straight = p.q_ship_accel_straight;
  c.q_manoeuvre = p.q_ship_accel_manoeuvre;
  c.sigma_fix = p.sigma_ship_gps;
  c.window = p.ship_manoeuvre_window;
  c.gate = p.ship_manoeuvre_gate;
  c.lookback = p.ship_manoeuvre_lookback;
  c.hold = p.ship_manoeuvre_hold;
  c.init_sigma_velocity = p.init_sigma_ship_velocity;
  return c;
}
}  // namespace

Navigator::Navigator(const NavParams& params, const VehicleModel& model)
    : params_(params), model_(model), ship_manoeuvres_(detectorConfig(params)) {
  detect_ship_manoeuvres_ = params_.ship_manoeuvre_detection &&
                            params_.ship_position_source == ShipPositionSource::kShipGps;
  config_error_ = params_.validate();
  if (params_.dynamic_model) config_error_ += model_.validate();
  layout_.has_current = params_.estimate_current;
  layout_.has_bias = params_.estimate_heading_bias;
  layout_.has_model_error = params_.estimate_model_error;
  layout_.model_error_level = params_.model_error_level;
  layout_.has_current_rate = params_.estimate_current && params_.estimate_current_rate;
  layout_.has_range_scale = params_.estimate_range_scale && params_.use_ranges;
  layout_.has_range_bias = params_.estimate_range_bias && params_.use_ranges;
  if (params_.dynamic_model) {
    process_ = makeDynamicModel(model_, layout_.has_current, params_.rk4_step);
  } else {
    process_ = makeKinematicModel(layout_.has_current, params_.rk4_step);
  }
  process_->setExactJacobian(params_.exact_jacobian);
  fallback_ = makeKinematicModel(layout_.has_current, params_.rk4_step);
}

const char* sensorName(Sensor s) {
  switch (s) {
    case Sensor::kActuators:
      return "actuators";
    case Sensor::kAttitude:
      return "attitude";
    case Sensor::kDepth:
      return "depth";
    case Sensor::kDvl:
      return "dvl";
    case Sensor::kVehicleGps:
      return "vehicle_gps";
    case Sensor::kShipGps:
      return "ship_gps";
    case Sensor::kRange:
      return "range";
    case Sensor::kShipPacket:
      return "ship_packet";
    case Sensor::kRangeRate:
      return "range_rate";
    case Sensor::kRangeRateAtToa:
      return "range_rate_toa";
    case Sensor::kPropagation:
      return "propagation";
    case Sensor::kFilter:
    case Sensor::kCount:
      break;
  }
  return "filter";
}

void Navigator::reject(const char* reason, Sensor sensor) {
  ++(processing_ ? rejections_ : input_rejections_)[std::string(reason) + ":" + sensorName(sensor)];
}

uint64_t Navigator::clockSecondRepairs() const {
  // From the filter's own counts: they are rewound with it, so a re-filter counts once.
  const auto it = rejections_.find("clock_second_repaired:range");
  return it == rejections_.end() ? 0 : it->second;
}

std::map<std::string, uint64_t> Navigator::rejections() const {
  std::map<std::string, uint64_t> all = rejections_;
  for (const auto& kv : input_rejections_) all[kv.first] += kv.second;
  return all;
}

Navigator::Checkpoint Navigator::checkpoint(double t) const {
  Checkpoint c;
  c.time = t;
  c.processed_until = processed_until_;
  c.initialized = initialized_;
  c.ship_initialized = ship_initialized_;
  c.filter_time = time_;
  c.x = x_;
  c.P = P_;
  c.clones = clones_;
  c.deferred = deferred_;
  c.input = input_;
  c.have_attitude = have_attitude_;
  c.have_depth = have_depth_;
  c.have_gps = have_gps_;
  c.have_dvl = have_dvl_;
  c.last_attitude = last_attitude_;
  c.last_dvl = last_dvl_;
  c.last_depth = last_depth_;
  c.last_gps_time = last_gps_time_;
  c.last_dvl_time = last_dvl_time_;
  c.last_gps = last_gps_;
  c.ranges_used = ranges_used_;
  c.ranges_rejected = ranges_rejected_;
  c.consecutive_rejects = consecutive_rejects_;
  c.range_nis = range_nis_;
  c.rejections = rejections_;
  if (rts_on_) {
    c.rts = rts_;
    c.rts.snapshots = rts_snaps_.size();
  }
  return c;
}

void Navigator::restore(const Checkpoint& c) {
  processed_until_ = c.processed_until;
  initialized_ = c.initialized;
  ship_initialized_ = c.ship_initialized;
  time_ = c.filter_time;
  x_ = c.x;
  P_ = c.P;
  clones_ = c.clones;
  deferred_ = c.deferred;
  input_ = c.input;
  have_attitude_ = c.have_attitude;
  have_depth_ = c.have_depth;
  have_gps_ = c.have_gps;
  have_dvl_ = c.have_dvl;
  last_attitude_ = c.last_attitude;
  last_dvl_ = c.last_dvl;
  last_depth_ = c.last_depth;
  last_gps_time_ = c.last_gps_time;
  last_dvl_time_ = c.last_dvl_time;
  last_gps_ = c.last_gps;
  ranges_used_ = c.ranges_used;
  ranges_rejected_ = c.ranges_rejected;
  consecutive_rejects_ = c.consecutive_rejects;
  range_nis_ = c.range_nis;
  rejections_ = c.rejections;
  if (rts_on_) {
    // Snapshots taken after the checkpoint saw inputs that are now re-filtered: drop them; the
    // interval restored with the filter links the last one kept to the next one taken.
    rts_ = c.rts;
    if (rts_snaps_.size() > c.rts.snapshots) rts_snaps_.resize(c.rts.snapshots);
    if (!rts_snaps_.empty()) rts_snaps_.back().linked = false;
  }
}

void Navigator::rtsSnapshot() {
  if (!rts_on_ || !initialized_) return;
  if (rts_.open && !rts_snaps_.empty()) {
    RtsSnapshot& last = rts_snaps_.back();
    last.xa = rts_.xa;
    last.Pa = rts_.Pa;
    last.C = rts_.C;
    last.linked = true;
  }
  RtsSnapshot s;
  s.t = time_;
  s.x = x_;
  s.P = P_;
  rts_snaps_.push_back(std::move(s));
  rts_.open = true;
  rts_.C = P_;
  rts_.xa = x_;
  rts_.Pa = P_;
}

std::vector<RtsSnapshot> Navigator::takeRtsRecording() {
  if (rts_.open && !rts_snaps_.empty() && !rts_snaps_.back().linked) {
    RtsSnapshot& last = rts_snaps_.back();
    last.xa = rts_.xa;
    last.Pa = rts_.Pa;
    last.closed = true;
  }
  rts_ = RtsInterval();
  std::vector<RtsSnapshot> out;
  out.swap(rts_snaps_);
  return out;
}

bool Navigator::rewindTo(double t) {
  if (processed_until_ - t > params_.max_input_delay) return false;
  auto it = std::find_if(checkpoints_.rbegin(), checkpoints_.rend(),
                         [t](const Checkpoint& c) { return c.time <= t; });
  if (it == checkpoints_.rend()) return false;
  restore(*it);
  const double from = it->time;
  checkpoints_.erase(it.base(), checkpoints_.end());  // keeps the one restored
  while (!history_.empty() && history_.back().t >= from) {
    Event e = std::move(history_.back());
    history_.pop_back();
    e.replay = true;
    // Ahead of anything queued at the same stamp, and (popping from the back) in the order
    // first processed: the re-filter repeats the same arithmetic exactly.
    const double t_e = e.t;
    buffer_.emplace_hint(buffer_.lower_bound(t_e), t_e, std::move(e));
  }
  return true;
}

void Navigator::forgetOldHistory() {
  // Keep the newest checkpoint that a max_input_delay-late input may still need, and every
  // input since.
  const double horizon = processed_until_ - params_.max_input_delay;
  while (checkpoints_.size() > 1 && checkpoints_[1].time <= horizon) checkpoints_.pop_front();
  const double oldest = checkpoints_.empty() ? processed_until_ : checkpoints_.front().time;
  while (!history_.empty() && history_.front().t < oldest) history_.pop_front();
}

namespace {
Measurement stamped(Sensor sensor, double t) {
  Measurement m;
  m.sensor = sensor;
  m.t = t;
  return m;
}
Measurement vectorMeasurement(Sensor sensor, double t, const Eigen::Vector3d& v) {
  Measurement m = stamped(sensor, t);
  m.v = v;
  return m;
}
}  // namespace

Measurement Measurement::actuators(double t, const VehicleInput& in) {
  Measurement m = stamped(Sensor::kActuators, t);
  m.input = in;
  return m;
}
Measurement Measurement::attitude(double t, double roll, double pitch, double heading) {
  return vectorMeasurement(Sensor::kAttitude, t, Eigen::Vector3d(roll, pitch, heading));
}
Measurement Measurement::depth(double t, double depth) {
  return vectorMeasurement(Sensor::kDepth, t, Eigen::Vector3d(depth, 0, 0));
}
Measurement Measurement::dvl(double t, const Eigen::Vector3d& velocity_b) {
  return vectorMeasurement(Sensor::kDvl, t, velocity_b);
}
Measurement Measurement::vehicleGps(double t, double n, double e) {
  return vectorMeasurement(Sensor::kVehicleGps, t, Eigen::Vector3d(n, e, 0));
}
Measurement Measurement::shipGps(double t, double n, double e) {
  return vectorMeasurement(Sensor::kShipGps, t, Eigen::Vector3d(n, e, 0));
}
Measurement Measurement::owtt(const RangeMeasurement& r) {
  Measurement m = stamped(Sensor::kRange, r.toa);
  m.range = r;
  return m;
}

const char* Navigator::entryCheck(const Measurement& m) const {
  switch (m.sensor) {
    case Sensor::kActuators: {
      bool ok = finite(m.input.prop_speed);
      for (double f : m.input.fin) ok = ok && finite(f);
      return ok ? nullptr : "nan";
    }
    case Sensor::kAttitude:
      if (!m.v.allFinite()) return "nan";
      return std::abs(m.v(1)) >= 0.5 * kPi ? "out_of_range" : nullptr;
    case Sensor::kDepth:
      return finite(m.v(0)) ? nullptr : "nan";
    case Sensor::kDvl:
      if (!m.v.allFinite()) return "nan";
      return params_.use_dvl ? nullptr : "unused";
    case Sensor::kVehicleGps:
    case Sensor::kShipGps:
      return finite(m.v(0)) && finite(m.v(1)) ? nullptr : "nan";
    case Sensor::kRange: {
      const RangeMeasurement& r = m.range;
      if (!params_.use_ranges) return "unused";
      if (!finite(r.toa) || !finite(r.tol) || !finite(r.range)) return "nan";
      if (!(r.range > 0.0) || !(r.toa >= r.tol) || r.toa - r.tol > params_.clone_max_age)
        return "out_of_range";
      return nullptr;
    }
    default:
      return "unused";  // not an input
  }
}

bool Navigator::add(const Measurement& m) {
  // The range's TOA is its stamp, whatever the caller put in t.
  Event e(m);
  if (e.sensor == Sensor::kRange) {
    RangeMeasurement& r = e.range;
    e.t = r.toa;
    // Optional values that are not usable mean "unknown", as their documented 0 and -1 do.
    if (!(finite(r.sound_speed) && r.sound_speed > 0.0)) r.sound_speed = 0.0;
    if (!finite(r.ship_depth)) r.ship_depth = -1.0;
  }
  const Sensor sensor = e.sensor;
  if (const char* why = entryCheck(e)) {
    reject(why, sensor);
    return false;
  }
  if (!config_error_.empty()) {
    reject("config", sensor);
    return false;
  }
  if (!finite(e.t)) {
    reject("nan", sensor);
    return false;
  }
  if (e.t < processed_until_) {
    if (!rewindTo(e.t)) {
      reject("out_of_order", sensor);
      return false;
    }
    ++refiltered_;
    if (sensor == Sensor::kRange) ++late_ranges_;
  }
  newest_input_ = std::max(newest_input_, e.t);
  buffer_.emplace(e.t, std::move(e));
  if (sensor != Sensor::kShipGps) return true;
  double changed_from = 0.0;
  if (detect_ship_manoeuvres_ && ship_manoeuvres_.addFix(m.t, m.v(0), m.v(1), &changed_from) &&
      changed_from < processed_until_ && !checkpoints_.empty()) {
    // The filter has run straight through the start of this manoeuvre: run it again with the
    // manoeuvre's noise, from as far back as the checkpoints reach.
    const double from = std::max(
        {changed_from, checkpoints_.front().time, processed_until_ - params_.max_input_delay});
    if (rewindTo(from)) ++ship_manoeuvre_refilters_;
  }
  return true;
}

void Navigator::processUntil(double t) {
  while (!buffer_.empty() && buffer_.begin()->first <= t) {
    Event e = std::move(buffer_.begin()->second);
    buffer_.erase(buffer_.begin());
    if (params_.max_input_delay > 0.0 &&
        (checkpoints_.empty() || e.t >= checkpoints_.back().time + params_.checkpoint_period))
      checkpoints_.push_back(checkpoint(e.t));
    processed_until_ = std::max(processed_until_, e.t);
    replaying_ = e.replay;
    processing_ = true;
    current_ = &e;
    process(e);
    current_ = nullptr;
    processing_ = false;
    replaying_ = false;
    if (params_.max_input_delay > 0.0) {
      e.replay = false;
      history_.push_back(std::move(e));
    }
  }
  forgetOldHistory();
}

void Navigator::processReady() {
  processUntil(newest_input_ - params_.reorder_window);
}

void Navigator::process(const Event& e) {
  if (!initialized_) {
    // Gather what initialization needs (§5.1.2); measurements before it are not fused.
    switch (e.sensor) {
      case Sensor::kActuators:
        input_ = e.input;
        break;
      case Sensor::kAttitude:
        have_attitude_ = true;
        last_attitude_ = e.v;
        break;
      case Sensor::kDepth:
        have_depth_ = true;
        last_depth_ = e.v(0);
        break;
      case Sensor::kVehicleGps:
        have_gps_ = true;
        last_gps_ = e.v.head<2>();
        last_gps_time_ = e.t;
        break;
      case Sensor::kDvl:
        have_dvl_ = true;
        last_dvl_ = e.v;
        last_dvl_time_ = e.t;
        break;
      default:
        reject("not_initialized", e.sensor);
        break;
    }
    tryInitialize(e.t);
    if (!initialized_ || e.sensor == Sensor::kActuators) return;
  }

  predictTo(e.t);
  const StateLayout& L = layout_;
  const double s_att = params_.sigma_attitude;
  switch (e.sensor) {
    case Sensor::kActuators:
      input_ = e.input;
      break;
    case Sensor::kAttitude: {
      last_attitude_ = e.v;
      const Eigen::Matrix3d R = Eigen::Vector3d::Constant(s_att * s_att).asDiagonal();
      update(Sensor::kAttitude, e.t, predictAttitude(x_, L), e.v, R,
             {params_.gate_attitude, {0, 1, 2}, 0, consideredBy(Sensor::kAttitude)});
      break;
    }
    case Sensor::kDepth: {
      last_depth_ = e.v(0);
      const Eigen::Matrix<double, 1, 1> R(params_.sigma_depth * params_.sigma_depth);
      update(Sensor::kDepth, e.t, predictDepth(x_, L), e.v.head<1>(), R,
             {params_.gate_depth, {}, 0, consideredBy(Sensor::kDepth)});
      break;
    }
    case Sensor::kDvl: {
      const double s = params_.sigma_dvl;
      const Eigen::Matrix3d R = Eigen::Vector3d::Constant(s * s).asDiagonal();
      update(Sensor::kDvl, e.t, predictDvl(x_, L), e.v, R, {params_.gate_dvl, {}, 0, {}});
      break;
    }
    case Sensor::kVehicleGps: {
      // GPS only reaches an antenna at the surface.
      if (last_depth_ > params_.surface_depth) {
        reject("submerged", Sensor::kVehicleGps);
        break;
      }
      const double s = params_.sigma_vehicle_gps;
      const Eigen::Matrix2d R = Eigen::Vector2d::Constant(s * s).asDiagonal();
      if (params_.surface_reinit) {
        // At the surface the vehicle is not the submerged vehicle the model describes (waves,
        // half a hull out of the water, speeding up): restart it from each fix, so the dive
        // starts from the last fix before submerging (§5.1.2) and surface transients do not
        // leak into the current and bias estimates.
        last_gps_ = e.v.head<2>();
        last_gps_time_ = e.t;
        initializeVehicle(e.t);
        x_(kPosN) = e.v(0);
        x_(kPosE) = e.v(1);
        // The fix is good to sigma_vehicle_gps, but the dive starts a few seconds later from a
        // surface transient the model does not describe: keep at least init_sigma_position.
        P_(kPosN, kPosN) = P_(kPosE, kPosE) =
            std::max(s * s, params_.init_sigma_position * params_.init_sigma_position);
        break;
      }
      update(Sensor::kVehicleGps, e.t, predictVehiclePosition(x_, L), e.v.head<2>(), R,
             {params_.gate_gps, {}, 0, consideredBy(Sensor::kVehicleGps)});
      break;
    }
    case Sensor::kShipGps: {
      const int s_idx = L.ship();
      if (!ship_initialized_) {
        x_.segment<2>(s_idx) = e.v.head<2>();
        ship_initialized_ = true;
      }
      const double s = params_.sigma_ship_gps;
      const Eigen::Matrix2d R = Eigen::Vector2d::Constant(s * s).asDiagonal();
      update(Sensor::kShipGps, e.t, predictShipPosition(x_, L, s_idx), e.v.head<2>(), R,
             {params_.gate_gps, {}, 0, {}});
      break;
    }
    case Sensor::kRange:
      processRange(e.range);
      break;
    default:  // not an input
      break;
  }
  if (deferred_.empty()) return;
  const Measurement* const fusing = current_;
  current_ = nullptr;  // a deferred range-rate is not this input's update
  fuseDueRangeRates();
  current_ = fusing;
}

void Navigator::tryInitialize(double t) {
  if (!(have_attitude_ && have_depth_ && have_gps_) || t - last_gps_time_ > kInitGpsMaxAge) return;
  const StateLayout& L = layout_;
  const int n = L.base();
  x_ = Eigen::VectorXd::Zero(n);
  P_ = Eigen::MatrixXd::Zero(n, n);
  auto var = [&](int i, double sigma) { P_(i, i) = sigma * sigma; };
  if (L.has_current) {
    var(kCurrentN, params_.init_sigma_current);
    var(kCurrentE, params_.init_sigma_current);
  }
  if (L.has_bias) var(L.bias(), params_.init_sigma_heading_bias);
  if (L.has_current_rate) {
    var(L.currentRate(), params_.init_sigma_current_rate);
    var(L.currentRate() + 1, params_.init_sigma_current_rate);
  }
  if (L.has_model_error) {
    var(L.modelError() + kErrU, params_.model_error_sigma_surge);
    var(L.modelError() + kErrV, params_.model_error_sigma_sway);
  }
  if (L.has_range_scale) var(L.rangeScale(), soundSpeedSigma());
  if (L.has_range_bias) var(L.rangeBias(), params_.sigma_range_bias);
  // The ship is unknown until its first fix: start it on the vehicle with a wide prior.
  const int s = L.ship();
  x_(s + kShipN) = last_gps_(0);
  x_(s + kShipE) = last_gps_(1);
  var(s + kShipN, kShipPriorSigma);
  var(s + kShipE, kShipPriorSigma);
  var(s + kShipVn, params_.init_sigma_ship_velocity);
  var(s + kShipVe, params_.init_sigma_ship_velocity);
  clones_.clear();
  deferred_.clear();
  time_ = t;
  initialized_ = true;
  rts_.open = false;  // a new state: the chain restarts at the next snapshot
  initializeVehicle(t);
}

void Navigator::initializeVehicle(double t) {
  // §5.1.2: the vehicle starts at the GPS fix with the measured attitude and depth, surge from
  // the DVL at that time or else the commanded speed, sway and heave zero. Its correlations with
  // the rest of the state (ship, bias, current, clones) are dropped with the old vehicle state.
  const int nv = kVehicleDim;
  x_.head(nv).setZero();
  P_.topRows(nv).setZero();
  P_.leftCols(nv).setZero();
  if (rtsActive()) rts_.C.topRows(nv).setZero();  // the new vehicle's error is independent
  x_(kPosN) = last_gps_(0);
  x_(kPosE) = last_gps_(1);
  x_(kPosD) = last_depth_;
  x_(kRoll) = last_attitude_(0);
  x_(kPitch) = last_attitude_(1);
  x_(kYaw) = wrapAngle(last_attitude_(2) - (layout_.has_bias ? x_(layout_.bias()) : 0.0));
  if (params_.use_dvl && have_dvl_ && t - last_dvl_time_ < kInitDvlMaxAge) {
    x_(kVelU) = last_dvl_(0);
  } else if (params_.init_surge >= 0.0) {
    x_(kVelU) = params_.init_surge;
  } else {
    x_(kVelU) = steadySurgeSpeed(model_, input_.prop_speed);
  }
  auto var = [&](int i, double sigma) { P_(i, i) = sigma * sigma; };
  var(kPosN, params_.init_sigma_position);
  var(kPosE, params_.init_sigma_position);
  var(kPosD, params_.init_sigma_depth);
  for (int i = kRoll; i <= kYaw; ++i) var(i, params_.init_sigma_attitude);
  var(kVelU, params_.init_sigma_surge);
  var(kVelV, params_.init_sigma_sway_heave);
  var(kVelW, params_.init_sigma_sway_heave);
  for (int i = kRateP; i <= kRateR; ++i) var(i, params_.init_sigma_rate);
  if (layout_.has_bias) {
    // The yaw comes from the compass: yaw = heading - bias. Its error is the compass's noise
    // minus the bias's error, so it carries the bias's variance and is anti-correlated with
    // it (and with whatever the bias is correlated with). Started independent of the bias, the
    // first compass reading (heading = yaw + bias) would pin the bias to the attitude prior,
    // 2 deg, before anything had observed it.
    const int b = layout_.bias();
    const Eigen::VectorXd cross = -P_.row(b).transpose();
    P_.row(kYaw) = cross.transpose();
    P_.col(kYaw) = cross;
    P_(kYaw, kYaw) = params_.init_sigma_attitude * params_.init_sigma_attitude + P_(b, b);
    if (rtsActive()) rts_.C.row(kYaw) = -rts_.C.row(b);  // yaw error = noise - bias error
  }
}

double Navigator::rangeNisMean() const {
  if (range_nis_.empty()) return 0.0;
  double s = 0.0;
  for (double v : range_nis_) s += v;
  return s / static_cast<double>(range_nis_.size());
}

bool Navigator::diverged() const {
  return static_cast<int>(range_nis_.size()) >= params_.nis_window &&
         rangeNisMean() > params_.nis_diverged;
}

Estimate Navigator::estimate() const {
  Estimate e;
  e.time = time_;
  if (!initialized_) return e;
  const StateLayout& L = layout_;
  e.position = x_.segment<3>(kPosN);
  e.position_cov = P_.block<3, 3>(kPosN, kPosN);
  e.attitude = x_.segment<3>(kRoll);
  e.velocity_water = x_.segment<3>(kVelU);
  if (L.has_model_error)
    e.velocity_water += modelErrorBody(x_(kRoll), x_(kPitch), x_(L.modelError() + kErrU),
                                       x_(L.modelError() + kErrV), L.model_error_level);
  const Prediction ground_velocity = predictDvl(x_, L);
  e.velocity_ground = ground_velocity.h;
  e.rates = x_.segment<3>(kRateP);
  e.ship = x_.segment<4>(L.ship());
  e.ship_position_cov = P_.block<2, 2>(L.ship(), L.ship());
  e.ship_cov = P_.block<4, 4>(L.ship(), L.ship());
  e.pose_cov = P_.block<6, 6>(kPosN, kPosN);
  e.twist_cov = twistCovariance(ground_velocity, P_);
  if (L.has_bias) {
    e.heading_bias = x_(L.bias());
    e.heading_bias_sigma = std::sqrt(P_(L.bias(), L.bias()));
  }
  if (L.has_current) {
    e.current = x_.segment<2>(kCurrentN);
    e.current_cov = P_.block<2, 2>(kCurrentN, kCurrentN);
  }
  if (L.has_model_error) {
    e.model_error = x_.segment<2>(L.modelError());
    e.model_error_cov = P_.block<2, 2>(L.modelError(), L.modelError());
  }
  if (L.has_range_scale) {
    e.range_scale = x_(L.rangeScale());
    e.range_scale_sigma = std::sqrt(P_(L.rangeScale(), L.rangeScale()));
  } else {
    e.range_scale_sigma = soundSpeedSigma();
  }
  if (L.has_range_bias) {
    e.range_bias = x_(L.rangeBias());
    e.range_bias_sigma = std::sqrt(P_(L.rangeBias(), L.rangeBias()));
  }
  return e;
}

}  // namespace core
}  // namespace can_nav
