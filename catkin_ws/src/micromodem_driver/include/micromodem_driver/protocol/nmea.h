/**
 * @file nmea.h
 * @brief Micro-Modem sentences on top of marine_io's framing (ROS-free): the identifier rule
 * and the split into talker, type and fields.
 *
 * The modem speaks `$TTSSS,f1,f2,...*hh\r\n`: talker `CC` (host to modem), `CA`/`SN` (modem to
 * host). Checksum, framing and the error names are marine_io's (marine_io/nmea.h).
 */
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "marine_io/nmea.h"

namespace micromodem_driver {
namespace protocol {

/// One split, checksum-verified sentence.
struct NmeaSentence {
  std::string talker;               ///< first two identifier characters, e.g. "CA"
  std::string type;                 ///< rest of the identifier, e.g. "CST"
  std::vector<std::string> fields;  ///< fields after the identifier, field 1 is fields[0]
  bool had_checksum = false;        ///< whether `*hh` was present on the wire

  /// Full identifier, e.g. "CACST".
  std::string id() const { return talker + type; }
};

/**
 * @brief Unframe, verify and split one line (without its CR/LF).
 * @param line one line; leading/trailing whitespace is ignored
 * @param out filled on success
 * @param require_checksum when true a line without `*hh` is rejected
 * @param max_line_length longest accepted line (bytes)
 * @return kOk on success; a marine_io framing error, or kBadIdentifier when the identifier is
 *         not 5-8 upper-case letters (talker 2 + type >= 3; WHOI uses nothing else)
 */
marine_io::FrameError parseNmea(const std::string& line, NmeaSentence* out,
                                bool require_checksum = true,
                                std::size_t max_line_length = marine_io::kDefaultMaxLineLength);

/// Build `$ID,f1,...*hh` (no CR/LF) from an identifier and fields.
std::string buildNmea(const std::string& id, const std::vector<std::string>& fields);

}  // namespace protocol
}  // namespace micromodem_driver
