// rosrun can_tools compare [--label-dirs] [--title T] --out DIR RUN_DIR [RUN_DIR ...]
// Reads the metrics.json and error.csv that evaluate wrote in each RUN_DIR, prints a Markdown
// comparison table (accuracy and consistency), and writes DIR/comparison.md and
// DIR/error_comparison.png.

#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "can_tools/dataset.h"
#include "can_tools/figures.h"

int main(int argc, char** argv) {
  std::string out;
  std::vector<std::string> runs;
  std::string title;
  bool label_dirs = false;  // label rows "dive/run folder" instead of the estimator name
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else if (a == "--title" && i + 1 < argc) {
      title = argv[++i];
    } else if (a == "--label-dirs") {
      label_dirs = true;
    } else {
      runs.push_back(a);
    }
  }
  if (out.empty() || runs.empty()) {
    std::cerr << "usage: compare [--label-dirs] [--title T] --out DIR RUN_DIR [RUN_DIR ...]\n";
    return 2;
  }
  std::ostringstream md;
  md << std::fixed;
  md << "| run | XY RMSE (m) | XY max (m) | XY final (m) | surge RMSE (m/s) | inside 3σ | "
        "mean NEES | mean range NIS (accepted) | ranges used/received | wall (s) | real-time "
        "factor | "
        "current error at end (m/s) |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<can_tools::ErrorSeries> series;
  std::string dive_name;
  for (const auto& dir : runs) {
    YAML::Node m;
    try {
      m = YAML::LoadFile(dir + "/metrics.json");
    } catch (const YAML::Exception& e) {
      std::cerr << "compare: " << dir << "/metrics.json: " << e.what() << "\n";
      return 1;
    }
    dive_name = m["dive"].as<std::string>();
    auto num = [&](const char* k, int prec) {
      std::ostringstream s;
      if (m[k])
        s << std::fixed << std::setprecision(prec) << m[k].as<double>();
      else
        s << "n/a";
      return s.str();
    };
    const std::string inside = m["inside_3sigma"] ? num("inside_3sigma", 3) : std::string("n/a");
    std::ostringstream in3;
    if (m["inside_3sigma"])
      in3 << std::fixed << std::setprecision(1) << 100.0 * m["inside_3sigma"].as<double>() << " %";
    std::string label = m["estimator"].as<std::string>();
    if (label_dirs) {
      const std::string d = dir.back() == '/' ? dir.substr(0, dir.size() - 1) : dir;
      label = m["dive"].as<std::string>() + ": " + d.substr(d.find_last_of('/') + 1);
    }
    md << "| " << label << " | " << num("xy_rmse_m", 2) << " | " << num("xy_max_m", 2) << " | "
       << num("xy_final_m", 2) << " | " << num("surge_rmse_mps", 3) << " | "
       << (m["inside_3sigma"] ? in3.str() : "n/a") << " | " << num("nees_xy_mean", 2) << " | "
       << num("range_nis_mean", 2) << " (" << num("range_nis_mean_accepted", 2) << ") | "
       << m["ranges_used"].as<int>() << "/" << m["ranges_total"].as<int>() << " | "
       << num("wall_time_s", 3) << " | " << num("real_time_factor", 0) << " | "
       << num("current_error_final_mps", 3) << " |\n";
    if (m["vehicle_dr_xy_rmse_m"] && m["estimator"].as<std::string>() == "dr") {
      md << "| (vehicle's own DR) | " << num("vehicle_dr_xy_rmse_m", 2)
         << " | | | | | | | | | | |\n";
    }
    can_tools::Table err;
    std::string e;
    if (can_tools::readCsv(dir + "/error.csv", {"t", "xy_error_m"}, &err, &e)) {
      series.push_back({label, err.col("t"), err.col("xy_error_m")});
    }
  }
  const std::string fig_title = title.empty() ? "XY error on " + dive_name : "XY error: " + title;
  if (title.empty()) title = "Estimators on " + dive_name;
  std::ofstream(out + "/comparison.md") << "# " << title << "\n\n" << md.str();
  std::cout << md.str();
  std::string e;
  if (!series.empty() &&
      !can_tools::errorFigure(series, fig_title, out + "/error_comparison.png", &e)) {
    std::cerr << "compare: " << e << "\n";
    return 1;
  }
  return 0;
}
