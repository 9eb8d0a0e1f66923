#pragma once

// Where the tests find the benchmark dives. The dives ship in data/dives/ and make build (or
// scripts/dives.sh) unpacks them into the workspace's build tree, <ws>/build/dives. A dive is
// looked for, in order, in $CAN_DATASETS (make test sets it), in <ws>/build/dives, and in
// ../shared/datasets beside the repository; the first folder holding NAME/meta.json wins. When
// none does, the reason is printed and the first candidate is returned, so the test's readDive
// fails on it.

#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

// PATH without its last N components, lexically (the folders need not exist: "a/b/.." only
// resolves when a/b does, and CAN_TOOLS_TEST_DATA's test/data folder may not).
inline std::string benchmarkParentDir(std::string path, int n) {
  for (int i = 0; i < n; ++i) {
    const std::string::size_type slash = path.find_last_of('/');
    path = slash == std::string::npos ? std::string(".") : path.substr(0, slash);
  }
  return path;
}

inline std::string benchmarkDive(const std::string& name) {
  // CAN_TOOLS_TEST_DATA is <ws>/src/can_tools/test/data.
  const std::string ws = benchmarkParentDir(CAN_TOOLS_TEST_DATA, 4);
  std::vector<std::string> roots;
  const char* env = std::getenv("CAN_DATASETS");
  if (env && *env) roots.push_back(env);
  roots.push_back(ws + "/build/dives");
  roots.push_back(benchmarkParentDir(ws, 2) + "/shared/datasets");
  for (const std::string& root : roots) {
    const std::string dir = root + "/" + name;
    if (::access((dir + "/meta.json").c_str(), R_OK) == 0) return dir;
  }
  std::cerr << "benchmark dive " << name << " not found in";
  for (const std::string& root : roots) std::cerr << " " << root;
  std::cerr << " (run make build or scripts/dives.sh <ws>/build/dives, or set CAN_DATASETS)\n";
  return roots.front() + "/" + name;
}
