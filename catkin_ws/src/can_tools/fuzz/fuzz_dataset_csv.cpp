// libFuzzer target: the dive CSV reader (readCsv, strict and lenient) and the number parser
// behind it (parseNumber). The input is one CSV file: it is written to a file in a temporary
// folder of this process and read with the columns of every file of a dive (FORMAT.md), so the
// header picks which ones get past the column check. Invariants:
//  - a table read has one column per header field, all of one length, every value finite, and
//    its time column increasing (non-decreasing where equal times are allowed);
//  - the lenient report adds up (skipped = the sum of its reasons, at most the allowed share);
//  - strict reading succeeds exactly when lenient reading succeeds with nothing skipped, and
//    then both give the same table, bit for bit;
//  - parseNumber agrees with std::from_chars on every field (value bit for bit, end, error).
// Built outside catkin by scripts/fuzz.sh (docs/fuzzing.md).
#include <unistd.h>

#include <charconv>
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

struct Spec {
  std::vector<std::string> required;
  bool allow_equal;
};

// Every file of a dive (can_tools/src/dataset.cpp readDive, readTruth), and no required column.
const std::vector<Spec>& specs() {
  static const std::vector<Spec> s = {
      {{"t", "fin_top_deg", "fin_bottom_deg", "fin_port_deg", "fin_stbd_deg", "prop_rpm"}, false},
      {{"t", "heading_deg", "pitch_deg", "roll_deg"}, false},
      {{"t", "depth_m"}, false},
      {{"t", "lat_deg", "lon_deg"}, false},
      {{"toa", "tol", "src", "dest", "travel_time_s", "ship_lat_deg", "ship_lon_deg",
        "ship_depth_m", "range_rate_mps"},
       true},
      {{"t", "u_mps", "v_mps", "w_mps"}, false},
      {{"t", "lat_deg", "lon_deg", "depth_m", "north_m", "east_m", "yaw_deg", "u_mps", "v_mps",
        "w_mps", "current_n_mps", "current_e_mps"},
       false},
      {{}, false},
      {{}, true},
  };
  return s;
}

bool sameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

bool sameTable(const can_tools::Table& a, const can_tools::Table& b) {
  if (a.columns != b.columns || a.data.size() != b.data.size()) return false;
  for (std::size_t c = 0; c < a.data.size(); ++c) {
    if (a.data[c].size() != b.data[c].size()) return false;
    for (std::size_t r = 0; r < a.data[c].size(); ++r)
      if (!sameBits(a.data[c][r], b.data[c][r])) return false;
  }
  return true;
}

void checkTable(const can_tools::Table& t, const Spec& s) {
  FUZZ_CHECK(!t.columns.empty() && t.data.size() == t.columns.size());
  const std::size_t rows = t.rows();
  FUZZ_CHECK(rows > 0);
  for (const auto& c : t.data) {
    FUZZ_CHECK(c.size() == rows);
    for (double v : c) FUZZ_CHECK(std::isfinite(v));
  }
  std::size_t time_col = 0;
  if (!s.required.empty()) {
    for (const auto& r : s.required) (void)t.col(r);  // throws when a required column is absent
    const auto& tc = t.col(s.required[0]);
    time_col = static_cast<std::size_t>(&tc - t.data.data());
  }
  const auto& tv = t.data[time_col];
  for (std::size_t i = 1; i < tv.size(); ++i)
    FUZZ_CHECK(s.allow_equal ? tv[i] >= tv[i - 1] : tv[i] > tv[i - 1]);
}

void checkReport(const can_tools::SkippedRows& r, const can_tools::Table& t, double max_fraction) {
  FUZZ_CHECK(r.skipped == r.not_a_number + r.not_finite + r.wrong_fields + r.time_order);
  FUZZ_CHECK(r.skipped <= r.rows && t.rows() == r.rows - r.skipped);
  FUZZ_CHECK(static_cast<double>(r.skipped) <= max_fraction * static_cast<double>(r.rows));
  if (r.skipped > 0) FUZZ_CHECK(r.first_line >= 2 && !r.first_why.empty());
  FUZZ_CHECK(!r.describe().empty());
}

// parseNumber promises from_chars's answer (dataset.h); check it on every field and on the
// whole input.
void checkNumbers(const char* p, const char* end) {
  const char* field = p;
  for (const char* q = p;; ++q) {
    if (q == end || *q == ',' || *q == '\n') {
      double a = -1.0, b = -1.0;
      const std::from_chars_result ra = can_tools::parseNumber(field, q, &a);
      const std::from_chars_result rb = std::from_chars(field, q, b);
      FUZZ_CHECK(ra.ec == rb.ec && ra.ptr == rb.ptr);
      if (ra.ec == std::errc()) FUZZ_CHECK(sameBits(a, b));
      if (q == end) break;
      field = q + 1;
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const char* text = reinterpret_cast<const char*>(data);
  checkNumbers(text, text + size);
  {
    double a = -1.0, b = -1.0;
    const auto ra = can_tools::parseNumber(text, text + size, &a);
    const auto rb = std::from_chars(text, text + size, b);
    FUZZ_CHECK(ra.ec == rb.ec && ra.ptr == rb.ptr);
    if (ra.ec == std::errc()) FUZZ_CHECK(sameBits(a, b));
  }

  const std::string path = fuzz_support::tempFile("in.csv");
  {
    // A new file each time: rewriting one in place (O_TRUNC) makes ext4 flush it on close
    // (auto_da_alloc), which costs more than the read.
    std::remove(path.c_str());
    std::ofstream out(path, std::ios::binary);
    out.write(text, static_cast<std::streamsize>(size));
    if (!out) std::abort();
  }
  for (const Spec& s : specs()) {
    can_tools::Table strict_table, lenient_table, all_table;
    std::string strict_error, lenient_error, all_error;
    const bool strict_ok =
        can_tools::readCsv(path, s.required, &strict_table, &strict_error, s.allow_equal);
    can_tools::ReadOptions lenient;
    can_tools::SkippedRows report;
    const bool lenient_ok = can_tools::readCsv(path, s.required, lenient, &lenient_table, &report,
                                               &lenient_error, s.allow_equal);
    FUZZ_CHECK(strict_ok || !strict_error.empty());
    FUZZ_CHECK(lenient_ok || !lenient_error.empty());
    if (lenient_ok) {
      checkTable(lenient_table, s);
      checkReport(report, lenient_table, lenient.max_corrupt_fraction);
    }
    FUZZ_CHECK(strict_ok == (lenient_ok && report.skipped == 0));
    if (strict_ok) {
      checkTable(strict_table, s);
      FUZZ_CHECK(sameTable(strict_table, lenient_table));
    }
    // Any share of corrupt rows accepted: succeeds whenever lenient did, keeping the same rows.
    can_tools::ReadOptions any;
    any.max_corrupt_fraction = 1.0;
    can_tools::SkippedRows any_report;
    const bool any_ok = can_tools::readCsv(path, s.required, any, &all_table, &any_report,
                                           &all_error, s.allow_equal);
    if (lenient_ok) FUZZ_CHECK(any_ok && sameTable(all_table, lenient_table));
    if (any_ok) {
      checkTable(all_table, s);
      checkReport(any_report, all_table, 1.0);
    }
  }
  return 0;
}
