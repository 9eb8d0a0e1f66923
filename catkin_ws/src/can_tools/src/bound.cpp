#include "can_tools/bound.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include <Eigen/Cholesky>
#include <Eigen/Dense>

namespace can_tools {

namespace nc = can_nav::core;

bool boundNoise(const nc::NavParams& params_in, const std::string& hypothesis, bool with_profile,
                BoundNoise* noise, std::string* error) {
  nc::NavParams params = params_in;
  if (params.current_hypotheses.size() >= 2) {
    nc::CurrentHypothesis h = params.current_hypotheses.front();
    if (!hypothesis.empty() && !nc::parseCurrentHypothesis(hypothesis, &h)) {
      *error = "unknown current hypothesis '" + hypothesis + "'";
      return false;
    }
    params = params.forHypothesis(h);
  } else if (!hypothesis.empty()) {
    *error = "--hypothesis " + hypothesis + ": the estimator has no bank of current hypotheses";
    return false;
  }
  BoundNoise n;
  n.velocity = true;
  n.current = params.estimate_current;
  n.current_rate = params.estimate_current && params.estimate_current_rate;
  n.heading_bias = params.estimate_heading_bias;
  n.range_scale = params.estimate_range_scale;
  n.range_rate = params.use_ranges && params.use_range_rate;
  n.q_position = params.q_position;
  n.q_surge = params.q_accel_linear;
  n.q_sway = params.q_accel_lateral < 0.0 ? params.q_accel_linear : params.q_accel_lateral;
  n.q_current = params.q_current;
  n.q_current_rate = params.q_current_rate;
  n.q_heading_bias = params.q_heading_bias;
  n.q_range_scale = params.q_range_scale;
  n.sigma_range_m = params.sigma_range;
  n.sigma_range_rate_mps = params.sigma_range_rate;
  n.sigma_vehicle_gps_m = params.sigma_vehicle_gps;
  n.sigma_dvl_mps = params.sigma_dvl;
  n.sigma_depth_m = params.sigma_depth;
  n.init_depth_m = params.init_sigma_depth;
  n.init_position_m = params.init_sigma_position;
  n.init_surge_mps = params.init_sigma_surge;
  n.init_sway_mps = params.init_sigma_sway_heave;
  n.init_current_mps = params.init_sigma_current;
  n.init_current_rate_mps2 = params.init_sigma_current_rate;
  n.init_heading_bias_rad = params.init_sigma_heading_bias;
  n.init_range_scale =
      with_profile ? params.sigma_sound_speed_profile : params.sigma_sound_speed_constant;
  n.sigma_ship_gps_m = params.sigma_ship_gps;
  n.q_ship_accel =
      params.ship_manoeuvre_detection ? params.q_ship_accel_straight : params.q_ship_accel;
  n.q_ship_position = params.q_ship_position;
  n.init_ship_position_m = params.init_sigma_ship_position;
  n.init_ship_velocity_mps = params.init_sigma_ship_velocity;
  *noise = n;
  return true;
}

Eigen::Matrix3d modelDamping(const nc::VehicleModel& model, const double* att, const double* nu,
                             const nc::VehicleInput& in) {
  const nc::FinAxes axes(model.geometry, in);
  nc::BodyAccelerationJacobian jac;
  nc::bodyAccelerationJacobian(model.geometry, model.coeffs.data(), att, nu, in, nullptr, axes,
                               &jac);
  return jac.nu.topLeftCorner<3, 3>();
}

// ---------------------------------------------------------------------------------------------
// The ship: one constant-velocity filter per axis. Both axes see the same fixes and noise, so
// one 2x2 covariance [position, velocity] serves both.

namespace {

void shipPredict(const BoundNoise& n, double dt, Eigen::Matrix2d* P) {
  Eigen::Matrix2d F;
  F << 1.0, dt, 0.0, 1.0;
  const double qa = n.q_ship_accel * n.q_ship_accel, qp = n.q_ship_position * n.q_ship_position;
  Eigen::Matrix2d Q;
  Q << qa * dt * dt * dt / 3.0 + qp * dt, qa * dt * dt / 2.0, qa * dt * dt / 2.0, qa * dt;
  *P = F * *P * F.transpose() + Q;
}

}  // namespace

ShipBound::ShipBound(const std::vector<double>& fix_times, const BoundNoise& noise)
    : t_(fix_times), noise_(noise) {
  const size_t n = t_.size();
  filtered_.resize(n);
  smoothed_.resize(n);
  std::vector<Eigen::Matrix2d> predicted(n);
  Eigen::Matrix2d P = Eigen::Vector2d(noise.init_ship_position_m * noise.init_ship_position_m,
                                      noise.init_ship_velocity_mps * noise.init_ship_velocity_mps)
                          .asDiagonal();
  const double r = noise.sigma_ship_gps_m * noise.sigma_ship_gps_m;
  for (size_t k = 0; k < n; ++k) {
    if (k > 0) shipPredict(noise, t_[k] - t_[k - 1], &P);
    predicted[k] = P;
    const Eigen::Vector2d K = P.col(0) / (P(0, 0) + r);
    P -= K * P.row(0);
    P = 0.5 * (P + P.transpose()).eval();
    filtered_[k] = P;
  }
  if (n == 0) return;
  smoothed_[n - 1] = filtered_[n - 1];
  for (size_t k = n - 1; k-- > 0;) {
    Eigen::Matrix2d F;
    F << 1.0, t_[k + 1] - t_[k], 0.0, 1.0;
    const Eigen::Matrix2d C =
        predicted[k + 1].ldlt().solve(F * filtered_[k]).transpose();  // Pf F' Pp^-1
    smoothed_[k] = filtered_[k] + C * (smoothed_[k + 1] - predicted[k + 1]) * C.transpose();
  }
}

ShipVariance ShipBound::at(double t, bool smoothed) const {
  Eigen::Matrix2d P = Eigen::Vector2d(noise_.init_ship_position_m * noise_.init_ship_position_m,
                                      noise_.init_ship_velocity_mps * noise_.init_ship_velocity_mps)
                          .asDiagonal();
  if (!t_.empty() && t >= t_.front()) {
    const size_t k =
        static_cast<size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
    P = smoothed ? smoothed_[k] : filtered_[k];
    // Between fixes: predicted from the last one, which overstates a smoothed variance a little.
    if (t > t_[k]) shipPredict(noise_, t - t_[k], &P);
  }
  return ShipVariance{P(0, 0), P(1, 1)};
}

// ---------------------------------------------------------------------------------------------
// The vehicle.

namespace {

// State columns; -1 when absent.
struct Layout {
  int v = -1, d = -1, c = -1, a = -1, b = -1, s = -1;
  int n = 2;  // position north, east first
  explicit Layout(const BoundNoise& noise) {
    if (noise.velocity) {
      v = take(3);
      d = take(1);
    }
    if (noise.current) c = take(2);
    if (noise.current && noise.current_rate) a = take(2);
    if (noise.heading_bias) b = take(1);
    if (noise.range_scale) s = take(1);
  }
  int take(int k) {
    const int i = n;
    n += k;
    return i;
  }
};

// Body FRD -> NED for the sample's attitude (Z-Y-X Euler), and its derivative by the yaw.
struct Rotation {
  Eigen::Matrix3d R, dR;
  explicit Rotation(const BoundSample& x) {
    const double cr = std::cos(x.roll_rad), sr = std::sin(x.roll_rad);
    const double cp = std::cos(x.pitch_rad), sp = std::sin(x.pitch_rad);
    const double cy = std::cos(x.heading_rad), sy = std::sin(x.heading_rad);
    Eigen::Matrix3d Rz, Rzd, Ry, Rx;
    Rz << cy, -sy, 0, sy, cy, 0, 0, 0, 1;
    Rzd << -sy, -cy, 0, cy, -sy, 0, 0, 0, 0;
    Ry << cp, 0, sp, 0, 1, 0, -sp, 0, cp;
    Rx << 1, 0, 0, 0, cr, -sr, 0, sr, cr;
    R = Rz * Ry * Rx;
    dR = Rzd * Ry * Rx;
  }
};

Eigen::Vector3d bodyVelocity(const BoundSample& x) {
  return Eigen::Vector3d(x.surge_mps, x.sway_mps, x.heave_mps);
}

Eigen::MatrixXd continuousF(const Layout& L, const BoundSample& x) {
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(L.n, L.n);
  const Rotation rot(x);
  if (L.v >= 0) {
    F.block<2, 3>(0, L.v) = rot.R.topRows<2>();
    F.block<1, 3>(L.d, L.v) = rot.R.row(2);
    F.block<3, 3>(L.v, L.v) = x.damping;
  }
  if (L.c >= 0) F.block<2, 2>(0, L.c).setIdentity();
  if (L.a >= 0) F.block<2, 2>(L.c, L.a).setIdentity();
  // The heading the kinematics use is the measured one less the bias.
  if (L.b >= 0) F.block<2, 1>(0, L.b) = -(rot.dR * bodyVelocity(x)).head<2>();
  return F;
}

Eigen::VectorXd processDensity(const Layout& L, const BoundNoise& n) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(L.n);
  q.head<2>().setConstant(n.q_position * n.q_position);
  if (L.v >= 0)
    q.segment<3>(L.v) << n.q_surge * n.q_surge, n.q_sway * n.q_sway, n.q_sway * n.q_sway;
  if (L.c >= 0) q.segment<2>(L.c).setConstant(n.q_current * n.q_current);
  if (L.a >= 0) q.segment<2>(L.a).setConstant(n.q_current_rate * n.q_current_rate);
  if (L.b >= 0) q(L.b) = n.q_heading_bias * n.q_heading_bias;
  if (L.s >= 0) q(L.s) = n.q_range_scale * n.q_range_scale;
  return q;
}

Eigen::MatrixXd prior(const Layout& L, const BoundNoise& n) {
  Eigen::VectorXd d = Eigen::VectorXd::Zero(L.n);
  d.head<2>().setConstant(n.init_position_m * n.init_position_m);
  if (L.v >= 0) {
    d.segment<3>(L.v) << n.init_surge_mps * n.init_surge_mps, n.init_sway_mps * n.init_sway_mps,
        n.init_sway_mps * n.init_sway_mps;
    d(L.d) = n.init_depth_m * n.init_depth_m;
  }
  if (L.c >= 0) d.segment<2>(L.c).setConstant(n.init_current_mps * n.init_current_mps);
  if (L.a >= 0) d.segment<2>(L.a).setConstant(n.init_current_rate_mps2 * n.init_current_rate_mps2);
  if (L.b >= 0) d(L.b) = n.init_heading_bias_rad * n.init_heading_bias_rad;
  if (L.s >= 0) d(L.s) = n.init_range_scale * n.init_range_scale;
  return d.asDiagonal();
}

// Transition and process covariance over dt with F held: the series of exp(F dt) and of
// Van Loan's integral to third order, on steps short against the model's damping.
void discretize(const Eigen::MatrixXd& F, const Eigen::VectorXd& qc, double dt,
                Eigen::MatrixXd* Phi, Eigen::MatrixXd* Qd) {
  const int n = static_cast<int>(F.rows());
  *Phi = Eigen::MatrixXd::Identity(n, n);
  *Qd = Eigen::MatrixXd::Zero(n, n);
  const int steps = std::max(1, static_cast<int>(std::ceil(dt / 0.5)));
  const double h = dt / steps;
  const Eigen::MatrixXd F2 = F * F;
  const Eigen::MatrixXd A =
      Eigen::MatrixXd::Identity(n, n) + F * h + F2 * (h * h / 2.0) + F2 * F * (h * h * h / 6.0);
  const Eigen::MatrixXd Qc = qc.asDiagonal();
  const Eigen::MatrixXd FQ = F * Qc;
  const Eigen::MatrixXd Q =
      Qc * h + (FQ + FQ.transpose()) * (h * h / 2.0) +
      (F * FQ + 2.0 * FQ * F.transpose() + FQ.transpose() * F.transpose()) * (h * h * h / 6.0);
  for (int i = 0; i < steps; ++i) {
    *Phi = A * *Phi;
    *Qd = A * *Qd * A.transpose() + Q;
  }
}

void updateScalar(Eigen::MatrixXd* P, const Eigen::RowVectorXd& h, double r) {
  const Eigen::VectorXd Ph = *P * h.transpose();
  const double s = h.dot(Ph) + r;
  *P -= Ph * Ph.transpose() / s;
  *P = 0.5 * (*P + P->transpose()).eval();
}

enum EventKind { kOutput = 0, kSample = 1, kRange = 2 };
struct Event {
  double t;
  int kind;
  size_t index;
};

// The track at t: position and depth interpolated, the rest held from the sample before.
BoundSample sampleAt(const std::vector<BoundSample>& s, double t) {
  auto it = std::upper_bound(s.begin(), s.end(), t,
                             [](double tt, const BoundSample& x) { return tt < x.t; });
  const size_t k1 = std::min<size_t>(static_cast<size_t>(it - s.begin()), s.size() - 1);
  const size_t k0 = k1 > 0 ? k1 - 1 : 0;
  BoundSample x = s[k0];
  x.gps = x.dvl = x.depth = 0;
  if (k1 != k0 && s[k1].t > s[k0].t) {
    const double w = std::clamp((t - s[k0].t) / (s[k1].t - s[k0].t), 0.0, 1.0);
    x.north_m += w * (s[k1].north_m - s[k0].north_m);
    x.east_m += w * (s[k1].east_m - s[k0].east_m);
    x.depth_m += w * (s[k1].depth_m - s[k0].depth_m);
  }
  x.t = t;
  return x;
}

struct Step {
  Eigen::MatrixXd Phi, predicted, filtered;  // transition into this step, P before and after
  double t = 0.0;
  int output = -1;  // row index, or -1
};

// One forward pass. @param smoothed_ship the ship's smoothed variance at TOL (the smoother's
// pass) or its filtered one. Fills rows' filter columns when !smoothed_ship.
bool forwardPass(const BoundInput& in, const BoundNoise& noise, const ShipBound& ship,
                 bool smoothed_ship, std::vector<Step>* steps, BoundResult* result,
                 std::string* error) {
  const Layout L(noise);
  const Eigen::VectorXd qc = processDensity(L, noise);
  std::vector<Event> ev;
  ev.reserve(in.samples.size() + in.ranges.size() + in.output_times.size());
  for (size_t i = 0; i < in.samples.size(); ++i) ev.push_back({in.samples[i].t, kSample, i});
  for (size_t i = 0; i < in.ranges.size(); ++i) ev.push_back({in.ranges[i].toa, kRange, i});
  for (size_t i = 0; i < in.output_times.size(); ++i)
    ev.push_back({in.output_times[i], kOutput, i});
  std::stable_sort(ev.begin(), ev.end(), [](const Event& a, const Event& b) {
    return a.t < b.t || (a.t == b.t && a.kind > b.kind);  // updates before the row they make
  });
  const double t0 = in.samples.front().t, t1 = in.samples.back().t;
  Eigen::MatrixXd P = prior(L, noise);
  double t_prev = t0;
  const double r_range = noise.sigma_range_m * noise.sigma_range_m;
  const double r_rate = noise.sigma_range_rate_mps * noise.sigma_range_rate_mps;
  const double r_gps = noise.sigma_vehicle_gps_m * noise.sigma_vehicle_gps_m;
  const double r_dvl = noise.sigma_dvl_mps * noise.sigma_dvl_mps;
  const double r_depth = noise.sigma_depth_m * noise.sigma_depth_m;
  int fused = 0, skipped = 0;
  for (size_t e = 0; e < ev.size();) {
    const double t = ev[e].t;
    if (t < t0 || t > t1) {  // outside the track: nothing to linearize about
      if (ev[e].kind == kRange) ++skipped;
      ++e;
      continue;
    }
    Step step;
    step.t = t;
    const BoundSample lin = sampleAt(in.samples, t_prev);
    Eigen::MatrixXd Qd;
    discretize(continuousF(L, lin), qc, t - t_prev, &step.Phi, &Qd);
    P = step.Phi * P * step.Phi.transpose() + Qd;
    P = 0.5 * (P + P.transpose()).eval();
    step.predicted = P;
    for (; e < ev.size() && ev[e].t == t; ++e) {
      const Event& x = ev[e];
      if (x.kind == kOutput) {
        step.output = static_cast<int>(x.index);
        continue;
      }
      if (x.kind == kSample) {
        const BoundSample& s = in.samples[x.index];
        Eigen::RowVectorXd h = Eigen::RowVectorXd::Zero(L.n);
        for (int axis = 0; axis < 2 && s.gps > 0; ++axis) {
          h.setZero();
          h(axis) = 1.0;
          updateScalar(&P, h, r_gps / s.gps);
        }
        if (s.depth > 0 && L.d >= 0) {
          h.setZero();
          h(L.d) = 1.0;
          updateScalar(&P, h, r_depth / s.depth);
        }
        if (s.dvl > 0 && L.v >= 0) {
          // Body velocity over ground: the model's plus its error, plus the current in body axes.
          const Rotation rot(s);
          for (int axis = 0; axis < 3; ++axis) {
            h.setZero();
            h(L.v + axis) = 1.0;
            if (L.c >= 0) h.segment<2>(L.c) = rot.R.block<2, 1>(0, axis).transpose();
            updateScalar(&P, h, r_dvl / s.dvl);
          }
        }
        continue;
      }
      const BoundRange& r = in.ranges[x.index];
      const BoundSample v = sampleAt(in.samples, r.toa);
      const Eigen::Vector3d d(v.north_m - r.ship_north_m, v.east_m - r.ship_east_m,
                              v.depth_m - r.ship_depth_m);
      const double slant = d.norm();
      if (!std::isfinite(slant) || slant < 1e-3) {
        ++skipped;
        continue;
      }
      const Eigen::Vector3d u = d / slant;
      const ShipVariance sv = ship.at(r.tol, smoothed_ship);
      const double h2 = u.head<2>().squaredNorm();  // the ship's noise is horizontal
      Eigen::RowVectorXd h = Eigen::RowVectorXd::Zero(L.n);
      h.head<2>() = u.head<2>().transpose();
      if (L.d >= 0) h(L.d) = u(2);
      if (L.s >= 0) h(L.s) = slant;
      updateScalar(&P, h, r_range + sv.position_m2 * h2);
      ++fused;
      if (!noise.range_rate || !r.has_range_rate) continue;
      const Rotation rot(v);
      const Eigen::Vector3d nu = bodyVelocity(v);
      const Eigen::Vector3d v_rel = rot.R * nu - Eigen::Vector3d(r.ship_vn_mps, r.ship_ve_mps, 0.0);
      const double rate = u.dot(v_rel);
      const Eigen::Vector3d by_position = (v_rel - u * rate) / slant;
      h.setZero();
      h.head<2>() = by_position.head<2>().transpose();
      if (L.d >= 0) h(L.d) = by_position(2);
      if (L.v >= 0) h.segment<3>(L.v) = u.transpose() * rot.R;
      if (L.c >= 0) h.segment<2>(L.c) = u.head<2>().transpose();
      if (L.b >= 0) h(L.b) = -u.dot(rot.dR * nu);
      if (L.s >= 0 && noise.range_rate_scaled) h(L.s) = r.range_rate_mps;
      updateScalar(&P, h, r_rate + sv.velocity_m2s2 * h2);
    }
    if (!P.allFinite()) {
      std::ostringstream o;
      o << "the bound's covariance is not finite at t = " << std::fixed << t;
      *error = o.str();
      return false;
    }
    step.filtered = P;
    if (step.output >= 0 && !smoothed_ship) {
      BoundRow& row = result->rows[static_cast<size_t>(step.output)];
      row.sigma_north_m = std::sqrt(std::max(0.0, P(0, 0)));
      row.sigma_east_m = std::sqrt(std::max(0.0, P(1, 1)));
    }
    t_prev = t;
    if (steps) steps->push_back(std::move(step));
  }
  if (!smoothed_ship) {
    result->ranges_fused = fused;
    result->ranges_skipped = skipped;
  }
  return true;
}

bool sortedFinite(const BoundInput& in, std::string* error) {
  for (size_t i = 0; i < in.samples.size(); ++i) {
    const BoundSample& s = in.samples[i];
    const bool finite = std::isfinite(s.t) && std::isfinite(s.north_m) && std::isfinite(s.east_m) &&
                        std::isfinite(s.depth_m) && std::isfinite(s.heading_rad) &&
                        std::isfinite(s.roll_rad) && std::isfinite(s.pitch_rad) &&
                        std::isfinite(s.surge_mps) && std::isfinite(s.sway_mps) &&
                        std::isfinite(s.heave_mps) && s.damping.allFinite();
    if (!finite || (i > 0 && !(s.t > in.samples[i - 1].t))) {
      std::ostringstream o;
      o << "track sample " << i << (finite ? " is not after the one before" : " is not finite");
      *error = o.str();
      return false;
    }
  }
  for (size_t i = 0; i < in.ranges.size(); ++i) {
    const BoundRange& r = in.ranges[i];
    if (!(std::isfinite(r.toa) && std::isfinite(r.tol) && std::isfinite(r.ship_north_m) &&
          std::isfinite(r.ship_east_m) && std::isfinite(r.ship_depth_m) &&
          std::isfinite(r.ship_vn_mps) && std::isfinite(r.ship_ve_mps) &&
          std::isfinite(r.range_rate_mps))) {
      *error = "range " + std::to_string(i) + " has a non-finite field";
      return false;
    }
  }
  for (double t : in.output_times) {
    if (!std::isfinite(t)) {
      *error = "an output time is not finite";
      return false;
    }
  }
  return true;
}

}  // namespace

