// rosrun can_tools identify (--dataset DIR | --bag FILE)... --out MODEL.yaml
//                           [--report REPORT_DIR] [--vehicle VEHICLE.yaml] [--segment S]
//                           [--no-linear-drag] [--no-thrust-advance] [--thrust-inflow water|ground]
//                           [--prop-diameter D] [--advance-ratio-sigma S] [--quiet] [--strict]
// Identifies the CAN-DYN model from the DVL data of one or more dives with Ceres (one parameter
// set, one current per dive) and reports how well it did on each dive's held-out last stretch.

#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <vector>

#include <opencv2/core.hpp>

#include "can_nav/config_io.h"
#include "can_tools/identification.h"
#include "can_tools/model_check.h"
#include "can_tools/plot.h"
#include "can_tools/png.h"
#include "can_tools/ros/dive_to_bag.h"

namespace {

int usage(const std::string& why) {
  if (!why.empty()) std::cerr << "identify: " << why << "\n";
  std::cerr << "usage: identify (--dataset DIR | --bag FILE)... --out MODEL.yaml "
               "[--report REPORT_DIR] [--vehicle VEHICLE.yaml] [--segment S] [--no-linear-drag] "
               "[--no-thrust-advance] [--thrust-inflow water|ground] [--prop-diameter D]\n"
               "       [--advance-ratio-sigma S] [--quiet] [--strict]\n"
               "  --dataset, --bag: give either, each as often as there are dives; one parameter\n"
               "             set is fitted to all, each dive with its own water current\n"
               "  --vehicle: a model file whose geometry and masses are the known, fixed part\n"
               "             and whose coefficients are the prior (default: the built-in\n"
               "             REMUS-class prior, fin area from meta.json)\n"
               "  --bag FILE: a bag of the project's topics (as can_tools import writes) instead\n"
               "             of a dive folder\n"
               "  --segment S: multiple-shooting segment length (s, default 30: long against\n"
               "             the slow sway mode near zero sideslip; one TDMA cycle)\n"
               "  --thrust-inflow water|ground: the propeller's advance speed (default: the\n"
               "             --vehicle file's, else water, as a real propeller; ground only\n"
               "             for simulators that feed it the speed over ground)\n"
               "  --prop-diameter D: propeller diameter (m; default meta.json's\n"
               "             vehicle.prop_diameter_m), for the prior on its operating point\n"
               "  --advance-ratio-sigma S: prior sigma of the propeller's operating point\n"
               "             r = J/J0 around the prior model's (default 0.05; 0: none)\n"
               "  --strict: refuse a dive folder with any corrupt row (default: skip such rows\n"
               "             and warn; refuse only an unusable file)\n";
  return 2;
}

// Predicted against measured velocity on the held-out stretch, identified and prior.
void plotHeldOut(const can_tools::OpenLoopResult& id, const can_tools::OpenLoopResult& pr,
                 const std::string& dive, const std::string& path) {
  if (id.t.empty()) return;
  const double t0 = id.t.front();
  auto minutes = [&](const std::vector<double>& t) {
    std::vector<double> m;
    for (double v : t) m.push_back((v - t0) / 60.0);
    return m;
  };
  const auto ti = minutes(id.t), tp = minutes(pr.t);
  const cv::Scalar dvl(60, 60, 60), idc(200, 90, 20), prc(40, 40, 220);
  auto panel = [&](const std::string& title, const std::string& yl, const std::vector<double>& m,
                   const std::vector<double>& a, const std::vector<double>& b) {
    can_tools::Plot p(1100, 420, title, "time on the held-out stretch (min)", yl);
    const auto xr = can_tools::span({ti}, 0.0);
    const auto yr = can_tools::span({m, a, b});
    p.setRange(xr.first, xr.second, yr.first, yr.second);
    p.markers(ti, m, dvl, 1);
    p.line(tp, b, prc, 1);
    p.line(ti, a, idc, 2);
    p.legend({{"DVL", dvl}, {"identified model", idc}, {"prior model", prc}});
    return p.image().clone();
  };
  cv::Mat u = panel(dive + ": open-loop surge prediction, 60 s windows", "u (m/s)", id.u_dvl,
                    id.u_pred, pr.u_pred);
  cv::Mat v = panel(dive + ": open-loop sway prediction, 60 s windows", "v (m/s)", id.v_dvl,
                    id.v_pred, pr.v_pred);
  cv::Mat both;
  cv::vconcat(u, v, both);
  can_tools::writePng(path, both);
}

// One input dive: where it came from, what was read, and its held-out check.
struct Input {
  bool is_bag = false;
  std::string path;
  can_tools::Dive dive;
  can_tools::OpenLoopResult ol_id, ol_prior;
  bool held_out = false;
  std::string held_out_why;
};

// RMSE over several dives' windows, each weighted by its number of samples.
double pooledRmse(const std::vector<Input>& in, double can_tools::OpenLoopResult::*field,
                  bool prior) {
  double se = 0.0;
  int n = 0;
  for (const auto& i : in) {
    if (!i.held_out) continue;
    const auto& r = prior ? i.ol_prior : i.ol_id;
    se += r.*field * (r.*field) * r.samples;
    n += r.samples;
  }
  return n > 0 ? std::sqrt(se / n) : 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<Input> inputs;
  std::string out, report, vehicle;
  can_tools::IdentifyOptions opt;
  can_tools::ReadOptions read_opt;
  double prop_diameter = 0.0;  // (m); 0: from meta.json
  // Empty: the --vehicle file's, or the built-in prior's (through the water).
  std::string inflow;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string* dst) {
      if (i + 1 >= argc) return false;
      *dst = argv[++i];
      return true;
    };
    // A number within [lo, hi]; on failure, why (for usage()).
    auto number = [&](double lo, double hi, double* dst, std::string* why) {
      std::string s;
      if (!value(&s)) {
        *why = a + " needs a value";
        return false;
      }
      char* end = nullptr;
      const double v = std::strtod(s.c_str(), &end);
      if (end == s.c_str() || *end != '\0' || !(v >= lo && v <= hi)) {
        std::ostringstream range;
        range << a << " must be a number within " << lo << ".." << hi;
        *why = range.str();
        return false;
      }
      *dst = v;
      return true;
    };
    std::string why;
    if (a == "--dataset" || a == "--bag") {
      Input in;
      in.is_bag = (a == "--bag");
      if (!value(&in.path)) return usage(a + " needs a value");
      inputs.push_back(std::move(in));
    } else if (a == "--out") {
      if (!value(&out)) return usage("--out needs a value");
    } else if (a == "--report") {
      if (!value(&report)) return usage("--report needs a value");
    } else if (a == "--vehicle") {
      if (!value(&vehicle)) return usage("--vehicle needs a value");
    } else if (a == "--segment") {
      if (!number(2.0, 120.0, &opt.segment_s, &why)) return usage(why + " (s)");
    } else if (a == "--no-linear-drag") {
      opt.linear_drag = false;
    } else if (a == "--advance-ratio-sigma") {
      if (!number(0.0, 10.0, &opt.sigma_advance_ratio, &why)) return usage(why + " (0: no prior)");
    } else if (a == "--thrust-inflow") {
      if (!value(&inflow)) return usage("--thrust-inflow needs a value");
      if (inflow != "water" && inflow != "ground")
        return usage("--thrust-inflow must be water or ground");
    } else if (a == "--prop-diameter") {
      if (!number(0.01, 2.0, &prop_diameter, &why)) return usage(why + " (m)");
    } else if (a == "--no-thrust-advance") {
      opt.thrust_advance = false;
    } else if (a == "--quiet") {
      opt.verbose = false;
    } else if (a == "--strict") {
      read_opt.strict = true;
    } else if (a == "-h" || a == "--help") {
      return usage("");
    } else {
      return usage("unknown argument " + a);
    }
  }
  if (inputs.empty() || out.empty())
    return usage("at least one --dataset or --bag, and --out, are required");

  // Fail before a minute of work, not after it, when the output cannot be written.
  const size_t slash = out.find_last_of('/');
  if (slash != std::string::npos && slash > 0 && !can_tools::makeDirs(out.substr(0, slash))) {
    std::cerr << "identify: cannot create the folder of " << out << "\n";
    return 1;
  }
  if (!std::ofstream(out, std::ios::app)) {
    std::cerr << "identify: cannot write " << out << "\n";
    return 1;
  }
  std::string err;
  can_nav::core::VehicleModel prior = can_tools::defaultIdentificationPrior();
  if (!vehicle.empty() && !can_nav::loadVehicleModel(vehicle, &prior, &err)) {
    std::cerr << "identify: " << err << "\n";
    return 1;
  }
  std::vector<can_tools::IdentificationData> data(inputs.size());
  double meta_diameter = 0.0;  // the dives' own (m), all equal when given
  for (size_t k = 0; k < inputs.size(); ++k) {
    Input& in = inputs[k];
    const std::string label = "dive " + std::to_string(k + 1) + " of " +
                              std::to_string(inputs.size()) + " (" + in.path + ")";
    if (in.is_bag) {
      // A bag of the project's topics (e.g. from a vehicle with a DVL) feeds the same problem.
      std::map<std::string, size_t> skipped;
      if (!can_tools::diveFromBag(in.path, can_tools::BagTopics(), "", &in.dive, &skipped, &err)) {
        std::cerr << "identify: " << label << ": " << err << "\n";
        return 1;
      }
      for (const auto& kv : skipped)
        std::cerr << "identify: " << in.path << ": skipped " << kv.second
                  << " unusable messages on " << kv.first << "\n";
    } else {
      std::vector<can_tools::SkippedRows> skipped;
      if (!can_tools::readDive(in.path, true, read_opt, &in.dive, &skipped, &err)) {
        std::cerr << "identify: " << label << ": " << err << "\n";
        return 1;
      }
      for (const auto& s : skipped) std::cerr << "identify: warning: " << s.describe() << "\n";
    }
    if (in.dive.meta.name.empty()) in.dive.meta.name = in.path;
    if (!can_tools::identificationDataFromDive(in.dive, &data[k], &err)) {
      std::cerr << "identify: " << label << ": " << err << "\n";
      return 1;
    }
    const double d = in.dive.meta.prop_diameter_m;
    if (d > 0.0 && meta_diameter > 0.0 && std::abs(d - meta_diameter) > 1e-6 &&
        !(prop_diameter > 0.0)) {
      std::cerr << "identify: " << in.path << " gives a propeller diameter of " << d
                << " m, an earlier dive " << meta_diameter
                << " m: one vehicle has one propeller (pass --prop-diameter)\n";
      return 1;
    }
    if (d > 0.0) meta_diameter = d;
  }
  if (!inflow.empty()) prior.geometry.thrust_inflow_over_ground = (inflow == "ground");
  // The propeller diameter centres the prior on its operating point (IdentifyOptions).
  opt.prop_diameter_m = prop_diameter > 0.0 ? prop_diameter : meta_diameter;
  if (!(opt.prop_diameter_m > 0.0)) {
    std::cerr << "identify: no propeller diameter (meta.json vehicle.prop_diameter_m, or "
                 "--prop-diameter): the propeller's operating point is held at the prior "
                 "model's own\n";
  }
  can_tools::IdentifyResult res;
  if (!can_tools::identify(data, prior, opt, &res, &err)) {
    std::cerr << "identify: " << err << "\n";
    return 1;
  }
  std::string names;
  for (const auto& in : inputs) names += (names.empty() ? "" : " + ") + in.dive.meta.name;
  std::ostringstream comment;
  comment << std::fixed << std::setprecision(4) << "Identified by can_tools identify from " << names
          << " (" << res.segments << " segments, in-sample DVL RMSE " << res.fit_dvl_rmse
          << " m/s).";
  if (!can_nav::saveVehicleModel(out, res.model, comment.str(), &err)) {
    std::cerr << "identify: " << err << "\n";
    return 1;
  }

  // Held-out check per dive: open-loop 60 s windows after its fit stretch, with its own
  // current, identified against prior.
  for (size_t k = 0; k < inputs.size(); ++k) {
    Input& in = inputs[k];
    can_tools::OpenLoopOptions ol;
    ol.t_begin = res.dives[k].fit_end_t;
    ol.current = res.dives[k].current;
    in.held_out = can_tools::openLoopPrediction(in.dive, res.model, ol, &in.ol_id, &err) &&
                  can_tools::openLoopPrediction(in.dive, prior, ol, &in.ol_prior, &err);
    if (!in.held_out) in.held_out_why = err;
  }
  std::printf(
      "identify: %zu dive%s, %d segments, %d iterations, %.1f s, in-sample DVL RMSE "
      "%.4f m/s\n",
      inputs.size(), inputs.size() == 1 ? "" : "s", res.segments, res.iterations, res.wall_s,
      res.fit_dvl_rmse);
  for (size_t k = 0; k < inputs.size(); ++k) {
    const Input& in = inputs[k];
    const auto& d = res.dives[k];
    std::printf(
        "identify: %s: %d segments, in-sample DVL RMSE %.4f m/s; current (%.3f, %.3f) "
        "m/s\n",
        in.dive.meta.name.c_str(), d.segments, d.fit_dvl_rmse, d.current(0), d.current(1));
    if (in.held_out) {
      std::printf(
          "identify: %s: held-out open-loop 60 s RMSE surge %.4f m/s (prior %.4f), sway %.4f "
          "(prior %.4f), heave %.4f (prior %.4f), %d windows\n",
          in.dive.meta.name.c_str(), in.ol_id.surge_rmse, in.ol_prior.surge_rmse,
          in.ol_id.sway_rmse, in.ol_prior.sway_rmse, in.ol_id.heave_rmse, in.ol_prior.heave_rmse,
          in.ol_id.windows);
    } else {
      std::printf("identify: %s: no held-out check: %s\n", in.dive.meta.name.c_str(),
                  in.held_out_why.c_str());
    }
  }
  using OL = can_tools::OpenLoopResult;
  if (inputs.size() > 1) {
    std::printf(
        "identify: all dives: held-out surge %.4f m/s (prior %.4f), sway %.4f (prior "
        "%.4f), heave %.4f (prior %.4f)\n",
        pooledRmse(inputs, &OL::surge_rmse, false), pooledRmse(inputs, &OL::surge_rmse, true),
        pooledRmse(inputs, &OL::sway_rmse, false), pooledRmse(inputs, &OL::sway_rmse, true),
        pooledRmse(inputs, &OL::heave_rmse, false), pooledRmse(inputs, &OL::heave_rmse, true));
  }
  std::printf("identify: wrote %s\n", out.c_str());

  if (!report.empty()) {
    if (!can_tools::makeDirs(report)) {
      std::cerr << "identify: cannot create " << report << "\n";
      return 1;
    }
    std::ofstream md(report + "/report.md");
    md << "# Model identification: " << names << "\n\n";
    md << "- dives: " << inputs.size() << "; segments: " << res.segments << " of " << opt.segment_s
       << " s, fit on the first " << 100.0 * opt.fit_fraction
       << " % of each dive, the rest held out\n";
    md << "- solver: " << res.solver_report << "\n";
    md << std::fixed << std::setprecision(4);
    md << "- in-sample DVL velocity RMSE, all dives: " << res.fit_dvl_rmse << " m/s\n";
    md << "- cruise point (all dives pooled): surge " << res.cruise_surge << " m/s, propeller "
       << res.cruise_prop_speed
       << " rad/s; propeller operating point r = J/J0 = k u/(beta w): prior "
       << res.advance_ratio_prior << ", identified " << res.advance_ratio << "\n";
    md << "- propeller advance speed (thrust_inflow): "
       << (res.model.geometry.thrust_inflow_over_ground ? "over ground" : "through the water")
       << "\n";
    md << "- wall time: " << std::setprecision(1) << res.wall_s << " s\n\n";
    md << std::setprecision(4);
    md << "## Per dive\n\n";
    md << "Held out: open-loop prediction over 60 s windows on the last "
       << 100.0 * (1.0 - opt.fit_fraction)
       << " % of the dive, with the dive's identified current; the prior in brackets.\n\n";
    md << "| dive | segments | in-sample DVL RMSE (m/s) | current n, e (m/s) | held-out surge "
          "RMSE (m/s) | sway | heave | windows |\n";
    md << "|---|---|---|---|---|---|---|---|\n";
    for (size_t k = 0; k < inputs.size(); ++k) {
      const Input& in = inputs[k];
      const auto& d = res.dives[k];
      md << "| " << in.dive.meta.name << " | " << d.segments << " | " << d.fit_dvl_rmse << " | "
         << std::setprecision(3) << d.current(0) << ", " << d.current(1);
      if (d.current_sigma(0) >= 0.0)
        md << " (σ " << d.current_sigma(0) << ", " << d.current_sigma(1) << ")";
      md << std::setprecision(4) << " | ";
      if (in.held_out) {
        md << in.ol_id.surge_rmse << " (" << in.ol_prior.surge_rmse << ") | " << in.ol_id.sway_rmse
           << " (" << in.ol_prior.sway_rmse << ") | " << in.ol_id.heave_rmse << " ("
           << in.ol_prior.heave_rmse << ") | " << in.ol_id.windows << " |\n";
      } else {
        md << "n/a: " << in.held_out_why << " | | | |\n";
      }
    }
    if (inputs.size() > 1) {
      md << "| all dives | " << res.segments << " | " << res.fit_dvl_rmse << " | | "
         << pooledRmse(inputs, &OL::surge_rmse, false) << " ("
         << pooledRmse(inputs, &OL::surge_rmse, true) << ") | "
         << pooledRmse(inputs, &OL::sway_rmse, false) << " ("
         << pooledRmse(inputs, &OL::sway_rmse, true) << ") | "
         << pooledRmse(inputs, &OL::heave_rmse, false) << " ("
         << pooledRmse(inputs, &OL::heave_rmse, true) << ") | |\n";
    }
    md << "\n";
    for (size_t k = 0; k < inputs.size(); ++k) {
      const Input& in = inputs[k];
      if (!in.held_out) continue;
      const std::string png = inputs.size() == 1
                                  ? std::string("velocity_prediction.png")
                                  : "velocity_prediction_" + std::to_string(k + 1) + ".png";
      plotHeldOut(in.ol_id, in.ol_prior, in.dive.meta.name, report + "/" + png);
      md << "![held-out prediction, " << in.dive.meta.name << "](" << png << ")\n\n";
    }
    md << "## Parameters\n\n| name | free | prior | identified | sigma | bounds |\n";
    md << "|---|---|---|---|---|---|\n";
    md << std::setprecision(6);
    for (const auto& p : res.params) {
      md << "| " << p.name << " | " << (p.free ? "yes" : "fixed") << " | " << p.prior << " | "
         << p.value << " | ";
      if (p.free && p.sigma >= 0) md << p.sigma;
      md << " | ";
      if (p.free) md << "[" << p.lower << ", " << p.upper << "]";
      md << " |\n";
    }
    md << "\n## Strongly correlated pairs (|rho| > 0.95)\n\n";
    if (res.correlated.empty()) md << "none\n";
    for (const auto& c : res.correlated) md << "- " << c << "\n";
    // The full matrix, for tools that propagate it (e.g. into the filter's process noise).
    if (res.covariance.size() > 0) {
      std::ofstream cov(report + "/parameter_covariance.csv");
      const auto& cn = can_nav::core::coeffNames();
      cov << "name";
      for (int i : res.covariance_index) cov << "," << cn[i];
      cov << "\n" << std::setprecision(10) << std::scientific;
      for (int a = 0; a < res.covariance.rows(); ++a) {
        cov << cn[res.covariance_index[a]];
        for (int b = 0; b < res.covariance.cols(); ++b) cov << "," << res.covariance(a, b);
        cov << "\n";
      }
      md << "\nFull covariance of the free coefficients (marginal over the segments' initial "
            "states and the currents): `parameter_covariance.csv`.\n";
    }
    std::printf("identify: report in %s/report.md\n", report.c_str());
  }
  return 0;
}
