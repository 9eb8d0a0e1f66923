// rosrun can_tools evaluate --dataset DIR | --bag FILE [--truth DIR] --estimator VARIANT
//                           [--model MODEL.yaml]
//                           [--config NAV.yaml] --out OUTDIR [--no-figures] [--strict]
// Runs one estimator over a dive as fast as the CPU allows; scores it when truth.csv exists.
// can_dyn without --model flies the built-in prior with can_nav's config/nav_prior_model.yaml
// under any --config, as can_nav.launch does.
// Corrupt rows of a dive folder are skipped with a warning per file (--strict: refused).
// Built three times: `evaluate` without ROS and without figures, which hands a --bag run to
// `evaluate_bag` beside it (the same source with can_tools_ros) and a run with figures to
// `evaluate_figures` (with OpenCV), so that a dive folder's run loads neither rosbag and the ~40
// ROS libraries behind it (a quarter of a whole run on lawnmower_a) nor, with --no-figures,
// OpenCV and its BLAS, TBB and X11 (8 ms of start-up).

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstring>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "can_nav/config_io.h"
#include "can_tools/evaluation.h"
#ifdef CAN_TOOLS_EVALUATE_FIGURES
#include "can_tools/figures.h"
#endif
#ifdef CAN_TOOLS_EVALUATE_BAGS
#include "can_tools/ros/dive_to_bag.h"
#endif

namespace {

int usage(const char* why) {
  if (why) std::cerr << "evaluate: " << why << "\n";
  std::cerr << "usage: evaluate --dataset DIR | --bag FILE [--truth DIR] "
               "--estimator can_dyn|can_kin|can_kin_dvl|"
               "can_dyn_dvl|dr [--model MODEL.yaml] [--config NAV.yaml] --out OUTDIR "
               "[--no-figures] [--strict]\n"
               "  --strict: refuse a dive folder with any corrupt row (default: skip such rows\n"
               "            and warn; refuse only an unusable file)\n";
  return 2;
}

#ifndef CAN_TOOLS_EVALUATE_BAGS
// Replaces this process with the executable `name` in this one's folder, same arguments, for
// `what` (the failure message's words). @return only on failure: the exit code, after saying why.
int execSibling(const char* name, const char* what, char** argv) {
  char self[PATH_MAX];
  const ssize_t len = ::readlink("/proc/self/exe", self, sizeof(self) - 1);
  std::string path = name;
  if (len > 0) {
    const std::string exe(self, static_cast<size_t>(len));
    path = exe.substr(0, exe.find_last_of('/') + 1) + name;
  }
  ::execv(path.c_str(), argv);
  std::cerr << "evaluate: cannot start " << path << " " << what << ": " << std::strerror(errno)
            << "\n";
  return 1;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  std::string dataset, bag, truth_dir, estimator, model_path, config_path, out;
  bool figures = true;
  bool smooth = false;  // PROTOTYPE (issue 23): also OUT/smoothed/ from an RTS pass
  can_tools::ReadOptions read_opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string* dst) {
      if (i + 1 >= argc) return false;
      *dst = argv[++i];
      return true;
    };
    if (a == "--dataset") {
      if (!value(&dataset)) return usage("--dataset needs a value");
    } else if (a == "--bag") {
      if (!value(&bag)) return usage("--bag needs a value");
    } else if (a == "--truth") {
      if (!value(&truth_dir)) return usage("--truth needs a value");
    } else if (a == "--estimator") {
      if (!value(&estimator)) return usage("--estimator needs a value");
    } else if (a == "--model") {
      if (!value(&model_path)) return usage("--model needs a value");
    } else if (a == "--config") {
      if (!value(&config_path)) return usage("--config needs a value");
    } else if (a == "--out") {
      if (!value(&out)) return usage("--out needs a value");
    } else if (a == "--smooth") {
      smooth = true;
    } else if (a == "--no-figures") {
      figures = false;
    } else if (a == "--strict") {
      read_opt.strict = true;
    } else if (a == "-h" || a == "--help") {
      return usage(nullptr);
    } else {
      return usage(("unknown argument " + a).c_str());
    }
  }
  if (dataset.empty() == bag.empty() || estimator.empty() || out.empty())
    return usage("one of --dataset and --bag, and --estimator and --out, are required");
#ifndef CAN_TOOLS_EVALUATE_BAGS
  if (!bag.empty()) return execSibling("evaluate_bag", "to read the bag", argv);
