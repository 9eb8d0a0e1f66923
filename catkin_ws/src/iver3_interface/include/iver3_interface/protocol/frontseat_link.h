/**
 * @file frontseat_link.h
 * @brief Protocol state of the backseat side: polling, command forwarding, ACK tracking,
 *        retries and the watchdog. Pure: the caller supplies time and does the I/O.
 */
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "iver3_interface/protocol/helm_safety.h"
#include "iver3_interface/protocol/messages.h"

namespace iver3_interface {
namespace protocol {

/** Link timing. Times in seconds. */
struct LinkConfig {
  ProtocolOptions proto;
  OsdRequest osd;                       ///< what each poll asks for
  double poll_period_s = 0.1;           ///< $OSD period (s); 10 Hz as goby
  double resend_period_s = 1.0;         ///< keep-alive of the active set-point (s), < UVC timeout
  double min_command_interval_s = 0.2;  ///< at most one helm command per interval reaches the wire
  double ack_timeout_s = 2.0;           ///< wait for $ACK before a retry (s); PeRL used ~2 s
  int max_retries = 2;                  ///< retries after the first send, then give up
  int oms_timeout_s = 5;                ///< $OMS timeout field (s, 0-120); goby default 5
  int omp_timeout_s = 2;                ///< $OMP timeout field (s, 0-120)
  double silence_timeout_s = 3.0;       ///< no line for this long: the link is silent (s)
  HelmLimits limits;
};

/** Counters for diagnostics. */
struct LinkCounters {
  uint64_t rx_lines = 0;
  uint64_t rx_bad = 0;
  uint64_t polls_sent = 0;
  uint64_t commands_sent = 0;
  uint64_t commands_accepted = 0;
  uint64_t commands_refused = 0;
  uint64_t commands_coalesced = 0;  ///< replaced by a newer request before the rate limit let
                                    ///< them out
  uint64_t acks_ok = 0;
  uint64_t acks_error = 0;
  uint64_t ack_timeouts = 0;
  uint64_t retries = 0;
  uint64_t watchdog_trips = 0;
};

/** Something worth a log line. */
struct LinkEvent {
  enum class Level { kInfo, kWarn, kError };
  Level level = Level::kInfo;
  std::string text;
};

/** The backseat side of the Remote Helm protocol. */
class FrontseatLink {
 public:
  /** Turns an accepted direct request into $OMP counts (calibration lives in conversions). */
  using OmpEncoder = std::function<OmpCommand(const HelmRequest&)>;

  FrontseatLink(const LinkConfig& cfg, OmpEncoder encoder);

  /**
   * @brief Offer a helm request. If accepted it becomes the active set-point.
   * @param now_s current time (s).
   * @return the decision; refusals are also counted and reported as events.
   */
  HelmDecision submit(const HelmRequest& req, double now_s);

  /** @brief Queue a one-shot command line ($OJW, $OMW, $OMSTART, $OMSTOP, $OPOS), ACK tracked. */
  void sendCommand(SentenceType type, const std::string& framed_line, double now_s);

  /** @brief Drop the active set-point: the UVC times out and falls back by itself. */
  void release(const std::string& why);

  /** @brief Account for a received, parsed line (updates navigation and ACK state). */
  void onParsed(const ParseResult& r, double now_s);

  /** @return lines due for transmission at @p now_s (polls, commands, retries). */
  std::vector<std::string> tick(double now_s);

  /** @return and clear the events since the last call. */
  std::vector<LinkEvent> takeEvents();

  /** Latest navigation as seen from $OSI. */
  const NavSnapshot& nav() const { return nav_; }
  /** Latest $OSI, if any. */
  const std::optional<Osi>& lastOsi() const { return last_osi_; }
  /** True while a set-point is being forwarded. */
  bool commanding() const { return active_.has_value(); }
  /** Why the last set-point was released ("" if never). */
  const std::string& lastReleaseReason() const { return release_reason_; }
  /** Seconds since the last good line, or nullopt if none yet. */
  std::optional<double> secondsSinceRx(double now_s) const;
  /** Whether the link is silent (no good line within silence_timeout_s). */
  bool silent(double now_s) const;
  const LinkCounters& counters() const { return counters_; }
  const LinkConfig& config() const { return cfg_; }

 private:
  struct Pending {
    std::string line;
    double sent_s = 0.0;
    int retries = 0;
    bool is_setpoint = false;
  };
  void event(LinkEvent::Level l, const std::string& t) { events_.push_back({l, t}); }
  std::string encodeActive() const;
  void watchdog(double now_s);
  void sendTracked(int ack_type, const std::string& line, bool setpoint, double now_s,
                   std::vector<std::string>* out);

  LinkConfig cfg_;
  OmpEncoder encoder_;
  NavSnapshot nav_;
  std::optional<Osi> last_osi_;
  std::optional<HelmRequest> active_;
  bool active_dirty_ = false;
  std::optional<double> last_cmd_sent_s_;
  std::optional<double> next_poll_s_;
  std::optional<double> last_rx_s_;
  std::map<int, Pending> pending_;  // by ACK msg_type: one outstanding command per type
  std::vector<std::pair<int, std::string>> oneshots_;
  std::string release_reason_;
  LinkCounters counters_;
  std::vector<LinkEvent> events_;
};

}  // namespace protocol
}  // namespace iver3_interface
