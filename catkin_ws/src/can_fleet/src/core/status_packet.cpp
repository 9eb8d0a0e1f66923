#include "can_fleet/core/status_packet.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "marine_io/heading.h"

namespace can_fleet {
namespace core {
namespace {

constexpr double kPi = marine_io::kHeadingPi;

// Flag bits of byte 2.
enum Flags : uint8_t {
  kPositionValid = 0x01,
  kEllipseValid = 0x02,
  kDepthValid = 0x04,
  kHeadingValid = 0x08,
  kSpeedValid = 0x10,
  kInitialized = 0x20,
  kDiverged = 0x40,
  kBackseat = 0x80,
};

// Byte offsets (docs/can_fleet_status_packet.md).
constexpr std::size_t kOffTime = 4, kOffEast = 8, kOffNorth = 11, kOffMajor = 14, kOffMinor = 16,
                      kOffOrient = 18, kOffDepth = 19, kOffHeading = 21, kOffSpeed = 23,
                      kOffUsed = 24, kOffRejected = 25, kOffBattery = 26, kOffFault = 27,
                      kOffSeq = 28, kOffClamped = 29, kOffCrc = 30;
constexpr uint32_t kMsPerDay = 86400000u;

struct FaultName {
  const char* code;
  uint8_t value;
};
// A.4's table; the values are the wire's and never change meaning.
constexpr FaultName kFaults[] = {
    {"N", 0},   {"Sop", 1}, {"Stl", 2}, {"Sle", 3},  {"Sfp", 4},  {"Sed", 5}, {"Sup", 6},
    {"Srp", 7}, {"Snd", 8}, {"Snc", 9}, {"Spw", 10}, {"Sti", 11}, {"E", 12},  {"Stf", 13},
};

void put16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v);
  p[1] = static_cast<uint8_t>(v >> 8);
}
void put24(uint8_t* p, int32_t v) {
  const uint32_t u = static_cast<uint32_t>(v);
  p[0] = static_cast<uint8_t>(u);
  p[1] = static_cast<uint8_t>(u >> 8);
  p[2] = static_cast<uint8_t>(u >> 16);
}
void put32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
uint16_t get16(const uint8_t* p) {
  return static_cast<uint16_t>(p[0] | (p[1] << 8));
}
int32_t get24(const uint8_t* p) {
  uint32_t u = p[0] | (p[1] << 8) | (static_cast<uint32_t>(p[2]) << 16);
  if (u & 0x800000u) u |= 0xFF000000u;  // sign-extend
  return static_cast<int32_t>(u);
}
uint32_t get32(const uint8_t* p) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

// Rounds @p v / @p step into [lo, hi]; sets @p clamped when it had to saturate.
long quantise(double v, double step, long lo, long hi, bool* clamped) {
  const double q = std::round(v / step);
  if (q < lo) {
    *clamped = true;
    return lo;
  }
  if (q > hi) {
    *clamped = true;
    return hi;
  }
  return static_cast<long>(q);
}

}  // namespace

const char* estimatorName(Estimator e) {
  switch (e) {
    case Estimator::kCanDyn:
      return "can_dyn";
    case Estimator::kCanKin:
      return "can_kin";
    case Estimator::kCanKinDvl:
      return "can_kin_dvl";
    case Estimator::kCanDynDvl:
      return "can_dyn_dvl";
    case Estimator::kDeadReckoning:
      return "dr";
    case Estimator::kUnknown:
      break;
  }
  return "unknown";
}

Estimator estimatorFromName(const std::string& name) {
  for (uint8_t i = 1; i <= 5; ++i) {
    const Estimator e = static_cast<Estimator>(i);
    if (name == estimatorName(e)) return e;
  }
  return Estimator::kUnknown;
}

const char* helmModeCode(HelmMode m) {
  switch (m) {
    case HelmMode::kUnknown:
      return "";
    case HelmMode::kNormal:
      return "N";
    case HelmMode::kStopped:
      return "S";
    case HelmMode::kParking:
      return "P";
    case HelmMode::kManual:
      return "M";
    case HelmMode::kManualParking:
      return "mP";
    case HelmMode::kServo:
      return "A";
    case HelmMode::kMission:
      return "W";
    case HelmMode::kOther:
      break;
  }
  return "?";
}

const char* helmModeName(HelmMode m) {
  switch (m) {
    case HelmMode::kUnknown:
      return "unknown";
    case HelmMode::kNormal:
      return "normal";
    case HelmMode::kStopped:
      return "stopped";
    case HelmMode::kParking:
      return "parking";
    case HelmMode::kManual:
      return "manual";
    case HelmMode::kManualParking:
      return "manual_parking";
    case HelmMode::kServo:
      return "servo";
    case HelmMode::kMission:
      return "mission";
    case HelmMode::kOther:
      break;
  }
  return "other";
}

