/**
 * @file transport_factory.h
 * @brief One way to open a driver's byte transport, from a URL or from options (ROS-free).
 *
 * URLs (the part after "://" up to '?' is the path; '%XX' escapes are decoded):
 * - `serial:///dev/ttyUSB0?baud=19200&flush_on_open=false&deassert_rts=true&write_timeout_s=0.5`
 * - `replay:///path/to/log?rate=1&start_delay_s=1&gate_timeout_s=10` (rate 0 = as fast as
 *   possible; `replay://relative/log` names a path relative to the working directory)
 * - `pty://` or `pty:///tmp/link`: the device side of a pseudo-terminal; the peer opens the
 *   link (TransportResult::peer), a fresh /tmp path when none is given
 * - `tcp://host:port?connect_timeout_s=2&write_timeout_s=0.5`
 *
 * Flags take true/false (or 1/0). Options a URL does not name keep the caller's values, so a
 * driver sets its defaults (e.g. the Micro-Modem's deassert_rts) and parses the URL over them.
 */
#pragma once

#include <memory>
#include <string>

#include "marine_io/replay.h"
#include "marine_io/serial_port.h"
#include "marine_io/tcp_transport.h"
#include "marine_io/transport.h"

namespace marine_io {

/** The kinds of transport the factory makes. */
enum class TransportKind { kSerial, kReplay, kPty, kTcp };

/** @return the URL scheme of @p k: "serial", "replay", "pty" or "tcp". */
const char* transportKindName(TransportKind k);
/** @return whether @p name is a scheme; sets @p k then. */
bool transportKindFromName(const std::string& name, TransportKind* k);

/** Everything a transport is opened from. Only the part for `kind` is used. */
struct TransportOptions {
  TransportKind kind = TransportKind::kSerial;
  /** Serial device, replay log file, or pty link (empty for pty: a fresh /tmp path). */
  std::string path;
  SerialOptions serial;
  ReplayOptions replay;  ///< start_gate cannot come from a URL: the caller sets it
  TcpOptions tcp;
};

/** What makeTransport() gives. */
struct TransportResult {
  std::unique_ptr<Transport> transport;  ///< null on error (not opened yet otherwise)
  std::string error;                     ///< why there is none, naming the option or URL part
  std::string peer;                      ///< pty: the path the peer opens; else empty
  bool ok() const { return transport != nullptr; }
};

/**
 * @brief Parse @p url into @p options (fields the URL does not set are left as they are).
 * @return false with @p error naming what is wrong (scheme, path, option, value); never throws.
 */
bool parseTransportUrl(const std::string& url, TransportOptions* options, std::string* error);

/** @brief Check @p o (path given, baud supported, rate >= 0, port 1-65535, ...). */
bool validateTransportOptions(const TransportOptions& o, std::string* error);

/** @return @p o as a URL that parseTransportUrl() reads back (replay's start_gate aside). */
std::string transportUrl(const TransportOptions& o);

/** @brief Make the transport @p o describes (validated first); open() is the caller's. */
TransportResult makeTransport(const TransportOptions& o);
/** @brief parseTransportUrl() over default options, then makeTransport(). */
TransportResult makeTransport(const std::string& url);

}  // namespace marine_io
