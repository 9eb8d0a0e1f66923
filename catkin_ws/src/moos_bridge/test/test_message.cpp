// Serialization against bytes recorded from a real core-moos MOOSDB (test/data, written by
// test/capture_session.py, which speaks the wire by hand), plus malformed input.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "moos_bridge/protocol/moos_message.h"

using namespace moos_bridge::protocol;

namespace {

struct Line {
  bool tx;
  std::vector<uint8_t> bytes;
};

std::vector<Line> session() {
  std::ifstream f(std::string(MOOS_BRIDGE_TEST_DATA) + "/moosdb_session.txt");
  std::vector<Line> out;
  std::string dir, hex;
  while (f >> dir >> hex) {
    Line l;
    l.tx = dir == "tx";
    for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
      l.bytes.push_back(static_cast<uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
    }
    out.push_back(l);
  }
  return out;
}

std::vector<MoosMessage> decodeOk(const std::vector<uint8_t>& b) {
  std::vector<MoosMessage> m;
  EXPECT_EQ(decodePacket(b.data(), b.size(), DecodeLimits(), &m), DecodeStatus::kOk);
  return m;
}

}  // namespace

TEST(Session, ProtocolStringIs32NulPaddedBytes) {
  const auto s = session();
  ASSERT_GE(s.size(), 5u);
  ASSERT_EQ(s[0].bytes.size(), kProtocolNameBytes);
  std::vector<uint8_t> ours(kProtocolNameBytes, 0);
  const std::string name = kProtocolName;
  std::copy(name.begin(), name.end(), ours.begin());
  EXPECT_EQ(s[0].bytes, ours);
}

TEST(Session, WelcomeFromRealDb) {
  const auto s = session();
  const auto m = decodeOk(s[2].bytes);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].type, kWelcome);
  EXPECT_EQ(m[0].data_type, kDouble);
  EXPECT_EQ(m[0].text, "asynchronous");  // a V10 DB announces asynchronous support
  EXPECT_EQ(m[0].source_aux.rfind("hostname=", 0), 0u);
  EXPECT_EQ(m[0].community, "#1");        // MOOSDB's default community name
  EXPECT_LT(std::fabs(m[0].value), 5.0);  // skew, same host
}

TEST(Session, OurEncodingOfTheRecordedClientPacketsIsByteIdentical) {
  const auto s = session();
  // The handshake packet: re-encode from the decoded fields, compare every byte.
  for (std::size_t i : {1u, 3u}) {
    const auto m = decodeOk(s[i].bytes);
    EXPECT_EQ(encodePacket(m), s[i].bytes) << "line " << i;
  }
  const auto hs = decodeOk(s[1].bytes);
  ASSERT_EQ(hs.size(), 1u);
  EXPECT_EQ(hs[0].type, kData);
  EXPECT_EQ(hs[0].key, "asynchronous");
  EXPECT_EQ(hs[0].text, "capture");
}

TEST(Session, NotificationsEchoedByRealDb) {
  const auto s = session();
  const auto m = decodeOk(s[4].bytes);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(m[0].type, kTiming);  // the DB answers a timing message first, with its time
  EXPECT_GT(m[0].value, m[0].time_s - 1.0);
  EXPECT_EQ(m[1].type, kNotify);
  EXPECT_EQ(m[1].key, "X_DBL");
  EXPECT_EQ(m[1].value, 3.5);
  EXPECT_EQ(m[1].source, "capture");
  EXPECT_EQ(m[1].community, "#1");  // stamped by the DB
  EXPECT_EQ(m[2].data_type, kString);
  EXPECT_EQ(m[2].text, std::string("a\0b", 3));  // binary-safe: the NUL survives
  // Hand-computed sizes: 54 fixed bytes + "capture" (7) + "#1" (2) + key + payload.
  EXPECT_EQ(encodedSize(m[1]), 54u + 7 + 2 + 5);
  EXPECT_EQ(encodedSize(m[2]), 54u + 7 + 2 + 5 + 3);
}

TEST(Encode, HandLayoutOfOneDouble) {
  auto b = encodePacket({makeNotify("K", 1.0, 2.0)});
  // 9 header + 54 + 1 key byte.
  ASSERT_EQ(b.size(), 64u);
  EXPECT_EQ(b[0], 64);
  EXPECT_EQ(b[4], 1);
  EXPECT_EQ(b[8], 0);
  EXPECT_EQ(b[9], 55);     // message length
  EXPECT_EQ(b[13], 0xff);  // id -1
  EXPECT_EQ(b[17], 'N');
  EXPECT_EQ(b[18], 'D');
  EXPECT_EQ(b[31], 1);  // key length after three empty strings (19..30)
  EXPECT_EQ(b[35], 'K');
  // time 2.0 = 0x4000000000000000 little-endian
  EXPECT_EQ(b[36 + 7], 0x40);
  EXPECT_EQ(b[36 + 6], 0x00);
  // value 1.0 = 0x3ff0000000000000
  EXPECT_EQ(b[44 + 7], 0x3f);
  EXPECT_EQ(b[44 + 6], 0xf0);
}

