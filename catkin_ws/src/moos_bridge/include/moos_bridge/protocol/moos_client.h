/**
 * @file moos_client.h
 * @brief A ROS-free MOOS V10 client: TCP connection to a MOOSDB with handshake, registrations,
 * notifications, heartbeat, reconnect with backoff and a bounded outbox.
 *
 * One worker thread owns the connection, a marine_io::TcpTransport (the drivers' transport
 * interface, `tcp://host:port` in marine_io's factory). The connect/handshake/backoff loop stays
 * here rather than in marine_io::LineLink: MOOS packets are binary and length-prefixed, not
 * lines, and a session starts with the handshake. The worker connects, handshakes as an
 * asynchronous client, then
 * sends the outbox (and a timing message, the heartbeat, every heartbeat_period_s) and reads
 * whatever the DB pushes. The DB answers every packet that carries a timing message, so a link
 * that stays silent for link_timeout_s is dead: the client drops it and reconnects. Callbacks
 * run on the worker thread and must not block.
 */
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "moos_bridge/protocol/moos_message.h"

namespace marine_io {
class TcpTransport;
}

namespace moos_bridge {
namespace protocol {

/// How the DB's clock skew enters MOOS time.
enum class SkewMode {
  kAuto,    ///< as core-moos clients: only when the DB reports another host name
  kAlways,  ///< always (the welcome's skew, then refined by each heartbeat's round trip)
  kNever,   ///< MOOS time = local UNIX time
};

/// Client settings. Times in seconds.
struct ClientConfig {
  std::string host = "localhost";
  int port = 9000;
  std::string name = "moos_bridge";  ///< unique among the DB's clients
  double heartbeat_period_s = 1.0;   ///< timing message period (the DB drops clients silent 5 s)
  double link_timeout_s = 3.0;       ///< nothing received for this long: reconnect
  double connect_timeout_s = 2.0;    ///< TCP connect plus welcome
  double reconnect_min_s = 0.5;      ///< first retry delay; doubles up to reconnect_max_s
  double reconnect_max_s = 5.0;
  std::size_t outbox_limit = 1024;  ///< messages; beyond it the oldest are dropped and counted
  SkewMode skew_mode = SkewMode::kAuto;
  DecodeLimits limits;
};

/// Counters and link state, copied under the lock.
struct ClientStatus {
  bool connected = false;
  uint64_t connects = 0;  ///< successful handshakes
  uint64_t connect_failures = 0;
  uint64_t disconnects = 0;
  uint64_t packets_in = 0;
  uint64_t packets_out = 0;
  uint64_t msgs_in = 0;   ///< delivered to the mail callback
  uint64_t msgs_out = 0;  ///< user messages sent (heartbeats not counted)
  uint64_t outbox_dropped = 0;
  uint64_t bytes_in = 0;
  uint64_t bytes_out = 0;
  std::map<std::string, uint64_t> errors;  ///< decode and link errors by reason
  double skew_s = 0.0;                     ///< MOOS time - local UNIX time (s)
  double last_rx_wall = 0.0;  ///< local UNIX time of the last bytes received (s), 0 never
  std::string community;      ///< from the welcome
  std::string db_host;        ///< the DB's host name, from the welcome
  std::string last_error;
};

/// The client.
class MoosClient {
 public:
  using MailCallback = std::function<void(const std::vector<MoosMessage>&)>;
  using LinkCallback = std::function<void(bool connected, const std::string& why)>;
  /// Local UNIX time (s); injectable for tests.
  using Clock = std::function<double()>;

  explicit MoosClient(const ClientConfig& cfg, Clock clock = Clock());
  ~MoosClient();
  MoosClient(const MoosClient&) = delete;
  MoosClient& operator=(const MoosClient&) = delete;

  void setMailCallback(MailCallback cb);
  void setLinkCallback(LinkCallback cb);

  /// Start the worker thread (returns at once).
  void start();
  /// Stop and join; closes the socket.
  void stop();

  /**
   * @brief Subscribe to @p key. Kept across reconnects (re-sent after every handshake).
   * @param interval_s minimum time between deliveries (s); 0 = every posting
   */
  void subscribe(const std::string& key, double interval_s = 0.0);
  void unsubscribe(const std::string& key);
  /// Queue a notification of a double. Returns false (and counts) when not connected.
  bool notify(const std::string& key, double value);
  /// Queue a notification of a string (binary-safe).
  bool notify(const std::string& key, const std::string& text);
  /// The same, stamped @p moos_time_s (s, MOOS time, as moosTime() returns) instead of now:
  /// postings that describe one instant (NAV_X and NAV_Y of one fix) carry one time, so a
  /// reader can pair them even when the process is preempted between the two calls.
  bool notifyAt(const std::string& key, double value, double moos_time_s);
  bool notifyAt(const std::string& key, const std::string& text, double moos_time_s);

  /// MOOS time now: local UNIX time plus the DB's skew (s).
  double moosTime() const;
  bool connected() const { return connected_.load(); }
  ClientStatus status() const;

 private:
  void run();
  bool connectAndHandshake(std::string* why);
  bool sendAll(const std::vector<uint8_t>& bytes, std::string* why);
  bool serviceLink(std::string* why);
  bool queue(MoosMessage m);
  void closeLink();
  void countError(const std::string& reason);
  double moosTimeLocked() const;
  double now() const { return clock_(); }

  ClientConfig cfg_;
  Clock clock_;
  std::atomic<bool> running_{false};
  std::atomic<bool> connected_{false};
  std::thread worker_;
  std::unique_ptr<marine_io::TcpTransport> link_;  // worker thread only
  PacketFramer framer_;                            // worker thread only
  double last_timing_sent_ = 0;                    // worker thread only (local s)

  mutable std::mutex mutex_;  // guards everything below
  std::condition_variable wake_;
  std::deque<MoosMessage> outbox_;
  std::map<std::string, double> subscriptions_;
  ClientStatus status_;
  double skew_s_ = 0.0;
  bool apply_skew_ = false;
  int32_t next_id_ = 0;
  MailCallback on_mail_;
  LinkCallback on_link_;
};

/// Local UNIX time from the system clock (s).
double systemUnixTime();

}  // namespace protocol
}  // namespace moos_bridge