#endif
#ifndef CAN_TOOLS_EVALUATE_FIGURES
  if (figures) return execSibling("evaluate_figures", "to draw the figures", argv);
#endif

  namespace nc = can_nav::core;
  nc::NavParams params;
  nc::Variant variant;
  if (!nc::parseVariant(estimator, &variant))
    return usage(("unknown estimator " + estimator).c_str());
  params.applyVariant(variant);
  std::string err;
  std::vector<std::string> renamed;  // keys of a config read under their old names
  if (model_path.empty() && params.dynamic_model && !params.use_dvl) {
    // The un-identified prior navigates with its own overlay, as can_nav.launch does: without
    // it the filter trusts a model whose surge is known to be off and is confidently wrong
    // (config/nav_prior_model.yaml, docs/can_nav_smaller_choices.md).
    // Where can_nav's sources were at build time, else in an installed workspace on
    // CMAKE_PREFIX_PATH (share/can_nav/config). Not rospack: its crawl cost 25 ms, a tenth of a
    // whole run, and this tool is ROS-free.
    std::string overlay = std::string(CAN_NAV_CONFIG_DIR) + "/nav_prior_model.yaml";
    const char* prefixes = std::getenv("CMAKE_PREFIX_PATH");
    std::stringstream search(prefixes ? prefixes : "");
    for (std::string prefix; !can_tools::fileExists(overlay) && std::getline(search, prefix, ':');)
      if (!prefix.empty()) overlay = prefix + "/share/can_nav/config/nav_prior_model.yaml";
    if (!can_tools::fileExists(overlay)) {
      std::cerr << "evaluate: warning: no " << overlay
                << " (is the workspace sourced?); the prior model runs without its overlay\n";
    } else if (!can_nav::loadNavParams(overlay, &params, &err, /*apply_estimator_key=*/false,
                                       &renamed)) {
      std::cerr << "evaluate: " << err << "\n";
      return 1;
    } else {
      std::cerr << "evaluate: no --model given: the built-in REMUS-class prior, with its filter "
                   "overlay "
                << overlay << "\n";
    }
  }
  if (!config_path.empty()) {
    // The command line names the variant; the file only tunes it.
    if (!can_nav::loadNavParams(config_path, &params, &err, /*apply_estimator_key=*/false,
                                &renamed)) {
      std::cerr << "evaluate: " << err << "\n";
      return 1;
    }
  }
  for (const std::string& w : renamed) std::cerr << "evaluate: warning: " << w << "\n";
  nc::VehicleModel model = nc::defaultRemusModel();
  if (!model_path.empty() && !can_nav::loadVehicleModel(model_path, &model, &err)) {
    std::cerr << "evaluate: " << err << "\n";
    return 1;
  }
  if (model_path.empty() && params.dynamic_model && params.use_dvl) {
    std::cerr << "evaluate: no --model given; using the built-in REMUS-class prior\n";
  }

  can_tools::Dive dive;
#ifdef CAN_TOOLS_EVALUATE_BAGS
  if (!bag.empty()) {
    std::map<std::string, size_t> skipped;
    if (!can_tools::diveFromBag(bag, can_tools::BagTopics(), truth_dir, &dive, &skipped, &err)) {
      std::cerr << "evaluate: " << err << "\n";
      return 1;
    }
    for (const auto& kv : skipped)
      std::cerr << "evaluate: skipped " << kv.second << " unusable messages on " << kv.first
                << "\n";
    if (!params.use_dvl) dive.dvl = can_tools::Table();  // a no-DVL variant never sees it
    if (params.use_dvl && !dive.has_dvl()) {
      std::cerr << "evaluate: " << estimator << " needs DVL messages in the bag\n";
      return 1;
    }
    dataset = truth_dir;
  } else
