/**
 * @file line_framer.h
 * @brief Reassembles `$` lines from a byte stream that splits or merges them arbitrarily
 * (ROS-free).
 */
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "marine_io/nmea.h"

namespace marine_io {

/** Counters of a LineFramer. Every byte that is not handed out lands in exactly one of them. */
struct FramerStats {
  uint64_t bytes = 0;            ///< bytes fed in
  uint64_t lines = 0;            ///< complete lines handed out
  uint64_t garbage_bytes = 0;    ///< bytes outside any '$' line (CR and LF not counted), dropped
  uint64_t restarted_lines = 0;  ///< lines cut short by a '$' before their line end, dropped
  uint64_t overflow_lines = 0;   ///< lines dropped for exceeding the maximum length
};

/**
 * @brief Turns bytes into candidate lines.
 *
 * A line starts at '$' and ends at CR or LF (the Micro-Modem ends lines with CR, sometimes
 * CR LF; the UVC with CR LF). A '$' in the middle of a line restarts it: on a noisy link a lost
 * line end must not glue two sentences into one, and neither device sends '$' inside a field.
 * Bytes before the first '$' of a line are garbage. The framer does not judge the content of a
 * line: unframe() does (control bytes, checksum).
 */
class LineFramer {
 public:
  /** @param max_line_length longest line handed out (bytes, '$' included, CR/LF excluded). */
  explicit LineFramer(std::size_t max_line_length = kDefaultMaxLineLength)
      : max_len_(max_line_length) {}

  /**
   * @brief Feed received bytes.
   * @param data @p n bytes as read from the transport, anything at all.
   * @param out complete lines (starting with '$', no line end) are appended here.
   */
  void push(const char* data, std::size_t n, std::vector<std::string>* out);

  /** Drop any partial line (after a reconnect the tail of the old stream is meaningless). */
  void reset();

  const FramerStats& stats() const { return stats_; }
  std::size_t maxLineLength() const { return max_len_; }

 private:
  std::size_t max_len_;
  std::string buf_;
  bool in_line_ = false;
  bool overflow_ = false;
  FramerStats stats_;
};

}  // namespace marine_io
