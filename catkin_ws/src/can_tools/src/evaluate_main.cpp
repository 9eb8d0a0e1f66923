// rosrun can_tools evaluate --dataset DIR | --bag FILE [--truth DIR] --estimator VARIANT
//                           [--model MODEL.yaml]
//                           [--config NAV.yaml] --out OUTDIR [--no-figures] [--strict]
//                           [--bound BOUND.csv]
// rosrun can_tools smooth   the same arguments (--estimator defaults to can_dyn): the RTS
//                           smoother over the same filter (evaluate --smooth is the same run).
// Runs one estimator over a dive as fast as the CPU allows; scores it when truth.csv exists.
// can_dyn without --model flies the built-in prior with can_nav's config/nav_prior_model.yaml
// under any --config, as can_nav.launch does.
// Corrupt rows of a dive folder are skipped with a warning per file (--strict: refused).
// Built four times: `evaluate` and `smooth` without ROS and without figures, which hand a --bag
// run to `evaluate_bag` beside them (the same source with can_tools_ros) and a run with figures
// to `evaluate_figures` (with OpenCV), so that a dive folder's run loads neither rosbag and the
// ~40 ROS libraries behind it (a quarter of a whole run on lawnmower_a) nor, with --no-figures,
// OpenCV and its BLAS, TBB and X11 (8 ms of start-up). `smooth` hands them --smooth.

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstring>

#include <chrono>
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

// The name in messages: "smooth" for an RTS run, from either executable.
std::string g_tool = "evaluate";

int usage(const char* why) {
  if (why) std::cerr << g_tool << ": " << why << "\n";
  std::cerr << "usage: " << g_tool
            << " --dataset DIR | --bag FILE [--truth DIR] "
               "--estimator can_dyn|can_kin|can_kin_dvl|"
               "can_dyn_dvl|dr [--model MODEL.yaml] [--config NAV.yaml] --out OUTDIR "
               "[--no-figures] [--strict] [--bound BOUND.csv]\n"
               "  --strict: refuse a dive folder with any corrupt row (default: skip such rows\n"
               "            and warn; refuse only an unusable file)\n"
               "  --bound: a bound.csv (can_tools bound): RMSE against its RMS, and the bound on\n"
               "           error.png\n"
               "  smooth (or evaluate --smooth): the RTS smoothed run in OUTDIR, the filter's in\n"
               "           OUTDIR/filtered; --estimator defaults to can_dyn\n";
  return 2;
}

// One run's files in dir: estimate.csv, state.csv, innovations.csv (the forward pass's: the
// filter's, or for the smoothed run the pass it smoothed), metrics.json, summary.md and, with
// truth, error.csv. metrics: filled when has_truth.
bool writeRun(const std::string& dir, const can_tools::Dive& dive, const can_tools::RunResult& run,
              bool has_truth, double surface_depth, double bound_rms_m, can_tools::Metrics* metrics,
              std::string* err) {
  if (!can_tools::makeDirs(dir)) {
    *err = "cannot create " + dir;
    return false;
  }
  if (!can_tools::writeEstimateCsv(dir + "/estimate.csv", run, err) ||
      !can_tools::writeStateCsv(dir + "/state.csv", run, err) ||
      !can_tools::writeInnovationCsv(dir + "/innovations.csv", run, err))
    return false;
  if (has_truth && !can_tools::scoreRun(dive, run, surface_depth, metrics, err)) {
    *err = "scoring failed: " + *err;
    return false;
  }
  if (!can_tools::writeMetrics(dir, dive, run, has_truth ? metrics : nullptr, err, bound_rms_m))
    return false;
  if (has_truth) {
    std::ofstream e(dir + "/error.csv");
    e << "t,xy_error_m\n";
    for (size_t i = 0; i < metrics->t.size(); ++i)
      e << std::fixed << metrics->t[i] << ',' << metrics->err[i] << '\n';
  }
  return true;
}

// The printed line of one run.
void printRun(const can_tools::Dive& dive, const can_tools::RunResult& run, bool has_truth,
              const can_tools::Metrics& metrics, double bound_rms_m, const std::string& dir) {
  std::printf("%s%s on %s: ", run.estimator.c_str(), run.smoothed ? " smoothed" : "",
              dive.meta.name.c_str());
  if (has_truth) {
    std::printf(
        "XY RMSE %.2f m, max %.2f m, final %.2f m, inside 3-sigma %.1f %%, "
        "mean NEES %.2f, ",
        metrics.xy_rmse, metrics.xy_max, metrics.xy_final, 100.0 * metrics.inside_3sigma,
        metrics.nees_mean);
    if (bound_rms_m > 0.0)
      std::printf("bound RMS %.2f m (RMSE %.2fx), ", bound_rms_m, metrics.xy_rmse / bound_rms_m);
  } else if (bound_rms_m > 0.0) {
    std::printf("bound RMS %.2f m, ", bound_rms_m);
  }
  std::printf("mean range NIS %.2f, ", can_tools::rangeNis(run).mean);
  std::printf("ranges %llu/%llu used, wall %.3f s (x%.0f real time) -> %s\n",
              static_cast<unsigned long long>(run.ranges_used),
              static_cast<unsigned long long>(run.ranges_total), run.wall_s,
              run.wall_s > 0 ? run.data_s / run.wall_s : 0.0, dir.c_str());
}

