/**
 * @file modem_driver.h
 * @brief One Micro-Modem without ROS: the transport (opened through marine_io's factory), a
 *        marine_io::LineLink (its own thread: opens and reopens the transport, frames input)
 *        feeding the ModemEngine, the TDMA runner thread that starts slots, the clock thread
 *        that times the clock-set command, the keep-alive, and the reconfiguration after a
 *        reconnect or a modem reboot.
 *
 * A transport that cannot write (a replay) only decodes: no TDMA, no clock set, no keep-alive
 * and no start-up configuration, since a recorded log already holds what was sent.
 *
 * Callbacks run on the driver's threads (link, TDMA, clock) or on the caller's for
 * setShipFix(), never while an internal lock is held, so they may call back into the driver.
 */
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "marine_io/line_link.h"
#include "marine_io/transport_factory.h"
#include "micromodem_driver/protocol/modem_engine.h"
#include "micromodem_driver/protocol/tdma.h"

namespace micromodem_driver {
namespace driver {

/**
 * @return the transport defaults the modem needs (serial, /dev/ttyUSB0 at 19200 baud): it
 * prints its boot banner ($CAREV) before the driver may have opened the port, so what is queued
 * is kept (flush_on_open false); an MM2 garbles its output with RTS asserted (deassert_rts,
 * goby). A URL parsed over them keeps them unless it names them.
 */
marine_io::TransportOptions modemTransportDefaults();

/** Driver options. Times in seconds. */
struct ModemDriverOptions {
  marine_io::TransportOptions transport = modemTransportDefaults();  ///< serial or replay
  protocol::EngineParams engine;
  protocol::TdmaConfig tdma = protocol::paperTable2(1, 2);
  double reconnect_period_s = 1.0;    ///< wait between reopen attempts (s), > 0
  bool tdma_enabled = true;           ///< run the TDMA cycle (live transports only)
  bool set_clock = true;              ///< set the modem clock (live transports only)
  double allowed_clock_skew_s = 1.0;  ///< |modem - host| above this triggers a clock set (s)
  double keepalive_period_s = 10.0;   ///< keep-alive query period (s); 0 = never
  int max_clock_attempts = 5;         ///< clock sets per (re)connect before giving up
};

/** Counters and state, one snapshot. */
struct ModemDriverStatus {
  std::string transport;  ///< the transport's description
  bool live = false;      ///< the transport writes to a modem (not a replay)
  marine_io::LinkStats link;
  protocol::SchedulerStats tdma;
  protocol::EngineStats engine;  ///< tx_lines counts every line written, engine-made or not
  double sound_speed_mps = 0.0;
  uint64_t startup_configs = 0;  ///< start-up configurations sent (connects and reboots)
  uint64_t clock_sets = 0;       ///< clock-set lines sent
  uint64_t keepalives = 0;       ///< keep-alive queries sent
};

/** The threaded modem driver. */
class ModemDriver {
 public:
  struct Callbacks {
    /** A range the engine accepted (vehicle role). */
    std::function<void(const protocol::OwttResult&)> on_range;
    /** A vehicle's status uplink frame the ship heard (ship role). */
    std::function<void(const protocol::UplinkFrame&)> on_uplink;
    /** An engine status message; level "warn" or "error". */
    std::function<void(const std::string& level, const std::string& text)> on_status;
    /** Every line read from the modem, with its stamp (data clock, UTC epoch s). */
    std::function<void(const std::string& line, double stamp_s)> on_rx;
    /** Every line written to the modem (no line end), with its stamp (data clock, s). */
    std::function<void(const std::string& line, double stamp_s)> on_tx;
    /** The link came up (@p up, detail = transport) or was lost (detail = why). */
    std::function<void(bool up, const std::string& detail)> on_link;
  };

  /**
   * @brief Validate @p options and make the transport; nothing is started.
   * @return null with @p error (naming the option) when an option is bad.
   */
  static std::unique_ptr<ModemDriver> create(const ModemDriverOptions& options, Callbacks callbacks,
                                             std::string* error);
  /** @brief The same over a transport made by the caller (e.g. a fake device in a test). */
  static std::unique_ptr<ModemDriver> create(const ModemDriverOptions& options,
                                             std::unique_ptr<marine_io::Transport> transport,
                                             Callbacks callbacks, std::string* error);
  /** Stops and joins every thread. */
  ~ModemDriver();
  ModemDriver(const ModemDriver&) = delete;
  ModemDriver& operator=(const ModemDriver&) = delete;

  /** @brief Start the threads (returns at once; opening happens on the link thread). */
  void start();
  /** @brief Stop and join; idempotent. Nothing is called back after it returns. */
  void stop();

  /** @brief The ship's GPS fix (ship role), stamped UTC epoch (s). */
  void setShipFix(const protocol::ShipFix& fix);
  /** @brief The status payload the vehicle's slots send while fresh (vehicle role). */
  void setUplinkPayload(const protocol::UplinkPayload& payload);
  /** @brief The sound speed (m/s). @return false when implausible (kept the old one). */
  bool setSoundSpeed(double c_mps);

  ModemDriverStatus status() const;
  /** @return whether the transport writes to a modem (false for a replay). */
  bool live() const { return live_; }
  const ModemDriverOptions& options() const { return opt_; }

 private:
  ModemDriver(const ModemDriverOptions& options, std::unique_ptr<marine_io::Transport> transport,
              Callbacks callbacks);

  /** What the engine asked for while the lock was held, handed out once it is released. */
  struct Output {
    enum class Kind { kSend, kRange, kStatus, kUplink } kind;
    std::string text;  // line to send, or status text
    std::string level;
    protocol::OwttResult range;
    protocol::UplinkFrame uplink;
  };

  void onLine(const std::string& line, double stamp_s);
  void onLink(marine_io::LinkEvent e, const std::string& detail);
  void onCycle(double now_s);
  void onSlot(const protocol::SlotEvent& ev);
  void clockLoop();
  void requestClockSet(bool reset_attempts);
  void sendStartup();
  void sendLine(const std::string& line);
  void flush(std::vector<Output>* out);
  std::vector<Output> takeOutput();

  ModemDriverOptions opt_;
  Callbacks cb_;
  bool live_ = false;

  mutable std::mutex engine_mtx_;  // guards engine_, pending_ and the counters below
  std::unique_ptr<protocol::ModemEngine> engine_;
  std::vector<Output> pending_;
  uint64_t startup_configs_ = 0;
  uint64_t clock_sets_ = 0;
  uint64_t keepalives_ = 0;
  double last_keepalive_s_ = 0.0;  // wall clock (s)
  std::atomic<uint64_t> tx_lines_{0};

  std::mutex clock_mtx_;  // guards the clock request; never held while taking engine_mtx_
  std::condition_variable clock_cv_;
  bool clock_request_ = false;
  int clock_attempts_ = 0;
  std::atomic<bool> running_{false};
  std::thread clock_thread_;

  std::unique_ptr<protocol::TdmaRunner> tdma_;
  std::unique_ptr<marine_io::LineLink> link_;  // last: its thread stops before the rest goes
};

}  // namespace driver
}  // namespace micromodem_driver
