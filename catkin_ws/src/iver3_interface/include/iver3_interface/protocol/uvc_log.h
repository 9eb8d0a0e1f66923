/**
 * @file uvc_log.h
 * @brief Reader for UVC mission logs (semicolon-separated, one header row).
 *
 * Column order changes between UVC versions, so columns are found by header name only. Depth
 * columns carry their unit in the name ("DFS Depth (m)"); older UVC versions without "(m)" log
 * feet, which is the rule used here when the header does not say.
 */
#pragma once

#include <cstddef>
#include <istream>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace iver3_interface {
namespace protocol {

/** One row in SI units. Absent or unparsable cells are empty optionals. */
struct UvcLogSample {
  std::optional<double> stamp_s;      ///< UTC epoch (s), from Date + Time (+ utc_offset)
  std::optional<double> lat_deg;      ///< (deg)
  std::optional<double> lon_deg;      ///< (deg)
  std::optional<double> heading_rad;  ///< true heading, NED, clockwise from north (rad)
  std::optional<double> pitch_rad;    ///< nose-up positive (rad)
  std::optional<double> roll_rad;     ///< starboard-down positive (rad)
  std::optional<double> depth_m;      ///< depth from surface (m, positive down)
  std::optional<double> altitude_m;   ///< height above bottom (m)
  std::optional<double> speed_mps;    ///< vehicle speed (m/s)
  std::optional<double> fin_pitch_r;  ///< raw, unit unknown [?]
  std::optional<double> fin_pitch_l;  ///< raw, unit unknown [?]
  std::optional<double> fin_yaw_t;    ///< raw, unit unknown [?]
  std::optional<double> fin_yaw_b;    ///< raw, unit unknown [?]
  std::optional<double> motor_cmd;    ///< raw
  std::string vehicle_state;          ///< raw code
  std::string error_state;            ///< A.4 code
};

/** Reader options. */
struct UvcLogOptions {
  /** Seconds to add to the logged clock to get UTC; UVC logs carry no zone [?]. */
  double utc_offset_s = 0.0;
};

/** Streaming reader. */
class UvcLogReader {
 public:
  explicit UvcLogReader(const UvcLogOptions& opts = UvcLogOptions()) : opts_(opts) {}

  /**
   * @brief Read the header row.
   * @return false (with error()) on a missing or empty header.
   */
  bool readHeader(std::istream& in);

  /**
   * @brief Read the next data row.
   * @param out filled on success.
   * @return false at end of file. Malformed rows are skipped and counted, never fatal.
   */
  bool next(std::istream& in, UvcLogSample* out);

  /** @return the column index of @p name (exact header spelling, trimmed), or -1. */
  int column(const std::string& name) const;
  /** Raw cells of the last row read. */
  const std::vector<std::string>& cells() const { return cells_; }
  /** Rows skipped because their cell count did not match the header. */
  std::size_t badRows() const { return bad_rows_; }
  const std::string& error() const { return error_; }

  /**
   * @brief Parse a UVC date and time into UTC epoch seconds (before utc_offset).
   * @param date "m/d/Y" (2- or 4-digit year).
   * @param time "H:M:S[.ff]" optionally followed by " AM"/" PM" (UVC 2.x).
   */
  static std::optional<double> parseDateTime(const std::string& date, const std::string& time);

 private:
  const std::string* cell(const std::string& name) const;
  std::optional<double> num(const std::string& name) const;

  UvcLogOptions opts_;
  std::map<std::string, int> columns_;
  std::vector<std::string> cells_;
  std::size_t bad_rows_ = 0;
  std::string error_;
};

}  // namespace protocol
}  // namespace iver3_interface
