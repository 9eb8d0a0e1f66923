#pragma once

// Copies of a benchmark dive for the tests that run the tools as programs, and reading back
// what they wrote (test_corrupt_dive.cpp, test_smooth.cpp).

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "can_tools/dataset.h"

inline const char* const kDiveFiles[] = {
    "vehicle_actuators.csv", "vehicle_ahrs.csv", "vehicle_depth.csv",
    "vehicle_dvl.csv",       "vehicle_gps.csv",  "vehicle_dr.csv",
    "ship_gps.csv",          "owtt.csv",         "truth.csv"};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::vector<std::string> lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  std::string l;
  while (std::getline(in, l)) out.push_back(l);
  return out;
}

inline void writeLines(const std::string& path, const std::vector<std::string>& ls) {
  std::ofstream out(path);
  for (const auto& l : ls) out << l << '\n';
}

// The first `seconds` of a dive: every row whose time (first column) is before start + seconds.
inline bool truncatedCopy(const std::string& src, const std::string& dst, double seconds) {
  ::mkdir(dst.c_str(), 0755);
  can_tools::DiveMeta meta;
  std::string err;
  if (!can_tools::readDiveMeta(src, &meta, &err)) {
    ADD_FAILURE() << err;
    return false;
  }
  std::ofstream(dst + "/meta.json") << slurp(src + "/meta.json");
  for (const char* f : kDiveFiles) {
    const std::vector<std::string> all = lines(src + "/" + f);
    if (all.empty()) continue;
    std::vector<std::string> kept = {all[0]};
    for (size_t i = 1; i < all.size(); ++i)
      if (std::strtod(all[i].c_str(), nullptr) < meta.start_utc + seconds) kept.push_back(all[i]);
    writeLines(dst + "/" + f, kept);
  }
  return true;
}

struct Process {
  int rc = -1;
  std::string out, err;
};

inline Process runProcess(const std::string& command, const std::string& log) {
  Process r;
  const int status = std::system((command + " >" + log + ".out 2>" + log + ".err").c_str());
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(log + ".out");
  r.err = slurp(log + ".err");
  return r;
}

inline bool finiteCsv(const std::string& path) {
  const std::vector<std::string> ls = lines(path);
  if (ls.size() < 2) return false;
  for (size_t i = 1; i < ls.size(); ++i) {
    std::stringstream s(ls[i]);
    std::string f;
    while (std::getline(s, f, ','))
      if (!std::isfinite(std::strtod(f.c_str(), nullptr))) return false;
  }
  return true;
}
