/**
 * @file time_util.h
 * @brief UTC time helpers for modem timestamps (ROS-free). All times are double seconds since
 * the Unix epoch, UTC; leap seconds are not represented (the modem clock does not show them).
 */
#pragma once

#include <cstdint>
#include <string>

namespace micromodem_driver {
namespace protocol {

/// Broken-down UTC time.
struct CivilTime {
  int year = 1970;
  int month = 1;        ///< 1-12
  int day = 1;          ///< 1-31
  int hour = 0;         ///< 0-23
  int minute = 0;       ///< 0-59
  double second = 0.0;  ///< [0, 60)
};

/// Seconds in one UTC day.
constexpr double kSecondsPerDay = 86400.0;

/// Civil date-time to epoch seconds (UTC). No range checks.
double civilToEpoch(const CivilTime& c);

/// Epoch seconds to civil time; seconds rounded to whole microseconds.
CivilTime epochToCivil(double epoch_sec);

/// True when the fields form a real calendar date and time of day.
bool isValidCivil(const CivilTime& c);

/// UTC midnight at or before @p epoch_sec (s).
double startOfDay(double epoch_sec);

/// Parse `hhmmss[.s...]` to seconds of day [0, 86400). False on bad syntax or range.
bool parseHhmmss(const std::string& s, double* sec_of_day);

/// Parse `YYYYMMDD` to epoch seconds at UTC midnight.
bool parseYyyymmdd(const std::string& s, double* epoch_sec);

/// Parse `YYYYMMDDhhmmss[.ffffff]` (CACST v6+ TOA) to epoch seconds.
bool parseCompactDateTime(const std::string& s, double* epoch_sec);

/// Parse ISO-8601 `YYYY-MM-DDThh:mm:ss[.fff][Z]` (CCTMS/CATMQ) to epoch seconds.
bool parseIso8601(const std::string& s, double* epoch_sec);

/// Format seconds of day of @p epoch_sec as `hhmmss` plus @p decimals fractional digits.
std::string formatHhmmss(double epoch_sec, int decimals);

/// Format as `YYYYMMDD`.
std::string formatYyyymmdd(double epoch_sec);

/// Format as `YYYYMMDDhhmmss.ffffff` (6 fractional digits, as pyacomms expects).
std::string formatCompactDateTime(double epoch_sec);

/// Format as `YYYY-MM-DDThh:mm:ssZ` (whole seconds, truncated).
std::string formatIso8601(double epoch_sec);

/**
 * @brief Attach a date to a time of day, choosing the day that puts it nearest @p ref_epoch.
 * @param sec_of_day seconds since UTC midnight
 * @param ref_epoch a time known to be within 12 h of the answer (s, UTC epoch)
 * @return epoch seconds; handles a UTC day rollover between the event and @p ref_epoch
 */
double resolveTimeOfDay(double sec_of_day, double ref_epoch);

}  // namespace protocol
}  // namespace micromodem_driver
