/**
 * @file line_transport.h
 * @brief Line-oriented transports for the modem link (ROS-free): a termios serial port with
 * reconnect, and a log-file replay that feeds recorded lines through the same path.
 */
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "micromodem_driver/protocol/nmea.h"

namespace micromodem_driver {
namespace transport {

/// Counters of a transport.
struct TransportStats {
  bool connected = false;
  uint64_t connects = 0;     ///< successful opens
  uint64_t disconnects = 0;  ///< EIO, hang-up, EOF or write failure
  uint64_t open_failures = 0;
  uint64_t bytes_rx = 0;
  uint64_t bytes_tx = 0;
  uint64_t write_failures = 0;  ///< lines dropped because the port was down
  protocol::FramerStats framer;
  bool finished = false;  ///< replay: end of file reached
};

/// Abstract line transport. Callbacks run on the transport's own reader thread.
class LineTransport {
 public:
  /// One received line without CR/LF, and the host UTC epoch time (s) it was read (or logged).
  using LineCallback = std::function<void(const std::string& line, double host_sec)>;
  /// Connection state changes: true on (re)connect, false on loss.
  using LinkCallback = std::function<void(bool connected)>;

  virtual ~LineTransport() = default;
  /// Start the reader thread. Never blocks on the device.
  virtual void start(LineCallback on_line, LinkCallback on_link) = 0;
  /// Stop and join; closes the device first so a blocking read returns.
  virtual void stop() = 0;
  /// Queue one line (CR LF is appended). @return false when the link is down.
  virtual bool write(const std::string& line) = 0;
  virtual TransportStats stats() const = 0;
};

/// termios serial port (also works on a pty). Reopens the path after EIO, hang-up or unplug.
class SerialTransport : public LineTransport {
 public:
  /**
   * @param path device or symlink, e.g. /dev/ttyUSB0
   * @param baud one of 4800 ... 230400
   * @param reconnect_period_sec wait between open attempts (s)
   * @param max_line_length longest accepted line (bytes)
   */
  SerialTransport(std::string path, int baud, double reconnect_period_sec,
                  std::size_t max_line_length);
  ~SerialTransport() override;

  void start(LineCallback on_line, LinkCallback on_link) override;
  void stop() override;
  bool write(const std::string& line) override;
  TransportStats stats() const override;

  /// True when @p baud is supported.
  static bool validBaud(int baud);

 private:
  void loop();
  bool openPort();
  void closePort(bool count_disconnect);

  const std::string path_;
  const int baud_;
  const double reconnect_sec_;
  protocol::LineFramer framer_;
  LineCallback on_line_;
  LinkCallback on_link_;
  mutable std::mutex mtx_;  // guards fd_ and stats_
  std::condition_variable cv_;
  int fd_ = -1;
  TransportStats stats_;
  std::atomic<bool> running_{false};
  std::thread thread_;
};

/// Replays a file of `[<UTC epoch s> ]<line>` lines through the same callback as the serial port.
class ReplayTransport : public LineTransport {
 public:
  /**
   * @param path log file
   * @param realtime pace lines by their timestamps (scaled by @p rate); else as fast as possible
   * @param rate playback speed factor when @p realtime
   * @param start_gate optional predicate polled every 50 ms before playback starts (e.g. "a
   *        subscriber is connected"); playback starts anyway after @p gate_timeout_sec
   */
  ReplayTransport(std::string path, bool realtime, double rate, std::size_t max_line_length,
                  std::function<bool()> start_gate = nullptr, double gate_timeout_sec = 10.0);
  ~ReplayTransport() override;

  void start(LineCallback on_line, LinkCallback on_link) override;
  void stop() override;
  /// Lines written during replay go nowhere; they are counted.
  bool write(const std::string& line) override;
  TransportStats stats() const override;

 private:
  void loop();
  bool sleepFor(double sec);

  const std::string path_;
  const bool realtime_;
  const double rate_;
  std::function<bool()> gate_;
  const double gate_timeout_;
  protocol::LineFramer framer_;
  LineCallback on_line_;
  LinkCallback on_link_;
  mutable std::mutex mtx_;
  std::condition_variable cv_;
  TransportStats stats_;
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace transport
}  // namespace micromodem_driver