HelmMode helmModeFromCode(const std::string& code) {
  if (code.empty()) return HelmMode::kUnknown;
  // PeRL's os-conduit spells manual parking "Mp" (protocols.md A.4).
  if (code == "Mp") return HelmMode::kManualParking;
  for (uint8_t i = 1; i <= 7; ++i) {
    const HelmMode m = static_cast<HelmMode>(i);
    if (code == helmModeCode(m)) return m;
  }
  return HelmMode::kOther;
}

uint8_t faultFromCode(const std::string& code) {
  if (code.empty()) return kFaultUnknown;
  for (const auto& f : kFaults) {
    if (code == f.code) return f.value;
  }
  return kFaultOther;
}

const char* faultCode(uint8_t fault) {
  if (fault == kFaultUnknown) return "";
  for (const auto& f : kFaults) {
    if (fault == f.value) return f.code;
  }
  return "?";
}

const char* statusErrorName(StatusError e) {
  switch (e) {
    case StatusError::kNone:
      return "none";
    case StatusError::kTruncated:
      return "truncated";
    case StatusError::kOversize:
      return "oversize";
    case StatusError::kMagic:
      return "magic";
    case StatusError::kVersion:
      return "version";
    case StatusError::kCrc:
      return "crc";
    case StatusError::kRange:
      return "range";
    case StatusError::kBadTime:
      return "bad_time";
  }
  return "unknown";
}

uint16_t crc16(const uint8_t* data, std::size_t n) {
  uint16_t crc = 0xFFFF;
  for (std::size_t i = 0; i < n; ++i) {
    crc ^= static_cast<uint16_t>(data[i] << 8);
    for (int b = 0; b < 8; ++b) {
      crc = (crc & 0x8000) ? static_cast<uint16_t>((crc << 1) ^ 0x1021)
                           : static_cast<uint16_t>(crc << 1);
    }
  }
  return crc;
}

double resolveTimeOfDay(double time_of_day_s, double reference_time_s) {
  const double day_start = std::floor(reference_time_s / kSecondsPerDay) * kSecondsPerDay;
  double t = day_start + time_of_day_s;
  if (t - reference_time_s > kSecondsPerDay / 2) t -= kSecondsPerDay;
  if (reference_time_s - t > kSecondsPerDay / 2) t += kSecondsPerDay;
  return t;
}

StatusError encodeStatus(const StatusReport& r, StatusBytes* out, uint8_t* clamped_out) {
  if (!std::isfinite(r.time_s) || r.time_s < 0.0) return StatusError::kBadTime;
  StatusBytes b{};
  uint8_t clamped = 0;
  bool c = false;
  b[0] = kStatusPacketMagic;
  b[1] = kStatusPacketVersion;
  uint8_t flags = 0;

  // Rounding can reach the next day: 23:59:59.9996 is 00:00:00.000 of that day.
  const double tod = std::fmod(r.time_s, kSecondsPerDay);
  put32(&b[kOffTime], static_cast<uint32_t>(std::llround(tod / kTimeStepS)) % kMsPerDay);

  if (r.position_valid && std::isfinite(r.east_m) && std::isfinite(r.north_m)) {
    if (std::abs(r.east_m) <= kPositionMaxM && std::abs(r.north_m) <= kPositionMaxM) {
      put24(&b[kOffEast], static_cast<int32_t>(std::lround(r.east_m / kPositionStepM)));
      put24(&b[kOffNorth], static_cast<int32_t>(std::lround(r.north_m / kPositionStepM)));
      flags |= kPositionValid;
    } else {
      clamped |= kClampPosition;
    }
  }
  if (r.ellipse_valid && std::isfinite(r.sigma_major_m) && std::isfinite(r.sigma_minor_m) &&
      std::isfinite(r.orientation_rad) && r.sigma_minor_m >= 0.0 &&
      r.sigma_major_m >= r.sigma_minor_m) {
    c = false;
    const long major = quantise(r.sigma_major_m, kSigmaStepM, 0, 65535, &c);
    const long minor = std::min(major, quantise(r.sigma_minor_m, kSigmaStepM, 0, 65535, &c));
    if (c) clamped |= kClampSigma;
    put16(&b[kOffMajor], static_cast<uint16_t>(major));
    put16(&b[kOffMinor], static_cast<uint16_t>(minor));
    // The axis is a line: theta and theta + pi are one orientation.
    double o = std::fmod(r.orientation_rad, kPi);
    if (o < 0) o += kPi;
    b[kOffOrient] = static_cast<uint8_t>(std::lround(o / kOrientationStepRad) % 256);
    flags |= kEllipseValid;
  }
  if (r.depth_valid && std::isfinite(r.depth_m)) {
    c = false;
    const long d = quantise(r.depth_m, kDepthStepM, -32768, 32767, &c);
    if (c) clamped |= kClampDepth;
    put16(&b[kOffDepth], static_cast<uint16_t>(static_cast<int16_t>(d)));
    flags |= kDepthValid;
  }
  if (r.heading_valid && std::isfinite(r.heading_rad)) {
    const double h = marine_io::wrapTwoPi(r.heading_rad);
    put16(&b[kOffHeading], static_cast<uint16_t>(std::lround(h / kHeadingStepRad) % 65536));
    flags |= kHeadingValid;
  }
  if (r.speed_valid && std::isfinite(r.speed_mps)) {
    c = false;
    // A negative speed is a magnitude's rounding noise or a bad input: it is flagged too.
    b[kOffSpeed] = static_cast<uint8_t>(quantise(r.speed_mps, kSpeedStepMps, 0, 255, &c));
    if (c) clamped |= kClampSpeed;
    flags |= kSpeedValid;
  }
  b[kOffUsed] = static_cast<uint8_t>(r.ranges_used & 0xFFu);
  b[kOffRejected] = static_cast<uint8_t>(r.ranges_rejected & 0xFFu);
  if (r.battery_percent == kBatteryUnknown) {
    b[kOffBattery] = 255;
  } else {
    c = false;
    b[kOffBattery] = static_cast<uint8_t>(quantise(r.battery_percent, 1.0, 0, 100, &c));
    if (c) clamped |= kClampBattery;
  }
  b[kOffFault] = r.fault;
  b[kOffSeq] = r.seq;
  b[kOffClamped] = clamped;
  if (r.initialized) flags |= kInitialized;
  if (r.diverged) flags |= kDiverged;
  if (r.backseat_commanding) flags |= kBackseat;
  b[2] = flags;
  b[3] = static_cast<uint8_t>((static_cast<uint8_t>(r.estimator) & 0x0F) |
                              (static_cast<uint8_t>(r.helm) << 4));
  put16(&b[kOffCrc], crc16(b.data(), kOffCrc));
  *out = b;
  if (clamped_out) *clamped_out = clamped;
  return StatusError::kNone;
}

