/**
 * @file sound_speed.h
 * @brief Sound speed in seawater and sound-speed profiles (ROS-free).
 *
 * The equations (Mackenzie 1981; UNESCO = Chen & Millero 1977 with Saunders 1981 depth to
 * pressure) are the ones micromodem_driver's OWTT code used, moved here so that there is one
 * copy; check values: modeling_notes.md section 5. A profile is sound speed against depth; a
 * one-way travel time becomes a range through its harmonic mean between the two depths
 * (straight ray: adequate for the shallow, short ranges of single-beacon navigation).
 *
 * Nothing here throws or logs: the parser and loader return false and a message naming the
 * file, line and column, and they accept arbitrary bytes (fuzzed, fuzz/fuzz_sound_speed.cpp).
 */
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace marine_io {

/// Mackenzie (1981) nine-term sound speed (m/s). @param t_c temperature (degC), @param s_psu
/// practical salinity, @param depth_m depth (m, positive down). Valid 2-30 degC, 25-40, 0-8000 m.
double soundSpeedMackenzie(double t_c, double s_psu, double depth_m);

/// UNESCO (Chen & Millero 1977, Fofonoff & Millard 1983) sound speed (m/s). @param s_psu
/// practical salinity, @param t68_c temperature, IPTS-68 (degC), @param p_dbar sea pressure
/// (dbar). Valid 0-40 degC, 0-40, 0-10000 dbar.
double soundSpeedUnesco(double s_psu, double t68_c, double p_dbar);

/// Saunders (1981) sea pressure (dbar) at @p depth_m (m, positive down) and latitude
/// @p lat_deg (WGS-84 degrees). Depths beyond the formula's reach give its maximum, never NaN.
double depthToPressureDbar(double depth_m, double lat_deg);

/// UNESCO sound speed (m/s) from @p t90_c (ITS-90 degC; T68 = 1.00024 T90), @p s_psu,
/// @p depth_m (m, positive down) at latitude @p lat_deg (degrees).
double soundSpeedUnescoDepth(double t90_c, double s_psu, double depth_m, double lat_deg);

/// Limits every profile obeys (makeSoundSpeedProfile, parseSoundSpeedProfile).
constexpr double kMaxProfileDepthM = 12000.0;     ///< deepest sample (m); Challenger Deep ~10.9 km
constexpr double kMinSoundSpeedMps = 1300.0;      ///< below any seawater (fresh ice water ~1400)
constexpr double kMaxSoundSpeedMps = 1800.0;      ///< above any seawater (UNESCO max ~1760)
constexpr double kMinProfileTemperatureC = -2.0;  ///< seawater freezes near -1.9 degC
constexpr double kMaxProfileTemperatureC = 40.0;  ///< UNESCO's range
constexpr double kMaxProfileSalinityPsu = 42.0;   ///< Red Sea brines reach ~41
constexpr std::size_t kMaxProfileSamples = 100000;
constexpr std::size_t kMaxProfileLineLength = 4096;  ///< characters, without the line end

/// A sound-speed profile: sound speed (m/s) at strictly increasing depths (m, positive down).
struct SoundSpeedProfile {
  std::vector<double> depth_m;
  std::vector<double> sound_speed_mps;
  std::string source;  ///< where it came from, for logs: a file path, "param", "topic"
};

/**
 * @brief Validates and builds a profile from samples (depth strictly increasing, finite, within
 * [0, 12000] m; speeds finite within [1300, 1800] m/s; at least one sample, at most 100000).
 *
 * @param depth_m sample depths (m, positive down)
 * @param c_mps sound speed at each depth (m/s), as many as @p depth_m
 * @param out on success the profile, with an empty `source` (the caller names it); untouched on
 *        failure
 * @param error on failure the reason, naming the sample index
 */
bool makeSoundSpeedProfile(const std::vector<double>& depth_m, const std::vector<double>& c_mps,
                           SoundSpeedProfile* out, std::string* error);

/**
 * @brief Parses CSV text into a profile.
 *
 * The first non-comment line is a header naming the columns, in any order, either
 * `depth_m,sound_speed_mps` or `depth_m,temperature_c,salinity_psu`; when both forms are
 * present, `sound_speed_mps` (a measured speed) is used. Other columns are ignored. Every row
 * has as many fields as the header; fields are strict decimal numbers (spaces around them
 * allowed; no quoting, no NaN/Inf/hex). Lines starting with '#' and blank lines are skipped;
 * CRLF line ends and a UTF-8 byte-order mark are tolerated. T/S rows become sound speed with
 * UNESCO at @p lat_deg, T taken as ITS-90. Rows must also meet kMaxProfileLineLength and
 * kMaxProfileSamples and the temperature and salinity limits above.
 *
 * @param csv_text the file's bytes (any bytes: never throws)
 * @param lat_deg latitude (WGS-84 degrees, [-90, 90]) for depth to pressure
 * @param out on success the profile, with an empty `source`; untouched on failure
 * @param error on failure "line N: ..." naming the column or the missing header column
 */
bool parseSoundSpeedProfile(const std::string& csv_text, double lat_deg, SoundSpeedProfile* out,
                            std::string* error);

/// Reads the file at @p path (at most 64 MiB) and parses it as parseSoundSpeedProfile() does;
/// `source` is @p path and the error starts with it. @param lat_deg latitude (degrees).
bool loadSoundSpeedProfile(const std::string& path, double lat_deg, SoundSpeedProfile* out,
                           std::string* error);

/**
 * @brief Harmonic-mean (straight-ray effective) sound speed (m/s) between two depths.
 *
 * |z2 - z1| / integral of dz / c(z), with c linear in depth between samples and held constant
 * beyond the first and last sample; the integral is exact per segment, so the result is a true
 * travel-time average. When z1 == z2 (within 1e-6 m), c at that depth. The result always lies
 * within the profile's speeds over [z1, z2].
 *
 * @param p a profile from makeSoundSpeedProfile() or the readers
 * @param z1_m, z2_m depths (m, positive down), either order, may lie beyond the samples
 * @return NaN for an empty profile or non-finite depths
 */
double harmonicMeanSoundSpeed(const SoundSpeedProfile& p, double z1_m, double z2_m);

/// c (m/s) at @p depth_m (m, positive down): linear between samples, constant beyond the ends;
/// NaN for an empty profile or a non-finite depth.
double soundSpeedAt(const SoundSpeedProfile& p, double depth_m);

}  // namespace marine_io
