/**
 * @file nmea.h
 * @brief NMEA-0183 style framing for the WHOI Micro-Modem serial link (ROS-free).
 *
 * The modem speaks `$TTSSS,f1,f2,...*hh\r\n`: talker `CC` (host to modem), `CA`/`SN` (modem to
 * host). The checksum is the XOR of every byte strictly between `$` and `*`, printed as two
 * upper-case hex digits (protocols.md B.0).
 */
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace micromodem_driver {
namespace protocol {

/// Why a line was rejected by the framer or the sentence splitter.
enum class FrameError {
  kNone = 0,
  kEmpty,          ///< nothing but whitespace
  kNoStart,        ///< no leading `$`
  kBadChecksum,    ///< checksum present but wrong
  kNoChecksum,     ///< checksum missing while required
  kMalformed,      ///< bad checksum syntax, bad identifier
  kOversize,       ///< longer than the configured maximum line length
  kBinaryGarbage,  ///< non-printable bytes inside the line
};

/// Human-readable name of a FrameError, stable for logs and JSON.
const char* frameErrorName(FrameError e);

/// One split, checksum-verified sentence.
struct NmeaSentence {
  std::string talker;               ///< first two identifier characters, e.g. "CA"
  std::string type;                 ///< rest of the identifier, e.g. "CST"
  std::vector<std::string> fields;  ///< fields after the identifier, field 1 is fields[0]
  bool had_checksum = false;        ///< whether `*hh` was present on the wire

  /// Full identifier, e.g. "CACST".
  std::string id() const { return talker + type; }
};

/// XOR checksum of @p body (the text strictly between `$` and `*`).
uint8_t nmeaChecksum(const std::string& body);

/**
 * @brief Split and verify one line (without its CR/LF).
 * @param line one line; leading/trailing whitespace is ignored
 * @param out filled on success
 * @param require_checksum when true a line without `*hh` is rejected
 * @return kNone on success
 */
FrameError parseNmea(const std::string& line, NmeaSentence* out, bool require_checksum = true);

/// Build `$ID,f1,...*hh` (no CR/LF) from an identifier and fields.
std::string buildNmea(const std::string& id, const std::vector<std::string>& fields);

/// Counters kept by LineFramer; every rejected line lands in exactly one counter.
struct FramerStats {
  uint64_t lines = 0;           ///< complete lines handed out
  uint64_t oversize = 0;        ///< lines dropped for exceeding the maximum length
  uint64_t binary_garbage = 0;  ///< lines dropped for non-printable bytes
  uint64_t partial = 0;         ///< text discarded because a new `$` started mid-line
  uint64_t bytes = 0;           ///< bytes fed in
};

/**
 * @brief Turns an arbitrary byte stream into candidate lines.
 *
 * Lines end at CR or LF (the modem uses CR, sometimes CR LF). A `$` in the middle of a line
 * restarts the line: the modem never sends `$` inside a field, so text before it is a partial
 * sentence (e.g. after a reconnect) and is discarded and counted.
 */
class LineFramer {
 public:
  /// @param max_line_length longest accepted line in bytes, excluding CR/LF
  explicit LineFramer(std::size_t max_line_length = 1024) : max_len_(max_line_length) {}

  /**
   * @brief Feed bytes; complete lines are appended to @p lines.
   * @param data pointer to @p n bytes, may contain anything
   */
  void feed(const char* data, std::size_t n, std::vector<std::string>* lines);

  /// Drop any partially assembled line (e.g. after a reconnect).
  void reset();

  const FramerStats& stats() const { return stats_; }

 private:
  void finishLine(std::vector<std::string>* lines);

  std::size_t max_len_;
  std::string buf_;
  bool overflow_ = false;
  bool garbage_ = false;
  FramerStats stats_;
};

}  // namespace protocol
}  // namespace micromodem_driver
