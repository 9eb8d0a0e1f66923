/**
 * @file nmea.h
 * @brief `$...*hh` sentence framing shared by the marine drivers: checksum, hex digits, framing
 * and unframing with one set of error names (ROS-free).
 *
 * Both the OceanServer Remote Helm link and the WHOI Micro-Modem speak NMEA-0183-style lines:
 * `$` + body + `*` + two hex digits + CR LF, the checksum being the XOR of every byte strictly
 * between `$` and `*` (protocols.md A.0, B.0). Nothing here assumes the NMEA 2+3 character
 * address: Remote Helm identifiers have any length and its compass line has no commas, so the
 * identifier rule belongs to each protocol.
 */
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace marine_io {

/** Longest line (bytes, without CR LF) accepted by default by the framer and unframe(). A
 * Micro-Modem $CARXD of a 256-byte frame is 512 hex digits plus its header, so 512 is too few. */
constexpr std::size_t kDefaultMaxLineLength = 1024;

/** The line end both devices use on output and accept on input. */
constexpr const char* kCrLf = "\r\n";

/**
 * @brief XOR of every byte of @p body.
 * @param body the characters strictly between `$` and `*`.
 */
uint8_t checksum(const std::string& body);

/**
 * @brief Frame a sentence body.
 * @param body sentence without `$`, checksum and line end, e.g. "OSD,G,C,S,P,,,,".
 * @return "$" + body + "*HH" with an upper-case hex checksum, no line end.
 */
std::string frame(const std::string& body);

/** Why a line is not a well-framed sentence. One list for every protocol. */
enum class FrameError {
  kOk = 0,
  kEmpty,             ///< nothing but whitespace
  kNoDollar,          ///< does not start with '$'
  kTooLong,           ///< longer than the maximum line length
  kBadChecksumField,  ///< '*' not followed by exactly two hex digits
  kChecksumMismatch,  ///< checksum present and wrong
  kMissingChecksum,   ///< no '*hh' and a checksum was required
  kBadCharacter,      ///< control or non-ASCII byte, or a second '$', inside the sentence
  kBadIdentifier,     ///< identifier refused by the protocol's own rule (never from unframe())
};

/**
 * @return a short, stable snake_case name for @p e ("checksum_mismatch", "too_long", ...), the
 * one used in logs, diagnostics keys and decode_log JSON by every driver.
 */
const char* frameErrorName(FrameError e);

/** Result of unframe(). */
struct Unframed {
  FrameError error = FrameError::kOk;
  std::string body;           ///< characters between '$' and '*' (or the line end)
  bool had_checksum = false;  ///< '*hh' was present (and, when kOk, correct)
};

/**
 * @brief Strip `$`, verify the checksum.
 * @param line one line; surrounding spaces, tabs, CR and LF are ignored.
 * @param require_checksum when true, a line without '*hh' is refused (kMissingChecksum).
 * @param max_line_length longest accepted line (bytes, after trimming).
 */
Unframed unframe(const std::string& line, bool require_checksum,
                 std::size_t max_line_length = kDefaultMaxLineLength);

/** @return the value of hex digit @p c (either case), or -1. */
int hexValue(char c);

/** @return upper-case hex of @p n bytes at @p data (two digits a byte). */
std::string toHex(const uint8_t* data, std::size_t n);
/** @return upper-case hex of @p data. */
std::string toHex(const std::vector<uint8_t>& data);

/**
 * @brief Parse hex text (either case).
 * @return false on an odd length or a non-hex digit (then @p out is unspecified).
 */
bool fromHex(const std::string& hex, std::vector<uint8_t>* out);

}  // namespace marine_io
