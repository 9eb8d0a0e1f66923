#include "micromodem_driver/protocol/time_util.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace micromodem_driver {
namespace protocol {

namespace {

bool allDigits(const std::string& s, std::size_t b, std::size_t n) {
  if (b + n > s.size()) return false;
  for (std::size_t i = b; i < b + n; ++i) {
    if (!std::isdigit(static_cast<unsigned char>(s[i]))) return false;
  }
  return true;
}

int num(const std::string& s, std::size_t b, std::size_t n) {
  return std::atoi(s.substr(b, n).c_str());
}

// Parses ".ddd" (or nothing) at @p b to a fraction of a second.
bool parseFraction(const std::string& s, std::size_t b, double* frac) {
  *frac = 0.0;
  if (b == s.size()) return true;
  if (s[b] != '.') return false;
  if (b + 1 == s.size()) return true;
  if (!allDigits(s, b + 1, s.size() - b - 1) || s.size() - b - 1 > 9) return false;
  *frac = std::atof(("0" + s.substr(b)).c_str());
  return true;
}

}  // namespace

bool parseHhmmss(const std::string& s, double* sec_of_day) {
  if (!allDigits(s, 0, 6)) return false;
  const int h = num(s, 0, 2);
  const int m = num(s, 2, 2);
  const int sec = num(s, 4, 2);
  double frac = 0.0;
  if (!parseFraction(s, 6, &frac)) return false;
  if (h > 23 || m > 59 || sec > 59) return false;
  *sec_of_day = h * 3600.0 + m * 60.0 + sec + frac;
  return true;
}

bool parseYyyymmdd(const std::string& s, double* epoch_s) {
  if (s.size() != 8 || !allDigits(s, 0, 8)) return false;
  CivilTime c;
  c.year = num(s, 0, 4);
  c.month = num(s, 4, 2);
  c.day = num(s, 6, 2);
  if (!isValidCivil(c)) return false;
  *epoch_s = civilToEpoch(c);
  return true;
}

bool parseCompactDateTime(const std::string& s, double* epoch_s) {
  if (!allDigits(s, 0, 14)) return false;
  double midnight = 0.0;
  double sod = 0.0;
  if (!parseYyyymmdd(s.substr(0, 8), &midnight)) return false;
  if (!parseHhmmss(s.substr(8), &sod)) return false;
  *epoch_s = midnight + sod;
  return true;
}

bool parseIso8601(const std::string& in, double* epoch_s) {
  std::string s = in;
  if (!s.empty() && (s.back() == 'Z' || s.back() == 'z')) s.pop_back();
  if (s.size() < 19 || !allDigits(s, 0, 4) || s[4] != '-' || !allDigits(s, 5, 2) || s[7] != '-' ||
      !allDigits(s, 8, 2) || (s[10] != 'T' && s[10] != ' ') || !allDigits(s, 11, 2) ||
      s[13] != ':' || !allDigits(s, 14, 2) || s[16] != ':' || !allDigits(s, 17, 2)) {
    return false;
  }
  CivilTime c;
  c.year = num(s, 0, 4);
  c.month = num(s, 5, 2);
  c.day = num(s, 8, 2);
  c.hour = num(s, 11, 2);
  c.minute = num(s, 14, 2);
  double frac = 0.0;
  if (!parseFraction(s, 19, &frac)) return false;
  c.second = num(s, 17, 2) + frac;
  if (!isValidCivil(c)) return false;
  *epoch_s = civilToEpoch(c);
  return true;
}

std::string formatHhmmss(double epoch_s, int decimals) {
  // Integer microseconds avoid printing x.999999 for a value stored as x+1 - 1 ulp.
  const int64_t us_per_day = 86400LL * 1000000LL;
  int64_t rem = std::llround(epoch_s * 1e6) % us_per_day;
  if (rem < 0) rem += us_per_day;
  const int64_t sec = rem / 1000000;
  const int64_t frac_us = rem % 1000000;
  const int h = static_cast<int>(sec / 3600);
  const int m = static_cast<int>((sec % 3600) / 60);
  const int s = static_cast<int>(sec % 60);
  char buf[48];
  if (decimals <= 0) {
    std::snprintf(buf, sizeof(buf), "%02d%02d%02d", h, m, s);
  } else {
    if (decimals > 6) decimals = 6;
    int64_t div = 1;
    for (int k = decimals; k < 6; ++k) div *= 10;
    // Truncate so the printed time never runs ahead of the true one.
    std::snprintf(buf, sizeof(buf), "%02d%02d%02d.%0*lld", h, m, s, decimals,
                  static_cast<long long>(frac_us / div));
  }
  return buf;
}

std::string formatYyyymmdd(double epoch_s) {
  const CivilTime c = epochToCivil(epoch_s);
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%04d%02d%02d", c.year, c.month, c.day);
  return buf;
}

std::string formatCompactDateTime(double epoch_s) {
  return formatYyyymmdd(epoch_s) + formatHhmmss(epoch_s, 6);
}

std::string formatIso8601(double epoch_s) {
  const CivilTime c = epochToCivil(std::floor(epoch_s));
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%04d-%02d-%02dT%02d:%02d:%02dZ", c.year, c.month, c.day, c.hour,
                c.minute, static_cast<int>(c.second));
  return buf;
}

}  // namespace protocol
}  // namespace micromodem_driver
