// rosrun can_tools bound --dataset DIR [--model M] [--estimator E] [--config NAV.yaml]
//                        [--track ESTIMATE.csv] [--hypothesis H] --out OUT
//                        [--slow-states known|random] [--no-figures] [--strict]
// rosrun can_tools bound --plan-vehicle V.csv --plan-ship S.csv [--depth D] [--speed U]
//                        [--ship-speed U] [--cycle-s C] [--slots A,B,C] [--model M]
//                        [--estimator E] [--config NAV.yaml] --out OUT [--no-figures]
// The posterior Cramer-Rao bound of a dive (or of a planned mission), filtering and smoothing
// (docs/can_tools_bound.md). Reads no truth.csv.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "can_nav/config_io.h"
#include "can_tools/bound.h"
#include "can_tools/bound_dive.h"
#include "can_tools/bound_figures.h"
#include "can_tools/bound_plan.h"

namespace {

namespace nc = can_nav::core;

int usage(const std::string& why) {
  if (!why.empty()) std::cerr << "bound: " << why << "\n";
  std::cerr << "usage: bound --dataset DIR [--model M] [--estimator E] [--config NAV.yaml]\n"
               "             [--track ESTIMATE.csv] [--hypothesis changing|steady|none] --out OUT\n"
               "             [--slow-states known|random] [--no-figures] [--strict]\n"
               "       bound --plan-vehicle V.csv --plan-ship S.csv [--depth D] [--speed U]\n"
               "             [--ship-speed U] [--cycle-s C] [--slots A,B,C] [--sound-speed C]\n"
               "             [--model M] [--estimator E] [--config NAV.yaml] --out OUT\n"
               "             [--slow-states known|random] [--no-figures]\n";
  return 2;
}

bool parseList(const std::string& s, std::vector<double>* out) {
  out->clear();
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');) {
    double v = 0.0;
    const auto r = can_tools::parseNumber(item.data(), item.data() + item.size(), &v);
    if (r.ec != std::errc() || r.ptr != item.data() + item.size()) return false;
    out->push_back(v);
  }
  return !out->empty();
}

