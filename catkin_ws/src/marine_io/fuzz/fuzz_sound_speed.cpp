// libFuzzer target: arbitrary bytes as a sound-speed profile CSV. Whatever parses must be a
// profile the rest of the stack may trust: depths strictly increasing within the limits, speeds
// finite within [1300, 1800] m/s, and harmonic means finite and within the profile's speeds.
// Built outside catkin from this file and src/sound_speed.cpp alone.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "marine_io/sound_speed.h"

namespace {
void check(bool ok) {
  if (!ok) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  marine_io::SoundSpeedProfile p;
  std::string error;
  // Latitude from the first byte, so depth -> pressure sees the whole [-90, 90] deg range.
  const double lat_deg = size > 0 ? (data[0] / 255.0) * 180.0 - 90.0 : 45.0;
  if (!marine_io::parseSoundSpeedProfile(text, lat_deg, &p, &error)) {
    check(!error.empty());
    return 0;
  }
  const std::size_t n = p.depth_m.size();
  check(n > 0 && n == p.sound_speed_mps.size() && n <= marine_io::kMaxProfileSamples);
  double c_min = p.sound_speed_mps[0], c_max = p.sound_speed_mps[0];
  for (std::size_t i = 0; i < n; ++i) {
    const double z = p.depth_m[i], c = p.sound_speed_mps[i];
    check(std::isfinite(z) && z >= 0.0 && z <= marine_io::kMaxProfileDepthM);
    check(i == 0 || z > p.depth_m[i - 1]);
    check(std::isfinite(c) && c >= marine_io::kMinSoundSpeedMps &&
          c <= marine_io::kMaxSoundSpeedMps);
    c_min = std::fmin(c_min, c);
    c_max = std::fmax(c_max, c);
  }
  const double first = p.depth_m.front(), last = p.depth_m.back();
  const double mid = 0.5 * (first + last);
  const double pairs[][2] = {{first, last},    {last, first},       {0.0, 0.0},   {mid, mid + 1e-7},
                             {-50.0, 20000.0}, {mid, last + 100.0}, {first, mid}, {0.0, 1e-3}};
  for (const auto& zz : pairs) {
    const double h = marine_io::harmonicMeanSoundSpeed(p, zz[0], zz[1]);
    check(std::isfinite(h) && h >= c_min && h <= c_max);
  }
  const double c_mid = marine_io::soundSpeedAt(p, mid);
  check(std::isfinite(c_mid) && c_mid >= c_min && c_mid <= c_max);
  return 0;
}
