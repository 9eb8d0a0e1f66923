// rosrun can_tools identify --dataset DIR | --bag FILE --out MODEL.yaml [--report REPORT_DIR]
//                           [--vehicle VEHICLE.yaml] [--segment S] [--no-linear-drag]
//                           [--no-thrust-advance] [--thrust-inflow water|ground]
//                           [--prop-diameter D] [--advance-ratio-sigma S] [--quiet]
// Identifies the CAN-DYN model from a dive's DVL data with Ceres and reports how well it did
// on a held-out stretch of the same dive.

#include <sys/stat.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "can_nav/config_io.h"
#include "can_tools/identification.h"
#include "can_tools/model_check.h"
#include "can_tools/plot.h"
#include "can_tools/ros/dive_to_bag.h"

namespace {

int usage(const std::string& why) {
  if (!why.empty()) std::cerr << "identify: " << why << "\n";
  std::cerr << "usage: identify --dataset DIR | --bag FILE --out MODEL.yaml [--report REPORT_DIR] "
               "[--vehicle VEHICLE.yaml] [--segment S] [--no-linear-drag] "
               "[--no-thrust-advance] [--thrust-inflow water|ground] [--prop-diameter D]\n"
               "       [--advance-ratio-sigma S] [--quiet]\n"
               "  --vehicle: a model file whose geometry and masses are the known, fixed part\n"
               "             and whose coefficients are the prior (default: the built-in\n"
               "             REMUS-class prior, fin area from meta.json)\n"
               "  --bag FILE: a bag of the project's topics (as can_tools import writes) instead\n"
               "             of a dive folder\n"
               "  --thrust-inflow water|ground: the propeller's advance speed (default: the\n"
               "             --vehicle file's, else water, as a real propeller; ground only\n"
               "             for simulators that feed it the speed over ground)\n"
               "  --prop-diameter D: propeller diameter (m; default meta.json's\n"
               "             vehicle.prop_diameter_m), for the prior on its operating point\n"
               "  --advance-ratio-sigma S: prior sigma of the propeller's operating point\n"
               "             r = J/J0 around the prior model's (default 0.05; 0: none)\n";
  return 2;
}

// Predicted against measured velocity on the held-out stretch, identified and prior.
void plotHeldOut(const can_tools::OpenLoopResult& id, const can_tools::OpenLoopResult& pr,
                 const std::string& path) {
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
  cv::Mat u =
      panel("open-loop surge prediction, 60 s windows", "u (m/s)", id.u_dvl, id.u_pred, pr.u_pred);
  cv::Mat v =
      panel("open-loop sway prediction, 60 s windows", "v (m/s)", id.v_dvl, id.v_pred, pr.v_pred);
  cv::Mat both;
  cv::vconcat(u, v, both);
  cv::imwrite(path, both);
}

}  // namespace

