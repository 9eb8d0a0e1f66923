#ifndef CAN_TOOLS_TEST_BENCHMARK_DIVES_H
#define CAN_TOOLS_TEST_BENCHMARK_DIVES_H

// Where the tests find the shared benchmark dives: $CAN_DATASETS (make test sets it to
// ../shared/datasets), else ../shared/datasets relative to the repository.

#include <cstdlib>
#include <string>

inline std::string benchmarkDive(const std::string& name) {
  const char* env = std::getenv("CAN_DATASETS");
  const std::string root =
      env ? env : std::string(CAN_TOOLS_TEST_DATA) + "/../../../../../../shared/datasets";
  return root + "/" + name;
}

#endif  // CAN_TOOLS_TEST_BENCHMARK_DIVES_H
