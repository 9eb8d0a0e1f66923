#ifndef CAN_TOOLS_DATASET_H
#define CAN_TOOLS_DATASET_H

/// @file
/// Reader for the benchmark dives in data/dives/ (see its FORMAT.md). Each file is checked:
/// required columns present, time strictly sorted, at least one row, no NaN. A file that fails
/// is an error with its name and line; nothing is silently dropped. Units are converted to SI
/// and radians here, so the rest of the tools never see degrees or rpm.

#include <map>
#include <string>
#include <vector>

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

/// Reads a CSV file with a header line. @param required columns that must exist; the first one
/// is the time column and must be strictly increasing (or non-decreasing when allow_equal_time).
/// @return false with *error set on any problem.
bool readCsv(const std::string& path, const std::vector<std::string>& required, Table* table,
             std::string* error, bool allow_equal_time = false);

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
  Table actuators;    ///< t, fin_top/bottom/port/stbd (rad), prop (rad/s)
  Table ahrs;         ///< t, roll, pitch, heading (rad)
  Table depth;        ///< t, depth_m
  Table dvl;          ///< t, u, v, w (m/s), altitude_m; empty unless requested
  Table vehicle_gps;  ///< t, lat_deg, lon_deg
  Table ship_gps;     ///< t, lat_deg, lon_deg
  Table owtt;         ///< toa, tol, src, dest, travel_time_s, ship_*, range_rate_mps
  bool has_dvl() const { return dvl.rows() > 0; }
};

/// Reads a dive folder's meta.json. @return false with *error when missing or malformed.
bool readDiveMeta(const std::string& dir, DiveMeta* meta, std::string* error);

/// Reads a dive. @param with_dvl read vehicle_dvl.csv (required then); when false the file is
/// never opened, so a "no DVL" estimator works with it absent.
bool readDive(const std::string& dir, bool with_dvl, Dive* dive, std::string* error);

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

#endif  // CAN_TOOLS_DATASET_H