bool computeBound(const BoundInput& input, const BoundNoise& noise, BoundResult* result,
                  std::string* error, const BoundNoise* smoother_noise) {
  if (input.samples.empty()) {
    *error = "no track to evaluate the bound along";
    return false;
  }
  if (!sortedFinite(input, error)) return false;
  BoundResult out;
  out.rows.resize(input.output_times.size());
  for (size_t i = 0; i < out.rows.size(); ++i) out.rows[i].t = input.output_times[i];
  // The filter's columns from its noise; the smoother's pass (the ship smoothed, every step
  // kept for RTS) from the smoother's.
  const BoundNoise& sn = smoother_noise ? *smoother_noise : noise;
  std::vector<Step> steps;
  if (!forwardPass(input, noise, ShipBound(input.ship_fix_times, noise), false, nullptr, &out,
                   error) ||
      !forwardPass(input, sn, ShipBound(input.ship_fix_times, sn), true, &steps, &out, error))
    return false;
  // Rauch-Tung-Striebel: the smoothed covariance of the linear-Gaussian system, the inverse of
  // the whole dive's information about each state.
  Eigen::MatrixXd Ps;
  for (size_t k = steps.size(); k-- > 0;) {
    if (k + 1 == steps.size()) {
      Ps = steps[k].filtered;
    } else {
      const Step& next = steps[k + 1];
      // C' = Pp^-1 Phi Pf; a singular Pp (a state known exactly) takes the minimum-norm
      // solution, which leaves that state's smoothed variance at its filtered one.
      const Eigen::MatrixXd rhs = next.Phi * steps[k].filtered;
      Eigen::MatrixXd Ct = next.predicted.ldlt().solve(rhs);
      if (!Ct.allFinite() || !(next.predicted * Ct).isApprox(rhs, 1e-8))
        Ct = next.predicted.completeOrthogonalDecomposition().solve(rhs);
      Ps = steps[k].filtered + Ct.transpose() * (Ps - next.predicted) * Ct;
      Ps = 0.5 * (Ps + Ps.transpose()).eval();
    }
    if (!Ps.allFinite()) {
      std::ostringstream o;
      o << "the smoothing bound is not finite at t = " << std::fixed << steps[k].t;
      *error = o.str();
      return false;
    }
    if (steps[k].output >= 0) {
      BoundRow& row = out.rows[static_cast<size_t>(steps[k].output)];
      row.smoothed_sigma_north_m = std::sqrt(std::max(0.0, Ps(0, 0)));
      row.smoothed_sigma_east_m = std::sqrt(std::max(0.0, Ps(1, 1)));
    }
  }
  // Rows outside the track were never reached: drop them rather than write zeros.
  const double t0 = input.samples.front().t, t1 = input.samples.back().t;
  out.rows.erase(std::remove_if(out.rows.begin(), out.rows.end(),
                                [&](const BoundRow& r) { return r.t < t0 || r.t > t1; }),
                 out.rows.end());
  *result = std::move(out);
  return true;
}