#endif
  {
    std::vector<can_tools::SkippedRows> skipped;
    if (!can_tools::readDive(dataset, params.use_dvl, read_opt, &dive, &skipped, &err)) {
      std::cerr << "evaluate: " << err << "\n";
      return 1;
    }
    for (const auto& s : skipped) std::cerr << "evaluate: warning: " << s.describe() << "\n";
    if (!dive.sound_speed_profile_error.empty()) {
      std::cerr << "evaluate: warning: " << dive.sound_speed_profile_error
                << "; the ranges use meta.json's sound_speed_mps " << dive.meta.sound_speed_mps
                << " m/s with the prior of a constant speed\n";
    }
  }
  if (!dive.meta.can_slots_s.empty()) {
    params.tol_slots = dive.meta.can_slots_s;
    params.tdma_cycle = dive.meta.cycle_s;
  }
  params.default_ship_depth = dive.meta.ship_transducer_depth_m;

  can_tools::RunResult run, smoothed;
  double smooth_wall_s = 0.0;
  if (smooth
          ? !can_tools::smoothDive(dive, params, model, 1.0, &run, &smoothed, &smooth_wall_s, &err)
          : !can_tools::runDive(dive, params, model, 1.0, &run, &err)) {
    std::cerr << "evaluate: " << err << "\n";
    return 1;
  }
  if (smooth) {
    const std::string sdir = out + "/smoothed";
    if (!can_tools::makeDirs(sdir) ||
        !can_tools::writeEstimateCsv(sdir + "/estimate.csv", smoothed, &err) ||
        !can_tools::writeStateCsv(sdir + "/state.csv", smoothed, &err)) {
      std::cerr << "evaluate: smoothed output: " << err << "\n";
      return 1;
    }
    std::printf("smoother: %zu of %zu rows, backward pass %.3f s -> %s\n", smoothed.rows.size(),
                run.rows.size(), smooth_wall_s, sdir.c_str());
  }
  if (!can_tools::makeDirs(out)) {
    std::cerr << "evaluate: cannot create " << out << "\n";
    return 1;
  }
  if (!can_tools::writeEstimateCsv(out + "/estimate.csv", run, &err) ||
      !can_tools::writeStateCsv(out + "/state.csv", run, &err) ||
      !can_tools::writeInnovationCsv(out + "/innovations.csv", run, &err)) {
    std::cerr << "evaluate: " << err << "\n";
    return 1;
  }
  can_tools::Metrics metrics;
  const bool has_truth = !dataset.empty() && can_tools::fileExists(dataset + "/truth.csv");
  if (has_truth && !can_tools::scoreRun(dive, run, params.surface_depth, &metrics, &err)) {
    std::cerr << "evaluate: scoring failed: " << err << "\n";
    return 1;
  }
  if (!can_tools::writeMetrics(out, dive, run, has_truth ? &metrics : nullptr, &err)) {
    std::cerr << "evaluate: " << err << "\n";
    return 1;
  }
  if (has_truth) {
    std::ofstream e(out + "/error.csv");
    e << "t,xy_error_m\n";
    for (size_t i = 0; i < metrics.t.size(); ++i)
      e << std::fixed << metrics.t[i] << ',' << metrics.err[i] << '\n';
  }
#ifdef CAN_TOOLS_EVALUATE_FIGURES
  if (figures) {
    bool ok = can_tools::trackFigure(dive, run, out + "/track.png", &err) &&
              can_tools::velocityFigure(dive, run, out + "/velocity.png", &err);
    if (ok) {
      ok = can_tools::consistencyFigure(run, has_truth ? &metrics : nullptr,
                                        run.estimator + " on " + dive.meta.name,
                                        out + "/consistency.png", &err);
    }
    if (ok && has_truth) {
      ok = can_tools::errorFigure({{run.estimator, metrics.t, metrics.err}},
                                  run.estimator + " on " + dive.meta.name + ": XY error",
                                  out + "/error.png", &err);
    }
    if (!ok) {
      std::cerr << "evaluate: figures: " << err << "\n";
      return 1;
    }
  }
#endif
  std::printf("%s on %s: ", run.estimator.c_str(), dive.meta.name.c_str());
  if (has_truth) {
    std::printf(
        "XY RMSE %.2f m, max %.2f m, final %.2f m, inside 3-sigma %.1f %%, "
        "mean NEES %.2f, ",
        metrics.xy_rmse, metrics.xy_max, metrics.xy_final, 100.0 * metrics.inside_3sigma,
        metrics.nees_mean);
  }
  std::printf("mean range NIS %.2f, ", can_tools::rangeNis(run).mean);
  std::printf("ranges %llu/%llu used, wall %.3f s (x%.0f real time) -> %s\n",
              static_cast<unsigned long long>(run.ranges_used),
              static_cast<unsigned long long>(run.ranges_total), run.wall_s,
              run.wall_s > 0 ? run.data_s / run.wall_s : 0.0, out.c_str());
  return 0;
}
