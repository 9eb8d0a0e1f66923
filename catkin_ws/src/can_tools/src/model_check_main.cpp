// rosrun can_tools model_check --dataset DIR [--model MODEL.yaml] [--window S]
//   [--integrate-attitude] [--current N E] [--csv FILE]
// Open-loop velocity prediction RMSE of a model against the DVL, over windows of S seconds.

#include <cstdio>
#include <iostream>

#include "can_nav/config_io.h"
#include "can_tools/model_check.h"

int main(int argc, char** argv) {
  std::string dataset, model_path, csv;
  can_tools::OpenLoopOptions opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--dataset" && i + 1 < argc)
      dataset = argv[++i];
    else if (a == "--model" && i + 1 < argc)
      model_path = argv[++i];
    else if (a == "--window" && i + 1 < argc)
      opt.window_s = std::atof(argv[++i]);
    else if (a == "--integrate-attitude")
      opt.attitude_from_ahrs = false;
    else if (a == "--csv" && i + 1 < argc)
      csv = argv[++i];
    else if (a == "--current" && i + 2 < argc) {
      opt.current(0) = std::atof(argv[++i]);
      opt.current(1) = std::atof(argv[++i]);
    } else {
      std::cerr << "usage: model_check --dataset DIR [--model MODEL.yaml] [--window S] "
                   "[--integrate-attitude] [--current N E] [--csv FILE]\n";
      return 2;
    }
  }
  if (dataset.empty()) {
    std::cerr << "model_check: --dataset is required\n";
    return 2;
  }
  can_nav::core::VehicleModel model = can_nav::core::defaultRemusModel();
  std::string err;
  if (!model_path.empty() && !can_nav::loadVehicleModel(model_path, &model, &err)) {
    std::cerr << "model_check: " << err << "\n";
    return 1;
  }
  can_tools::Dive dive;
  if (!can_tools::readDive(dataset, true, &dive, &err)) {
    std::cerr << "model_check: " << err << "\n";
    return 1;
  }
  can_tools::OpenLoopResult r;
  if (!can_tools::openLoopPrediction(dive, model, opt, &r, &err)) {
    std::cerr << "model_check: " << err << "\n";
    return 1;
  }
  if (!csv.empty()) {
    FILE* f = std::fopen(csv.c_str(), "w");
    if (!f) {
      std::cerr << "model_check: cannot write " << csv << "\n";
      return 1;
    }
    std::fprintf(f, "t,u_pred,v_pred,u_dvl,v_dvl\n");
    for (size_t i = 0; i < r.t.size(); ++i)
      std::fprintf(f, "%.3f,%.4f,%.4f,%.4f,%.4f\n", r.t[i], r.u_pred[i], r.v_pred[i], r.u_dvl[i],
                   r.v_dvl[i]);
    std::fclose(f);
  }
  std::printf(
      "%d windows of %.0f s, %d DVL samples: surge RMSE %.4f m/s, sway %.4f m/s, "
      "heave %.4f m/s\n",
      r.windows, opt.window_s, r.samples, r.surge_rmse, r.sway_rmse, r.heave_rmse);
  return 0;
}
