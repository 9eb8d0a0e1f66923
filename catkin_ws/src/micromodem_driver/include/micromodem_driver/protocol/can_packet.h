/**
 * @file can_packet.h
 * @brief CAN packet, layout version 1: the ship's time of launch and position in one 64-byte
 * PSK frame (ROS-free). The byte layout is documented in the package README.
 */
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace micromodem_driver {
namespace protocol {

/// Size of one CAN packet: exactly one rate-1 PSK frame (B.3).
constexpr std::size_t kCanPacketSize = 64;
/// First byte of every CAN packet.
constexpr uint8_t kCanPacketMagic = 0xCA;
/// Layout version this library writes.
constexpr uint8_t kCanPacketVersion = 1;

/// Flag bits in CanPacket::flags.
enum CanFlags : uint8_t {
  kFlagPositionValid = 0x01,  ///< lat/lon are from a valid GPS fix
  kFlagPpsSynced = 0x02,      ///< ship modem clock disciplined by PPS
  kFlagUtcGood = 0x04,        ///< ship modem clock set to UTC
  kFlagTolMeasured = 0x08,    ///< TOL taken from a measured $CAXST rather than predicted
  kFlagDepthValid = 0x10,     ///< transducer depth is known
};

/// Decoded content of one CAN packet.
struct CanPacket {
  uint8_t version = kCanPacketVersion;
  uint8_t src = 0;            ///< acoustic id of the sender (the ship modem)
  uint8_t flags = 0;          ///< CanFlags
  uint8_t clock_mode = 0;     ///< sender modem clock mode as reported by its modem (B.2)
  uint16_t seq = 0;           ///< increments per packet sent, wraps at 65535
  int64_t tol_us = 0;         ///< time of launch, microseconds since the Unix epoch (UTC)
  int32_t lat_e7 = 0;         ///< ship transducer latitude, WGS-84, 1e-7 deg
  int32_t lon_e7 = 0;         ///< ship transducer longitude, WGS-84, 1e-7 deg
  int32_t depth_mm = 0;       ///< ship transducer depth, positive down, mm
  uint16_t pos_sigma_cm = 0;  ///< 1-sigma horizontal position error, cm (0 = unknown)

  /// TOL as double seconds since the epoch (UTC).
  double tolSec() const { return static_cast<double>(tol_us) * 1e-6; }
  double latDeg() const { return lat_e7 * 1e-7; }    ///< deg
  double lonDeg() const { return lon_e7 * 1e-7; }    ///< deg
  double depthM() const { return depth_mm * 1e-3; }  ///< m, positive down
};

/// Why decodeCanPacket() refused a frame.
enum class CanError { kNone = 0, kSize, kMagic, kVersion, kCrc, kRange };

/// Stable name of a CanError.
const char* canErrorName(CanError e);

/// CRC-32 (IEEE 802.3, reflected, init and xorout 0xFFFFFFFF); "123456789" gives 0xCBF43926.
uint32_t crc32(const uint8_t* data, std::size_t n);

/// Serialize to exactly kCanPacketSize bytes (little-endian fields, CRC in the last 4 bytes).
std::vector<uint8_t> encodeCanPacket(const CanPacket& p);

/**
 * @brief Validate and decode one frame.
 * @param bytes received frame; must be exactly kCanPacketSize bytes
 * @param out filled on success
 * @return kNone, or the first check that failed (size, magic, version, CRC, value ranges)
 */
CanError decodeCanPacket(const std::vector<uint8_t>& bytes, CanPacket* out);

/**
 * @brief Build a packet from double-valued inputs, rounding to the wire resolution.
 * @param tol_s time of launch, UTC epoch seconds
 * @param lat_deg latitude, deg (WGS-84), @param lon_deg longitude, deg
 * @param depth_m transducer depth, m, positive down
 */
CanPacket makeCanPacket(uint8_t src, uint16_t seq, double tol_s, double lat_deg, double lon_deg,
                        double depth_m, uint8_t flags, uint8_t clock_mode);

}  // namespace protocol
}  // namespace micromodem_driver
