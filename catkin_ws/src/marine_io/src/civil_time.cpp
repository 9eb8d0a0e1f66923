#include "marine_io/civil_time.h"

#include <chrono>
#include <cmath>

namespace marine_io {

// Howard Hinnant's days_from_civil / civil_from_days algorithms (public domain description).
int64_t daysFromCivil(int64_t y, int month, int day) {
  const unsigned m = static_cast<unsigned>(month);
  const unsigned d = static_cast<unsigned>(day);
  y -= m <= 2;
  const int64_t era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m > 2 ? m - 3 : m + 9) + 2) / 5 + d - 1;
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
  const int64_t days = daysFromCivil(c.year, c.month, c.day);
  return static_cast<double>(days) * kSecondsPerDay + c.hour * 3600.0 + c.minute * 60.0 + c.second;
}

CivilTime epochToCivil(double epoch_s) {
  // Integer microseconds, so that x.9999996 does not print as second 60.
  const int64_t us = std::llround(epoch_s * 1e6);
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

double startOfDay(double epoch_s) {
  return std::floor(epoch_s / kSecondsPerDay) * kSecondsPerDay;
}

double resolveTimeOfDay(double sec_of_day, double ref_epoch) {
  double t = startOfDay(ref_epoch) + sec_of_day;
  if (t - ref_epoch > kSecondsPerDay / 2) t -= kSecondsPerDay;
  if (ref_epoch - t > kSecondsPerDay / 2) t += kSecondsPerDay;
  return t;
}

double wallNow() {
  using namespace std::chrono;
  return duration_cast<duration<double>>(system_clock::now().time_since_epoch()).count();
}

}  // namespace marine_io
