/**
 * @file log_line.h
 * @brief The timestamped sentence log format, one rule for every reader (ROS-free).
 *
 * A log holds one record a line: `<UTC epoch seconds> <sentence>`, or a bare `<sentence>`.
 * The replay transports and both decode_log tools read it through parseLogLine(), so they
 * agree on every line of a file:
 * - surrounding spaces, tabs, CR and LF are ignored; an empty line is kBlank;
 * - a line starting with '#' is kComment;
 * - a line starting with a digit must start with a time stamp: a strict decimal number of
 *   seconds in [0, kMaxStampSec], then spaces or tabs, then the sentence; anything else
 *   ("12x3 $CACYC", a stamp with nothing after it) is kBadStamp;
 * - any other line is a sentence without a stamp (kSentence, no stamp_s); whether it is a
 *   valid sentence is for the protocol parser to say.
 */
#pragma once

#include <optional>
#include <string>

namespace marine_io {

/** Latest accepted stamp (s): 2201-05-02, far beyond any log, well inside a double's range. */
constexpr double kMaxStampSec = 7.3e9;

/** One parsed log line. */
struct LogLine {
  enum class Kind {
    kBlank,     ///< nothing but whitespace
    kComment,   ///< starts with '#'
    kSentence,  ///< a record: text, with or without stamp_s
    kBadStamp,  ///< starts with a digit but not with a valid stamp and a sentence
  };
  Kind kind = Kind::kBlank;
  std::optional<double> stamp_s;  ///< UTC epoch (s), when the record is stamped
  std::string text;               ///< the sentence (trimmed); the whole line for kBadStamp
};

/** @brief Classify and split one line of a log (see the file comment for the rule). */
LogLine parseLogLine(const std::string& line);

/**
 * @brief Write one record in the format parseLogLine() reads.
 * @param stamp_s UTC epoch (s), printed with microseconds.
 * @param sentence the line without its line end.
 * @return "<stamp> <sentence>" without a line end.
 */
std::string formatLogLine(double stamp_s, const std::string& sentence);

}  // namespace marine_io
