#pragma once

/// @file
/// Reader for the benchmark dives in data/dives/ (see its FORMAT.md). Units are converted to SI
/// and radians here, so the rest of the tools never see degrees or rpm.
///
/// Each file is checked. A *corrupt row* is one with a field that is not a number or not finite
/// (NaN, inf), with fewer or more fields than the header, or whose time is out of order (not
/// after the rows kept before it: backwards or a duplicate; equal times are allowed where a file
/// allows them). By default such rows are skipped and counted (SkippedRows), and the file is
/// refused only when it is unusable: missing, no header, a required column missing, no valid
/// row, or more than half of its data rows corrupt. Strict reading (the old behaviour) refuses
/// the file at its first corrupt row. A refusal names the file, the line and the reason. No
/// row with a non-finite value is ever kept.

#include <charconv>
#include <map>
#include <string>
#include <vector>

#include "marine_io/sound_speed.h"

namespace can_tools {

/// A CSV table: named columns of doubles.
struct Table {
  std::string path;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> data;  ///< data[column][row]
  size_t rows() const { return data.empty() ? 0 : data[0].size(); }
  /// Column by name; throws std::out_of_range (never for a validated column).
  const std::vector<double>& col(const std::string& name) const;
};

/// How corrupt rows are handled (see the file comment).
struct ReadOptions {
  /// Refuse a file at its first corrupt row instead of skipping it (the old behaviour).
  bool strict = false;
  /// A file with more than this share of its data rows corrupt is refused (0..1).
  double max_corrupt_fraction = 0.5;
};

/// What a lenient read skipped in one file.
struct SkippedRows {
  std::string path;
  size_t rows = 0;          ///< data rows in the file (blank lines are not rows)
  size_t skipped = 0;       ///< corrupt rows skipped
  size_t first_line = 0;    ///< line number (1 = the header) of the first skipped row
  std::string first_why;    ///< why that row was skipped
  size_t not_a_number = 0;  ///< rows with a field that is not a number (text, empty)
  size_t not_finite = 0;    ///< rows with a NaN or infinite field
  size_t wrong_fields = 0;  ///< rows with fewer or more fields than the header
  size_t time_order = 0;    ///< rows out of time order (backwards, duplicate, or ahead)
  /// "PATH: skipped N of M rows (...); first at line L: WHY".
  std::string describe() const;
};

/// Parses a number as std::from_chars(first, last, *value) does (general format), with the same
/// value bit for bit and the same end: plain decimals ("-12.3456", "1513004400.000000") whose
/// digits fit 2^53 and with at most 22 after the point take a fast path (one correctly rounded
/// division of two exact doubles); everything else goes to std::from_chars.
std::from_chars_result parseNumber(const char* first, const char* last, double* value);

/// Reads a CSV file with a header line. @param required columns that must exist; the first one
/// is the time column and must be strictly increasing (or non-decreasing when allow_equal_time).
/// Strict: any corrupt row is an error (this overload is always strict).
/// @return false with *error set on any problem.
bool readCsv(const std::string& path, const std::vector<std::string>& required, Table* table,
             std::string* error, bool allow_equal_time = false);

/// The same, with corrupt rows handled as opt says. Out of order rows: the rows kept are the
/// longest run of rows (in file order) whose times increase, the earliest such run when several
/// are as long; so one wrong time, ahead or behind, costs one row and not the rows after it.
/// @param skipped what was skipped (may be null); skipped->skipped is 0 for a clean file.
bool readCsv(const std::string& path, const std::vector<std::string>& required,
             const ReadOptions& opt, Table* table, SkippedRows* skipped, std::string* error,
             bool allow_equal_time = false);

/// meta.json fields the tools use.
struct DiveMeta {
  std::string name;
  double origin_lat_deg = 0.0;
  double origin_lon_deg = 0.0;
  double sound_speed_mps = 1500.0;
  double ship_transducer_depth_m = 1.0;
  double start_utc = 0.0;
  double duration_s = 0.0;
  std::vector<double> can_slots_s;  ///< ship->AUV CAN slots within the TDMA cycle (s)
  double cycle_s = 30.0;
  double prop_rpm = 0.0;         ///< mission propeller command (rpm)
  double prop_diameter_m = 0.0;  ///< vehicle.prop_diameter_m; 0 when not given (m)
};

/// What a dive folder holds. Optional files that are absent leave their table empty.
struct Dive {
  std::string dir;
  DiveMeta meta;
  /// t, fin_{top,bottom,port,stbd}_rad, prop_rad_s: the file's *_deg and prop_rpm, converted
  /// and renamed for what they hold.
  Table actuators;
  Table ahrs;         ///< t, heading_rad, pitch_rad, roll_rad (the file's *_deg, converted)
  Table depth;        ///< t, depth_m
  Table dvl;          ///< t, u, v, w (m/s), altitude_m; empty unless requested
  Table vehicle_gps;  ///< t, lat_deg, lon_deg
  Table ship_gps;     ///< t, lat_deg, lon_deg
  Table owtt;         ///< toa, tol, src, dest, travel_time_s, ship_*, range_rate_mps
  /// sound_speed_profile.csv (optional): the water's speed by depth. Empty when the file is
  /// absent or unusable; then sound_speed_profile_error says why (empty when absent) and the
  /// ranges use meta.sound_speed_mps, with the wider prior of a constant speed.
  marine_io::SoundSpeedProfile sound_speed_profile;
  std::string sound_speed_profile_error;
  bool has_dvl() const { return dvl.rows() > 0; }
};

/// Reads a dive folder's meta.json. @return false with *error when missing or malformed.
bool readDiveMeta(const std::string& dir, DiveMeta* meta, std::string* error);

/// Reads a dive, strictly (any corrupt row is an error). @param with_dvl read vehicle_dvl.csv
/// (required then); when false the file is never opened, so a "no DVL" estimator works with it
/// absent.
bool readDive(const std::string& dir, bool with_dvl, Dive* dive, std::string* error);

/// Reads a dive with corrupt rows handled as opt says. @param skipped one entry per file that
/// had rows skipped (may be null), for the caller to warn about.
bool readDive(const std::string& dir, bool with_dvl, const ReadOptions& opt, Dive* dive,
              std::vector<SkippedRows>* skipped, std::string* error);

/// Ground truth (truth.csv), for scoring only.
bool readTruth(const std::string& dir, Table* truth, std::string* error);

/// Linear interpolation of column y of a time-sorted table at time t; false outside the range.
bool interpolate(const Table& table, const std::string& y, double t, double* value);

bool fileExists(const std::string& path);

/// Creates a folder and its parents (like mkdir -p). @return true when it exists afterwards.
bool makeDirs(const std::string& path);

/// Index of the last sample at or before t in a sorted time vector (0 before the first):
/// the zero-order hold the logged commands get.
size_t holdIndex(const std::vector<double>& times, double t);

}  // namespace can_tools
