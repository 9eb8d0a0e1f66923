#include "can_tools/identification.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include <ceres/ceres.h>
#include <Eigen/Dense>

#include "can_nav/core/geometry.h"

namespace can_tools {

namespace nc = can_nav::core;

namespace {

// Attitude at a time, heading interpolated on the circle.
Eigen::Vector3d attitudeAt(const IdentificationData& d, double t) {
  const size_t i = holdIndex(d.ahrs_t, t);
  const size_t j = std::min(i + 1, d.ahrs_t.size() - 1);
  double a = 0.0;
  if (j > i && d.ahrs_t[j] > d.ahrs_t[i])
    a = std::clamp((t - d.ahrs_t[i]) / (d.ahrs_t[j] - d.ahrs_t[i]), 0.0, 1.0);
  const Eigen::Vector3d& p = d.attitude[i];
  const Eigen::Vector3d& q = d.attitude[j];
  return Eigen::Vector3d(p(0) + a * (q(0) - p(0)), p(1) + a * (q(1) - p(1)),
                         nc::wrapAngle(p(2) + a * nc::wrapAngle(q(2) - p(2))));
}

// Body rates from AHRS central differences over +-half_window (rad/s).
Eigen::Vector3d bodyRatesAt(const IdentificationData& d, double t, double half_window = 0.5) {
  const Eigen::Vector3d a0 = attitudeAt(d, t - half_window), a1 = attitudeAt(d, t + half_window);
  const Eigen::Vector3d euler_rate(nc::wrapAngle(a1(0) - a0(0)), a1(1) - a0(1),
                                   nc::wrapAngle(a1(2) - a0(2)));
  const Eigen::Vector3d att = attitudeAt(d, t);
  return nc::bodyRatesToEulerRates(att(0), att(1)).inverse() * (euler_rate / (2 * half_window));
}

// One RK4 sub-step with the attitude given at its start, middle and end.
struct SubStep {
  double h;
  Eigen::Vector3d att0, attm, att1;
  nc::VehicleInput input;
};

// One DVL sample inside a segment: after `steps` sub-steps from the segment start.
struct Sample {
  int steps;
  Eigen::Vector3d dvl;
  Eigen::Vector3d rates;
  Eigen::Matrix<double, 3, 2> current_to_body;  // R^T restricted to the horizontal current
};

struct Segment {
  double t0 = 0.0;
  std::vector<SubStep> steps;
  std::vector<Sample> samples;  // samples[0] is at t0
};

struct SegmentCost {
  SegmentCost(const nc::ModelGeometry* geo, const Segment* seg, const IdentifyOptions& opt)
      : geo_(geo), seg_(seg), w_dvl_(1.0 / opt.sigma_dvl), w_rate_(1.0 / opt.sigma_rate) {}

  int numResiduals() const { return 6 * static_cast<int>(seg_->samples.size()); }

  template <typename T>
  bool operator()(const T* theta, const T* nu0, const T* cur, T* res) const {
    T nu[6], k1[6], k2[6], k3[6], k4[6], tmp[6];
    for (int i = 0; i < 6; ++i) nu[i] = nu0[i];
    int done = 0;
    int r = 0;
    for (const Sample& s : seg_->samples) {
      for (; done < s.steps; ++done) {
        const SubStep& st = seg_->steps[done];
        const T att0[3] = {T(st.att0(0)), T(st.att0(1)), T(st.att0(2))};
        const T attm[3] = {T(st.attm(0)), T(st.attm(1)), T(st.attm(2))};
        const T att1[3] = {T(st.att1(0)), T(st.att1(1)), T(st.att1(2))};
        const double h = st.h;
        nc::bodyAcceleration(*geo_, theta, att0, nu, st.input, k1, cur);
        for (int i = 0; i < 6; ++i) tmp[i] = nu[i] + k1[i] * (0.5 * h);
        nc::bodyAcceleration(*geo_, theta, attm, tmp, st.input, k2, cur);
        for (int i = 0; i < 6; ++i) tmp[i] = nu[i] + k2[i] * (0.5 * h);
        nc::bodyAcceleration(*geo_, theta, attm, tmp, st.input, k3, cur);
        for (int i = 0; i < 6; ++i) tmp[i] = nu[i] + k3[i] * h;
        nc::bodyAcceleration(*geo_, theta, att1, tmp, st.input, k4, cur);
        for (int i = 0; i < 6; ++i)
          nu[i] = nu[i] + (k1[i] + k2[i] * 2.0 + k3[i] * 2.0 + k4[i]) * (h / 6.0);
      }
      for (int i = 0; i < 3; ++i) {
        const T c_b = s.current_to_body(i, 0) * cur[0] + s.current_to_body(i, 1) * cur[1];
        res[r++] = (nu[i] + c_b - s.dvl(i)) * w_dvl_;
      }
      for (int i = 0; i < 3; ++i) res[r++] = (nu[3 + i] - s.rates(i)) * w_rate_;
    }
    return true;
  }

