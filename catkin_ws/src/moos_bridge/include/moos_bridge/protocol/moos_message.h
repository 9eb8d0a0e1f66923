/**
 * @file moos_message.h
 * @brief MOOS V10 messages and packets as the MOOSDB puts them on the wire. Pure: no sockets.
 *
 * Byte layout (all integers int32 and all doubles IEEE-754 binary64, little-endian; a string is
 * an int32 byte count followed by that many bytes, no terminator, so binary data is safe):
 *
 *   packet  = int32 total_bytes (this field included) | int32 message_count | uint8 compressed (0)
 *             | message * message_count
 *   message = int32 message_bytes (this field included) | int32 id | char type | char data_type
 *             | string source | string source_aux | string community | string key
 *             | double time | double value | double value2 | string text
 *
 * Written from the observed behaviour of core-moos's MOOSDB (V10, protocol string
 * "ELKS CAN'T DANCE 2/8/10"); see the README for how it was checked.
 */
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace moos_bridge {
namespace protocol {

/// The 32-byte, NUL-padded string a client sends first on a new connection.
constexpr const char* kProtocolName = "ELKS CAN'T DANCE 2/8/10";
constexpr std::size_t kProtocolNameBytes = 32;

/// Message types (MOOSMsg type byte).
enum MsgType : char {
  kNotify = 'N',
  kRegister = 'R',
  kUnregister = 'U',
  kWildcardRegister = '*',
  kWildcardUnregister = '/',
  kNullMsg = '.',
  kData = 'i',
  kPoison = 'K',
  kWelcome = 'W',
  kServerRequest = 'Q',
  kTiming = 'T',
  kCommand = 'C',
};

/// Data types (MOOSMsg data-type byte).
enum DataType : char { kDouble = 'D', kString = 'S', kBinaryString = 'B' };

/// One MOOS message. Times are MOOS time: UNIX epoch seconds with the DB's skew applied.
struct MoosMessage {
  char type = kNullMsg;
  char data_type = kDouble;
  int32_t id = -1;
  std::string source;  ///< the posting client's name
  std::string source_aux;
  std::string community;  ///< set by the DB
  std::string key;        ///< variable name
  double time_s = -1.0;   ///< MOOS time of the posting (s)
  double value = -1.0;    ///< double payload
  double value2 = -1.0;   ///< second double (timing messages: the DB's consolidation period)
  std::string text;       ///< string or binary payload

  bool isDouble() const { return data_type == kDouble; }
  bool isString() const { return data_type == kString || data_type == kBinaryString; }
};

/// A notification of a double variable.
MoosMessage makeNotify(const std::string& key, double value, double time_s);
/// A notification of a string variable; binary-safe (embedded NULs are kept).
MoosMessage makeNotify(const std::string& key, const std::string& text, double time_s);
/// A registration for @p key with a minimum interval between deliveries (s, 0 = every change).
MoosMessage makeRegister(const std::string& key, double interval_s, double time_s);
/// Undo a registration.
MoosMessage makeUnregister(const std::string& key, double time_s);

/// Bytes one message occupies on the wire.
std::size_t encodedSize(const MoosMessage& m);
/// Append one message to @p out.
void encodeMessage(const MoosMessage& m, std::vector<uint8_t>* out);
/// A whole packet of @p msgs (uncompressed).
std::vector<uint8_t> encodePacket(const std::vector<MoosMessage>& msgs);

/// Size limits applied to everything read from the wire.
struct DecodeLimits {
  std::size_t max_packet_bytes = 8u << 20;  ///< larger packets are refused (bytes)
  std::size_t max_string_bytes = 1u << 20;  ///< larger strings are refused (bytes)
};

/// Result of decoding a packet. Messages decoded before an error are kept.
enum class DecodeStatus {
  kOk,
  kShortHeader,     ///< fewer than 9 bytes
  kLengthMismatch,  ///< the length field disagrees with the bytes given
  kTooLarge,        ///< packet beyond DecodeLimits::max_packet_bytes
  kCompressed,      ///< compression flag set: not supported
  kBadCount,        ///< negative or impossible message count
  kBadMessage,      ///< a message's length or a string runs past its bounds
  kStringTooLong,   ///< a string beyond DecodeLimits::max_string_bytes
  kTrailingBytes,   ///< bytes left after the announced messages
};

/// Stable short name of a status, for counters ("ok", "bad_message", ...).
const char* decodeStatusName(DecodeStatus s);

/**
 * @brief Decode one complete packet (@p len is its whole length, length field included).
 * @param out decoded messages are appended here, also those before an error
 */
DecodeStatus decodePacket(const uint8_t* data, std::size_t len, const DecodeLimits& limits,
                          std::vector<MoosMessage>* out);

/**
 * @brief Cuts a TCP byte stream into packets by their length field.
 *
 * A length field below the header size or above the limit means the stream is lost (there is
 * no resynchronisation marker in MOOS): next() then reports kTooLarge or kShortHeader and the
 * caller must drop the connection.
 */
class PacketFramer {
 public:
  explicit PacketFramer(const DecodeLimits& limits = DecodeLimits()) : limits_(limits) {}
  /// Append received bytes.
  void feed(const uint8_t* data, std::size_t len);
  /**
   * @brief Take the next complete packet.
   * @return true and the packet in @p packet; false when more bytes are needed (status kOk) or
   * when the stream is broken (status set to the reason).
   */
  bool next(std::vector<uint8_t>* packet, DecodeStatus* status);
  /// Bytes held that do not yet form a packet (a DB that vanished mid-packet leaves some).
  std::size_t pending() const { return buf_.size(); }
  void clear() { buf_.clear(); }

 private:
  DecodeLimits limits_;
  std::vector<uint8_t> buf_;
};

}  // namespace protocol
}  // namespace moos_bridge
