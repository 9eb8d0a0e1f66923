/**
 * @file json.h
 * @brief One-line JSON rendering of parsed sentences (decode_log output format).
 *
 * Field names carry their unit (`depth_m`, `heading_deg`, `speed_mps`). Angles are printed in
 * degrees for people; everything else is SI. Absent optional fields are printed as null, and
 * no NaN or infinity is ever printed (marine_io::JsonObject).
 */
#pragma once

#include <optional>
#include <string>

#include "iver3_interface/protocol/messages.h"
#include "iver3_interface/protocol/uvc_log.h"

namespace iver3_interface {
namespace protocol {

/**
 * @brief Render a parse result as decode_log prints it.
 * @param r parse result (ok or not).
 * @param stamp_s receive time when the input line was timestamped (s), printed as "t".
 */
std::string toJson(const ParseResult& r, const std::optional<double>& stamp_s);

/** @brief Render one UVC log sample ("sentence": "UVCLOG"). */
std::string toJson(const UvcLogSample& s);

}  // namespace protocol
}  // namespace iver3_interface