  const nc::ModelGeometry* geo_;
  const Segment* seg_;
  double w_dvl_, w_rate_;
};

struct PriorCost {
  std::vector<int> idx;
  std::vector<double> mean, inv_sigma;
  template <typename T>
  bool operator()(const T* theta, T* res) const {
    for (size_t k = 0; k < idx.size(); ++k) res[k] = (theta[idx[k]] - mean[k]) * inv_sigma[k];
    return true;
  }
};

// The propeller's operating point r = J / J0 = k u / (beta w): thrust beta w^2 - k u w falls to
// zero at u0 = beta w / k, so r = u / u0 at the cruise point (u, w).
// (Meaningless without thrust: callers check beta > 0 for plain numbers.)
template <typename T>
T advanceRatio(const T* theta, double u, double w) {
  return theta[nc::kThrustAdvance] * u / (theta[nc::kThrust] * w + T(1e-12));
}

struct AdvanceRatioPrior {
  double u, w, mean, inv_sigma;
  template <typename T>
  bool operator()(const T* theta, T* res) const {
    res[0] = (advanceRatio(theta, u, w) - mean) * inv_sigma;
    return true;
  }
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

class Progress : public ceres::IterationCallback {
 public:
  explicit Progress(bool verbose) : verbose_(verbose), start_(std::chrono::steady_clock::now()) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (verbose_) {
      const double el =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
      std::fprintf(stderr, "[identify] iteration %3d  cost %.6e  step %s  %.1f s\n", s.iteration,
                   s.cost, s.step_is_successful ? "ok  " : "back", el);
    }
    return ceres::SOLVER_CONTINUE;
  }

