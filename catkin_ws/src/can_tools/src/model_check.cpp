#include "can_tools/model_check.h"

#include <algorithm>
#include <cmath>

#include "can_nav/core/geometry.h"
#include "can_nav/core/process_model.h"

namespace can_tools {

namespace nc = can_nav::core;

namespace {

// AHRS attitude at a time, heading interpolated on the circle.
Eigen::Vector3d attitudeAt(const Dive& d, double t) {
  const auto& ts = d.ahrs.col("t");
  const size_t i = holdIndex(ts, t);
  const size_t j = std::min(i + 1, ts.size() - 1);
  const double a =
      (j > i && ts[j] > ts[i]) ? std::clamp((t - ts[i]) / (ts[j] - ts[i]), 0.0, 1.0) : 0.0;
  auto lerp = [&](const std::vector<double>& c) { return c[i] + a * (c[j] - c[i]); };
  const auto& h = d.ahrs.col("heading_rad");
  const double yaw = nc::wrapAngle(h[i] + a * nc::wrapAngle(h[j] - h[i]));
  return Eigen::Vector3d(lerp(d.ahrs.col("roll_rad")), lerp(d.ahrs.col("pitch_rad")), yaw);
}

}  // namespace

bool openLoopPrediction(const Dive& dive, const nc::VehicleModel& model, const OpenLoopOptions& opt,
                        OpenLoopResult* out, std::string* error) {
  if (!dive.has_dvl()) {
    *error = "the model check needs vehicle_dvl.csv";
    return false;
  }
  const auto process = nc::makeDynamicModel(model, true, opt.step_s);
  const auto &vt = dive.dvl.col("t"), &vu = dive.dvl.col("u_mps"), &vv = dive.dvl.col("v_mps"),
             &vw = dive.dvl.col("w_mps");
  const auto &at = dive.actuators.col("t"), &top = dive.actuators.col("fin_top_rad"),
             &bot = dive.actuators.col("fin_bottom_rad"),
             &port = dive.actuators.col("fin_port_rad"), &stbd = dive.actuators.col("fin_stbd_rad"),
             &prop = dive.actuators.col("prop_rad_s");
  const auto &dt = dive.depth.col("t"), &dd = dive.depth.col("depth_m");
  OpenLoopResult r;
  double su = 0, sv = 0, sw = 0;
  size_t k = 0;
  while (k < vt.size()) {
    const double t0 = vt[k];
    if (t0 < opt.t_begin || t0 + opt.window_s > std::min(opt.t_end, vt.back()) ||
        dd[holdIndex(dt, t0)] < opt.min_depth_m) {
      ++k;
      continue;
    }
    // Start from the measured state: DVL velocity minus the current, AHRS attitude, rates from
    // the AHRS differences over half a second.
    Eigen::VectorXd x = Eigen::VectorXd::Zero(nc::kVehicleWithCurrentDim);
    Eigen::Vector3d att = attitudeAt(dive, t0);
    const Eigen::Vector3d att_next = attitudeAt(dive, t0 + 0.5);
    x.segment<3>(nc::kRoll) = att;
    const Eigen::Matrix3d rwb = nc::bodyToWorld(att(0), att(1), att(2));
    const Eigen::Vector3d c_b =
        rwb.transpose() * Eigen::Vector3d(opt.current(0), opt.current(1), 0);
    x.segment<3>(nc::kVelU) = Eigen::Vector3d(vu[k], vv[k], vw[k]) - c_b;
    const Eigen::Vector3d euler_rate(nc::wrapAngle(att_next(0) - att(0)) / 0.5,
                                     (att_next(1) - att(1)) / 0.5,
                                     nc::wrapAngle(att_next(2) - att(2)) / 0.5);
    x.segment<3>(nc::kRateP) = nc::bodyRatesToEulerRates(att(0), att(1)).inverse() * euler_rate;
    x(nc::kCurrentN) = opt.current(0);
    x(nc::kCurrentE) = opt.current(1);
    double t = t0;
    size_t j = k + 1;
    for (; j < vt.size() && vt[j] <= t0 + opt.window_s; ++j) {
      while (t < vt[j]) {
        const double h = std::min(opt.step_s, vt[j] - t);
        const size_t ia = holdIndex(at, t);
        nc::VehicleInput in;
        in.fin = {{top[ia], bot[ia], port[ia], stbd[ia]}};
        in.prop_speed = prop[ia];
        process->propagate(in, h, x, nullptr);
        t += h;
        if (opt.attitude_from_ahrs) x.segment<3>(nc::kRoll) = attitudeAt(dive, t);
      }
      if (!x.allFinite()) {
        *error =
            "the model diverged (non-finite state) in the window starting at " + std::to_string(t0);
        return false;
      }
      att = x.segment<3>(nc::kRoll);
      const Eigen::Vector3d cb = nc::bodyToWorld(att(0), att(1), att(2)).transpose() *
                                 Eigen::Vector3d(opt.current(0), opt.current(1), 0);
      const Eigen::Vector3d v = x.segment<3>(nc::kVelU) + cb;
      su += (v(0) - vu[j]) * (v(0) - vu[j]);
      sv += (v(1) - vv[j]) * (v(1) - vv[j]);
      sw += (v(2) - vw[j]) * (v(2) - vw[j]);
      ++r.samples;
      r.t.push_back(vt[j]);
      r.u_pred.push_back(v(0));
      r.v_pred.push_back(v(1));
      r.u_dvl.push_back(vu[j]);
      r.v_dvl.push_back(vv[j]);
    }
    ++r.windows;
    k = j;
  }
  if (r.samples == 0) {
    *error = "no prediction window fits the DVL data";
    return false;
  }
  r.surge_rmse = std::sqrt(su / r.samples);
  r.sway_rmse = std::sqrt(sv / r.samples);
  r.heave_rmse = std::sqrt(sw / r.samples);
  *out = std::move(r);
  return true;
}

}  // namespace can_tools
