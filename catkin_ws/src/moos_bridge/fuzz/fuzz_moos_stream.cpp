// libFuzzer target: the MOOS V10 stream framer (PacketFramer) and the decoder behind it, fed as
// MoosClient's receive loop feeds them: whatever recv() returned, then every packet next() cuts
// goes to decodePacket. The input is a TCP byte stream from the DB. Invariants:
//  - the packets cut are consecutive slices of the stream, each as long as its length field
//    (at least the 9-byte header, at most the limit), and pending() is what is left;
//  - the framer stops (status set) only at a length field below the header or above the limit,
//    and its answer does not depend on how the stream was split into reads: one read, reads of
//    1, 2, 3, ... bytes, and a next() after every read all give the same packets and status.
// Built outside catkin by scripts/fuzz.sh (docs/fuzzing.md).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "fuzz_moos.h"
#include "fuzz_support.h"
#include "moos_bridge/protocol/moos_message.h"

namespace mp = moos_bridge::protocol;

namespace {

using fuzz_moos::le32;

struct Cut {
  std::vector<std::vector<uint8_t>> packets;
  mp::DecodeStatus status = mp::DecodeStatus::kOk;
  std::size_t pending = 0;
};

// Feed the stream in reads whose sizes cycle through 1..step (step 0: one read), draining the
// framer after every read as the client does; stop at the first broken-stream status.
Cut cut(const uint8_t* data, std::size_t size, std::size_t step, const mp::DecodeLimits& limits,
        std::size_t* decoded) {
  mp::PacketFramer framer(limits);
  Cut c;
  std::size_t pos = 0, k = 1;
  while (pos < size && c.status == mp::DecodeStatus::kOk) {
    const std::size_t n = step == 0 ? size : std::min(size - pos, k);
    if (step != 0) k = k % step + 1;
    framer.feed(data + pos, n);
    pos += n;
    std::vector<uint8_t> packet;
    while (framer.next(&packet, &c.status)) {
      std::vector<mp::MoosMessage> msgs;
      (void)mp::decodePacket(packet.data(), packet.size(), limits, &msgs);
      *decoded += msgs.size();
      c.packets.push_back(packet);
    }
  }
  c.pending = framer.pending();
  return c;
}

void checkCut(const uint8_t* data, std::size_t size, const Cut& c, const mp::DecodeLimits& limits) {
  std::size_t off = 0;
  for (const auto& p : c.packets) {
    FUZZ_CHECK(p.size() >= 9 && p.size() <= limits.max_packet_bytes);
    FUZZ_CHECK(static_cast<std::size_t>(le32(p.data())) == p.size());
    FUZZ_CHECK(off + p.size() <= size && std::memcmp(p.data(), data + off, p.size()) == 0);
    off += p.size();
  }
  if (c.status == mp::DecodeStatus::kOk) {
    // Nothing lost: the rest is held, and it is not a whole packet yet.
    FUZZ_CHECK(c.pending == size - off);
    if (c.pending >= 4) {
      const int32_t total = le32(data + off);
      FUZZ_CHECK(total >= 9 && static_cast<std::size_t>(total) <= limits.max_packet_bytes &&
                 c.pending < static_cast<std::size_t>(total));
    }
  } else {
    FUZZ_CHECK(size - off >= 4);
    const int32_t total = le32(data + off);
    if (c.status == mp::DecodeStatus::kShortHeader) {
      FUZZ_CHECK(total < 9);
    } else {
      FUZZ_CHECK(c.status == mp::DecodeStatus::kTooLarge && total >= 9 &&
                 static_cast<std::size_t>(total) > limits.max_packet_bytes);
    }
  }
}

void run(const uint8_t* data, std::size_t size, const mp::DecodeLimits& limits) {
  std::size_t decoded = 0;
  const Cut whole = cut(data, size, 0, limits, &decoded);
  checkCut(data, size, whole, limits);
  for (std::size_t step : {1u, 7u}) {
    std::size_t d = 0;
    const Cut c = cut(data, size, step, limits, &d);
    checkCut(data, size, c, limits);
    FUZZ_CHECK(c.packets == whole.packets && c.status == whole.status && d == decoded);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fuzz_moos::withDefaultAndSmallLimits(
      256, [&](const mp::DecodeLimits& limits) { run(data, size, limits); });
  return 0;
}