 private:
  bool verbose_;
  std::chrono::steady_clock::time_point start_;
};

// Which coefficients are identified, with prior sigma and bounds.
struct FreeSpec {
  int index;
  double sigma;         // prior standard deviation (coefficient units)
  double lower, upper;  // bounds
};

std::vector<FreeSpec> freeParameters(const nc::VehicleModel& prior, const IdentifyOptions& opt) {
  const auto& c = prior.coeffs;
  auto rel = [&](int i, double frac, double floor) {
    return std::max(std::abs(c[i]) * frac, floor);
  };
  std::vector<FreeSpec> f;
  // Added mass in sway/heave and pitch/yaw inertia: moderately known (Lamb k-factors).
  for (int i : {1, 2})
    f.push_back({nc::kInertia + i, rel(nc::kInertia + i, 0.3, 1.0), 0.5 * c[nc::kInertia + i],
                 3.0 * c[nc::kInertia + i]});
  for (int i : {4, 5})
    f.push_back({nc::kInertia + i, rel(nc::kInertia + i, 0.5, 0.5), 0.2 * c[nc::kInertia + i],
                 5.0 * c[nc::kInertia + i]});
  // Quadratic drag: surge well excited, the others weakly.
  f.push_back({nc::kQuadDrag + 0, rel(nc::kQuadDrag + 0, 0.5, 0.5), 0.0, 50.0});
  for (int i : {1, 2, 4, 5})
    f.push_back({nc::kQuadDrag + i, rel(nc::kQuadDrag + i, 1.0, 1.0), 0.0,
                 20.0 * std::max(1.0, c[nc::kQuadDrag + i])});
  if (opt.linear_drag) {
    for (int i : {0, 1, 2, 4, 5})
      f.push_back({nc::kLinDrag + i, rel(nc::kLinDrag + i, 1.0, 2.0), 0.0,
                   20.0 * std::max(5.0, c[nc::kLinDrag + i])});
  }
  f.push_back({nc::kFinLiftSlope, rel(nc::kFinLiftSlope, 0.5, 0.5), 0.1, 8.0});
  f.push_back({nc::kFinDrag0, 0.05, 0.0, 0.5});
  f.push_back({nc::kFinDragAlpha2, 0.5, 0.0, 5.0});
  f.push_back({nc::kThrust, rel(nc::kThrust, 0.5, 1e-6), 0.0, 10.0 * c[nc::kThrust] + 1e-3});
  if (opt.thrust_advance)
    f.push_back({nc::kThrustAdvance, rel(nc::kThrustAdvance, 1.0, 0.05), 0.0,
                 10.0 * c[nc::kThrustAdvance] + 1.0});
  // Net buoyancy and the CG position relative to the CB (the weight stays fixed: it is weighed).
  const double w = c[nc::kWeight];
  f.push_back({nc::kBuoyancy, 5.0, 0.9 * w, 1.1 * w});
  f.push_back({nc::kCg + 0, 0.02, c[nc::kCg + 0] - 0.2, c[nc::kCg + 0] + 0.2});
  f.push_back({nc::kCg + 2, 0.02, c[nc::kCg + 2] - 0.1, c[nc::kCg + 2] + 0.1});
  return f;
}

}  // namespace

nc::VehicleModel defaultIdentificationPrior() {
  return nc::defaultRemusModel();
}

bool identificationDataFromDive(const Dive& dive, IdentificationData* d, std::string* error) {
  if (!dive.has_dvl()) {
    *error = "identification needs vehicle_dvl.csv";
    return false;
  }
  IdentificationData out;
  out.name = dive.meta.name;
  const auto &vt = dive.dvl.col("t"), &vu = dive.dvl.col("u_mps"), &vv = dive.dvl.col("v_mps"),
             &vw = dive.dvl.col("w_mps");
  for (size_t i = 0; i < vt.size(); ++i) {
    out.dvl_t.push_back(vt[i]);
    out.dvl.emplace_back(vu[i], vv[i], vw[i]);
  }
  const auto &ht = dive.ahrs.col("t"), &hr = dive.ahrs.col("roll_rad"),
             &hp = dive.ahrs.col("pitch_rad"), &hh = dive.ahrs.col("heading_rad");
  for (size_t i = 0; i < ht.size(); ++i) {
    out.ahrs_t.push_back(ht[i]);
    out.attitude.emplace_back(hr[i], hp[i], hh[i]);
  }
  const auto& a = dive.actuators;
  const auto &at = a.col("t"), &top = a.col("fin_top_rad"), &bot = a.col("fin_bottom_rad"),
             &port = a.col("fin_port_rad"), &stbd = a.col("fin_stbd_rad"),
             &prop = a.col("prop_rad_s");
  double rudder_max = 0.0, prop_max = 0.0;
  for (size_t i = 0; i < at.size(); ++i) {
    nc::VehicleInput in;
    in.fin = {{top[i], bot[i], port[i], stbd[i]}};
    in.prop_speed = prop[i];
    out.act_t.push_back(at[i]);
    out.inputs.push_back(in);
    rudder_max = std::max(rudder_max, std::abs(top[i]));
    prop_max = std::max(prop_max, std::abs(prop[i]));
  }
  out.depth_t = dive.depth.col("t");
  out.depth = dive.depth.col("depth_m");
  if (out.dvl.size() < 100) {
    *error = "too little DVL data (" + std::to_string(out.dvl.size()) + " samples)";
    return false;
  }
  if (prop_max < 1.0 || rudder_max < 2.0 * nc::kDegToRad) {
    *error = "no excitation: the dive has no propeller or no turns (max rudder " +
             std::to_string(rudder_max * nc::kRadToDeg) +
             " deg); identification needs turns and a running propeller";
    return false;
  }
  *d = std::move(out);
  return true;
}

namespace {

// "dive 2 of 3 (undulate_s)": errors name the dive, since several may share a name or have none.
std::string diveLabel(const std::vector<IdentificationData>& dives, size_t i) {
  std::string s = "dive " + std::to_string(i + 1) + " of " + std::to_string(dives.size());
  if (!dives[i].name.empty()) s += " (" + dives[i].name + ")";
  return s;
}

// Why a dive's data cannot feed the fit; empty when it can.
std::string checkData(const IdentificationData& d) {
  if (d.dvl_t.empty()) return "no DVL data (identification needs vehicle_dvl.csv)";
  if (d.dvl_t.size() != d.dvl.size()) return "DVL times and samples differ in number";
  if (d.ahrs_t.empty() || d.ahrs_t.size() != d.attitude.size()) return "no AHRS attitude";
  if (d.act_t.empty() || d.act_t.size() != d.inputs.size()) return "no actuator commands";
  if (d.depth_t.empty() || d.depth_t.size() != d.depth.size()) return "no depth";
  return "";
}

// Cuts the first fit_fraction of a dive's submerged DVL record into segments.
std::vector<std::unique_ptr<Segment>> cutSegments(const IdentificationData& data, double fit_end,
                                                  const IdentifyOptions& opt) {
  std::vector<std::unique_ptr<Segment>> segments;
  size_t k = 0;
  const size_t n = data.dvl_t.size();
  while (k < n && data.dvl_t[k] < fit_end) {
    const double t0 = data.dvl_t[k];
    if (data.depth[holdIndex(data.depth_t, t0)] < opt.min_depth_m) {
      ++k;
      continue;
    }
    auto seg = std::make_unique<Segment>();
    seg->t0 = t0;
    double t = t0;
    size_t j = k;
    while (j < n && data.dvl_t[j] <= t0 + opt.segment_s && data.dvl_t[j] < fit_end) {
      if (j > k && data.dvl_t[j] - data.dvl_t[j - 1] > opt.max_gap_s) break;
      if (data.depth[holdIndex(data.depth_t, data.dvl_t[j])] < opt.min_depth_m) break;
      while (t < data.dvl_t[j] - 1e-9) {
        SubStep st;
        st.h = std::min(opt.step_s, data.dvl_t[j] - t);
        st.att0 = attitudeAt(data, t);
        st.attm = attitudeAt(data, t + 0.5 * st.h);
        st.att1 = attitudeAt(data, t + st.h);
        st.input = data.inputs[holdIndex(data.act_t, t)];
        seg->steps.push_back(st);
        t += st.h;
      }
      Sample s;
      s.steps = static_cast<int>(seg->steps.size());
      s.dvl = data.dvl[j];
      s.rates = bodyRatesAt(data, data.dvl_t[j]);
      const Eigen::Vector3d att = attitudeAt(data, data.dvl_t[j]);
      s.current_to_body = nc::bodyToWorld(att(0), att(1), att(2)).transpose().leftCols<2>();
      seg->samples.push_back(s);
      ++j;
    }
    if (seg->samples.size() >= 10 && seg->steps.size() >= 10) segments.push_back(std::move(seg));
    k = std::max(j, k + 1);
  }
  return segments;
}

// Marginal covariance of the global parameters (free coefficients, then the currents) from the
// Jacobian at the solution. The segments' initial states are eliminated by their Schur
// complement, segment by segment: ceres::Covariance would form the dense Jacobian over every
// segment's state (tens of thousands of rows by hundreds of columns per dive), which took most
// of a single dive's wall time and grows with the square of the number of dives.
bool globalCovariance(ceres::Problem* problem, std::vector<std::array<double, 6>>& nu0,
                      double* theta, int n_free, std::vector<std::array<double, 2>>& currents,
                      bool with_currents, int threads, Eigen::MatrixXd* cov) {
  ceres::Problem::EvaluateOptions eo;
  for (auto& v : nu0) eo.parameter_blocks.push_back(v.data());
  eo.parameter_blocks.push_back(theta);
  if (with_currents)
    for (auto& c : currents) eo.parameter_blocks.push_back(c.data());
  // Each residual block's Jacobian is computed on its own, so threads change no entry of it.
  eo.num_threads = std::max(1, threads);
  ceres::CRSMatrix jac;
  double cost = 0.0;
  if (!problem->Evaluate(eo, &cost, nullptr, nullptr, &jac)) return false;
  const int n_local = 6 * static_cast<int>(nu0.size());
  const int n_global = n_free + (with_currents ? 2 * static_cast<int>(currents.size()) : 0);
  if (jac.num_cols != n_local + n_global) return false;
  const size_t n_seg = nu0.size();
  std::vector<Eigen::Matrix<double, 6, 6>> a(n_seg, Eigen::Matrix<double, 6, 6>::Zero());
  std::vector<Eigen::MatrixXd> b(n_seg, Eigen::MatrixXd::Zero(6, n_global));
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n_global, n_global);
  std::vector<std::pair<int, double>> loc, glob;
  for (int r = 0; r < jac.num_rows; ++r) {
    loc.clear();
    glob.clear();
    for (int k = jac.rows[r]; k < jac.rows[r + 1]; ++k) {
      const int c = jac.cols[k];
      if (c < n_local)
        loc.emplace_back(c, jac.values[k]);
      else
        glob.emplace_back(c - n_local, jac.values[k]);
    }
    // Each residual touches at most one segment's state (a segment cost, or a prior).
    const int s = loc.empty() ? -1 : loc.front().first / 6;
    for (const auto& [i, vi] : loc) {
      for (const auto& [j, vj] : loc) a[s](i % 6, j % 6) += vi * vj;
      for (const auto& [j, vj] : glob) b[s](i % 6, j) += vi * vj;
    }
    for (const auto& [i, vi] : glob)
      for (const auto& [j, vj] : glob) h(i, j) += vi * vj;
  }
  for (size_t s = 0; s < n_seg; ++s) {
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(a[s]);
    if (ldlt.info() != Eigen::Success) return false;
    h -= b[s].transpose() * ldlt.solve(b[s]);
  }
  // Pseudo-inverse of the information, Jacobi-scaled first so that the coefficients' units
  // (kg next to metres of CG offset) do not decide what counts as unobservable. A direction the
  // data do not fix gets no variance instead of a huge one; the threshold is ceres::Covariance's
  // default for DENSE_SVD with null_space_rank -1 (1e-14 of the largest eigenvalue).
  const Eigen::VectorXd diag = h.diagonal();
  Eigen::VectorXd scale(n_global);
  for (int i = 0; i < n_global; ++i) scale(i) = diag(i) > 0.0 ? 1.0 / std::sqrt(diag(i)) : 0.0;
  const Eigen::MatrixXd hs = scale.asDiagonal() * h * scale.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (hs + hs.transpose()));
  if (es.info() != Eigen::Success) return false;
  const Eigen::VectorXd ev = es.eigenvalues();
  const double tol = std::max(ev.cwiseAbs().maxCoeff(), 1e-300) * 1e-14;
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(ev.size());
  for (int i = 0; i < ev.size(); ++i)
    if (ev(i) > tol) inv(i) = 1.0 / ev(i);
  *cov = scale.asDiagonal() * es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose() *
         scale.asDiagonal();
  return true;
}

}  // namespace

