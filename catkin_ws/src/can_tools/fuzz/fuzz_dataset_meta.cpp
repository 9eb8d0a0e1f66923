// libFuzzer target: a dive's meta.json reader (readDiveMeta) and the dive reader that starts
// with it (readDive). The input is meta.json: it is written into a dive folder of this process
// (under $TMPDIR or /tmp) that also holds small valid CSV files, so readDive's outcome depends
// on meta.json alone. Invariants:
//  - a meta read has every number finite and the sound speed inside (1000, 2000) m/s;
//  - readDive (strict and lenient, with and without the DVL) succeeds exactly when
//    readDiveMeta does, with the same meta, bit for bit;
//  - a refusal always says why.
// Built outside catkin by scripts/fuzz.sh (docs/fuzzing.md).
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "can_tools/dataset.h"
#include "fuzz_support.h"

namespace {

// Two rows of every file a dive needs (data/dives/FORMAT.md).
const char* const kFiles[][2] = {
    {"vehicle_actuators.csv",
     "t,fin_top_deg,fin_bottom_deg,fin_port_deg,fin_stbd_deg,prop_rpm\n"
     "1513004400.000000,0.000000,0.000000,15.000000,15.000000,780.000000\n"
     "1513004400.100000,0.000000,0.000000,15.000000,15.000000,780.000000\n"},
    {"vehicle_ahrs.csv",
     "t,heading_deg,pitch_deg,roll_deg\n1513004400.000000,32.732857,0.288478,-1.236577\n"
     "1513004400.250000,32.188423,1.775058,-1.818099\n"},
    {"vehicle_depth.csv", "t,depth_m\n1513004400.000000,0.035926\n1513004400.250000,-0.034190\n"},
    {"vehicle_gps.csv",
     "t,lat_deg,lon_deg\n1513004400.000000,38.961207,-76.423005\n"
     "1513004401.000000,38.961182,-76.422993\n"},
    {"ship_gps.csv",
     "t,lat_deg,lon_deg\n1513004400.000000,38.962099,-76.419190\n"
     "1513004401.000000,38.962143,-76.419188\n"},
    {"owtt.csv",
     "toa,tol,src,dest,travel_time_s,ship_lat_deg,ship_lon_deg,ship_depth_m,range_rate_mps\n"
     "1513004405.234550,1513004405.000000,0,1,0.234550,38.962131,-76.419141,1.000000,-0.059962\n"
     "1513004410.233182,1513004410.000000,0,1,0.233183,38.962186,-76.419121,1.000000,0.006444\n"},
    {"vehicle_dvl.csv",
     "t,u_mps,v_mps,w_mps,altitude_m\n1513004407.000000,1.272073,-0.021099,-0.037479,10.070668\n"
     "1513004407.200000,1.292380,-0.002179,-0.028469,10.035694\n"},
};

// The dive folder: the fixed CSV files, written once; meta.json is the fuzz input.
const std::string& diveDir() {
  static bool written = false;
  if (!written) {
    for (const auto& f : kFiles) {
      std::ofstream out(fuzz_support::tempFile(f[0]), std::ios::binary);
      out << f[1];
      if (!out) std::abort();
    }
    fuzz_support::tempFile("meta.json");  // removed at exit too
    written = true;
  }
  return fuzz_support::tempDir();
}

bool sameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

bool sameMeta(const can_tools::DiveMeta& a, const can_tools::DiveMeta& b) {
  if (a.can_slots_s.size() != b.can_slots_s.size()) return false;
  for (std::size_t i = 0; i < a.can_slots_s.size(); ++i)
    if (!sameBits(a.can_slots_s[i], b.can_slots_s[i])) return false;
  return a.name == b.name && sameBits(a.origin_lat_deg, b.origin_lat_deg) &&
         sameBits(a.origin_lon_deg, b.origin_lon_deg) &&
         sameBits(a.sound_speed_mps, b.sound_speed_mps) &&
         sameBits(a.ship_transducer_depth_m, b.ship_transducer_depth_m) &&
         sameBits(a.start_utc, b.start_utc) && sameBits(a.duration_s, b.duration_s) &&
         sameBits(a.cycle_s, b.cycle_s) && sameBits(a.prop_rpm, b.prop_rpm) &&
         sameBits(a.prop_diameter_m, b.prop_diameter_m);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& dir = diveDir();
  {
    // A new file each time: rewriting one in place (O_TRUNC) makes ext4 flush it on close
    // (auto_da_alloc), which costs more than the read.
    std::remove((dir + "/meta.json").c_str());
    std::ofstream out(dir + "/meta.json", std::ios::binary);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) std::abort();
  }
  can_tools::DiveMeta meta;
  std::string error;
  const bool ok = can_tools::readDiveMeta(dir, &meta, &error);
  FUZZ_CHECK(ok || !error.empty());
  if (ok) {
    FUZZ_CHECK(std::isfinite(meta.origin_lat_deg) && std::isfinite(meta.origin_lon_deg));
    FUZZ_CHECK(std::isfinite(meta.ship_transducer_depth_m) && std::isfinite(meta.start_utc));
    FUZZ_CHECK(std::isfinite(meta.duration_s) && std::isfinite(meta.cycle_s));
    FUZZ_CHECK(std::isfinite(meta.prop_rpm) && std::isfinite(meta.prop_diameter_m));
    FUZZ_CHECK(meta.sound_speed_mps > 1000.0 && meta.sound_speed_mps < 2000.0);
    for (double s : meta.can_slots_s) FUZZ_CHECK(std::isfinite(s));
  }
  for (int strict = 0; strict < 2; ++strict) {
    for (int dvl = 0; dvl < 2; ++dvl) {
      can_tools::Dive dive;
      std::string dive_error;
      std::vector<can_tools::SkippedRows> skipped;
      can_tools::ReadOptions opt;
      opt.strict = strict != 0;
      const bool dive_ok = can_tools::readDive(dir, dvl != 0, opt, &dive, &skipped, &dive_error);
      FUZZ_CHECK(dive_ok == ok);
      if (dive_ok) {
        FUZZ_CHECK(sameMeta(dive.meta, meta) && skipped.empty());
        FUZZ_CHECK(dive.has_dvl() == (dvl != 0) && dive.owtt.rows() == 2);
      } else {
        FUZZ_CHECK(dive_error == error);
      }
    }
  }
  return 0;
}
