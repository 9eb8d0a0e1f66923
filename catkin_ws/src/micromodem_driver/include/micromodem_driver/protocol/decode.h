/**
 * @file decode.h
 * @brief Sentence to JSON, for decode_log and the pyacomms interop test (ROS-free).
 */
#pragma once

#include <string>

#include "marine_io/nmea.h"
#include "micromodem_driver/protocol/sentences.h"

namespace micromodem_driver {
namespace protocol {

/// Options of decodeLineToJson().
struct DecodeOptions {
  bool require_checksum = true;
  /// Date used for time-of-day-only fields when the line has no timestamp prefix: UTC epoch
  /// seconds of any instant that day, or a negative value for "unknown".
  double default_date_s = -1.0;
  std::size_t max_line_length = marine_io::kDefaultMaxLineLength;  ///< bytes; longer: "too_long"
};

/**
 * @brief Decode one log line to one JSON object (no trailing newline).
 *
 * The line is a record of the timestamped log format (marine_io/log_line.h): an NMEA sentence
 * or `<UTC epoch seconds> <sentence>`; a bad stamp gives error "bad_timestamp", a blank line
 * "empty", a comment "comment". Output always has `ok`; on success `sentence` (e.g. "CACST") and
 * the typed fields with pyacomms names; on failure `error`. A `$CARXD`/`$CCTXD` whose data is a
 * valid CAN packet v1 also gets a `can` object (seq, tol, lat, lon, depth, flags). Times are UTC
 * epoch seconds with 6 decimals; a time of day whose date is not known is given as seconds of day
 * with `<field>_date_unknown: true`.
 */
std::string decodeLineToJson(const std::string& line, const DecodeOptions& opt);

/// JSON object of one parsed sentence (without `ok`), times resolved against @p ref_s
/// (negative = unknown date).
std::string sentenceToJson(const Sentence& s, double ref_s);

}  // namespace protocol
}  // namespace micromodem_driver
