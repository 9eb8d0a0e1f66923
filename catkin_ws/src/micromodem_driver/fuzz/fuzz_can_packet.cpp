// libFuzzer target: the CAN packet decoder (decodeCanPacket) and the NMEA path that carries it
// ($CARXD / $CCTXD hex data -> parseLine -> decodeCanPacket, and decode_log's JSON). The input
// is used four ways:
//  1. as the raw frame;
//  2. its first 60 bytes (zero-padded) with their CRC-32 appended, so the checks after the CRC
//     are reached (magic, version, value ranges);
//  3. hex-encoded into a $CARXD and a $CCTXD sentence: the sentence parser must give back the
//     same bytes, and decode_log's JSON has a "can" object exactly when the bytes decode;
//  4. as a log line itself ("$CARXD,...*hh", with or without a time stamp).
// Invariants: a decoded packet's values are in range; decode -> encode -> decode gives the same
// packet; the encoding equals the frame in every byte but the reserved ones (7, 30-59) and the CRC,
// and in all 64 when the reserved bytes are zero; a packet built by makeCanPacket from in-range
// values decodes to them within half a unit of the wire resolution.
// Built outside catkin by scripts/fuzz.sh (docs/fuzzing.md).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <variant>
#include <vector>

#include "fuzz_support.h"
#include "marine_io/nmea.h"
#include "micromodem_driver/protocol/can_packet.h"
#include "micromodem_driver/protocol/decode.h"
#include "micromodem_driver/protocol/sentences.h"

namespace mp = micromodem_driver::protocol;

