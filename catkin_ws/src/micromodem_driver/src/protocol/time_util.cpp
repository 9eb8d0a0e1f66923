#include "micromodem_driver/protocol/time_util.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace micromodem_driver {
namespace protocol {

namespace {

// Howard Hinnant's days_from_civil: proleptic Gregorian, valid far beyond any modem date.
int64_t daysFromCivil(int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const int64_t era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<int64_t>(doe) - 719468;
}

void civilFromDays(int64_t z, int* y, int* m, int* d) {
  z += 719468;
  const int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const unsigned doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const int64_t yy = static_cast<int64_t>(yoe) + era * 400;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  *d = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  *m = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  *y = static_cast<int>(yy + (*m <= 2));
}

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

int64_t roundMicros(double epoch_sec) {
  return std::llround(epoch_sec * 1e6);
}

}  // namespace

bool isValidCivil(const CivilTime& c) {
  static const int kDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (c.year < 1970 || c.year > 2200 || c.month < 1 || c.month > 12) return false;
  const bool leap = (c.year % 4 == 0 && c.year % 100 != 0) || c.year % 400 == 0;
  const int dim = kDays[c.month - 1] + ((c.month == 2 && leap) ? 1 : 0);
  if (c.day < 1 || c.day > dim) return false;
  if (c.hour < 0 || c.hour > 23 || c.minute < 0 || c.minute > 59) return false;
  return c.second >= 0.0 && c.second < 60.0;
}

double civilToEpoch(const CivilTime& c) {
  const int64_t days =
      daysFromCivil(c.year, static_cast<unsigned>(c.month), static_cast<unsigned>(c.day));
  return static_cast<double>(days) * kSecondsPerDay + c.hour * 3600.0 + c.minute * 60.0 + c.second;
}

CivilTime epochToCivil(double epoch_sec) {
  const int64_t us = roundMicros(epoch_sec);
  const int64_t us_per_day = 86400LL * 1000000LL;
  int64_t days = us / us_per_day;
  int64_t rem = us % us_per_day;
  if (rem < 0) {
    rem += us_per_day;
    --days;
  }
  CivilTime c;
  civilFromDays(days, &c.year, &c.month, &c.day);
  const int64_t sec = rem / 1000000;
  c.hour = static_cast<int>(sec / 3600);
  c.minute = static_cast<int>((sec % 3600) / 60);
  c.second = static_cast<double>(sec % 60) + static_cast<double>(rem % 1000000) * 1e-6;
  return c;
}

double startOfDay(double epoch_sec) {
  return std::floor(epoch_sec / kSecondsPerDay) * kSecondsPerDay;
}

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

bool parseYyyymmdd(const std::string& s, double* epoch_sec) {
  if (s.size() != 8 || !allDigits(s, 0, 8)) return false;
  CivilTime c;
  c.year = num(s, 0, 4);
  c.month = num(s, 4, 2);
  c.day = num(s, 6, 2);
  if (!isValidCivil(c)) return false;
  *epoch_sec = civilToEpoch(c);
  return true;
}

bool parseCompactDateTime(const std::string& s, double* epoch_sec) {
  if (!allDigits(s, 0, 14)) return false;
  double midnight = 0.0;
  double sod = 0.0;
  if (!parseYyyymmdd(s.substr(0, 8), &midnight)) return false;
  if (!parseHhmmss(s.substr(8), &sod)) return false;
  *epoch_sec = midnight + sod;
  return true;
}

bool parseIso8601(const std::string& in, double* epoch_sec) {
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
  *epoch_sec = civilToEpoch(c);
  return true;
}

std::string formatHhmmss(double epoch_sec, int decimals) {
  // Integer microseconds avoid printing x.999999 for a value stored as x+1 - 1 ulp.
  const int64_t us_per_day = 86400LL * 1000000LL;
  int64_t rem = roundMicros(epoch_sec) % us_per_day;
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

std::string formatYyyymmdd(double epoch_sec) {
  const CivilTime c = epochToCivil(epoch_sec);
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%04d%02d%02d", c.year, c.month, c.day);
  return buf;
}

std::string formatCompactDateTime(double epoch_sec) {
  return formatYyyymmdd(epoch_sec) + formatHhmmss(epoch_sec, 6);
}

std::string formatIso8601(double epoch_sec) {
  const CivilTime c = epochToCivil(std::floor(epoch_sec));
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%04d-%02d-%02dT%02d:%02d:%02dZ", c.year, c.month, c.day, c.hour,
                c.minute, static_cast<int>(c.second));
  return buf;
}

double resolveTimeOfDay(double sec_of_day, double ref_epoch) {
  const double day0 = startOfDay(ref_epoch);
  double t = day0 + sec_of_day;
  if (t - ref_epoch > kSecondsPerDay / 2) t -= kSecondsPerDay;
  if (ref_epoch - t > kSecondsPerDay / 2) t += kSecondsPerDay;
  return t;
}

}  // namespace protocol
}  // namespace micromodem_driver
