/**
 * @file messages.h
 * @brief Typed Remote Helm sentences: parse and serialize, both directions.
 *
 * Units inside are SI (m, m/s, rad, s) except geodetic latitude/longitude, which stay in
 * decimal degrees (`*_deg`). Angles from the UVC are NED/FRD: heading clockwise from true north,
 * pitch positive nose-up, roll positive starboard-down. Wire units (knots, feet, degrees) exist
 * only inside messages.cpp. Every unit that protocols.md marks uncertain is a field of
 * ProtocolOptions, so it can be changed from configuration.
 */
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "iver3_interface/protocol/units.h"

namespace iver3_interface {
namespace protocol {

/** Wire units and version switches. Defaults follow protocols.md Part A. */
struct ProtocolOptions {
  /** Remote Helm major version. Decides $OMS depth units and $OSI fields 16+ (A.5). */
  int remote_helm_version = 5;
  /** Metres per unit of $OSI field 9 (altimeter). Feet for RH <= 4 [OK]; RH 5 unconfirmed [?]. */
  double osi_altitude_unit_m = kFootToM;
  /** Metres per unit of $OSI field 15 (depth from surface). goby reads feet, also on RH 5 [~]. */
  double osi_depth_unit_m = kFootToM;
  /** Metres per unit of the `D` item of the $C line. Feet on UVC 4.x [OK]. */
  double compass_depth_unit_m = kFootToM;
  /** Metres per unit of $OMW depths; unset = same rule as $OMS (the likely case, [~]/[?]). */
  std::optional<double> omw_depth_unit_m;
  /** Checksum required on input. Off: lines without '*hh' pass (they are counted). */
  bool require_checksum = false;

