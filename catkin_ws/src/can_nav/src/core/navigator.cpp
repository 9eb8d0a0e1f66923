#include "can_nav/core/navigator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "can_nav/core/geometry.h"
#include "can_nav/core/viz_geometry.h"

namespace can_nav {
namespace core {
namespace {

// A vehicle GPS fix older than this (s) does not start the filter: the vehicle has moved on.
constexpr double kInitGpsMaxAge = 5.0;
// A DVL velocity older than this (s) does not initialize the velocity states.
constexpr double kInitDvlMaxAge = 1.0;
// The ship's position before its first fix (m, 1 sigma): anywhere within acoustic range.
constexpr double kShipPriorSigma = 1000.0;
// A range whose TOA the filter has passed by more than this (s) is modelled from the vehicle
// moved back along its velocity; below it the delay is rounding.
constexpr double kLateRangeMin = 1e-3;
// The range's line of sight is normalized by at least this distance (m).
constexpr double kMinRangeForDirection = 1.0;
// A range-rate's Jacobian points along the bearing, trusted only with the ship farther than
// kBearingSigmas times the horizontal position sigma plus kBearingMargin (m).
constexpr double kBearingSigmas = 3.0;
constexpr double kBearingMargin = 5.0;

// y = A x for a fixed NV x NV matrix A, as NV column updates of a fixed-size accumulator: the
// compiler vectorizes and unrolls these, where a general matrix-vector product per column of P
// spent most of its time on dispatch.
template <int NV, typename M>
Eigen::Matrix<double, NV, 1> timesColumn(const M& a, const double* x) {
  Eigen::Matrix<double, NV, 1> y = a.col(0) * x[0];
  for (int k = 1; k < NV; ++k) y += a.col(k) * x[k];
  return y;
}

// P <- F P F' for F = blockdiag(F_v, I): only the vehicle's NV rows and columns change. With P
// symmetric that is [F P_vv F', F P_vr; P_rv F', P_rr]: F times each column's vehicle part,
// one NV x NV product, and the lower-left block is the transpose of the upper-right.
// fp: work space, NV x n.
template <int NV>
void propagateCovariance(const Eigen::MatrixXd& F, Eigen::MatrixXd* P, Eigen::MatrixXd* fp) {
  const int n = static_cast<int>(P->rows());
  const Eigen::Map<const Eigen::Matrix<double, NV, NV>> f(F.data());
  fp->resize(NV, n);
  for (int j = 0; j < n; ++j) fp->col(j) = timesColumn<NV>(f, P->col(j).data());
  P->topRightCorner(NV, n - NV) = fp->rightCols(n - NV);
  P->bottomLeftCorner(n - NV, NV) = fp->rightCols(n - NV).transpose();
  // (F P_vv) F': column j is (F P_vv) times row j of F.
  const Eigen::Matrix<double, NV, NV> fpv = fp->leftCols(NV);
  const Eigen::Matrix<double, NV, NV> ft = f.transpose();
  for (int j = 0; j < NV; ++j)
    P->col(j).template head<NV>() = timesColumn<NV>(fpv, ft.col(j).data());
}

bool finite(double v) {
  return std::isfinite(v);
}

// Next TDMA launch time strictly after t, or +inf when there are no slots.
double nextSlot(double t, double cycle, const std::vector<double>& slots) {
  double best = std::numeric_limits<double>::infinity();
  const double start = std::floor(t / cycle) * cycle;
  for (int k = 0; k < 2; ++k) {
    for (double s : slots) {
      const double ts = start + k * cycle + s;
      if (ts > t + 1e-9 && ts < best) best = ts;
    }
  }
  return best;
}

// P's lower triangle from its upper one: the update writes the upper triangle only.
void mirrorUpper(Eigen::MatrixXd* P) {
  const int n = static_cast<int>(P->rows());
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < j; ++i) (*P)(j, i) = (*P)(i, j);
}

}  // namespace

Navigator::Navigator(const NavParams& params, const VehicleModel& model)
    : params_(params), model_(model) {
  config_error_ = params_.validate();
  if (params_.dynamic_model) config_error_ += model_.validate();
  layout_.has_current = params_.estimate_current;
  layout_.has_bias = params_.estimate_heading_bias;
  layout_.has_model_error = params_.estimate_model_error;
  layout_.has_current_rate = params_.estimate_current && params_.estimate_current_rate;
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

bool Navigator::push(Event e) {
  const Sensor sensor = e.type;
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
    if (e.type == Sensor::kRange) ++late_ranges_;
  }
  newest_input_ = std::max(newest_input_, e.t);
  buffer_.emplace(e.t, std::move(e));
  return true;
}

bool Navigator::addActuators(double t, const VehicleInput& in) {
  bool ok = finite(in.prop_speed);
  for (double f : in.fin) ok = ok && finite(f);
  if (!ok) {
    reject("nan", Sensor::kActuators);
    return false;
  }
  Event e{Sensor::kActuators, t, Eigen::Vector3d::Zero(), in, {}};
  return push(e);
}

bool Navigator::addAttitude(double t, double roll, double pitch, double heading) {
  if (!finite(roll) || !finite(pitch) || !finite(heading)) {
    reject("nan", Sensor::kAttitude);
    return false;
  }
  if (std::abs(pitch) >= 0.5 * kPi) {
    reject("out_of_range", Sensor::kAttitude);
    return false;
  }
  return push({Sensor::kAttitude, t, Eigen::Vector3d(roll, pitch, heading), {}, {}});
}

bool Navigator::addDepth(double t, double depth) {
  if (!finite(depth)) {
    reject("nan", Sensor::kDepth);
    return false;
  }
  return push({Sensor::kDepth, t, Eigen::Vector3d(depth, 0, 0), {}, {}});
}

bool Navigator::addDvl(double t, const Eigen::Vector3d& v) {
  if (!v.allFinite()) {
    reject("nan", Sensor::kDvl);
    return false;
  }
  if (!params_.use_dvl) {
    reject("unused", Sensor::kDvl);
    return false;
  }
  return push({Sensor::kDvl, t, v, {}, {}});
}

bool Navigator::addVehicleGps(double t, double n, double e) {
  if (!finite(n) || !finite(e)) {
    reject("nan", Sensor::kVehicleGps);
    return false;
  }
  return push({Sensor::kVehicleGps, t, Eigen::Vector3d(n, e, 0), {}, {}});
}

bool Navigator::addShipGps(double t, double n, double e) {
  if (!finite(n) || !finite(e)) {
    reject("nan", Sensor::kShipGps);
    return false;
  }
  return push({Sensor::kShipGps, t, Eigen::Vector3d(n, e, 0), {}, {}});
}

bool Navigator::addRange(const RangeMeasurement& m) {
  if (!params_.use_ranges) {
    reject("unused", Sensor::kRange);
    return false;
  }
  if (!finite(m.toa) || !finite(m.tol) || !finite(m.range)) {
    reject("nan", Sensor::kRange);
    return false;
  }
  if (!(m.range > 0.0) || !(m.toa >= m.tol) || m.toa - m.tol > params_.clone_max_age) {
    reject("out_of_range", Sensor::kRange);
    return false;
  }
  return push({Sensor::kRange, m.toa, Eigen::Vector3d::Zero(), {}, m});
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
    process(e);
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
    switch (e.type) {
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
        reject("not_initialized", e.type);
        break;
    }
    tryInitialize(e.t);
    if (!initialized_ || e.type == Sensor::kActuators) return;
  }

