/**
 * @file time_util.h
 * @brief The modem's time formats (ROS-free): `hhmmss`, `YYYYMMDD`, compact and ISO-8601 date
 * times. All times are double seconds since the Unix epoch, UTC (marine_io/civil_time.h).
 */
#pragma once

#include <cstdint>
#include <string>

#include "marine_io/civil_time.h"

namespace micromodem_driver {
namespace protocol {

// The calendar itself is marine_io's; these names are part of the modem's time vocabulary.
using marine_io::CivilTime;
using marine_io::civilToEpoch;
using marine_io::epochToCivil;
using marine_io::isValidCivil;
using marine_io::kSecondsPerDay;
using marine_io::resolveTimeOfDay;
using marine_io::startOfDay;

/// Parse `hhmmss[.s...]` to seconds of day [0, 86400). False on bad syntax or range.
bool parseHhmmss(const std::string& s, double* sec_of_day);

/// Parse `YYYYMMDD` to epoch seconds at UTC midnight.
bool parseYyyymmdd(const std::string& s, double* epoch_s);

/// Parse `YYYYMMDDhhmmss[.ffffff]` (CACST v6+ TOA) to epoch seconds.
bool parseCompactDateTime(const std::string& s, double* epoch_s);

/// Parse ISO-8601 `YYYY-MM-DDThh:mm:ss[.fff][Z]` (CCTMS/CATMQ) to epoch seconds.
bool parseIso8601(const std::string& s, double* epoch_s);

/// Format seconds of day of @p epoch_s as `hhmmss` plus @p decimals fractional digits.
std::string formatHhmmss(double epoch_s, int decimals);

/// Format as `YYYYMMDD`.
std::string formatYyyymmdd(double epoch_s);

/// Format as `YYYYMMDDhhmmss.ffffff` (6 fractional digits, as pyacomms expects).
std::string formatCompactDateTime(double epoch_s);

/// Format as `YYYY-MM-DDThh:mm:ssZ` (whole seconds, truncated).
std::string formatIso8601(double epoch_s);

}  // namespace protocol
}  // namespace micromodem_driver