  /** Metres per unit of the $OMS depth field: feet below RH 5, metres from RH 5 on [OK]. */
  double omsDepthUnitM() const { return remote_helm_version >= 5 ? 1.0 : kFootToM; }
  /** Metres per unit of $OMW depth fields. */
  double omwDepthUnitM() const { return omw_depth_unit_m ? *omw_depth_unit_m : omsDepthUnitM(); }
};

/** Which sentence a line holds. */
enum class SentenceType {
  kUnknown,
  kOsi,
  kCompass,
  kAck,
  kOpi,
  kGprmc,
  kOsd,
  kOms,
  kOmp,
  kOjw,
  kOmw,
  kOmstart,
  kOmstop,
  kOpos,
};

/** @return the name used in logs and decode_log JSON: "OSI", "C", "ACK", "OMS", ... */
const char* sentenceTypeName(SentenceType t);

/** $OSI vehicle state (A.2.1). */
struct Osi {
  std::array<uint8_t, 4> fins_raw{{128, 128, 128, 128}};  ///< yaw-top, yaw-bottom, pitch-left,
                                                          ///< pitch-right counts (0-255)
  uint8_t motor_raw = 128;                                ///< motor counts (0-255), 128 = stop [~]
  std::string mode;                       ///< A.4 mode code ("N", "S", "P", "M", "mP", "A", "W")
  int next_wp = 0;                        ///< next waypoint index as sent (0-based [~])
  double lat_deg = 0.0;                   ///< WGS-84 latitude (deg)
  double lon_deg = 0.0;                   ///< WGS-84 longitude (deg)
  double speed_mps = 0.0;                 ///< speed (m/s); wire: knots
  std::optional<double> dist_to_wp_m;     ///< distance to next waypoint (m) [~]
  std::string error;                      ///< A.4 error code, "N" = none
  std::optional<double> altitude_m;       ///< height above bottom (m); wire unit configurable
  std::optional<double> park_time_s;      ///< park time (s); wire has one unknown prefix character
  std::optional<double> magdec_rad;       ///< magnetic declination (rad, east positive)
  std::string mission;                    ///< current mission name
  std::optional<double> mission_time;     ///< remaining mission time, unit unknown [?] (raw value)
  double heading_rad = 0.0;               ///< true heading, NED, clockwise from north (rad)
  double depth_m = 0.0;                   ///< corrected depth from surface, positive down (m)
  std::optional<double> battery_pct;      ///< RH >= 5 field 16 (%)
  std::optional<std::string> srp_active;  ///< RH <= 4 field 16, RH >= 5 field 17 (raw flag)
};

/** $C compass/attitude relay (A.2.2). Angles NED/FRD. */
struct Compass {
  double heading_rad = 0.0;       ///< compass heading, clockwise from north (rad) [magnetic ~]
  double pitch_rad = 0.0;         ///< pitch, nose-up positive (rad)
  double roll_rad = 0.0;          ///< roll, starboard-down positive (rad)
  std::optional<double> temp_c;   ///< board temperature (deg C)
  std::optional<double> depth_m;  ///< depth, positive down (m); wire unit configurable
};

/** $ACK command acknowledgement (A.2.4). */
struct Ack {
  int msg_type = 0;                ///< acknowledged command code (ackTypeName)
  int status = 0;                  ///< 0 = no error, 1 = error
  int err_num = 0;                 ///< error code (ackErrorName), 0 when OK
  std::vector<std::string> extra;  ///< fields 4+ ($ORWSET replies), raw
};

/** $OPI power report (A.2.3). */
struct Opi {
  double battery_pct = 0.0;  ///< remaining (%)
  double capacity_wh = 0.0;  ///< remaining capacity (Wh)
  double power_w = 0.0;      ///< charge or discharge power (W)
  double voltage_v = 0.0;    ///< (V)
  double current_a = 0.0;    ///< positive while charging (A)
  double time_s = 0.0;       ///< time until full or empty (s); wire: minutes
  char state = 'D';          ///< 'C' charging, 'D' discharging, 'F' fault
  int leak = 0;              ///< 0 none, 1 leak
};

/** $GPRMC (A.2.5). Optional fields are empty on the wire while there is no fix. */
struct Gprmc {
  bool valid = false;                ///< status 'A'
  std::optional<double> utc_s;       ///< fix time, UTC epoch (s), when time and date are present
  std::optional<double> lat_deg;     ///< WGS-84 (deg, north positive)
  std::optional<double> lon_deg;     ///< WGS-84 (deg, east positive)
  std::optional<double> speed_mps;   ///< speed over ground (m/s); wire: knots
  std::optional<double> track_rad;   ///< course over ground, clockwise from true north (rad)
  std::optional<double> magvar_rad;  ///< magnetic variation, east positive (rad)
};

/** $OSD data request: which replies the UVC should send (A.3). */
struct OsdRequest {
  bool gps = true;      ///< 'G' -> $GPRMC
  bool compass = true;  ///< 'C' -> $C
  bool state = true;    ///< 'S' -> $OSI
  bool power = true;    ///< 'P' -> $OPI
  bool ysi = false;     ///< 'Y' -> sonde [~]
  bool dvl = false;     ///< 'D' -> $DVL [~]
};

/** $OMS Normal-mode set-points. */
struct OmsCommand {
  double heading_rad = 0.0;    ///< true heading, NED, clockwise from north (rad)
  double depth_m = 0.0;        ///< depth, positive down (m); wire unit from remote_helm_version
  double max_pitch_rad = 0.0;  ///< largest pitch the UVC may use to reach depth (rad, >= 0)
  double speed_mps = 0.0;      ///< (m/s); wire: knots
  int timeout_s = 5;           ///< UVC drops the set-points after this (s, 0-120)
};

/** $OMP primitive actuator command: raw counts (128 = neutral [~]). */
struct OmpCommand {
  std::array<uint8_t, 4> fins_raw{{128, 128, 128, 128}};  ///< yaw-top, yaw-bottom, pitch-left,
                                                          ///< pitch-right
  uint8_t motor_raw = 128;                                ///< motor counts
  std::string field2 = "00";  ///< meaning unknown [?]; PeRL always sends "00"
  int timeout_s = 5;          ///< (s, 0-120)
};

/** $OJW jump to waypoint. */
struct OjwCommand {
  int waypoint = 0;  ///< 0-999
};

/** $OMW add waypoint (or STOP). */
struct OmwCommand {
  bool stop = false;               ///< "$OMW,STOP": all other fields ignored
  bool clear = false;              ///< drop existing waypoints first
  double lat_deg = 0.0;            ///< (deg)
  double lon_deg = 0.0;            ///< (deg)
  double depth1_m = 0.0;           ///< > 0 depth below surface, < 0 height above bottom (m)
  std::optional<double> depth2_m;  ///< second depth for undulating (m)
  double max_pitch_rad = 0.0;      ///< (rad)
  double speed_mps = 0.0;          ///< (m/s)
  double park_time_s = 0.0;        ///< (s)
  std::string sensors;             ///< raw sensor field
};

/** $OMSTART start a mission. */
struct OmstartCommand {
  bool ignore_gps = false;
  bool ignore_sounder = false;
  bool ignore_pressure_cal = false;
  int mission_type = 0;  ///< 0 normal, 1 SRP
  std::string mission_name;
  std::string srp_name;
};

/** $OMSTOP stop the mission. */
struct OmstopCommand {
  int flag = 0;  ///< always 0
};

/** $OPOS position update for the UVC dead reckoning. */
struct OposCommand {
  double lat_deg = 0.0;                 ///< (deg)
  double lon_deg = 0.0;                 ///< (deg)
  double speed_mps = 0.0;               ///< (m/s); wire: knots
  std::optional<double> conductivity;   ///< raw, optional
  std::optional<double> temperature_c;  ///< optional (deg C)
};

/** Any parsed sentence. */
using SentenceData =
    std::variant<std::monostate, Osi, Compass, Ack, Opi, Gprmc, OsdRequest, OmsCommand, OmpCommand,
                 OjwCommand, OmwCommand, OmstartCommand, OmstopCommand, OposCommand>;

/** Outcome of parsing one line. */
struct ParseResult {
  bool ok = false;
  SentenceType type = SentenceType::kUnknown;
  std::string error;  ///< stable reason when !ok, e.g. "checksum_mismatch", "osi_lat"
  bool had_checksum = false;
  SentenceData data;
};

/**
 * @brief Parse one received line (with '$', optional '*hh', optional CR LF).
 * @param line raw text.
 * @param opts wire units and version.
 * @return ok=false with an error for framing errors, unknown identifiers and bad fields.
 */
ParseResult parseLine(const std::string& line, const ProtocolOptions& opts);

/** @brief Parse an unframed body (no '$', no checksum). */
ParseResult parseBody(const std::string& body, const ProtocolOptions& opts);

/** @name Serializers: each returns a framed line "$...*hh" without a line end: the link that
 * writes it adds the CR LF (marine_io::LineLink::writeLine). */
///@{
std::string serialize(const Osi& m, const ProtocolOptions& opts);
std::string serialize(const Compass& m, const ProtocolOptions& opts);
std::string serialize(const Ack& m, const ProtocolOptions& opts);
std::string serialize(const Opi& m, const ProtocolOptions& opts);
/** @param m must hold utc_s for a meaningful time field. */
std::string serialize(const Gprmc& m, const ProtocolOptions& opts);
std::string serialize(const OsdRequest& m, const ProtocolOptions& opts);
/** Heading is wrapped to [0, 360) after rounding to tenths. */
std::string serialize(const OmsCommand& m, const ProtocolOptions& opts);
std::string serialize(const OmpCommand& m, const ProtocolOptions& opts);
std::string serialize(const OjwCommand& m, const ProtocolOptions& opts);
std::string serialize(const OmwCommand& m, const ProtocolOptions& opts);
std::string serialize(const OmstartCommand& m, const ProtocolOptions& opts);
std::string serialize(const OmstopCommand& m, const ProtocolOptions& opts);
std::string serialize(const OposCommand& m, const ProtocolOptions& opts);
///@}

/** $ACK msg_type code of a command sentence (OMS -> 9, ...), 0 for non-commands. */
int ackTypeOf(SentenceType t);
/** @return command name for an ACK msg_type ("OMS"), or "unknown". */
const char* ackTypeName(int msg_type);
/** @return description of an ACK err_num, or "unknown error". */
const char* ackErrorName(int err_num);
/** @return description of an A.4 error/safety code ("Sle" -> "leak"), or "unknown". */
const char* safetyErrorName(const std::string& code);

}  // namespace protocol
}  // namespace iver3_interface