namespace {

bool samePacket(const mp::CanPacket& a, const mp::CanPacket& b) {
  return a.version == b.version && a.src == b.src && a.flags == b.flags &&
         a.clock_mode == b.clock_mode && a.seq == b.seq && a.tol_us == b.tol_us &&
         a.lat_e7 == b.lat_e7 && a.lon_e7 == b.lon_e7 && a.depth_mm == b.depth_mm &&
         a.pos_sigma_cm == b.pos_sigma_cm;
}

// Decode one frame and check what a decoded packet promises. @return whether it decoded.
bool decodeAndCheck(const std::vector<uint8_t>& frame) {
  mp::CanPacket p;
  const mp::CanError e = mp::decodeCanPacket(frame, &p);
  FUZZ_CHECK(mp::canErrorName(e)[0] != '\0');
  if (e != mp::CanError::kNone) return false;
  FUZZ_CHECK(frame.size() == mp::kCanPacketSize);
  FUZZ_CHECK(p.version == mp::kCanPacketVersion);
  FUZZ_CHECK(std::fabs(p.latDeg()) <= 90.0 && std::fabs(p.lonDeg()) <= 180.0);
  FUZZ_CHECK(p.tolSec() > 0.0 && std::isfinite(p.tolSec()));
  FUZZ_CHECK(p.depthM() > -100.0 && p.depthM() < 11000.0);
  const std::vector<uint8_t> enc = mp::encodeCanPacket(p);
  FUZZ_CHECK(enc.size() == mp::kCanPacketSize);
  // Reserved (README "CAN packet v1"): byte 7 and bytes 30-59, written as 0.
  FUZZ_CHECK(std::memcmp(enc.data(), frame.data(), 7) == 0);
  FUZZ_CHECK(std::memcmp(enc.data() + 8, frame.data() + 8, 22) == 0);
  bool reserved_zero = frame[7] == 0;
  for (std::size_t i = 30; i < 60; ++i) reserved_zero = reserved_zero && frame[i] == 0;
  if (reserved_zero) FUZZ_CHECK(enc == frame);
  mp::CanPacket q;
  FUZZ_CHECK(mp::decodeCanPacket(enc, &q) == mp::CanError::kNone && samePacket(p, q));
  return true;
}

bool hasCan(const std::string& json) {
  return json.find("\"can\":") != std::string::npos;
}

// Bytes as the data field of a $CARXD and a $CCTXD: parsed back exactly, and decode_log's JSON
// carries the packet exactly when the bytes are one.
void throughSentences(const std::vector<uint8_t>& bytes, bool decodes) {
  const std::string hex = marine_io::toHex(bytes);
  for (const std::string& body : {"CARXD,1,0,0,1," + hex, "CCTXD,1,0,0," + hex}) {
    const std::string line = marine_io::frame(body);
    if (line.size() > marine_io::kDefaultMaxLineLength) continue;
    mp::Sentence s;
    std::string err;
    FUZZ_CHECK(mp::parseLine(line, &s, &err, true));
    const std::vector<uint8_t>* data = nullptr;
    if (const auto* x = std::get_if<mp::Rxd>(&s)) data = &x->data;
    if (const auto* t = std::get_if<mp::Txd>(&s)) data = &t->data;
    FUZZ_CHECK(data != nullptr && *data == bytes);
    mp::DecodeOptions opt;
    const std::string json = mp::decodeLineToJson(line, opt);
    FUZZ_CHECK(json.find("\"ok\":true") != std::string::npos);
    FUZZ_CHECK(hasCan(json) == decodes);
    FUZZ_CHECK(hasCan(mp::decodeLineToJson("1797076806.5 " + line, opt)) == decodes);
  }
}

// The input as a log line: whatever RXD/TXD data it carries is decoded, survives serialize ->
// parse, and the JSON shows the packet exactly when it decodes.
void asLine(const std::string& line) {
  mp::Sentence s;
  std::string err;
  if (!mp::parseLine(line, &s, &err, false)) return;
  const std::vector<uint8_t>* data = nullptr;
  if (const auto* x = std::get_if<mp::Rxd>(&s)) data = &x->data;
  if (const auto* t = std::get_if<mp::Txd>(&s)) data = &t->data;
  if (!data) return;
  const bool decodes = decodeAndCheck(*data);
  const std::string again = mp::serialize(s);
  if (again.size() <= marine_io::kDefaultMaxLineLength) {
    mp::Sentence s2;
    FUZZ_CHECK(mp::parseLine(again, &s2, &err, true));
    const std::vector<uint8_t>* data2 = nullptr;
    if (const auto* x = std::get_if<mp::Rxd>(&s2)) data2 = &x->data;
    if (const auto* t = std::get_if<mp::Txd>(&s2)) data2 = &t->data;
    FUZZ_CHECK(data2 != nullptr && *data2 == *data);
  }
  mp::DecodeOptions opt;
  opt.require_checksum = false;
  const std::string json = mp::decodeLineToJson(line, opt);
  if (json.find("\"ok\":true") != std::string::npos) FUZZ_CHECK(hasCan(json) == decodes);
}

double readDouble(const uint8_t* p) {
  double d;
  std::memcpy(&d, p, sizeof d);
  return d;
}

// makeCanPacket from in-range values decodes to them, within half a unit of the wire resolution.
void fromValues(const uint8_t* data, std::size_t size) {
  if (size < 36) return;
  const double tol = readDouble(data), lat = readDouble(data + 8), lon = readDouble(data + 16),
               depth = readDouble(data + 24);
  const uint8_t flags = data[32], clock = data[33];
  const uint16_t seq = static_cast<uint16_t>(data[34] | data[35] << 8);
  const bool in_range = tol > 1e-3 && tol < 7258118399.0 && lat >= -90.0 && lat <= 90.0 &&
                        lon >= -180.0 && lon <= 180.0 && depth > -99.99 && depth < 10999.99;
  if (!in_range) return;
  const mp::CanPacket p = mp::makeCanPacket(7, seq, tol, lat, lon, depth, flags, clock);
  mp::CanPacket q;
  FUZZ_CHECK(mp::decodeCanPacket(mp::encodeCanPacket(p), &q) == mp::CanError::kNone);
  FUZZ_CHECK(samePacket(p, q) && q.flags == flags && q.seq == seq && q.src == 7);
  // Half a unit, plus the rounding of the product itself (tol * 1e6 near 7e15 is exact to 1).
  FUZZ_CHECK(std::fabs(q.tolSec() - tol) <= 0.5e-6 + 4e-16 * tol);
  FUZZ_CHECK(std::fabs(q.latDeg() - lat) <= 0.51e-7 && std::fabs(q.lonDeg() - lon) <= 0.51e-7);
  FUZZ_CHECK(std::fabs(q.depthM() - depth) <= 0.51e-3);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<uint8_t> raw(data, data + size);
  const bool raw_decodes = decodeAndCheck(raw);

  std::vector<uint8_t> fixed(mp::kCanPacketSize, 0);
  std::memcpy(fixed.data(), data, std::min<std::size_t>(size, 60));
  const uint32_t crc = mp::crc32(fixed.data(), 60);
  for (int i = 0; i < 4; ++i) fixed[60 + i] = static_cast<uint8_t>(crc >> (8 * i));
  mp::CanPacket p;
  const mp::CanError e = mp::decodeCanPacket(fixed, &p);
  FUZZ_CHECK(e != mp::CanError::kSize && e != mp::CanError::kCrc);
  FUZZ_CHECK((e == mp::CanError::kMagic) == (fixed[0] != mp::kCanPacketMagic));
  const bool fixed_decodes = decodeAndCheck(fixed);

  throughSentences(raw, raw_decodes);
  throughSentences(fixed, fixed_decodes);
  asLine(std::string(reinterpret_cast<const char*>(data), size));
  fromValues(data, size);
  return 0;
}