int main(int argc, char** argv) {
  std::string dataset, bag, out, report, vehicle;
  can_tools::IdentifyOptions opt;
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
    if (a == "--dataset") {
      if (!value(&dataset)) return usage("--dataset needs a value");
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
    } else if (a == "--bag") {
      if (!value(&bag)) return usage("--bag needs a value");
    } else if (a == "-h" || a == "--help") {
      return usage("");
    } else {
      return usage("unknown argument " + a);
    }
  }
  if (dataset.empty() == bag.empty() || out.empty())
    return usage("one of --dataset and --bag, and --out, are required");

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
  can_tools::Dive dive;
  if (!bag.empty()) {
    // A bag of the project's topics (e.g. from a vehicle with a DVL) feeds the same problem.
    std::map<std::string, size_t> skipped;
    if (!can_tools::diveFromBag(bag, can_tools::BagTopics(), "", &dive, &skipped, &err)) {
      std::cerr << "identify: " << err << "\n";
      return 1;
    }
    for (const auto& kv : skipped)
      std::cerr << "identify: skipped " << kv.second << " unusable messages on " << kv.first
                << "\n";
    dataset = bag;
  } else if (!can_tools::readDive(dataset, true, &dive, &err)) {
    std::cerr << "identify: " << err << "\n";
    return 1;
  }
  if (!inflow.empty()) prior.geometry.thrust_inflow_over_ground = (inflow == "ground");
  // The propeller diameter centres the prior on its operating point (IdentifyOptions).
  opt.prop_diameter_m = prop_diameter > 0.0 ? prop_diameter : dive.meta.prop_diameter_m;
  if (!(opt.prop_diameter_m > 0.0)) {
    std::cerr << "identify: no propeller diameter (meta.json vehicle.prop_diameter_m, or "
                 "--prop-diameter): the propeller's operating point is held at the prior "
                 "model's own\n";
  }
  can_tools::IdentificationData data;
  if (!can_tools::identificationDataFromDive(dive, &data, &err)) {
    std::cerr << "identify: " << dataset << ": " << err << "\n";
    return 1;
  }
  can_tools::IdentifyResult res;
  if (!can_tools::identify(data, prior, opt, &res, &err)) {
    std::cerr << "identify: " << err << "\n";
    return 1;
  }
  std::ostringstream comment;
  comment << std::fixed << std::setprecision(4) << "Identified by can_tools identify from "
          << dive.meta.name << " (" << res.segments << " segments, in-sample DVL RMSE "
          << res.fit_dvl_rmse << " m/s).";
  if (!can_nav::saveVehicleModel(out, res.model, comment.str(), &err)) {
    std::cerr << "identify: " << err << "\n";
    return 1;
  }

  // Held-out check: open-loop 60 s windows after the fit stretch, identified against prior.
  can_tools::OpenLoopOptions ol;
  ol.t_begin = res.fit_end_t;
  ol.current = res.current;
  can_tools::OpenLoopResult ol_id, ol_prior;
  const bool ok_id = can_tools::openLoopPrediction(dive, res.model, ol, &ol_id, &err);
  const bool ok_prior = ok_id && can_tools::openLoopPrediction(dive, prior, ol, &ol_prior, &err);
  std::printf("identify: %s: %d segments, %d iterations, %.1f s; current (%.3f, %.3f) m/s\n",
              dive.meta.name.c_str(), res.segments, res.iterations, res.wall_s, res.current(0),
              res.current(1));
  if (ok_id && ok_prior) {
    std::printf(
        "identify: held-out open-loop 60 s RMSE surge %.4f m/s (prior %.4f), sway %.4f "
        "(prior %.4f), heave %.4f (prior %.4f)\n",
        ol_id.surge_rmse, ol_prior.surge_rmse, ol_id.sway_rmse, ol_prior.sway_rmse,
        ol_id.heave_rmse, ol_prior.heave_rmse);
  } else {
    std::printf("identify: no held-out check: %s\n", err.c_str());
  }
  std::printf("identify: wrote %s\n", out.c_str());

  if (!report.empty()) {
    if (!can_tools::makeDirs(report)) {
      std::cerr << "identify: cannot create " << report << "\n";
      return 1;
    }
    std::ofstream md(report + "/report.md");
    md << "# Model identification: " << dive.meta.name << "\n\n";
    md << "- segments: " << res.segments << " of " << opt.segment_s << " s, fit on the first "
       << 100.0 * opt.fit_fraction << " % of the dive, held out after\n";
    md << "- solver: " << res.solver_report << "\n";
    md << std::fixed << std::setprecision(4);
    md << "- in-sample DVL velocity RMSE: " << res.fit_dvl_rmse << " m/s\n";
    md << "- water current: n " << res.current(0) << ", e " << res.current(1) << " m/s\n";
    md << "- cruise point: surge " << res.cruise_surge << " m/s, propeller "
       << res.cruise_prop_speed
       << " rad/s; propeller operating point r = J/J0 = k u/(beta w): prior "
       << res.advance_ratio_prior << ", identified " << res.advance_ratio << "\n";
    md << "- propeller advance speed (thrust_inflow): "
       << (res.model.geometry.thrust_inflow_over_ground ? "over ground" : "through the water")
       << "\n";
    md << "- wall time: " << std::setprecision(1) << res.wall_s << " s\n\n";
    if (ok_id && ok_prior) {
      md << std::setprecision(4);
      md << "## Held-out open-loop prediction (60 s windows)\n\n";
      md << "| model | surge RMSE (m/s) | sway RMSE (m/s) | heave RMSE (m/s) | windows |\n";
      md << "|---|---|---|---|---|\n";
      md << "| identified | " << ol_id.surge_rmse << " | " << ol_id.sway_rmse << " | "
         << ol_id.heave_rmse << " | " << ol_id.windows << " |\n";
      md << "| prior | " << ol_prior.surge_rmse << " | " << ol_prior.sway_rmse << " | "
         << ol_prior.heave_rmse << " | " << ol_prior.windows << " |\n\n";
      plotHeldOut(ol_id, ol_prior, report + "/velocity_prediction.png");
      md << "![held-out prediction](velocity_prediction.png)\n\n";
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
    std::printf("identify: report in %s/report.md\n", report.c_str());
  }
  return 0;
}
