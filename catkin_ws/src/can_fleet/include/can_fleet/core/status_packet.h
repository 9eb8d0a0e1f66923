/**
 * @file status_packet.h
 * @brief The vehicle status packet, layout version 1: one vehicle's estimate, its uncertainty
 * and its health in one 32-byte rate-0 FH-FSK frame (protocols.md B.3). ROS-free.
 *
 * Byte layout, resolutions and the rules below: docs/can_fleet_status_packet.md.
 *
 * - Position is east/north (m) in the ENU `map` frame, i.e. the local tangent plane at an
 *   origin both ends are configured with; it is not carried in the packet.
 * - Time is the UTC millisecond of the day the estimate refers to; the receiver takes the day
 *   that puts it nearest its own clock (resolveTimeOfDay), so it is unambiguous while the
 *   estimate is less than 12 h old.
 * - A value that is not finite is never written as a number: its valid flag is cleared and its
 *   bytes are 0. A value beyond its field's range is saturated and flagged in `clamped`
 *   (ClampFlags), except the position, which is then sent as not valid (a saturated position
 *   would be a wrong one) with kClampPosition set.
 */
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace can_fleet {
namespace core {

/// One packet is exactly one rate-0 frame (bytes).
constexpr std::size_t kStatusPacketSize = 32;
/// First byte of every status packet (the CAN packet's is 0xCA).
constexpr uint8_t kStatusPacketMagic = 0xC5;
/// Layout version this library writes and reads.
constexpr uint8_t kStatusPacketVersion = 1;

/// Wire resolutions, the quantisation step of each field.
constexpr double kPositionStepM = 0.1;  ///< east, north
constexpr double kSigmaStepM = 0.01;    ///< ellipse semi-axes
constexpr double kOrientationStepRad = 3.14159265358979323846 / 256.0;
constexpr double kDepthStepM = 0.02;
constexpr double kHeadingStepRad = 2.0 * 3.14159265358979323846 / 65536.0;
constexpr double kSpeedStepMps = 0.02;
constexpr double kTimeStepS = 0.001;
constexpr double kSecondsPerDay = 86400.0;
/// Largest |east|, |north| a packet carries (m): a signed 24-bit count of kPositionStepM.
constexpr double kPositionMaxM = 8388607 * kPositionStepM;
constexpr double kSigmaMaxM = 65535 * kSigmaStepM;  ///< semi-axes beyond are saturated (m)
constexpr double kDepthMinM = -32768 * kDepthStepM;
constexpr double kDepthMaxM = 32767 * kDepthStepM;
constexpr double kSpeedMaxMps = 255 * kSpeedStepMps;

/// Which estimator produced the report (can_msgs/NavStatus.estimator).
enum class Estimator : uint8_t {
  kUnknown = 0,
  kCanDyn = 1,
  kCanKin = 2,
  kCanKinDvl = 3,
  kCanDynDvl = 4,
  kDeadReckoning = 5,
};
/// NavStatus's name of @p e ("can_dyn", ..., "dr"; "unknown").
const char* estimatorName(Estimator e);
/// The estimator named @p name; kUnknown for any other name.
Estimator estimatorFromName(const std::string& name);

/// The frontseat (UVC) mode of $OSI field 2 (protocols.md A.4).
enum class HelmMode : uint8_t {
  kUnknown = 0,        ///< no frontseat status received
  kNormal = 1,         ///< N
  kStopped = 2,        ///< S
  kParking = 3,        ///< P
  kManual = 4,         ///< M
  kManualParking = 5,  ///< mP
  kServo = 6,          ///< A
  kMission = 7,        ///< W
  kOther = 15,         ///< a code not listed in A.4
};
/// The UVC code of @p m ("N", ..., "mP"), "" for kUnknown, "?" for kOther.
const char* helmModeCode(HelmMode m);
/// Stable snake_case name ("normal", "manual_parking", ...).
const char* helmModeName(HelmMode m);
/// The mode of a UVC code; "" -> kUnknown, an unlisted code -> kOther.
HelmMode helmModeFromCode(const std::string& code);

/// Fault byte: the UVC error/safety code of $OSI field 8 (protocols.md A.4).
constexpr uint8_t kFaultNone = 0;       ///< "N"
constexpr uint8_t kFaultOther = 254;    ///< a code not listed in A.4
constexpr uint8_t kFaultUnknown = 255;  ///< no frontseat status received
/// The fault byte of a UVC error code ("N" -> 0, "Sop" -> 1, ..., "" -> kFaultUnknown).
uint8_t faultFromCode(const std::string& code);
/// The UVC code of a fault byte ("N", "Sle", ...), "" for kFaultUnknown, "?" for kFaultOther
/// and for bytes no code has.
const char* faultCode(uint8_t fault);

/// Bits of StatusReport::clamped: which values the encoder saturated.
enum ClampFlags : uint8_t {
  kClampPosition = 0x01,  ///< |east| or |north| beyond kPositionMaxM: position sent as not valid
  kClampSigma = 0x02,     ///< a semi-axis beyond kSigmaMaxM
  kClampDepth = 0x04,     ///< depth outside [kDepthMinM, kDepthMaxM]
  kClampSpeed = 0x08,     ///< speed beyond kSpeedMaxMps
  kClampBattery = 0x10,   ///< battery outside [0, 100] %
};

/// Battery byte meaning "not reported".
constexpr int kBatteryUnknown = -1;

/// One status report, in the units the cores use.
struct StatusReport {
  double time_s = 0.0;  ///< UTC epoch time the estimate refers to (s)
  bool position_valid = false;
  double east_m = 0.0, north_m = 0.0;  ///< map frame (ENU at the shared origin), m
  bool ellipse_valid = false;
  double sigma_major_m = 0.0, sigma_minor_m = 0.0;  ///< horizontal 1-sigma semi-axes (m)
  double orientation_rad = 0.0;  ///< major axis, ENU, counter-clockwise from east, [0, pi)
  bool depth_valid = false;
  double depth_m = 0.0;  ///< positive down (m)
  bool heading_valid = false;
  double heading_rad = 0.0;  ///< NED, clockwise from north, [0, 2 pi)
  bool speed_valid = false;
  double speed_mps = 0.0;  ///< horizontal speed over ground (m/s, >= 0)
  Estimator estimator = Estimator::kUnknown;
  bool initialized = false;
  bool diverged = false;
  /// Ranges the filter used and rejected since it started, modulo 256 on the wire: the
  /// receiver's difference of two reports is the count between them whatever the reports it
  /// missed, as long as fewer than 256 ranges came in between (rangesSince).
  uint32_t ranges_used = 0;
  uint32_t ranges_rejected = 0;
  HelmMode helm = HelmMode::kUnknown;
  bool backseat_commanding = false;
  int battery_percent = kBatteryUnknown;  ///< 0-100 (%), kBatteryUnknown when not reported
  uint8_t fault = kFaultUnknown;          ///< faultFromCode()
  uint8_t seq = 0;                        ///< increments per report, wraps
  uint8_t clamped = 0;                    ///< ClampFlags (set by the encoder)
};

/// Why a packet was refused (decode) or could not be written (encode).
enum class StatusError {
  kNone = 0,
  kTruncated,  ///< fewer than kStatusPacketSize bytes
  kOversize,   ///< more than kStatusPacketSize bytes
  kMagic,      ///< first byte is not kStatusPacketMagic: not a status packet
  kVersion,    ///< a layout version this library does not read
  kCrc,        ///< CRC mismatch
  kRange,      ///< CRC-valid but a field out of its range (time of day, minor > major)
  kBadTime,    ///< encode: the report's time is not finite or negative
};
/// Stable snake_case name ("truncated", "crc", ...).
const char* statusErrorName(StatusError e);

/// CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, not reflected); "123456789" gives 0x29B1.
uint16_t crc16(const uint8_t* data, std::size_t n);

using StatusBytes = std::array<uint8_t, kStatusPacketSize>;

/**
 * @brief Write @p r as one packet, rounding each value to its step.
 * @param out the packet; unchanged on an error
 * @param clamped when not null, the ClampFlags the encoder applied
 * @return kNone, or kBadTime
 */
StatusError encodeStatus(const StatusReport& r, StatusBytes* out, uint8_t* clamped = nullptr);

/**
 * @brief Check and read one packet.
 * @param reference_time_s the receiver's UTC epoch time (s), to resolve the day of the packet's
 *        time of day (resolveTimeOfDay)
 * @param out filled on success only
 * @return kNone, or the first check that failed: size, magic, version, CRC, ranges
 */
StatusError decodeStatus(const uint8_t* data, std::size_t n, double reference_time_s,
                         StatusReport* out);

/// Ranges counted between two reports whose counters (modulo 256) are @p earlier and @p later.
inline uint32_t rangesSince(uint32_t earlier, uint32_t later) {
  return (later - earlier) & 0xFFu;
}

/**
 * @brief The UTC epoch time (s) whose time of day is @p time_of_day_s and which lies nearest
 * @p reference_time_s (at most 12 h away).
 */
double resolveTimeOfDay(double time_of_day_s, double reference_time_s);

}  // namespace core
}  // namespace can_fleet