bool identify(const IdentificationData& data, const nc::VehicleModel& prior,
              const IdentifyOptions& opt, IdentifyResult* result, std::string* error) {
  return identify(std::vector<IdentificationData>{data}, prior, opt, result, error);
}

bool identify(const std::vector<IdentificationData>& dives, const nc::VehicleModel& prior,
              const IdentifyOptions& opt, IdentifyResult* result, std::string* error) {
  const auto start = std::chrono::steady_clock::now();
  const std::string why = prior.validate();
  if (!why.empty()) {
    *error = "prior model: " + why;
    return false;
  }
  if (dives.empty()) {
    *error = "no dive to identify from";
    return false;
  }
  const size_t n_dives = dives.size();
  IdentifyResult r;
  r.model = prior;
  r.dives.resize(n_dives);

  // Unusable input first, before any work on the others.
  for (size_t d = 0; d < n_dives; ++d) {
    const std::string bad = checkData(dives[d]);
    if (!bad.empty()) {
      *error = diveLabel(dives, d) + ": " + bad;
      return false;
    }
  }
  // Segments of every dive; seg_dive says whose current each one sees.
  std::vector<std::unique_ptr<Segment>> segments;
  std::vector<size_t> seg_dive;
  for (size_t d = 0; d < n_dives; ++d) {
    const IdentificationData& data = dives[d];
    const double t_first = data.dvl_t.front(), t_last = data.dvl_t.back();
    const double fit_end = t_first + opt.fit_fraction * (t_last - t_first);
    auto segs = cutSegments(data, fit_end, opt);
    double seg_time = 0.0;  // (s)
    for (const auto& s : segs) {
      double h = 0.0;
      for (const auto& st : s->steps) h += st.h;
      seg_time += h;
    }
    if (segs.size() < 2 || seg_time < opt.min_fit_s) {
      char buf[160];
      std::snprintf(buf, sizeof(buf),
                    ": only %zu usable segments (%.0f s of data, need %.0f s): too short, too "
                    "shallow, or too many DVL dropouts",
                    segs.size(), seg_time, opt.min_fit_s);
      *error = diveLabel(dives, d) + buf;
      return false;
    }
    DiveIdentification& di = r.dives[d];
    di.name = data.name;
    di.fit_begin_t = t_first;
    di.fit_end_t = fit_end;
    di.segments = static_cast<int>(segs.size());
    for (auto& s : segs) {
      di.dvl_samples += static_cast<int>(s->samples.size());
      segments.push_back(std::move(s));
      seg_dive.push_back(d);
    }
  }
  r.fit_end_t = r.dives.front().fit_end_t;
  r.segments = static_cast<int>(segments.size());
  std::array<double, nc::kNumCoeffs>& theta = r.model.coeffs;
  std::vector<std::array<double, 2>> currents(n_dives, std::array<double, 2>{0.0, 0.0});
  std::vector<std::array<double, 6>> nu0(segments.size());

  ceres::Problem problem;
  const std::vector<FreeSpec> free = freeParameters(prior, opt);
  std::vector<int> fixed;
  for (int i = 0; i < nc::kNumCoeffs; ++i) {
    if (std::none_of(free.begin(), free.end(), [i](const FreeSpec& f) { return f.index == i; }))
      fixed.push_back(i);
  }
  ceres::LossFunction* loss = new ceres::HuberLoss(opt.huber_sigmas);
  for (size_t s = 0; s < segments.size(); ++s) {
    const Segment& seg = *segments[s];
    const Eigen::Vector3d v = seg.samples[0].dvl;
    const Eigen::Vector3d w = seg.samples[0].rates;
    nu0[s] = {v(0), v(1), v(2), w(0), w(1), w(2)};
    auto* functor = new SegmentCost(&r.model.geometry, &seg, opt);
    auto* cost = new ceres::AutoDiffCostFunction<SegmentCost, ceres::DYNAMIC, nc::kNumCoeffs, 6, 2>(
        functor, functor->numResiduals());
    problem.AddResidualBlock(cost, loss, theta.data(), nu0[s].data(), currents[seg_dive[s]].data());
  }
  // Priors: a Gaussian on every identified coefficient, centred on the prior model. Once for
  // all dives: it is one piece of prior knowledge, not one per dive.
  auto* prior_cost = new PriorCost;
  for (const auto& f : free) {
    prior_cost->idx.push_back(f.index);
    prior_cost->mean.push_back(prior.coeffs[f.index]);
    prior_cost->inv_sigma.push_back(1.0 / f.sigma);
  }
  problem.AddResidualBlock(
      new ceres::AutoDiffCostFunction<PriorCost, ceres::DYNAMIC, nc::kNumCoeffs>(
          prior_cost, static_cast<int>(free.size())),
      nullptr, theta.data());
  {
    // One vehicle, one propeller: its operating point is the cruise point of all dives pooled.
    std::vector<double> us, ws;
    for (const auto& seg : segments) {
      for (const auto& s : seg->samples) us.push_back(s.dvl(0));
      for (const auto& st : seg->steps) ws.push_back(std::abs(st.input.prop_speed));
    }
    r.cruise_surge = median(us);
    r.cruise_prop_speed = median(ws);
    if (opt.prop_diameter_m > 0.0 && r.cruise_prop_speed > 1.0) {
      const double n_rps = r.cruise_prop_speed / (2.0 * nc::kPi);
      r.advance_ratio_prior =
          opt.prop_wake * r.cruise_surge / (n_rps * opt.prop_diameter_m) / opt.prop_j0;
    } else {
      r.advance_ratio_prior =
          prior.coeffs[nc::kThrust] > 0.0
              ? advanceRatio(prior.coeffs.data(), r.cruise_surge, r.cruise_prop_speed)
              : 0.0;
    }
  }
  const bool advance_free = std::any_of(
      free.begin(), free.end(), [](const FreeSpec& f) { return f.index == nc::kThrustAdvance; });
  if (advance_free && opt.sigma_advance_ratio > 0.0 && r.cruise_surge > 0.1 &&
      r.cruise_prop_speed > 1.0 && r.advance_ratio_prior > 0.0) {
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<AdvanceRatioPrior, 1, nc::kNumCoeffs>(
            new AdvanceRatioPrior{r.cruise_surge, r.cruise_prop_speed, r.advance_ratio_prior,
                                  1.0 / opt.sigma_advance_ratio}),
        nullptr, theta.data());
  }
  problem.SetManifold(theta.data(), new ceres::SubsetManifold(nc::kNumCoeffs, fixed));
  for (const auto& f : free) {
    problem.SetParameterLowerBound(theta.data(), f.index, f.lower);
    problem.SetParameterUpperBound(theta.data(), f.index, f.upper);
  }
  if (!opt.estimate_current)
    for (auto& c : currents) problem.SetParameterBlockConstant(c.data());

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_SCHUR;
  auto* ordering = new ceres::ParameterBlockOrdering;
  for (auto& v : nu0) ordering->AddElementToGroup(v.data(), 0);
  ordering->AddElementToGroup(theta.data(), 1);
  for (auto& c : currents) ordering->AddElementToGroup(c.data(), 1);
  so.linear_solver_ordering.reset(ordering);
  so.max_num_iterations = opt.max_iterations;
  so.num_threads = opt.threads;
  // The cost is a sum over thousands of DVL samples; a 0.2 % change is noise, not progress.
  so.function_tolerance = 2e-3;
  so.max_solver_time_in_seconds = opt.max_solver_s * static_cast<double>(n_dives);
  so.minimizer_progress_to_stdout = false;
  Progress progress(opt.verbose);
  so.callbacks.push_back(&progress);
  if (opt.verbose) {
    std::fprintf(stderr,
                 "[identify] %zu dive%s, %d segments of %.0f s, %zu free parameters, %zu "
                 "currents, solver cap %.0f s\n",
                 n_dives, n_dives == 1 ? "" : "s", r.segments, opt.segment_s, free.size(),
                 opt.estimate_current ? n_dives : 0, so.max_solver_time_in_seconds);
    for (size_t d = 0; d < n_dives; ++d)
      std::fprintf(stderr, "[identify]   %s: %d segments, fit until %.0f s\n",
                   diveLabel(dives, d).c_str(), r.dives[d].segments,
                   r.dives[d].fit_end_t - r.dives[d].fit_begin_t);
  }
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  r.solver_report = summary.BriefReport() + " (" + summary.message + ")";
  r.iterations = static_cast<int>(summary.iterations.size());
  r.initial_cost = summary.initial_cost;
  r.final_cost = summary.final_cost;
  if (!summary.IsSolutionUsable()) {
    *error = "the solver failed: " + summary.message;
    return false;
  }
  const std::string model_why = r.model.validate();
  if (!model_why.empty()) {
    *error = "the identified model is not physical: " + model_why;
    return false;
  }
  for (size_t d = 0; d < n_dives; ++d)
    r.dives[d].current = Eigen::Vector2d(currents[d][0], currents[d][1]);
  r.current = r.dives.front().current;
  r.advance_ratio = theta[nc::kThrust] > 0.0
                        ? advanceRatio(theta.data(), r.cruise_surge, r.cruise_prop_speed)
                        : 0.0;

  // In-sample DVL velocity RMSE at the solution, per dive and overall.
  std::vector<double> se(n_dives, 0.0);
  std::vector<int> cnt(n_dives, 0);
  for (size_t s = 0; s < segments.size(); ++s) {
    const size_t d = seg_dive[s];
    SegmentCost c(&r.model.geometry, segments[s].get(), opt);
    std::vector<double> res(c.numResiduals());
    c(theta.data(), nu0[s].data(), currents[d].data(), res.data());
    for (size_t i = 0; i < res.size(); i += 6) {
      for (int a = 0; a < 3; ++a) se[d] += std::pow(res[i + a] * opt.sigma_dvl, 2);
      cnt[d] += 3;
    }
  }
  double se_all = 0.0;
  int cnt_all = 0;
  for (size_t d = 0; d < n_dives; ++d) {
    r.dives[d].fit_dvl_rmse = std::sqrt(se[d] / std::max(1, cnt[d]));
    se_all += se[d];
    cnt_all += cnt[d];
  }
  r.fit_dvl_rmse = std::sqrt(se_all / std::max(1, cnt_all));

  // Parameter uncertainty and correlations from the Jacobian at the solution.
  const int nt = static_cast<int>(free.size());
  Eigen::MatrixXd cg;
  const auto cov_start = std::chrono::steady_clock::now();
  const bool have_cov = globalCovariance(&problem, nu0, theta.data(), nt, currents,
                                         opt.estimate_current, opt.threads, &cg);
  if (opt.verbose)
    std::fprintf(
        stderr, "[identify] parameter covariance: %.1f s\n",
        std::chrono::duration<double>(std::chrono::steady_clock::now() - cov_start).count());
  // Tangent-space order is the free indices in ascending order.
  std::vector<int> free_sorted;
  for (const auto& f : free) free_sorted.push_back(f.index);
  std::sort(free_sorted.begin(), free_sorted.end());
  Eigen::MatrixXd ct;
  if (have_cov) {
    ct = cg.topLeftCorner(nt, nt);
    r.covariance = ct;
    r.covariance_index = free_sorted;
    if (opt.estimate_current) {
      for (size_t d = 0; d < n_dives; ++d) {
        const int o = nt + 2 * static_cast<int>(d);
        r.dives[d].current_sigma = Eigen::Vector2d(std::sqrt(std::max(0.0, cg(o, o))),
                                                   std::sqrt(std::max(0.0, cg(o + 1, o + 1))));
      }
    }
  }
  const auto& names = nc::coeffNames();
  for (int i = 0; i < nc::kNumCoeffs; ++i) {
    ParameterReport p;
    p.name = names[i];
    p.prior = prior.coeffs[i];
    p.value = theta[i];
    p.sigma = -1.0;
    auto it =
        std::find_if(free.begin(), free.end(), [i](const FreeSpec& f) { return f.index == i; });
    if (it != free.end()) {
      p.free = true;
      p.lower = it->lower;
      p.upper = it->upper;
      const int ti = static_cast<int>(std::find(free_sorted.begin(), free_sorted.end(), i) -
                                      free_sorted.begin());
      if (have_cov) p.sigma = std::sqrt(std::max(0.0, ct(ti, ti)));
    }
    r.params.push_back(p);
  }
  if (have_cov) {
    for (int a = 0; a < nt; ++a) {
      for (int b = a + 1; b < nt; ++b) {
        const double d = std::sqrt(ct(a, a) * ct(b, b));
        if (d <= 0.0) continue;
        const double rho = ct(a, b) / d;
        if (std::abs(rho) > 0.95) {
          char buf[128];
          std::snprintf(buf, sizeof(buf), "%s ~ %s (rho = %+.3f)", names[free_sorted[a]].c_str(),
                        names[free_sorted[b]].c_str(), rho);
          r.correlated.push_back(buf);
        }
      }
    }
  } else {
    r.correlated.push_back("(covariance not available: the Jacobian could not be evaluated)");
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  *result = std::move(r);
  return true;
}

}  // namespace can_tools