StatusError decodeStatus(const uint8_t* data, std::size_t n, double reference_time_s,
                         StatusReport* out) {
  if (n < kStatusPacketSize) return StatusError::kTruncated;
  if (n > kStatusPacketSize) return StatusError::kOversize;
  if (data[0] != kStatusPacketMagic) return StatusError::kMagic;
  if (data[1] != kStatusPacketVersion) return StatusError::kVersion;
  if (crc16(data, kOffCrc) != get16(&data[kOffCrc])) return StatusError::kCrc;
  const uint32_t ms = get32(&data[kOffTime]);
  const uint16_t major = get16(&data[kOffMajor]), minor = get16(&data[kOffMinor]);
  const uint8_t flags = data[2];
  if (ms >= kMsPerDay || ((flags & kEllipseValid) && minor > major) ||
      (data[kOffBattery] > 100 && data[kOffBattery] != 255) || (data[3] & 0x0F) > 5) {
    return StatusError::kRange;
  }
  StatusReport r;
  r.time_s = resolveTimeOfDay(ms * kTimeStepS, reference_time_s);
  r.position_valid = flags & kPositionValid;
  if (r.position_valid) {
    r.east_m = get24(&data[kOffEast]) * kPositionStepM;
    r.north_m = get24(&data[kOffNorth]) * kPositionStepM;
  }
  r.ellipse_valid = flags & kEllipseValid;
  if (r.ellipse_valid) {
    r.sigma_major_m = major * kSigmaStepM;
    r.sigma_minor_m = minor * kSigmaStepM;
    r.orientation_rad = data[kOffOrient] * kOrientationStepRad;
  }
  r.depth_valid = flags & kDepthValid;
  if (r.depth_valid) r.depth_m = static_cast<int16_t>(get16(&data[kOffDepth])) * kDepthStepM;
  r.heading_valid = flags & kHeadingValid;
  if (r.heading_valid) r.heading_rad = get16(&data[kOffHeading]) * kHeadingStepRad;
  r.speed_valid = flags & kSpeedValid;
  if (r.speed_valid) r.speed_mps = data[kOffSpeed] * kSpeedStepMps;
  r.initialized = flags & kInitialized;
  r.diverged = flags & kDiverged;
  r.backseat_commanding = flags & kBackseat;
  r.estimator = static_cast<Estimator>(data[3] & 0x0F);
  const uint8_t helm = data[3] >> 4;
  r.helm = helm <= 7 ? static_cast<HelmMode>(helm) : HelmMode::kOther;
  r.ranges_used = data[kOffUsed];
  r.ranges_rejected = data[kOffRejected];
  r.battery_percent = data[kOffBattery] == 255 ? kBatteryUnknown : data[kOffBattery];
  r.fault = data[kOffFault];
  r.seq = data[kOffSeq];
  r.clamped = data[kOffClamped];
  *out = r;
  return StatusError::kNone;
}

}  // namespace core
}  // namespace can_fleet
