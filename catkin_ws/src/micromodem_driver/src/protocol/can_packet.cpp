#include "micromodem_driver/protocol/can_packet.h"

#include <cmath>
#include <type_traits>

namespace micromodem_driver {
namespace protocol {

namespace {

// Byte offsets of the v1 layout (README "CAN packet v1").
enum Offset : std::size_t {
  kOffMagic = 0,
  kOffVersion = 1,
  kOffSrc = 2,
  kOffFlags = 3,
  kOffSeq = 4,
  kOffClock = 6,
  kOffTol = 8,
  kOffLat = 16,
  kOffLon = 20,
  kOffDepth = 24,
  kOffSigma = 28,
  kOffCrc = 60,
};

template <typename T>
void put(std::vector<uint8_t>* b, std::size_t off, T v) {
  using U = typename std::make_unsigned<T>::type;
  U u = static_cast<U>(v);
  for (std::size_t i = 0; i < sizeof(T); ++i) (*b)[off + i] = static_cast<uint8_t>(u >> (8 * i));
}

template <typename T>
T get(const std::vector<uint8_t>& b, std::size_t off) {
  using U = typename std::make_unsigned<T>::type;
  U u = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i)
    u |= static_cast<U>(static_cast<U>(b[off + i]) << (8 * i));
  return static_cast<T>(u);
}

}  // namespace

const char* canErrorName(CanError e) {
  switch (e) {
    case CanError::kNone:
      return "ok";
    case CanError::kSize:
      return "wrong size";
    case CanError::kMagic:
      return "bad magic";
    case CanError::kVersion:
      return "unsupported version";
    case CanError::kCrc:
      return "bad CRC";
    case CanError::kRange:
      return "value out of range";
  }
  return "unknown";
}

uint32_t crc32(const uint8_t* data, std::size_t n) {
  uint32_t crc = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    crc ^= data[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return crc ^ 0xFFFFFFFFu;
}

std::vector<uint8_t> encodeCanPacket(const CanPacket& p) {
  std::vector<uint8_t> b(kCanPacketSize, 0);
  b[kOffMagic] = kCanPacketMagic;
  b[kOffVersion] = p.version;
  b[kOffSrc] = p.src;
  b[kOffFlags] = p.flags;
  put<uint16_t>(&b, kOffSeq, p.seq);
  b[kOffClock] = p.clock_mode;
  put<int64_t>(&b, kOffTol, p.tol_us);
  put<int32_t>(&b, kOffLat, p.lat_e7);
  put<int32_t>(&b, kOffLon, p.lon_e7);
  put<int32_t>(&b, kOffDepth, p.depth_mm);
  put<uint16_t>(&b, kOffSigma, p.pos_sigma_cm);
  put<uint32_t>(&b, kOffCrc, crc32(b.data(), kOffCrc));
  return b;
}

CanError decodeCanPacket(const std::vector<uint8_t>& b, CanPacket* out) {
  if (b.size() != kCanPacketSize) return CanError::kSize;
  if (b[kOffMagic] != kCanPacketMagic) return CanError::kMagic;
  if (b[kOffVersion] != kCanPacketVersion) return CanError::kVersion;
  if (get<uint32_t>(b, kOffCrc) != crc32(b.data(), kOffCrc)) return CanError::kCrc;
  CanPacket p;
  p.version = b[kOffVersion];
  p.src = b[kOffSrc];
  p.flags = b[kOffFlags];
  p.seq = get<uint16_t>(b, kOffSeq);
  p.clock_mode = b[kOffClock];
  p.tol_us = get<int64_t>(b, kOffTol);
  p.lat_e7 = get<int32_t>(b, kOffLat);
  p.lon_e7 = get<int32_t>(b, kOffLon);
  p.depth_mm = get<int32_t>(b, kOffDepth);
  p.pos_sigma_cm = get<uint16_t>(b, kOffSigma);
  // A CRC-valid packet from a buggy sender must still not inject impossible values.
  const bool ok = p.lat_e7 >= -900000000 && p.lat_e7 <= 900000000 && p.lon_e7 >= -1800000000 &&
                  p.lon_e7 <= 1800000000 && p.tol_us > 0 && p.tol_us < 7258118400000000LL &&
                  p.depth_mm > -100000 && p.depth_mm < 11000000;
  if (!ok) return CanError::kRange;
  *out = p;
  return CanError::kNone;
}

CanPacket makeCanPacket(uint8_t src, uint16_t seq, double tol_s, double lat_deg, double lon_deg,
                        double depth_m, uint8_t flags, uint8_t clock_mode) {
  CanPacket p;
  p.src = src;
  p.seq = seq;
  if (!std::isfinite(lat_deg) || !std::isfinite(lon_deg)) {
    lat_deg = 0.0;
    lon_deg = 0.0;
    flags = static_cast<uint8_t>(flags & ~kFlagPositionValid);
  }
  if (!std::isfinite(depth_m)) {
    depth_m = 0.0;
    flags = static_cast<uint8_t>(flags & ~kFlagDepthValid);
  }
  p.tol_us = std::llround(tol_s * 1e6);
  p.lat_e7 = static_cast<int32_t>(std::lround(lat_deg * 1e7));
  p.lon_e7 = static_cast<int32_t>(std::lround(lon_deg * 1e7));
  p.depth_mm = static_cast<int32_t>(std::lround(depth_m * 1e3));
  p.flags = flags;
  p.clock_mode = clock_mode;
  return p;
}

}  // namespace protocol
}  // namespace micromodem_driver
