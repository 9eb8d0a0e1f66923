/**
 * @file sentences.h
 * @brief Typed parse and serialize of the Micro-Modem sentences the driver uses (ROS-free).
 *
 * Field layouts follow protocols.md Part B. Field names follow WHOI's pyacomms where pyacomms
 * has a name (so decode_log output can be compared with it). Times of day without a date are
 * kept as seconds of day (`*_sod`); the caller attaches a date with resolveTimeOfDay().
 */
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "micromodem_driver/protocol/nmea.h"

namespace micromodem_driver {
namespace protocol {

/// `$CCCFG` / `$CACFG`: set or report one NVRAM parameter.
struct Cfg {
  bool from_modem = false;  ///< true for `$CACFG`
  std::string key;          ///< parameter name, e.g. "SRC" or "recv.base64data"
  std::string value;        ///< value as text
};

/// `$CCCFQ`: query a parameter ("ALL", "TOP" or a name).
struct Cfq {
  std::string key;
};

/// `$CCCLK` / `$CACLK`: set or report the MM1 clock (whole seconds).
struct Clk {
  bool from_modem = false;
  double time = 0.0;  ///< UTC epoch (s)
};

/// `$CCTMS`: set the MM2 clock. Mode semantics are not confirmed (protocols.md B.2).
struct Tms {
  double time = 0.0;  ///< UTC epoch (s), ISO-8601 on the wire
  int mode = 0;
};

/// `$CATMS`: reply to `$CCTMS`.
struct TmsReply {
  int timed_out = 0;
  bool has_time = false;
  double time = 0.0;  ///< UTC epoch (s) that was set
};

/// `$CCTMQ`: query the MM2 clock.
struct Tmq {
  int arg = 0;
};

/// `$CATMQ`: MM2 clock report.
struct TmqReply {
  double time = 0.0;  ///< UTC epoch (s)
  std::string clock_source;
  std::string pps_source;
};

/// `$CCCYC` / `$CACYC`: cycle init (command, local echo, or a remote cycle-init heard).
struct Cyc {
  bool from_modem = false;
  int cmd = 0;  ///< deprecated, 0
  int src = 0;
  int dest = 0;
  int rate_num = 0;  ///< packet type 0-6 (B.3)
  int ack = 0;
  int num_frames = 1;
};

/**
 * @return the bytes in one data frame at Micro-Modem packet rate @p rate (protocols.md B.3:
 * rates 0 and 6 carry 32 bytes, 1 and 2 64, 3-5 256), or 0 for a rate outside 0-6.
 */
int frameBytesForRate(int rate);

/// `$CADRQ`: modem asks the host for one data frame.
struct Drq {
  double time_sod = 0.0;  ///< seconds of day, modem clock
  int src = 0;
  int dest = 0;
  int ack = 0;
  int num_bytes = 0;  ///< maximum bytes the host may send
  int frame_num = 1;  ///< 1-based
};

/// `$CCTXD` / `$CATXD`: data for a requested frame (and its echo).
struct Txd {
  bool from_modem = false;
  int src = 0;
  int dest = 0;
  int ack = 0;
  std::vector<uint8_t> data;
};

/// `$CARXD`: one received data frame.
struct Rxd {
  int src = 0;
  int dest = 0;
  int ack = 0;
  int frame_num = 1;  ///< 1-based
  std::vector<uint8_t> data;
};

/// `$CAACK`: acknowledgement of a frame.
struct Ack {
  int src = 0;
  int dest = 0;
  int frame_num = 1;
  int ack = -1;  ///< 4th field when present, else -1
};

/// `$CAMSG`: modem status text, e.g. BAD_CRC, PACKET_TIMEOUT.
struct Msg {
  std::string msg_type;
  std::string number;
};

/// `$CAERR`: modem error. The DATA_TIMEOUT form puts the keyword in the module slot.
struct Err {
  bool has_time = false;
  double time_sod = 0.0;
  std::string module;
  std::string err_num;
  std::string message;
};

/// `$CAREV`: firmware revision; `INIT` identifier means the modem just rebooted.
struct Rev {
  bool has_time = false;
  double time_sod = 0.0;
  std::string ident;
  std::string version;
};

/**
 * @brief `$CACST` receive cycle statistics, versions 0/3/4 (no version field) and >= 6.
 *
 * Names are pyacomms' (`shift_ain` is field 10 of v6 as pyacomms labels it; protocols.md notes
 * that goby orders ainp before ain).
 */
struct Cst {
  int version_number = 0;
  int mode = 0;               ///< 0 good, 1 bad CRC, 2 packet timeout
  bool toa_has_date = false;  ///< v>=6 carries the date, v0 only a time of day
  double toa = 0.0;           ///< UTC epoch (s) when toa_has_date, else seconds of day, modem clock
  int toa_mode = 0;           ///< clock mode (B.2), see ClockMode
  int mfd_peak = 0;
  int mfd_pow = 0;
  int mfd_ratio = 0;
  int mfd_spl = 0;
  int agn = 0;
  int shift_ain = 0;
  int shift_ainp = 0;
  int shift_mfd = 0;
  int shift_p2b = 0;
  int rate_num = 0;
  int src = 0;
  int dest = 0;
  int psk_error = 0;
  int packet_type = 0;
  int num_frames = 0;
  int bad_frames_num = 0;
  int snr_rss = 0;
  double snr_in = 0.0;   ///< dB
  double snr_out = 0.0;  ///< dB
  double snr_sym = 0.0;  ///< dB
  double mse = 0.0;      ///< dB
  int dqf = 0;
  bool dop_valid = false;  ///< false when the field is empty
  double dop = 0.0;        ///< Doppler, m/s; sign convention: see README
  int noise = -100;        ///< -100 when absent (v0), as pyacomms
  int carrier = 0;         ///< Hz, 0 when absent
  int bandwidth = 0;       ///< Hz, 0 when absent
  int sequence_number = -1;
  int data_rate = -1;
  int num_data_frames = -1;
  int num_bad_data_frames = -1;
};

/// `$CAXST` transmit statistics, v0 and >= 6. `time` is the modem's transmit timestamp.
struct Xst {
  int version_number = 0;
  double time = 0.0;  ///< UTC epoch (s)
  int toa_mode = 0;   ///< clock mode
  int mode = 0;       ///< transmit mode, 0 success
  int probe_length = 0;
  int bandwidth = 0;  ///< Hz
  int carrier = 0;    ///< Hz
  int rate_num = 0;
  int src = 0;
  int dest = 0;
  int ack = 0;
  int num_frames_expected = 0;
  int num_frames_sent = 0;
  int packet_type = 0;
  int nbytes = 0;
  int actual_carrier = -1;  ///< Hz, v7+, else -1
};

/// `$CATOA`: time of arrival of the previous packet.
struct Toa {
  double toa_sod = 0.0;  ///< seconds of day, modem clock
  int toa_mode = 0;
};

/// `$CADOP`: Doppler message. Only the first field is interpreted (its layout is uncertain).
struct Dop {
  double dop = 0.0;                ///< m/s
  std::vector<std::string> extra;  ///< remaining fields, uninterpreted
};

/// `$CCMPC` (command), `$CAMPC` (echo), `$CAMPA` (ping heard): mini-packet ping.
struct Mpc {
  enum class Kind { kCommand, kEcho, kHeard };
  Kind kind = Kind::kCommand;
  int src = 0;
  int dest = 0;
};

/// `$CAMPR`: ping reply at the originator; src is the replying modem.
struct Mpr {
  int src = 0;
  int dest = 0;
  double owtt = 0.0;  ///< one-way travel time (s), derived from the round trip
};

/// `$CCPDT`: REMUS digital LBL ping.
struct Pdt {
  int group = 1;
  int channel = 1;
  int sf = 0;
  int sto = 0;
  int timeout_ms = 0;
  std::array<int, 4> enable{{0, 0, 0, 0}};  ///< beacons A-D
};

/// `$SNTTA`: LBL travel times.
struct Tta {
  std::array<bool, 4> valid{{false, false, false, false}};
  std::array<double, 4> travel_time{{0, 0, 0, 0}};  ///< one-way (s), per beacon A-D
  double time_sod = 0.0;                            ///< time of ping, seconds of day
};

/// Any sentence the library does not model; passed through unchanged.
struct Unknown {
  NmeaSentence sentence;
};

using Sentence = std::variant<Cfg, Cfq, Clk, Tms, TmsReply, Tmq, TmqReply, Cyc, Drq, Txd, Rxd, Ack,
                              Msg, Err, Rev, Cst, Xst, Toa, Dop, Mpc, Mpr, Pdt, Tta, Unknown>;

/** Why a framed sentence does not parse (CONTRIBUTING.md, errors: one list, stable names). */
enum class SentenceError {
  kOk = 0,
  kFieldCount,          ///< wrong number of fields for the identifier (or version)
  kMissingField,        ///< a field the identifier needs is absent
  kEmptyField,          ///< a field that must have a value is empty
  kBadInteger,          ///< not a strict integer
  kBadNumber,           ///< not a strict decimal number
  kBadTime,             ///< time, date or calendar value that does not parse or exist
  kBadHex,              ///< odd length or a non-hex digit in a data field
  kOutOfRange,          ///< a number outside the field's range
  kUnsupportedVersion,  ///< a statistics version this library does not read
};

/** @return the stable snake_case name of @p e ("field_count", "bad_number", ...): what the
 * engine counts (`parse_error/<name>` in diagnostics) and decode_log prints as "error". */
const char* sentenceErrorName(SentenceError e);

/**
 * @brief Typed parse of a split sentence. Never throws.
 * @param s framed sentence
 * @param out typed result; Unknown for identifiers the library does not model
 * @param detail when not null, set on failure to a one-line human-readable account naming the
 *        identifier and the field (for logs, not for counting)
 * @return kOk, or why the sentence does not parse
 */
SentenceError parseSentence(const NmeaSentence& s, Sentence* out, std::string* detail = nullptr);

/**
 * @brief Frame + typed parse of one raw line.
 * @param error set on failure to the stable reason: a marine_io framing name or a
 *        sentenceErrorName()
 * @param detail when not null, set on failure to the human-readable account
 * @return false on any failure
 */
bool parseLine(const std::string& line, Sentence* out, std::string* error,
               bool require_checksum = true, std::string* detail = nullptr);

/// Identifier the sentence is sent under, e.g. "CACST".
std::string sentenceId(const Sentence& s);

/// Serialize to one `$...*hh` line (no CR/LF).
std::string serialize(const Sentence& s);

/// TXD/RXD data is upper-case hex on the wire (marine_io/nmea.h).
using marine_io::fromHex;
using marine_io::toHex;

}  // namespace protocol
}  // namespace micromodem_driver
