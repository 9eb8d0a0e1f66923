/**
 * @file sentence.h
 * @brief Framing, checksum and field splitting for OceanServer Remote Helm sentences.
 *
 * Remote Helm lines look like NMEA (`$` + body + `*` + two hex digits + CR LF) but carry
 * identifiers of any length (`OSD`, `OMSTART`) and, for the compass relay, no commas at all
 * (`$C82.8P-3.89R-2.63T20.3D3.2*hh`). Nothing here assumes a 2+3 character NMEA address.
 */
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace iver3_interface {
namespace protocol {

/** Longest line accepted by the framer (bytes, without CR LF). Longer input is dropped. */
constexpr std::size_t kMaxLineLength = 512;

/**
 * @brief XOR of every byte of @p body.
 * @param body the characters strictly between `$` and `*`.
 * @return the checksum byte.
 */
uint8_t checksum(const std::string& body);

/**
 * @brief Frame a sentence body for transmission.
 * @param body sentence without `$`, checksum and line end, e.g. "OSD,G,C,S,P,,,,".
 * @return "$" + body + "*HH\r\n" with an upper-case hex checksum.
 */
std::string frame(const std::string& body);

/** Why a line could not be unframed. */
enum class FrameError {
  kOk = 0,
  kEmpty,             ///< nothing but whitespace
  kNoDollar,          ///< does not start with '$'
  kTooLong,           ///< longer than kMaxLineLength
  kBadChecksumField,  ///< '*' not followed by exactly two hex digits
  kChecksumMismatch,  ///< checksum present and wrong
  kMissingChecksum,   ///< no '*hh' and a checksum was required
  kBadCharacter,      ///< control or non-ASCII byte inside the body
};

/** @return a short, stable name for @p e ("checksum_mismatch", ...), used in logs and JSON. */
const char* frameErrorName(FrameError e);

/** Result of unframing one line. */
struct Unframed {
  FrameError error = FrameError::kOk;
  std::string body;           ///< characters between '$' and '*' (or line end)
  bool had_checksum = false;  ///< true when '*hh' was present (and, if kOk, correct)
};

/**
 * @brief Strip `$`, verify the checksum and line end.
 * @param line one line; surrounding whitespace and CR/LF are ignored.
 * @param require_checksum when true, a line without '*hh' is refused (kMissingChecksum).
 */
Unframed unframe(const std::string& line, bool require_checksum);

/**
 * @brief Split @p body on commas, keeping empty fields ("A,,B" gives "A", "", "B").
 * @return field 0 is the identifier.
 */
std::vector<std::string> splitFields(const std::string& body, char sep = ',');

/** @return @p s without leading and trailing spaces, tabs, CR and LF. */
std::string trim(const std::string& s);

/**
 * @brief Strict decimal parse: the whole string must be a finite number.
 * @return the value, or nullopt for empty, partial ("12abc"), NaN or infinite input.
 */
std::optional<double> parseDouble(const std::string& s);

/** @brief Strict integer parse (base 10, whole string, fits in long). */
std::optional<long> parseInt(const std::string& s);

/**
 * @brief Split a line of a timestamped sentence file: "<UTC epoch seconds> <sentence>".
 *
 * This is the replay and decode_log format (see README). A line without a leading number is
 * returned whole with no stamp, so bare sentence files work too.
 * @param line one line.
 * @param stamp_sec set to the leading time (s) when present, else reset.
 * @return the sentence part.
 */
std::string splitTimestamped(const std::string& line, std::optional<double>* stamp_sec);

/**
 * @brief Reassembles lines from a byte stream that may split or merge them arbitrarily.
 *
 * Lines end at LF or CR. A '$' in the middle of a line restarts it, because on a noisy link a
 * lost line end must not glue two sentences into one. Bytes before the first '$' are counted as
 * garbage and dropped.
 */
class LineFramer {
 public:
  /**
   * @brief Feed received bytes.
   * @param data bytes as read from the transport.
   * @param n number of bytes.
   * @param out complete lines (starting with '$', no line end) are appended here.
   */
  void push(const char* data, std::size_t n, std::vector<std::string>* out);

  /** Drop any partial line (after a reconnect the tail of the old stream is meaningless). */
  void reset() {
    buf_.clear();
    in_line_ = false;
  }

  /** Bytes discarded outside any '$' line. */
  std::size_t garbageBytes() const { return garbage_bytes_; }
  /** Lines dropped for exceeding kMaxLineLength. */
  std::size_t overflowLines() const { return overflow_lines_; }
  /** Lines restarted by an unexpected '$'. */
  std::size_t restartedLines() const { return restarted_lines_; }

 private:
  std::string buf_;
  bool in_line_ = false;
  bool overflow_ = false;
  std::size_t garbage_bytes_ = 0;
  std::size_t overflow_lines_ = 0;
  std::size_t restarted_lines_ = 0;
};

}  // namespace protocol
}  // namespace iver3_interface