int fail(const std::string& why) {
  std::cerr << "bound: " << why << "\n";
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::string dataset, model_path, estimator = "can_dyn", config_path, track_path, hypothesis, out,
                                   plan_vehicle, plan_ship, slow_states;
  bool figures = true;
  can_tools::ReadOptions read_opt;
  can_tools::PlanOptions plan;
  bool cycle_given = false, slots_given = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    auto text = [&](std::string* dst) {
      if (!has_value) return false;
      *dst = argv[++i];
      return true;
    };
    auto number = [&](double* dst) {
      std::string s;
      if (!text(&s)) return false;
      const auto r = can_tools::parseNumber(s.data(), s.data() + s.size(), dst);
      return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(*dst);
    };
    bool ok = true;
    if (a == "--dataset") {
      ok = text(&dataset);
    } else if (a == "--model") {
      ok = text(&model_path);
    } else if (a == "--estimator") {
      ok = text(&estimator);
    } else if (a == "--config") {
      ok = text(&config_path);
    } else if (a == "--track") {
      ok = text(&track_path);
    } else if (a == "--hypothesis") {
      ok = text(&hypothesis);
    } else if (a == "--out") {
      ok = text(&out);
    } else if (a == "--plan-vehicle") {
      ok = text(&plan_vehicle);
    } else if (a == "--plan-ship") {
      ok = text(&plan_ship);
    } else if (a == "--depth") {
      ok = number(&plan.depth_m) && plan.depth_m >= 0.0;
    } else if (a == "--speed") {
      ok = number(&plan.speed_mps) && plan.speed_mps > 0.0;
    } else if (a == "--ship-speed") {
      ok = number(&plan.ship_speed_mps) && plan.ship_speed_mps > 0.0;
    } else if (a == "--sound-speed") {
      ok = number(&plan.sound_speed_mps) && plan.sound_speed_mps > 0.0;
    } else if (a == "--cycle-s") {
      ok = number(&plan.cycle_s) && plan.cycle_s > 0.0;
      cycle_given = true;
    } else if (a == "--slots") {
      std::string s;
      ok = text(&s) && parseList(s, &plan.slots_s);
      slots_given = true;
    } else if (a == "--slow-states") {
      ok = text(&slow_states) && (slow_states == "known" || slow_states == "random");
    } else if (a == "--no-figures") {
      figures = false;
    } else if (a == "--strict") {
      read_opt.strict = true;
    } else if (a == "-h" || a == "--help") {
      return usage("");
    } else {
      return usage("unknown argument " + a);
    }
    if (!ok) return usage(a + " needs a valid value");
  }
  const bool planning = !plan_vehicle.empty() || !plan_ship.empty();
  if (out.empty()) return usage("--out is required");
  if (planning && (plan_vehicle.empty() || plan_ship.empty() || !dataset.empty()))
    return usage("planning needs --plan-vehicle and --plan-ship, and no --dataset");
  if (!planning && dataset.empty()) return usage("--dataset (or the planning mode) is required");

  std::string err;
  nc::NavParams params;
  nc::VehicleModel model;
  std::vector<std::string> notes;
  if (!can_tools::loadEstimatorParams(estimator, model_path, config_path, CAN_NAV_CONFIG_DIR,
                                      &params, &model, &notes, &err))
    return fail(err);
  for (const std::string& n : notes) std::cerr << "bound: " << n << "\n";
  // The smoothing bound is the smoother's: its own model's noise (config/nav_smoother.yaml).
  nc::NavParams smoother_params;
  if (!can_tools::loadSmootherParams(estimator, model_path, config_path, CAN_NAV_CONFIG_DIR,
                                     &smoother_params, &notes, &err))
    return fail(err);
  for (const std::string& n : notes) std::cerr << "bound: " << n << "\n";
  // A dive's bound takes its slow states as known (a dive is one draw of them); a plan's
  // averages over their priors (docs/can_tools_bound.md, "Slow states").
  if (slow_states.empty()) slow_states = planning ? "random" : "known";
  can_tools::BoundNoise smoother_noise;
  can_tools::BoundNoise noise;
  can_tools::BoundInput input;
  can_tools::PlanTracks tracks;
  std::string title;
  if (planning) {
    if (!cycle_given) plan.cycle_s = params.tdma_cycle;
    if (!slots_given) plan.slots_s = params.tol_slots;
    plan.ship_depth_m = params.default_ship_depth;
    std::vector<can_tools::Waypoint> vw, sw;
    if (!can_tools::readWaypoints(plan_vehicle, true, &vw, &err) ||
        !can_tools::readWaypoints(plan_ship, false, &sw, &err) ||
        !can_tools::planInput(vw, sw, plan, model, params.dynamic_model, &input, &tracks, &err) ||
        !can_tools::boundNoise(params, hypothesis, false, &noise, &err) ||
        !can_tools::boundNoise(smoother_params, hypothesis, false, &smoother_noise, &err))
      return fail(err);
    title = estimator + ", planned mission: PCRB";
  } else {
    if (!can_tools::fileExists(dataset + "/meta.json"))
      return fail(dataset + " is not a dive folder (no meta.json)");
    can_tools::Dive dive;
    std::vector<can_tools::SkippedRows> skipped;
    if (!can_tools::readDive(dataset, params.use_dvl, read_opt, &dive, &skipped, &err))
      return fail(err);
    for (const auto& s : skipped) std::cerr << "bound: warning: " << s.describe() << "\n";
    can_tools::applyDiveMeta(dive, &params);
    can_tools::BoundTrack track;
    std::vector<double> accepted;
    bool have_accepted = false;
    std::string source;
    if (!track_path.empty()) {
      if (!can_tools::readBoundTrack(track_path, &track, &err)) return fail(err);
      const std::string dir = track_path.substr(0, track_path.find_last_of('/') + 1);
      const std::string innovations = dir + "innovations.csv", state = dir + "state.csv";
      if (hypothesis.empty() && can_tools::fileExists(state) &&
          !can_tools::mostProbableHypothesis(state, &hypothesis, &err))
        return fail(err);
      if (can_tools::fileExists(innovations)) {
        if (!can_tools::readAcceptedRanges(innovations, &accepted, &err)) return fail(err);
        have_accepted = true;
        source = track_path + ", ranges accepted in " + innovations;
      } else {
        source = track_path + ", ranges gated against the track (no innovations.csv beside it)";
      }
    } else {
      can_tools::RunResult run;
      if (!can_tools::runDive(dive, params, model, 1.0, &run, &err)) return fail(err);
      track = can_tools::boundTrackFromRun(run);
      accepted = can_tools::acceptedRanges(run);
      if (hypothesis.empty()) hypothesis = can_tools::mostProbableHypothesis(run);
      have_accepted = true;
      source = estimator + "'s own filtered run (no --track), the ranges it accepted";
    }
    can_tools::BoundSelection sel;
    if (!can_tools::boundInputFromDive(dive, track, have_accepted ? &accepted : nullptr, model,
                                       params, &input, &sel, &err) ||
        !can_tools::boundNoise(params, hypothesis, !dive.sound_speed_profile.depth_m.empty(),
                               &noise, &err) ||
        !can_tools::boundNoise(smoother_params, hypothesis,
                               !dive.sound_speed_profile.depth_m.empty(), &smoother_noise, &err))
      return fail(err);
    if (params.current_hypotheses.size() >= 2) {
      std::cerr << "bound: current hypothesis: "
                << (hypothesis.empty() ? nc::currentHypothesisName(params.current_hypotheses[0]) +
                                             " (the bank's first: no weights beside the track)"
                                       : hypothesis)
                << "\n";
    }
    std::cerr << "bound: track: " << source << "; ranges " << sel.ranges_used << " of "
              << sel.ranges_in_dive << " (" << sel.ranges_refused << " not used by the estimator, "
              << sel.ranges_outside << " outside the track)\n";
    title = estimator + " on " + dive.meta.name + ": PCRB";
  }
  if (slow_states == "known") {
    can_tools::knowSlowStates(&noise);
    can_tools::knowSlowStates(&smoother_noise);
  }
  std::cerr << "bound: slow states (compass bias, current, range scale) " << slow_states << "\n";
  can_tools::BoundResult result;
  if (!can_tools::computeBound(input, noise, &result, &err, &smoother_noise)) return fail(err);
  if (!can_tools::makeDirs(out)) return fail("cannot create " + out);
  if (!can_tools::writeBoundCsv(out + "/bound.csv", result, &err)) return fail(err);
  if (figures) {
    const bool ok = planning ? can_tools::planFigure(tracks, input, result, title,
                                                     out + "/bound_plan.png", &err)
                             : can_tools::boundFigure(result, title, out + "/bound.png", &err);
    if (!ok) return fail("figure: " + err);
  }
  std::printf(
      "%s: %zu rows, RMS bound %.3f m filtering, %.3f m smoothing; %d ranges fused, %d "
      "skipped -> %s\n",
      title.c_str(), result.rows.size(), can_tools::boundRms(result, false),
      can_tools::boundRms(result, true), result.ranges_fused, result.ranges_skipped, out.c_str());
  return 0;
}
