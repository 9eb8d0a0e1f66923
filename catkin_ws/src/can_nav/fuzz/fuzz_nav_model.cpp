// libFuzzer target: the vehicle-model YAML loader (loadVehicleModel) and the writer whose files
// it reads back (saveVehicleModel: identify writes models, evaluate and the nodelet read them).
// The input is a model file, written to a folder of this process (under $TMPDIR or /tmp).
// Invariants:
//  - a refusal says why and leaves the model untouched;
//  - a model accepted passes validate() (every coefficient finite, fins finite, signs +-1);
//  - save -> load gives the model back: the same fins (names included, when they are UTF-8) and
//    every number within
//    the 10 significant digits the writer prints. Checked for ordinary magnitudes (0 or
//    1e-300 < |x| < 1e300): printing 10 digits of a number at the edge of the double range can
//    round it out of that range.
// Built outside catkin by scripts/fuzz.sh (docs/fuzzing.md).
#include <unistd.h>

#include <cmath>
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

bool ordinary(double x) {
  const double a = std::fabs(x);
  return a == 0.0 || (a > 1e-300 && a < 1e300);
}

// Whether s is valid UTF-8 (shortest forms, no surrogates, at most U+10FFFF): a YAML writer
// replaces anything else with U+FFFD.
bool validUtf8(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t n;  // continuation bytes
    uint32_t cp, min;
    if (c < 0x80) {
      n = 0, cp = c, min = 0;
    } else if ((c & 0xE0) == 0xC0) {
      n = 1, cp = c & 0x1F, min = 0x80;
    } else if ((c & 0xF0) == 0xE0) {
      n = 2, cp = c & 0x0F, min = 0x800;
    } else if ((c & 0xF8) == 0xF0) {
      n = 3, cp = c & 0x07, min = 0x10000;
    } else {
      return false;
    }
    if (i + n >= s.size() && n > 0) return false;
    for (std::size_t k = 1; k <= n; ++k) {
      const auto d = static_cast<unsigned char>(s[i + k]);
      if ((d & 0xC0) != 0x80) return false;
      cp = cp << 6 | (d & 0x3F);
    }
    if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += n + 1;
  }
  return true;
}

bool close(double a, double b) {
  return std::fabs(a - b) <= 1e-9 * std::fabs(a) + 1e-300;
}

// Every number of a model, in one list.
std::vector<double> numbers(const can_nav::core::VehicleModel& m) {
  std::vector<double> v(m.coeffs.begin(), m.coeffs.end());
  v.push_back(m.geometry.rho);
  v.push_back(m.geometry.fin_area);
  v.push_back(m.geometry.fin_stall_angle);
  for (const auto& f : m.geometry.fins) {
    for (int i = 0; i < 3; ++i) v.push_back(f.position_b(i));
    v.push_back(f.roll_position);
    v.push_back(f.sign);
  }
  return v;
}

void writeFile(const std::string& path, const uint8_t* data, std::size_t size) {
  // A new file each time: rewriting one in place (O_TRUNC) makes ext4 flush it on close.
  std::remove(path.c_str());
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = fuzz_support::tempFile("model.yaml");
  writeFile(path, data, size);
  const can_nav::core::VehicleModel untouched;
  can_nav::core::VehicleModel m;
  std::string error;
  if (!can_nav::loadVehicleModel(path, &m, &error)) {
    FUZZ_CHECK(!error.empty());
    FUZZ_CHECK(numbers(m) == numbers(untouched) && m.geometry.fins.empty());
    return 0;
  }
  FUZZ_CHECK(m.validate().empty());
  const std::vector<double> v = numbers(m);
  for (double x : v) FUZZ_CHECK(std::isfinite(x));
  for (double x : v)
    if (!ordinary(x)) return 0;

  const std::string saved = fuzz_support::tempFile("saved.yaml");
  std::remove(saved.c_str());
  FUZZ_CHECK(can_nav::saveVehicleModel(saved, m, "fuzz", &error));
  can_nav::core::VehicleModel back;
  const bool reloaded = can_nav::loadVehicleModel(saved, &back, &error);
  if (!reloaded) std::fprintf(stderr, "reload: %s\n", error.c_str());
  FUZZ_CHECK(reloaded);
  FUZZ_CHECK(back.geometry.thrust_inflow_over_ground == m.geometry.thrust_inflow_over_ground);
  FUZZ_CHECK(back.geometry.fins.size() == m.geometry.fins.size());
  for (std::size_t i = 0; i < m.geometry.fins.size(); ++i) {
    if (validUtf8(m.geometry.fins[i].name))
      FUZZ_CHECK(back.geometry.fins[i].name == m.geometry.fins[i].name);
  }
  const std::vector<double> w = numbers(back);
  FUZZ_CHECK(w.size() == v.size());
  for (std::size_t i = 0; i < v.size(); ++i) FUZZ_CHECK(close(v[i], w[i]));
  return 0;
}
