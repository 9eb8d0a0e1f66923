// libFuzzer target: the MOOS V10 wire decoder (decodePacket), the function MoosClient runs on
// every packet the framer cuts from the DB's byte stream (welcome and mail alike). The input is
// one packet. Invariants, beyond "no crash, no over-read":
//  - at most the announced number of messages comes out, also on an error;
//  - what was decoded re-encodes (encodePacket) to a packet that decodes kOk to the same
//    messages, bit for bit (doubles compared as bytes, so NaN payloads count too), and that the
//    framer cuts out whole;
//  - a kOk packet without padding after its messages re-encodes to exactly the input bytes.
// Built outside catkin by scripts/fuzz.sh (docs/fuzzing.md).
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

bool sameDouble(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

bool sameMessage(const mp::MoosMessage& a, const mp::MoosMessage& b) {
  return a.type == b.type && a.data_type == b.data_type && a.id == b.id && a.source == b.source &&
         a.source_aux == b.source_aux && a.community == b.community && a.key == b.key &&
         sameDouble(a.time_s, b.time_s) && sameDouble(a.value, b.value) &&
         sameDouble(a.value2, b.value2) && a.text == b.text;
}

using fuzz_moos::le32;

void decodeWith(const uint8_t* data, std::size_t size, const mp::DecodeLimits& limits) {
  std::vector<mp::MoosMessage> msgs;
  const mp::DecodeStatus st = mp::decodePacket(data, size, limits, &msgs);
  FUZZ_CHECK(mp::decodeStatusName(st)[0] != '\0');
  if (size >= 8) {
    const int32_t count = le32(data + 4);
    FUZZ_CHECK(msgs.empty() || (count > 0 && msgs.size() <= static_cast<std::size_t>(count)));
  }
  if (st == mp::DecodeStatus::kOk && size >= 8) {
    FUZZ_CHECK(msgs.size() == static_cast<uint32_t>(le32(data + 4)));
  }

  // Re-encode whatever was decoded: it must decode again, to the same messages.
  const std::vector<uint8_t> again = mp::encodePacket(msgs);
  std::size_t body = 0;
  for (const auto& m : msgs) body += mp::encodedSize(m);
  FUZZ_CHECK(again.size() == 9 + body);
  // Each message occupies at least its encoded size (the DB may pad: the announced length
  // wins), so the re-encoded packet is never longer than the input, and within the limits.
  if (!msgs.empty()) FUZZ_CHECK(again.size() <= size);
  if (st == mp::DecodeStatus::kOk && again.size() == size) {
    FUZZ_CHECK(std::memcmp(again.data(), data, size) == 0);
  }
  std::vector<mp::MoosMessage> back;
  FUZZ_CHECK(mp::decodePacket(again.data(), again.size(), limits, &back) == mp::DecodeStatus::kOk);
  FUZZ_CHECK(back.size() == msgs.size());
  for (std::size_t i = 0; i < msgs.size(); ++i) FUZZ_CHECK(sameMessage(msgs[i], back[i]));
  // The framer cuts the re-encoded packet out of a stream whole.
  mp::PacketFramer framer(limits);
  framer.feed(again.data(), again.size());
  std::vector<uint8_t> packet;
  mp::DecodeStatus fs;
  FUZZ_CHECK(framer.next(&packet, &fs) && fs == mp::DecodeStatus::kOk && packet == again);
  FUZZ_CHECK(framer.pending() == 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fuzz_moos::withDefaultAndSmallLimits(
      512, [&](const mp::DecodeLimits& limits) { decodeWith(data, size, limits); });
  return 0;
}