bool writeBoundCsv(const std::string& path, const BoundResult& result, std::string* error) {
  std::ofstream f(path);
  if (!f) {
    *error = "cannot write " + path;
    return false;
  }
  f << "t,sigma_north_m,sigma_east_m,smoothed_sigma_north_m,smoothed_sigma_east_m\n";
  char line[160];
  for (const BoundRow& r : result.rows) {
    std::snprintf(line, sizeof(line), "%.3f,%.4f,%.4f,%.4f,%.4f\n", r.t, r.sigma_north_m,
                  r.sigma_east_m, r.smoothed_sigma_north_m, r.smoothed_sigma_east_m);
    f << line;
  }
  if (!f) {
    *error = "cannot write " + path;
    return false;
  }
  return true;
}

void knowSlowStates(BoundNoise* noise) {
  noise->init_current_mps = 0.0;
  noise->init_current_rate_mps2 = 0.0;
  noise->init_heading_bias_rad = 0.0;
  noise->init_range_scale = 0.0;
}

double boundRms(const BoundResult& result, bool smoothed) {
  if (result.rows.empty()) return 0.0;
  double sum = 0.0;
  for (const BoundRow& r : result.rows) {
    const double n = smoothed ? r.smoothed_sigma_north_m : r.sigma_north_m;
    const double e = smoothed ? r.smoothed_sigma_east_m : r.sigma_east_m;
    sum += n * n + e * e;
  }
  return std::sqrt(sum / static_cast<double>(result.rows.size()));
}

}  // namespace can_tools
