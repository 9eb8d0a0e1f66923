// rosrun can_tools import --dataset DIR --out FILE.bag [--no-dvl]
// Writes a benchmark dive as a bag of the project's topics, stamped with the dive's times.

#include <cstdio>
#include <iostream>

#include "can_tools/ros/dive_to_bag.h"

int main(int argc, char** argv) {
  std::string dataset, out;
  bool with_dvl = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--dataset" && i + 1 < argc) {
      dataset = argv[++i];
    } else if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else if (a == "--no-dvl") {
      with_dvl = false;
    } else {
      std::cerr << "usage: import --dataset DIR --out FILE.bag [--no-dvl]\n";
      return 2;
    }
  }
  if (dataset.empty() || out.empty()) {
    std::cerr << "import: --dataset and --out are required\n";
    return 2;
  }
  std::string err;
  can_tools::Dive dive;
  // The DVL goes into the bag when the dive has one, unless asked not to.
  with_dvl = with_dvl && can_tools::fileExists(dataset + "/vehicle_dvl.csv");
  if (!can_tools::readDive(dataset, with_dvl, &dive, &err)) {
    std::cerr << "import: " << err << "\n";
    return 1;
  }
  std::map<std::string, size_t> counts;
  if (!can_tools::writeDiveBag(dive, out, can_tools::BagTopics(), &counts, &err)) {
    std::cerr << "import: " << err << "\n";
    return 1;
  }
  for (const auto& kv : counts)
    std::printf("import: %-12s %zu messages\n", kv.first.c_str(), kv.second);
  std::printf("import: wrote %s\n", out.c_str());
  return 0;
}
