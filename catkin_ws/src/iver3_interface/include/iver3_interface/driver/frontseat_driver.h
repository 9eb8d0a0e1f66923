/**
 * @file frontseat_driver.h
 * @brief The backseat driver without ROS: a marine_io::LineLink (its own thread: opens and
 *        reopens the transport, frames input) feeding the parser and the FrontseatLink protocol
 *        state, which it ticks every I/O period.
 *
 * The transport is opened through marine_io's factory (transport_factory.h) from
 * DriverConfig::transport; the constructor taking a Transport serves fakes in tests.
 *
 * Callbacks run on the link thread, never while the internal lock is held, so they may call
 * back into the driver (submit, sendCommand).
 */
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "iver3_interface/protocol/frontseat_link.h"
#include "marine_io/line_link.h"
#include "marine_io/transport.h"
#include "marine_io/transport_factory.h"

namespace iver3_interface {
namespace driver {

/** Driver configuration. Times in seconds. */
struct DriverConfig {
  /** The UVC's serial port (19200 baud, as shipped), or a replay of a log. */
  marine_io::TransportOptions transport;
  protocol::LinkConfig link;
  double reconnect_period_s = 1.0;    ///< wait between reopen attempts (s)
  double silence_reconnect_s = 10.0;  ///< reopen when no good line for this long (s); 0 = never
  double io_period_s = 0.01;          ///< read timeout = protocol tick period (s)
};

/** Snapshot for diagnostics. */
struct DriverStatus {
  bool connected = false;
  bool finished = false;  ///< replay ended
  std::string transport;
  std::string last_error;
  uint64_t reconnects = 0;
  uint64_t framer_garbage_bytes = 0;
  uint64_t framer_overflow_lines = 0;
  uint64_t framer_restarted_lines = 0;
  uint64_t tx_lines = 0;
  uint64_t write_failures = 0;
  protocol::LinkCounters link;
  bool commanding = false;
  std::string last_release_reason;
  std::optional<double> seconds_since_rx;
  std::map<std::string, uint64_t> rx_errors;  ///< parse/framing error reason -> count
};

/** Threaded backseat driver. */
class FrontseatDriver {
 public:
  struct Callbacks {
    /** Every received line, parsed (ok or not), with its stamp (data clock, s). */
    std::function<void(const protocol::ParseResult&, const std::string& line, double stamp_s)>
        on_rx;
    /** Every line written, with its stamp. */
    std::function<void(const std::string& line, double stamp_s)> on_tx;
    /** Link events (refusals, ACK errors, watchdog, reconnects). */
    std::function<void(const protocol::LinkEvent&)> on_event;
  };

  /**
   * @brief Make the transport of @p cfg.transport (nothing is opened or started yet).
   * @return null with @p error naming the bad transport option.
   */
  static std::unique_ptr<FrontseatDriver> create(const DriverConfig& cfg,
                                                 protocol::FrontseatLink::OmpEncoder encoder,
                                                 Callbacks callbacks, std::string* error);
  /** Over a transport made by the caller (a fake device); @p cfg.transport is not used. */
  FrontseatDriver(const DriverConfig& cfg, std::unique_ptr<marine_io::Transport> transport,
                  protocol::FrontseatLink::OmpEncoder encoder, Callbacks callbacks);
  /** Stops and joins the worker. */
  ~FrontseatDriver();

  /** @brief Start the link thread (returns at once; opening happens on that thread). */
  void start();
  /** @brief Stop and join; idempotent. */
  void stop();

  /** @brief Offer a helm request (see FrontseatLink::submit), stamped on the data clock. */
  protocol::HelmDecision submit(const protocol::HelmRequest& req);
  /**
   * @brief Queue a one-shot command line, ACK tracked.
   * @return "ok", or why it was not queued ("not_connected", "transport_read_only").
   */
  std::string sendCommand(protocol::SentenceType type, const std::string& framed_line);
  /** @brief Stop forwarding the active set-point. */
  void release(const std::string& why);
  DriverStatus status() const;
  /** Latest $OSI, if any. */
  std::optional<protocol::Osi> lastOsi() const;

 private:
  void onLine(const std::string& line, double t);
  void onLink(marine_io::LinkEvent e, const std::string& detail);
  void onCycle(double t);
  void emitEvents();

  DriverConfig cfg_;
  Callbacks cb_;
  mutable std::mutex mu_;  // guards link_, status_ and connected_since_
  protocol::FrontseatLink link_;
  DriverStatus status_;
  std::optional<double> connected_since_;  // data clock at the latest connect (s)
  marine_io::LineLink io_;                 // last: its thread stops before the rest goes
};

}  // namespace driver
}  // namespace iver3_interface