#ifndef CAN_TOOLS_EVALUATE_BAGS
// Replaces this process with the executable `name` in this one's folder, same arguments, for
// `what` (the failure message's words). @return only on failure: the exit code, after saying why.
int execSibling(const char* name, const char* what, int argc, char** argv, bool smooth) {
  char self[PATH_MAX];
  const ssize_t len = ::readlink("/proc/self/exe", self, sizeof(self) - 1);
  std::string path = name;
  if (len > 0) {
    const std::string exe(self, static_cast<size_t>(len));
    path = exe.substr(0, exe.find_last_of('/') + 1) + name;
  }
  std::vector<char*> args(argv, argv + argc);
  std::string smooth_flag = "--smooth";
  if (smooth) args.push_back(&smooth_flag[0]);
  args.push_back(nullptr);
  ::execv(path.c_str(), args.data());
  std::cerr << g_tool << ": cannot start " << path << " " << what << ": " << std::strerror(errno)
            << "\n";
  return 1;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  std::string dataset, bag, truth_dir, estimator, model_path, config_path, out;
  std::string bound_path;
  bool figures = true;
#ifdef CAN_TOOLS_SMOOTH_TOOL
  bool smooth = true;
#else
  bool smooth = false;
#endif
  for (int i = 1; i < argc; ++i) smooth = smooth || std::string(argv[i]) == "--smooth";
  if (smooth) g_tool = "smooth";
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
    } else if (a == "--bound") {
      if (!value(&bound_path)) return usage("--bound needs a value");
    } else if (a == "--smooth") {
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
  if (smooth && estimator.empty()) estimator = "can_dyn";
  if (dataset.empty() == bag.empty() || estimator.empty() || out.empty())
    return usage("one of --dataset and --bag, and --estimator and --out, are required");
#ifdef CAN_TOOLS_SMOOTH_TOOL
  constexpr bool kPassSmooth = true;  // the siblings are evaluate's: tell them
#else
  constexpr bool kPassSmooth = false;
#endif
#ifndef CAN_TOOLS_EVALUATE_BAGS
  if (!bag.empty()) return execSibling("evaluate_bag", "to read the bag", argc, argv, kPassSmooth);
#endif
#ifndef CAN_TOOLS_EVALUATE_FIGURES
  if (figures)
    return execSibling("evaluate_figures", "to draw the figures", argc, argv, kPassSmooth);
#endif
  (void)kPassSmooth;
  // Read first: a bound that cannot be read costs no run.
  can_tools::BoundTable bound;
  std::string err;
  if (!bound_path.empty() && !can_tools::readBoundCsv(bound_path, &bound, &err)) {
    std::cerr << g_tool << ": --bound: " << err << "\n";
    return 1;
  }

  namespace nc = can_nav::core;
  nc::NavParams params;
  nc::VehicleModel model;
  std::vector<std::string> notes;
  if (!can_tools::loadEstimatorParams(estimator, model_path, config_path, CAN_NAV_CONFIG_DIR,
                                      &params, &model, &notes, &err)) {
    if (err.rfind("unknown estimator", 0) == 0) return usage(err.c_str());
    std::cerr << g_tool << ": " << err << "\n";
    return 1;
  }
  for (const std::string& n : notes) std::cerr << g_tool << ": " << n << "\n";
  // The smoother's own model (config/nav_smoother.yaml), when it differs from the filter's.
  nc::NavParams smoother_params;
  bool own_model = false;
  if (smooth) {
    if (!can_tools::loadSmootherParams(estimator, model_path, config_path, CAN_NAV_CONFIG_DIR,
                                       &smoother_params, &notes, &err)) {
      std::cerr << g_tool << ": " << err << "\n";
      return 1;
    }
    for (const std::string& n : notes) std::cerr << g_tool << ": " << n << "\n";
    own_model = smoother_params.estimate_model_error && !params.estimate_model_error;
  }

  can_tools::Dive dive;
#ifdef CAN_TOOLS_EVALUATE_BAGS
  if (!bag.empty()) {
    std::map<std::string, size_t> skipped;
    if (!can_tools::diveFromBag(bag, can_tools::BagTopics(), truth_dir, &dive, &skipped, &err)) {
      std::cerr << g_tool << ": " << err << "\n";
      return 1;
    }
    for (const auto& kv : skipped)
      std::cerr << g_tool << ": skipped " << kv.second << " unusable messages on " << kv.first
                << "\n";
    if (!params.use_dvl) dive.dvl = can_tools::Table();  // a no-DVL variant never sees it
    if (params.use_dvl && !dive.has_dvl()) {
      std::cerr << g_tool << ": " << estimator << " needs DVL messages in the bag\n";
      return 1;
    }
    dataset = truth_dir;
  } else
#endif
  {
    std::vector<can_tools::SkippedRows> skipped;
    if (!can_tools::readDive(dataset, params.use_dvl, read_opt, &dive, &skipped, &err)) {
      std::cerr << g_tool << ": " << err << "\n";
      return 1;
    }
    for (const auto& s : skipped) std::cerr << g_tool << ": warning: " << s.describe() << "\n";
    if (!dive.sound_speed_profile_error.empty()) {
      std::cerr << g_tool << ": warning: " << dive.sound_speed_profile_error
                << "; the ranges use meta.json's sound_speed_mps " << dive.meta.sound_speed_mps
                << " m/s with the prior of a constant speed\n";
    }
  }
  can_tools::applyDiveMeta(dive, &params);
  can_tools::applyDiveMeta(dive, &smoother_params);

  can_tools::RunResult run, smoothed;
  double smooth_wall_s = 0.0;
  if (smooth) {
    // Progress on long runs only: a line per tenth of the dive once a second of wall time has
    // gone, to stderr (stdout keeps the result lines).
    const auto start = std::chrono::steady_clock::now();
    int shown = 0;
    const can_tools::ProgressFn progress = [&](double f) {
      const int tenth = static_cast<int>(f * 10.0 + 1e-9);
      if (tenth <= shown) return;
      if (std::chrono::steady_clock::now() - start < std::chrono::seconds(1)) return;
      shown = tenth;
      std::fprintf(stderr, "smooth: %d %% of the dive\n", 10 * tenth);
    };
    if (!can_tools::smoothDive(dive, params, model, 1.0, &run, &smoothed, &smooth_wall_s, &err,
                               progress, own_model ? &smoother_params : nullptr)) {
      std::cerr << g_tool << ": " << err << "\n";
      return 1;
    }
  } else if (!can_tools::runDive(dive, params, model, 1.0, &run, &err)) {
    std::cerr << g_tool << ": " << err << "\n";
    return 1;
  }
  const bool has_truth = !dataset.empty() && can_tools::fileExists(dataset + "/truth.csv");
  // The smoother writes OUT as evaluate would and the filter it ran over in OUT/filtered.
  const std::string filtered_dir = smooth ? out + "/filtered" : out;
  const double filter_bound = bound.filter_rms_m, smoother_bound = bound.smoother_rms_m;
  can_tools::Metrics metrics, smoothed_metrics;
  if (!writeRun(filtered_dir, dive, run, has_truth, params.surface_depth, filter_bound, &metrics,
                &err) ||
      (smooth && !writeRun(out, dive, smoothed, has_truth, params.surface_depth, smoother_bound,
                           &smoothed_metrics, &err))) {
    std::cerr << g_tool << ": " << err << "\n";
    return 1;
  }
#ifdef CAN_TOOLS_EVALUATE_FIGURES
  if (figures) {
    // The smoothed run is the figures' main run, the filtered one overlaid.
    const can_tools::RunResult& main_run = smooth ? smoothed : run;
    const can_tools::Metrics& main_metrics = smooth ? smoothed_metrics : metrics;
    const std::string name =
        main_run.estimator + (smooth ? " smoothed" : "") + " on " + dive.meta.name;
    bool ok =
        can_tools::trackFigure(dive, main_run, out + "/track.png", &err, smooth ? &run : nullptr) &&
        can_tools::velocityFigure(dive, main_run, out + "/velocity.png", &err);
    if (ok) {
      ok = can_tools::consistencyFigure(main_run, has_truth ? &main_metrics : nullptr, name,
                                        out + "/consistency.png", &err);
    }
    if (ok && smooth) {
      ok = can_tools::consistencyFigure(run, has_truth ? &metrics : nullptr,
                                        run.estimator + " filtered on " + dive.meta.name,
                                        filtered_dir + "/consistency.png", &err);
    }
    if (ok && (has_truth || !bound.t.empty())) {
      std::vector<can_tools::ErrorSeries> series;
      if (has_truth) {
        series.push_back(
            {smooth ? run.estimator + " filtered" : run.estimator, metrics.t, metrics.err});
        if (smooth)
          series.push_back({run.estimator + " smoothed", smoothed_metrics.t, smoothed_metrics.err});
      }
      if (!bound.t.empty()) {
        series.push_back({"filter bound (1-sigma)", bound.t, bound.filter_sigma_m});
        if (smooth) series.push_back({"smoother bound (1-sigma)", bound.t, bound.smoother_sigma_m});
      }
      ok = can_tools::errorFigure(series, name + ": XY error", out + "/error.png", &err);
    }
    if (!ok) {
      std::cerr << g_tool << ": figures: " << err << "\n";
      return 1;
    }
  }
#endif
  printRun(dive, run, has_truth, metrics, filter_bound, filtered_dir);
  if (smooth) {
    printRun(dive, smoothed, has_truth, smoothed_metrics, smoother_bound, out);
    std::printf("smoother: %zu of %zu rows, backward pass %.3f s", smoothed.rows.size(),
                run.rows.size(), smooth_wall_s);
    if (has_truth && metrics.xy_rmse > 0.0)
      std::printf(", XY RMSE smoothed / filtered %.2f", smoothed_metrics.xy_rmse / metrics.xy_rmse);
    std::printf("\n");
  }
  return 0;
}
