/**
 * @file replay.h
 * @brief Replay of a timestamped sentence log (log_line.h) through the Transport interface, and
 * the clock that paces it (ROS-free).
 */
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <functional>
#include <optional>
#include <string>

#include "marine_io/transport.h"

namespace marine_io {

/**
 * @brief Maps log time to wall time: a line stamped t is due at
 * wall0 + (t - t0) / rate, t0 being the first stamp seen after start().
 */
class ReplayClock {
 public:
  /** @param rate speed factor (2 = twice as fast); 0 = as fast as possible (always due). */
  explicit ReplayClock(double rate) : rate_(rate > 0.0 ? rate : 0.0) {}
  /** @brief Start playback at wall time @p wall_s (s, UTC epoch). */
  void start(double wall_s) {
    wall0_ = wall_s;
    log0_.reset();
  }
  /** @return the wall time (s) at which a line stamped @p log_s (s) is due. */
  double due(double log_s) {
    if (rate_ <= 0.0) return wall0_;
    if (!log0_) log0_ = log_s;
    return wall0_ + (log_s - *log0_) / rate_;
  }
  double rate() const { return rate_; }

 private:
  double rate_;
  double wall0_ = 0.0;
  std::optional<double> log0_;
};

/** When and how fast a replay plays. */
struct ReplayOptions {
  double rate = 1.0;           ///< speed factor; 0 = as fast as possible
  double start_delay_s = 0.0;  ///< wall time between open() and the first line (s)
  /** Optional: after the delay, playback waits until this returns true (e.g. "a subscriber is
   * connected"), polled every 50 ms, but at most gate_timeout_s. Called on the reader thread. */
  std::function<bool()> start_gate;
  double gate_timeout_s = 10.0;  ///< (s)
};

/**
 * @brief Replays a log file as if its lines arrived from a device.
 *
 * Every record comes out as its sentence + CR LF, at its recorded pace. now() is the stamp of
 * the latest line handed out: a line without a stamp takes the previous line's stamp, and before
 * the first stamp the wall clock. Blank and comment lines are skipped; lines with a bad stamp
 * are skipped and counted. Writes are accepted and dropped. close() keeps the position: a
 * replay is never reconnected, so a reopen continues where it was.
 */
class ReplayTransport : public Transport {
 public:
  ReplayTransport(const std::string& path, const ReplayOptions& options);
  bool open(std::string* error) override;
  void close() override {}
  bool isOpen() const override { return open_; }
  ReadStatus read(char* buf, std::size_t cap, std::size_t* n, double timeout_s) override;
  bool write(const std::string& data) override;
  double now() const override;
  bool writable() const override { return false; }
  std::string describe() const override { return "replay:" + path_; }
  /** Records handed out so far. */
  std::size_t linesReplayed() const { return lines_; }
  /** Lines skipped for a bad stamp (log_line.h). */
  std::size_t badStampLines() const { return bad_stamp_lines_; }

 private:
  bool loadNext();
  bool waitUntil(double wall_s, double timeout_s);

  std::string path_;
  ReplayOptions opt_;
  ReplayClock clock_;
  std::ifstream in_;
  bool open_ = false;
  bool started_ = false;
  double open_wall_s_ = 0.0;
  std::optional<std::string> next_line_;
  std::optional<double> next_stamp_;
  std::optional<double> last_stamp_;
  // Read by other threads (helm callbacks, diagnostics) while the reader advances it.
  std::atomic<double> file_now_{0.0};
  std::atomic<bool> have_stamp_{false};
  std::string pending_;  // bytes of the current line not yet handed out
  std::size_t lines_ = 0;
  std::size_t bad_stamp_lines_ = 0;
};

}  // namespace marine_io