  predictTo(e.t);
  const StateLayout& L = layout_;
  const double s_att = params_.sigma_attitude;
  switch (e.type) {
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
  // The ship is unknown until its first fix: start it on the vehicle with a wide prior.
  const int s = L.ship();
  x_(s + kShipN) = last_gps_(0);
  x_(s + kShipE) = last_gps_(1);
  var(s + kShipN, kShipPriorSigma);
  var(s + kShipE, kShipPriorSigma);
  var(s + kShipVn, params_.init_sigma_ship_velocity);
  var(s + kShipVe, params_.init_sigma_ship_velocity);
  clones_.clear();
  time_ = t;
  initialized_ = true;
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
}

void Navigator::predictTo(double t) {
  if (!initialized_ || !(t > time_)) return;
  const bool clones = params_.use_ranges && !params_.tol_slots.empty();
  while (time_ < t) {
    const double slot = clones ? nextSlot(time_, params_.tdma_cycle, params_.tol_slots)
                               : std::numeric_limits<double>::infinity();
    const double stop = std::min(t, slot);
    propagate(stop - time_);
    time_ = stop;
    if (stop == slot) addClone(slot);
  }
  marginalizeOldClones();
}

void Navigator::propagate(double dt) {
  if (!(dt > 0.0)) return;
  const int nv = layout_.vehicleBlock();
  Eigen::Matrix<double, kVehicleWithCurrentDim, 1> x_before;
  x_before.head(nv) = x_.head(nv);
  process_->propagate(input_, dt, x_.head(nv), &F_);
  if (!x_.head(nv).allFinite() || !F_.allFinite()) {
    // The model left its domain (a wild state after bad data): keep the filter alive with a
    // constant-velocity step from the last good state, zero the body rates and say so.
    x_.head(nv) = x_before.head(nv);
    x_.segment<3>(kRateP).setZero();
    fallback_->propagate(input_, dt, x_.head(nv), &F_);
    reject("numerical", Sensor::kPropagation);
  }
  // P <- F P F' with F = blockdiag(F_v, I, ...): only the vehicle's rows and columns change.
  // With P symmetric, [F P_vv F', F P_vr; P_rv F', P_rr]: one product F P_v. (nv x n) and one
  // nv x nv, and the lower-left block is the transpose of the upper-right.
  if (nv == kVehicleWithCurrentDim)
    propagateCovariance<kVehicleWithCurrentDim>(F_, &P_, &FP_);
  else
    propagateCovariance<kVehicleDim>(F_, &P_, &FP_);
  if (layout_.has_model_error) propagateModelError(dt);
  if (layout_.has_current_rate) {
    // c <- c + dt c_rate (an integrated random walk, exact over dt): only the current's rows
    // and columns change, and the rate's noise enters the current as dt^3/3 and dt^2/2.
    const int r = layout_.currentRate();
    x_.segment<2>(kCurrentN) += dt * x_.segment<2>(r);
    P_.middleRows<2>(kCurrentN) += dt * P_.middleRows<2>(r);
    P_.middleCols<2>(kCurrentN) += dt * P_.middleCols<2>(r);
    const double q = params_.q_current_rate * params_.q_current_rate;
    for (int i = 0; i < 2; ++i) {
      P_(kCurrentN + i, kCurrentN + i) += q * dt * dt * dt / 3.0;
      P_(kCurrentN + i, r + i) += q * dt * dt / 2.0;
      P_(r + i, kCurrentN + i) += q * dt * dt / 2.0;
      P_(r + i, r + i) += q * dt;
    }
  }
  const int s = layout_.ship();
  x_.segment<2>(s) += dt * x_.segment<2>(s + 2);
  P_.middleRows(s, 2) += dt * P_.middleRows(s + 2, 2);
  P_.middleCols(s, 2) += dt * P_.middleCols(s + 2, 2);

  auto addQ = [&](int i, double q) { P_(i, i) += q * q * dt; };
  for (int i = kPosN; i <= kPosD; ++i) addQ(i, params_.q_position);
  for (int i = kRoll; i <= kYaw; ++i) addQ(i, params_.q_attitude);
  addQ(kVelU, params_.q_accel_linear);
  const double q_lat =
      params_.q_accel_lateral >= 0.0 ? params_.q_accel_lateral : params_.q_accel_linear;
  addQ(kVelV, q_lat);
  addQ(kVelW, q_lat);
  for (int i = kRateP; i <= kRateR; ++i) addQ(i, params_.q_accel_angular);
  if (layout_.has_current) {
    addQ(kCurrentN, params_.q_current);
    addQ(kCurrentE, params_.q_current);
  }
  if (layout_.has_bias) addQ(layout_.bias(), params_.q_heading_bias);
  addQ(s + kShipN, params_.q_ship_position);
  addQ(s + kShipE, params_.q_ship_position);
  addQ(s + kShipVn, params_.q_ship_accel);
  addQ(s + kShipVe, params_.q_ship_accel);
}

void Navigator::propagateModelError(double dt) {
  // The error e decays as a first-order Gauss-Markov process, e' = -e / tau + w with
  // E[w w'] = 2 s^2 / tau, and moves the vehicle by R [e 0] beyond what the model says. Exact
  // discretization over dt (the filter may predict several seconds in one step), with the
  // attitude held: a = exp(-dt / tau), position += tau (1 - a) R e. The transition touches
  // the position rows (through the error and, at first order, the yaw that rotates it) and
  // the error rows only.
  const int m = layout_.modelError();
  const double tau = params_.model_error_tau;
  const double a = std::exp(-dt / tau);
  const double g = tau * (1.0 - a);
  const Eigen::Matrix<double, 3, 2> R2 = bodyToWorld(x_(kRoll), x_(kPitch), x_(kYaw)).leftCols<2>();
  const Eigen::Vector3d moved = g * R2 * x_.segment<2>(m);
  x_.segment<3>(kPosN) += moved;
  x_.segment<2>(m) *= a;
  // The transition touches the states n e d yaw du dv: position += g R2 e + (d(R e)/d yaw =
  // z x (R e)) dyaw, e *= a. P <- phi P phi' as row operations, then the same on the columns
  // (in place: the rows read, yaw and the error, are not the rows written before they are read).
  const Eigen::Matrix<double, 3, 2> gr = g * R2;
  const Eigen::Vector3d by_yaw(-moved(1), moved(0), 0.0);
  static_assert(kErrV == kErrU + 1, "the model error's two states are adjacent");
  P_.middleRows<3>(kPosN) += gr * P_.middleRows<2>(m + kErrU) + by_yaw * P_.row(kYaw);
  P_.middleRows<2>(m + kErrU) *= a;
  P_.middleCols<3>(kPosN) +=
      P_.middleCols<2>(m + kErrU) * gr.transpose() + P_.col(kYaw) * by_yaw.transpose();
  P_.middleCols<2>(m + kErrU) *= a;
  // Discrete noise of the pair (position increment, error), per component of variance s^2:
  // Q_ee = s^2 (1 - a^2), Q_pe = (2 s^2 / tau) tau^2 ((1 - a) - (1 - a^2) / 2),
  // Q_pp = (2 s^2 / tau) tau^2 (dt - 2 tau (1 - a) + tau (1 - a^2) / 2).
  const double q_ee = 1.0 - a * a;
  const double q_pe = 2.0 * tau * ((1.0 - a) - 0.5 * (1.0 - a * a));
  const double q_pp = 2.0 * tau * (dt - 2.0 * tau * (1.0 - a) + 0.5 * tau * (1.0 - a * a));
  const Eigen::Vector2d var(params_.model_error_sigma_surge * params_.model_error_sigma_surge,
                            params_.model_error_sigma_sway * params_.model_error_sigma_sway);
  const Eigen::Matrix<double, 3, 2> Qpe = q_pe * R2 * var.asDiagonal();
  P_.block<3, 3>(kPosN, kPosN) += q_pp * R2 * var.asDiagonal() * R2.transpose();
  P_.block<3, 2>(kPosN, m + kErrU) += Qpe;
  P_.block<2, 3>(m + kErrU, kPosN) += Qpe.transpose();
  P_.block<2, 2>(m + kErrU, m + kErrU) += Eigen::Matrix2d(q_ee * var.asDiagonal());
}

void Navigator::addClone(double t) {
  const int n = static_cast<int>(x_.size());
  const int s = layout_.ship();
  x_.conservativeResize(n + kShipDim);
  x_.tail<kShipDim>() = x_.segment<kShipDim>(s);
  Eigen::MatrixXd P(n + kShipDim, n + kShipDim);
  P.topLeftCorner(n, n) = P_;
  P.topRightCorner(n, kShipDim) = P_.middleCols(s, kShipDim);
  P.bottomLeftCorner(kShipDim, n) = P_.middleRows(s, kShipDim);
  P.bottomRightCorner<kShipDim, kShipDim>() = P_.block<kShipDim, kShipDim>(s, s);
  P_.swap(P);
  clones_.push_back({t});
}

void Navigator::addExtrapolatedClone(double tol) {
  // No clone was taken at this TOL (an off-schedule launch): reconstruct the ship at TOL from
  // the constant-velocity model run backwards, with the process noise of that interval.
  addClone(tol);
  const int c = layout_.clone(static_cast<int>(clones_.size()) - 1);
  const double dt = time_ - tol;
  Eigen::MatrixXd J = Eigen::MatrixXd::Identity(x_.size(), x_.size());
  J(c + kShipN, c + kShipVn) = -dt;
  J(c + kShipE, c + kShipVe) = -dt;
  x_(c + kShipN) -= dt * x_(c + kShipVn);
  x_(c + kShipE) -= dt * x_(c + kShipVe);
  P_ = J * P_ * J.transpose();
  const double q = params_.q_ship_accel * params_.q_ship_accel * dt * dt * dt / 3.0 +
                   params_.q_ship_position * params_.q_ship_position * dt;
  P_(c + kShipN, c + kShipN) += q;
  P_(c + kShipE, c + kShipE) += q;
}

void Navigator::removeClone(size_t i) {
  const int c = layout_.clone(static_cast<int>(i));
  const int n = static_cast<int>(x_.size());
  const int tail = n - c - kShipDim;
  Eigen::VectorXd x(n - kShipDim);
  x << x_.head(c), x_.tail(tail);
  Eigen::MatrixXd P(n - kShipDim, n - kShipDim);
  P.topLeftCorner(c, c) = P_.topLeftCorner(c, c);
  P.topRightCorner(c, tail) = P_.topRightCorner(c, tail);
  P.bottomLeftCorner(tail, c) = P_.bottomLeftCorner(tail, c);
  P.bottomRightCorner(tail, tail) = P_.bottomRightCorner(tail, tail);
  x_.swap(x);
  P_.swap(P);
  clones_.erase(clones_.begin() + static_cast<long>(i));
}

void Navigator::marginalizeOldClones() {
  // Marginalizing a Gaussian is dropping its rows and columns; no pending range can use a
  // clone older than the longest travel time we accept.
  for (size_t i = 0; i < clones_.size();) {
    if (time_ - clones_[i].time > params_.clone_max_age) {
      removeClone(i);
    } else {
      ++i;
    }
  }
}

int Navigator::findClone(double tol) const {
  for (size_t i = 0; i < clones_.size(); ++i) {
    if (std::abs(clones_[i].time - tol) <= params_.clone_match_tolerance)
      return static_cast<int>(i);
  }
  return -1;
}

bool Navigator::shipAtLaunch(double tol, Eigen::Vector2d* ship_ne) const {
  const int i = findClone(tol);
  if (i < 0) return false;
  *ship_ne = x_.segment<2>(layout_.clone(i) + kShipN);
  return true;
}

Navigator::RangeGeometry Navigator::rangeGeometry(const RangeMeasurement& m) const {
  RangeGeometry g;
  g.vehicle_depth = x_(kPosD);
  g.position_ne = x_.segment<2>(kPosN);
  g.position_cov = P_.block<2, 2>(kPosN, kPosN);
  g.have_ship = shipAtLaunch(m.tol, &g.ship_ne);
  g.horizontal_range = horizontalRange(m.range, g.vehicle_depth - shipDepth(m));
  return g;
}

double Navigator::shipDepth(const RangeMeasurement& m) const {
  return m.ship_depth >= 0.0 ? m.ship_depth : params_.default_ship_depth;
}

void Navigator::processRange(const RangeMeasurement& m) {
  if (!ship_initialized_ &&
      !(m.has_ship_position && params_.ship_position_source == ShipPositionSource::kPacket)) {
    reject("no_ship", Sensor::kRange);
    ++ranges_rejected_;
    return;
  }
  int ci = findClone(m.tol);
  if (ci < 0) {
    reject("no_clone", Sensor::kRange);  // counted, but the range is still used
    addExtrapolatedClone(m.tol);
    ci = static_cast<int>(clones_.size()) - 1;
  }
  const int c = layout_.clone(ci);
  const double ship_depth = shipDepth(m);

  if (params_.ship_position_source == ShipPositionSource::kPacket && m.has_ship_position) {
    if (!ship_initialized_) {
      x_.segment<2>(layout_.ship()) = Eigen::Vector2d(m.ship_n, m.ship_e);
      x_.segment<2>(c) = Eigen::Vector2d(m.ship_n, m.ship_e);
      ship_initialized_ = true;
    }
    const double s = params_.sigma_ship_gps;
    const Eigen::Matrix2d R = Eigen::Vector2d::Constant(s * s).asDiagonal();
    update(Sensor::kShipPacket, m.toa, predictShipPosition(x_, layout_, c),
           Eigen::Vector2d(m.ship_n, m.ship_e), R, {params_.gate_gps, {}, 0, {}});
  }

  double r_var =
      m.range_variance > 0.0 ? m.range_variance : params_.sigma_range * params_.sigma_range;
  // Inputs are fused in time order (a late one re-filters), so the filter is at TOA unless a
  // caller's predictTo() took it past: then the vehicle was where it is now less its estimated
  // velocity over the delay, whose uncertainty goes into the variance, not into the Jacobian.
  const double delay = std::max(0.0, time_ - m.toa);
  Eigen::Vector3d back = Eigen::Vector3d::Zero();
  Eigen::Matrix3d P_back = Eigen::Matrix3d::Zero();  // covariance of `back` (m^2)
  if (delay > kLateRangeMin) {
    // The velocity over ground and its covariance, as a DVL would measure it (body frame).
    const Prediction vg = predictDvl(x_, layout_);
    const Eigen::MatrixXd H = vg.H(Eigen::all, vg.cols);
    const Eigen::Matrix3d Rwb = bodyToWorld(x_(kRoll), x_(kPitch), x_(kYaw));
    back = -delay * (Rwb * vg.h);
    P_back = delay * delay * Rwb * (H * P_(vg.cols, vg.cols) * H.transpose()) * Rwb.transpose();
  }
  // Covariance of the relative position vehicle - ship clone (m^2).
  const std::vector<int> rel = {kPosN, kPosE, kPosD, c + kShipN, c + kShipE};
  Eigen::Matrix<double, 3, 5> D = Eigen::Matrix<double, 3, 5>::Zero();
  D.leftCols<3>().setIdentity();
  D(0, 3) = D(1, 4) = -1.0;
  const Eigen::Matrix3d P_rel = D * P_(rel, rel) * D.transpose();
  const Eigen::Vector3d d_rel(x_(kPosN) + back(0) - x_(c + kShipN),
                              x_(kPosE) + back(1) - x_(c + kShipE),
                              x_(kPosD) + back(2) - ship_depth);
  const double r_pred = std::max(d_rel.norm(), kMinRangeForDirection);
  // Second-order term of the range's expectation: with Hessian (I - u u')/r, the linearization
  // misses 1/2 tr((Hess P)^2) of variance. It matters only when the ship is close compared with
  // the position uncertainty, where a plain EKF would trust a range's bearing it does not have.
  const Eigen::Vector3d u = d_rel / r_pred;
  r_var += u.dot(P_back * u);
  const Eigen::Matrix3d hess = (Eigen::Matrix3d::Identity() - u * u.transpose()) / r_pred;
  const Eigen::Matrix3d hp = hess * P_rel;
  const double r_lin = 0.5 * (hp * hp).trace();
  const Eigen::Matrix<double, 1, 1> R(r_var + r_lin);
  const Eigen::Matrix<double, 1, 1> z(m.range);
  const Prediction pred = predictRange(x_, layout_, c, ship_depth, back);
  const bool ok = update(Sensor::kRange, m.toa, pred, z, R,
                         {params_.gate_range, {}, params_.range_reject_reopen, {}});
  if (ok) {
    ++ranges_used_;
  } else {
    ++ranges_rejected_;
  }

  // Range-rate is the velocity along the line of sight; when the ship is so close that the
  // bearing is unknown within the position uncertainty, its Jacobian points anywhere.
  const double sigma_xy = std::sqrt(P_(kPosN, kPosN) + P_(kPosE, kPosE));
  const bool bearing_known = d_rel.head<2>().norm() > kBearingSigmas * sigma_xy + kBearingMargin;
  if (ok && params_.use_range_rate && m.has_range_rate && finite(m.range_rate) && !bearing_known) {
    reject("geometry", Sensor::kRangeRate);
  } else if (ok && params_.use_range_rate && m.has_range_rate && finite(m.range_rate)) {
    const double rr_var = m.range_rate_variance > 0.0
                              ? m.range_rate_variance
                              : params_.sigma_range_rate * params_.sigma_range_rate;
    update(Sensor::kRangeRate, m.toa, predictRangeRate(x_, layout_, c, ship_depth),
           Eigen::Matrix<double, 1, 1>(m.range_rate), Eigen::Matrix<double, 1, 1>(rr_var),
           {params_.gate_range_rate, {}, 0, {}});
  }
}

bool Navigator::update(Sensor sensor, double t, const Prediction& pred, const Eigen::VectorXd& z,
                       const Eigen::MatrixXd& R, const UpdateOptions& options) {
  const double gate = options.gate;
  const std::vector<int>& consider = options.consider;
  int reopen_after = options.reopen_after;
  Eigen::VectorXd y = z - pred.h;
  for (int r : options.angle_rows) y(r) = wrapAngle(y(r));
  UpdateRecord rec;
  rec.time = t;
  rec.sensor = sensor;
  rec.innovation = y;
  rec.gate = gate;
  auto finish = [&](const char* reason) {
    rec.reason = reason;
    if (*reason) reject(reason, sensor);
    rec.accepted = !*reason;
    // A re-filtered input was reported when it first came; report only the late one.
    if (on_update_ && !replaying_) on_update_(rec);
    return rec.accepted;
  };
  if (!y.allFinite()) return finish("numerical");
  if (reopen_after <= 0) reopen_after = params_.gate_reopen;
  int& rejected_in_a_row = consecutive_rejects_[static_cast<size_t>(sensor)];
  Eigen::MatrixXd PHt, S;
  Eigen::LLT<Eigen::MatrixXd> llt;
  // H touches only a few states: work on those columns alone.
  const Eigen::MatrixXd Hs = pred.H(Eigen::all, pred.cols);
  for (int attempt = 0;; ++attempt) {
    PHt = P_(Eigen::all, pred.cols) * Hs.transpose();
    S = Hs * PHt(pred.cols, Eigen::all) + R;
    llt.compute(S);
    if (llt.info() != Eigen::Success) return finish("numerical");
    rec.nis = y.dot(llt.solve(y));
    rec.innovation_variance = S.diagonal();
    if (attempt == 0 && sensor == Sensor::kRange) {
      range_nis_.push_back(rec.nis);
      while (static_cast<int>(range_nis_.size()) > params_.nis_window) range_nis_.pop_front();
    }
    if (rec.nis <= gate) break;
    if (attempt > 0 || rejected_in_a_row + 1 < reopen_after) {
      ++rejected_in_a_row;
      return finish("gate");
    }
    // This sensor has disagreed several times in a row: the filter is more likely wrong than
    // the sensor. Widen the states it observes by the innovation and take it. The slow states
    // (compass bias, water current) are left alone: widening them on a transient would let one
    // burst of innovations rewrite what the whole dive has taught them.
    // Each row gets variance only along the direction it observes, and only as much as makes
    // its innovation a one-sigma one: P += (y^2 - S) h h' / |h|^4 (h: that row of H without
    // the slow states). Widening every touched state by y^2 / h_i^2 instead would blow up the
    // directions a range barely sees.
    reject("gate_reopen", sensor);
    for (int r = 0; r < Hs.rows(); ++r) {
      Eigen::VectorXd h = Hs.row(r).transpose();
      for (size_t k = 0; k < pred.cols.size(); ++k) {
        if (isSlowState(pred.cols[k])) h(k) = 0.0;
      }
      const double h2 = h.squaredNorm();
      const double excess = y(r) * y(r) - S(r, r);
      if (h2 > 1e-12 && excess > 0.0)
        P_(pred.cols, pred.cols) += (excess / (h2 * h2)) * h * h.transpose();
    }
  }
  rejected_in_a_row = 0;
  Eigen::MatrixXd K = llt.solve(PHt.transpose()).transpose();
  x_backup_ = x_;
  P_backup_ = P_;  // into kept storage: no allocation
  if (!consider.empty()) {
    // Schmidt update: zero gain on the considered states. The other rows keep the optimal
    // gain, so P+ = P - K PHt' - PHt K' + K S K' leaves the considered states' own block
    // unchanged and updates only their cross-covariance with the corrected states. As two
    // rank-m products: P+ = P - K PHt' + V K', V = K S - PHt (zero on the optimal rows).
    // On P's upper triangle only (symmetric rank updates), then mirrored:
    // -(K PHt' + PHt K') as m rank-2 updates, + K S K' = (K L)(K L)' with S = L L'.
    K(consider, Eigen::all).setZero();
    x_.noalias() += K * y;
    for (int k = 0; k < K.cols(); ++k)
      P_.selfadjointView<Eigen::Upper>().rankUpdate(K.col(k), PHt.col(k), -1.0);
    const Eigen::MatrixXd KL = K * llt.matrixL();
    P_.selfadjointView<Eigen::Upper>().rankUpdate(KL, 1.0);
  } else {
    // K PHt' = PHt S^-1 PHt' = G G' with G = PHt L^-T: one symmetric rank-m update.
    x_.noalias() += K * y;
    const Eigen::MatrixXd G = llt.matrixL().solve(PHt.transpose()).transpose();
    P_.selfadjointView<Eigen::Upper>().rankUpdate(G, -1.0);
  }
  mirrorUpper(&P_);
  x_(kRoll) = wrapAngle(x_(kRoll));
  x_(kYaw) = wrapAngle(x_(kYaw));
  if (layout_.has_bias) x_(layout_.bias()) = wrapAngle(x_(layout_.bias()));
  // P changed by products of K and PHt only: with those finite, so is P (checking them is
  // n m numbers instead of n^2 per update).
  if (!x_.allFinite() || !K.allFinite() || !PHt.allFinite() ||
      !(P_.diagonal().array() > 0.0).all()) {
    x_.swap(x_backup_);
    P_.swap(P_backup_);
    return finish("numerical");
  }
  if (sensor == Sensor::kRange) repairCovariance();
  return finish("");
}

std::vector<int> Navigator::slowStates(bool with_bias) const {
  const StateLayout& L = layout_;
  std::vector<int> s;
  if (with_bias && L.has_bias) s.push_back(L.bias());
  if (L.has_current) s.insert(s.end(), {kCurrentN, kCurrentE});
  if (L.has_model_error) s.insert(s.end(), {L.modelError() + kErrU, L.modelError() + kErrV});
  if (L.has_current_rate) s.insert(s.end(), {L.currentRate(), L.currentRate() + 1});
  return s;
}

std::vector<int> Navigator::consideredBy(Sensor sensor) const {
  std::vector<int> s;
  switch (sensor) {
    case Sensor::kAttitude:
      if (!params_.current_from_depth_attitude) s = slowStates(false);
      break;
    case Sensor::kDepth:
      if (!params_.current_from_depth_attitude) s = slowStates(false);
      if (!params_.depth_corrects_horizontal) s.insert(s.end(), {kPosN, kPosE, kVelU, kVelV});
      break;
    case Sensor::kVehicleGps:
      if (!params_.gps_corrects_slow_states) s = slowStates(true);
      break;
    default:
      break;
  }
  std::sort(s.begin(), s.end());
  return s;
}

bool Navigator::isSlowState(int i) const {
  const std::vector<int> s = slowStates(true);
  return std::find(s.begin(), s.end(), i) != s.end();
}

void Navigator::repairCovariance() {
  // The short-form update can lose positive-definiteness to rounding; check at each range
  // (the largest update) and clamp eigenvalues when it happened.
  Eigen::LLT<Eigen::MatrixXd> llt(P_);
  if (llt.info() == Eigen::Success) return;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(P_);
  Eigen::VectorXd ev = es.eigenvalues().cwiseMax(1e-12);
  P_ = es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
  reject("covariance_repair", Sensor::kFilter);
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
  if (L.has_model_error) e.velocity_water.head<2>() += x_.segment<2>(L.modelError());
  e.velocity_ground = groundVelocityBody(x_, L);
  e.rates = x_.segment<3>(kRateP);
  e.ship = x_.segment<4>(L.ship());
  e.ship_position_cov = P_.block<2, 2>(L.ship(), L.ship());
  e.ship_cov = P_.block<4, 4>(L.ship(), L.ship());
  e.pose_cov = P_.block<6, 6>(kPosN, kPosN);
  e.twist_cov = twistCovariance(x_, P_, L);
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
  return e;
}

}  // namespace core
}  // namespace can_nav
