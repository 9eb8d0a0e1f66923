/**
 * @file line_link.h
 * @brief A line-oriented link over any Transport, on its own reader thread: opens and reopens
 * the transport, frames what it reads and hands out lines with their stamps (ROS-free).
 *
 * Both drivers run their device this way: the serial port reconnects after EIO, hang-up or
 * unplug, and a replay feeds recorded lines through exactly the same path.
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

#include "marine_io/line_framer.h"
#include "marine_io/transport.h"

namespace marine_io {

/** Counters and state of a LineLink. */
struct LinkStats {
  bool connected = false;
  bool finished = false;  ///< a replay reached its end
  uint64_t connects = 0;
  uint64_t disconnects = 0;  ///< losses (EOF, hang-up, I/O error, write failure, reconnect())
  uint64_t open_failures = 0;
  uint64_t bytes_rx = 0;
  uint64_t bytes_tx = 0;  ///< line ends included
  uint64_t lines_tx = 0;
  uint64_t write_failures = 0;  ///< lines not written (link down, or the write failed)
  FramerStats framer;
  std::string last_error;  ///< latest open failure or loss reason
};

/** What happened to the link. */
enum class LinkEvent {
  kConnected,   ///< opened; detail = the transport's description
  kOpenFailed,  ///< an open attempt failed; detail = why (retried after the reconnect period)
  kLost,        ///< the link was lost and closed; detail = why (reopened after the period)
};

/** Options of a LineLink. */
struct LineLinkOptions {
  double reconnect_period_s = 1.0;  ///< wait after a failed open or a loss (s), > 0
  std::size_t max_line_length = kDefaultMaxLineLength;  ///< framer limit (bytes)
  double read_timeout_s = 0.1;  ///< longest read wait = period of on_cycle when idle (s)
};

/** The threaded link. */
class LineLink {
 public:
  /** Called on the link thread, never with an internal lock held: they may call writeLine(),
   * reconnect() and stats(). */
  struct Callbacks {
    /** One received line (no line end) and its stamp: the transport clock when it was read. */
    std::function<void(const std::string& line, double stamp_s)> on_line;
    std::function<void(LinkEvent event, const std::string& detail)> on_link;
    /** After every read (data or timeout) while connected, with the transport clock (s). */
    std::function<void(double now_s)> on_cycle;
  };

  LineLink(std::unique_ptr<Transport> transport, const LineLinkOptions& options);
  /** Stops and joins the thread. */
  ~LineLink();

  /** @brief Start the link thread; returns at once (opening happens on the thread). */
  void start(Callbacks callbacks);
  /** @brief Stop and join, then close the transport; idempotent. */
  void stop();

  /**
   * @brief Write @p line followed by CR LF. Any thread.
   * @param line one sentence without a line end: the serializers of both drivers return none,
   *        so that the line end is added here and only here.
   * @return false (counted in write_failures) when the link is down or the write failed; the
   *         line is then dropped, not queued.
   */
  bool writeLine(const std::string& line);
  /** @brief Close and reopen the link at the next cycle (e.g. it went silent). Any thread. */
  void reconnect(const std::string& why);

  LinkStats stats() const;
  /** @return the transport's data clock (s). */
  double now() const { return transport_->now(); }
  bool writable() const { return transport_->writable(); }
  std::string describe() const { return transport_->describe(); }

 private:
  void run();
  bool sleepFor(double period_s);

  std::unique_ptr<Transport> transport_;
  LineLinkOptions opt_;
  Callbacks cb_;
  LineFramer framer_;      // link thread only; stats_ holds a copy
  mutable std::mutex mu_;  // guards stats_, reconnect_why_
  std::condition_variable cv_;
  LinkStats stats_;
  std::string reconnect_why_;
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace marine_io