TEST(Decode, TruncatedAtEveryLengthNeverCrashes) {
  const auto s = session();
  const auto& full = s[4].bytes;
  for (std::size_t n = 0; n < full.size(); ++n) {
    std::vector<MoosMessage> m;
    EXPECT_NE(decodePacket(full.data(), n, DecodeLimits(), &m), DecodeStatus::kOk) << n;
    // A truncated buffer whose length field says more is a mismatch, never messages past n.
    EXPECT_TRUE(m.empty()) << n;
  }
}

TEST(Decode, CorruptMessageLengthKeepsEarlierMessages) {
  const auto s = session();
  auto b = s[4].bytes;
  // Second message starts after the 9-byte header and the 74-byte timing message.
  b[9 + 74] = 0xff;
  b[9 + 74 + 1] = 0x7f;
  std::vector<MoosMessage> m;
  EXPECT_EQ(decodePacket(b.data(), b.size(), DecodeLimits(), &m), DecodeStatus::kBadMessage);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].type, kTiming);
}

TEST(Decode, GarbageAndBadHeaders) {
  std::vector<MoosMessage> m;
  const DecodeLimits lim;
  std::vector<uint8_t> g = {9, 0, 0, 0, 0xff, 0xff, 0xff, 0xff, 0};
  EXPECT_EQ(decodePacket(g.data(), g.size(), lim, &m), DecodeStatus::kBadCount);
  g = {9, 0, 0, 0, 1, 0, 0, 0, 1};
  EXPECT_EQ(decodePacket(g.data(), g.size(), lim, &m), DecodeStatus::kCompressed);
  g = {10, 0, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(decodePacket(g.data(), g.size(), lim, &m), DecodeStatus::kLengthMismatch);
  g = {1, 2, 3};
  EXPECT_EQ(decodePacket(g.data(), g.size(), lim, &m), DecodeStatus::kShortHeader);
  // Random bytes with a consistent length field.
  uint32_t x = 12345;
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<uint8_t> r(9 + trial % 300);
    for (auto& c : r) c = static_cast<uint8_t>((x = x * 1103515245u + 12345u) >> 16);
    r[0] = static_cast<uint8_t>(r.size());
    r[1] = static_cast<uint8_t>(r.size() >> 8);
    r[2] = r[3] = 0;
    r[8] = 0;
    std::vector<MoosMessage> out;
    decodePacket(r.data(), r.size(), lim, &out);  // must simply not crash or over-read
  }
  EXPECT_TRUE(m.empty());
}

TEST(Decode, OversizedStringIsRefused) {
  MoosMessage big = makeNotify("BIG", std::string(5000, 'x'), 1.0);
  const auto b = encodePacket({big});
  DecodeLimits lim;
  lim.max_string_bytes = 4096;
  std::vector<MoosMessage> m;
  EXPECT_EQ(decodePacket(b.data(), b.size(), lim, &m), DecodeStatus::kStringTooLong);
  EXPECT_TRUE(m.empty());
  lim.max_string_bytes = 5000;
  EXPECT_EQ(decodePacket(b.data(), b.size(), lim, &m), DecodeStatus::kOk);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].text.size(), 5000u);
  // A string length field larger than the message (a lie) is a bad message.
  auto lie = encodePacket({makeNotify("K", std::string("abc"), 1.0)});
  lie[lie.size() - 7] = 0x40;  // text length field, 4 bytes before the 3 payload bytes
  m.clear();
  EXPECT_EQ(decodePacket(lie.data(), lie.size(), DecodeLimits(), &m), DecodeStatus::kBadMessage);
}

TEST(Framer, SplitsAStreamFedByteByByte) {
  const auto s = session();
  std::vector<uint8_t> stream = s[2].bytes;
  stream.insert(stream.end(), s[4].bytes.begin(), s[4].bytes.end());
  PacketFramer f;
  std::vector<std::vector<uint8_t>> got;
  std::vector<uint8_t> p;
  DecodeStatus st;
  for (uint8_t c : stream) {
    f.feed(&c, 1);
    while (f.next(&p, &st)) got.push_back(p);
    ASSERT_EQ(st, DecodeStatus::kOk);
  }
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0], s[2].bytes);
  EXPECT_EQ(got[1], s[4].bytes);
  EXPECT_EQ(f.pending(), 0u);
}

TEST(Framer, ImpossibleLengthBreaksTheStream) {
  PacketFramer f;
  const uint8_t neg[] = {0xff, 0xff, 0xff, 0xff};
  f.feed(neg, 4);
  std::vector<uint8_t> p;
  DecodeStatus st;
  EXPECT_FALSE(f.next(&p, &st));
  EXPECT_EQ(st, DecodeStatus::kShortHeader);
  PacketFramer g;
  const uint8_t huge[] = {0, 0, 0, 0x40};  // 1 GiB
  g.feed(huge, 4);
  EXPECT_FALSE(g.next(&p, &st));
  EXPECT_EQ(st, DecodeStatus::kTooLarge);
}
