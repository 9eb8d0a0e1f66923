// What the two MOOS V10 fuzz targets (fuzz_moos_packet, fuzz_moos_stream) share: the length
// fields they check against, and the two sets of limits every input runs under.
#pragma once

#include <cstddef>
#include <cstdint>

#include "moos_bridge/protocol/moos_message.h"

namespace fuzz_moos {

/** @return the little-endian int32 at @p p, as the wire's length and count fields. */
inline int32_t le32(const uint8_t* p) {
  return static_cast<int32_t>(static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 |
                              static_cast<uint32_t>(p[2]) << 16 |
                              static_cast<uint32_t>(p[3]) << 24);
}

/**
 * Runs @p check(limits) with the default limits, then with small ones (@p small_packet_bytes,
 * 16-byte strings), so that the too_large and string_too_long refusals come with small inputs.
 */
template <typename Check>
void withDefaultAndSmallLimits(std::size_t small_packet_bytes, Check check) {
  check(moos_bridge::protocol::DecodeLimits());
  moos_bridge::protocol::DecodeLimits small;
  small.max_packet_bytes = small_packet_bytes;
  small.max_string_bytes = 16;
  check(small);
}

}  // namespace fuzz_moos
