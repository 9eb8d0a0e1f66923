/**
 * @file civil_time.h
 * @brief UTC calendar helpers and the wall clock (ROS-free).
 *
 * All times are double seconds since the Unix epoch, UTC, proleptic Gregorian calendar. Leap
 * seconds are not represented: neither the modem clock nor the UVC shows them.
 */
#pragma once

#include <cstdint>

namespace marine_io {

/** Seconds in one UTC day. */
constexpr double kSecondsPerDay = 86400.0;

/** Broken-down UTC time. */
struct CivilTime {
  int year = 1970;
  int month = 1;        ///< 1-12
  int day = 1;          ///< 1-31
  int hour = 0;         ///< 0-23
  int minute = 0;       ///< 0-59
  double second = 0.0;  ///< [0, 60)
};

/**
 * @brief Days since 1970-01-01 of a date (negative before it). No range checks.
 * @param month 1-12. @param day 1-31.
 */
int64_t daysFromCivil(int64_t year, int month, int day);

/** @brief The date @p days days after 1970-01-01 (inverse of daysFromCivil). */
void civilFromDays(int64_t days, int* year, int* month, int* day);

/** @brief Civil date-time to epoch seconds (UTC). No range checks. */
double civilToEpoch(const CivilTime& c);

/** @brief Epoch seconds to civil time; seconds rounded to whole microseconds. */
CivilTime epochToCivil(double epoch_s);

/** @return whether the fields form a real date in 1970-2200 and a time of day. */
bool isValidCivil(const CivilTime& c);

/** @return UTC midnight at or before @p epoch_s (s). */
double startOfDay(double epoch_s);

/**
 * @brief Attach a date to a time of day, choosing the day that puts it nearest @p ref_epoch.
 * @param sec_of_day seconds since UTC midnight.
 * @param ref_epoch a time known to be within 12 h of the answer (s, UTC epoch).
 * @return epoch seconds; handles a UTC day rollover between the event and @p ref_epoch.
 */
double resolveTimeOfDay(double sec_of_day, double ref_epoch);

/** @return the system (wall) clock, UTC epoch (s). */
double wallNow();

}  // namespace marine_io
