// libFuzzer target: the filter-parameter YAML loaders (loadNavParams from a file,
// loadNavParamsFromYaml from a string). The input is the YAML text; the file form is written to
// a folder of this process (under $TMPDIR or /tmp). Both overlay it on the defaults, with and
// without the file's `estimator` key. Invariants:
//  - the file and the string loader agree: same answer, same parameters, same warnings;
//  - a refusal says why and leaves the parameters untouched;
//  - parameters accepted pass validate() and hold no NaN (a NaN compares unequal to itself, so
//    can_nav::diffNavParams(p, p) names it);
//  - loading is idempotent: the same text over its own result gives that result again.
// Built outside catkin by scripts/fuzz.sh (docs/fuzzing.md).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "can_nav/config_io.h"
#include "fuzz_support.h"

namespace {

// Warnings name their source (the path or "fuzz"): compare them without it.
std::vector<std::string> withoutSource(const std::vector<std::string>& w, const std::string& src) {
  std::vector<std::string> out;
  for (const auto& s : w)
    out.push_back(s.compare(0, src.size(), src) == 0 ? s.substr(src.size()) : s);
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string yaml(reinterpret_cast<const char*>(data), size);
  const std::string& path = fuzz_support::tempFile("nav.yaml");
  {
    // A new file each time: rewriting one in place (O_TRUNC) makes ext4 flush it on close.
    std::remove(path.c_str());
    std::ofstream out(path, std::ios::binary);
    out.write(yaml.data(), static_cast<std::streamsize>(yaml.size()));
    if (!out) std::abort();
  }
  for (const bool apply_estimator : {true, false}) {
    const can_nav::core::NavParams defaults;
    can_nav::core::NavParams from_file, from_text;
    std::string file_error, text_error;
    std::vector<std::string> file_warnings, text_warnings;
    const bool file_ok =
        can_nav::loadNavParams(path, &from_file, &file_error, apply_estimator, &file_warnings);
    const bool text_ok = can_nav::loadNavParamsFromYaml(yaml, "fuzz", &from_text, &text_error,
                                                        apply_estimator, &text_warnings);
    FUZZ_CHECK(file_ok == text_ok);
    if (!file_ok) {
      FUZZ_CHECK(!file_error.empty() && !text_error.empty());
      FUZZ_CHECK(can_nav::diffNavParams(from_file, defaults).empty());
      FUZZ_CHECK(can_nav::diffNavParams(from_text, defaults).empty());
      continue;
    }
    FUZZ_CHECK(withoutSource(file_warnings, path) == withoutSource(text_warnings, "fuzz"));
    FUZZ_CHECK(from_file.validate().empty());
    FUZZ_CHECK(can_nav::diffNavParams(from_file, from_file).empty());  // no NaN
    FUZZ_CHECK(can_nav::diffNavParams(from_file, from_text).empty());
    can_nav::core::NavParams again = from_text;
    std::string again_error;
    FUZZ_CHECK(can_nav::loadNavParamsFromYaml(yaml, "fuzz", &again, &again_error, apply_estimator,
                                              nullptr));
    FUZZ_CHECK(can_nav::diffNavParams(again, from_text).empty());
  }
  return 0;
}
