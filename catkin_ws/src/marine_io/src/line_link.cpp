#include "marine_io/line_link.h"

#include <chrono>
#include <vector>

#include "marine_io/nmea.h"

namespace marine_io {

LineLink::LineLink(std::unique_ptr<Transport> transport, const LineLinkOptions& options)
    : transport_(std::move(transport)), opt_(options), framer_(options.max_line_length) {}

LineLink::~LineLink() {
  stop();
}

void LineLink::start(Callbacks callbacks) {
  if (running_.exchange(true)) return;
  cb_ = std::move(callbacks);
  thread_ = std::thread([this] { run(); });
}

void LineLink::stop() {
  {
    // Under the lock, so that the thread cannot miss the wake-up between test and wait.
    std::lock_guard<std::mutex> l(mu_);
    running_ = false;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  transport_->close();
  std::lock_guard<std::mutex> l(mu_);
  stats_.connected = false;
}

bool LineLink::sleepFor(double period_s) {
  std::unique_lock<std::mutex> l(mu_);
  if (period_s > 0.0) {
    cv_.wait_for(l, std::chrono::duration<double>(period_s), [this] { return !running_; });
  }
  return running_;
}

bool LineLink::writeLine(const std::string& line) {
  {
    std::lock_guard<std::mutex> l(mu_);
    if (!stats_.connected) {
      ++stats_.write_failures;
      return false;
    }
  }
  // Not under mu_: a full output buffer may hold the write for a while.
  const std::string out = line + kCrLf;
  const bool ok = transport_->write(out);
  std::lock_guard<std::mutex> l(mu_);
  if (ok) {
    stats_.bytes_tx += out.size();
    ++stats_.lines_tx;
  } else {
    ++stats_.write_failures;
  }
  return ok;
}

void LineLink::reconnect(const std::string& why) {
  std::lock_guard<std::mutex> l(mu_);
  reconnect_why_ = why.empty() ? "reconnect requested" : why;
}

LinkStats LineLink::stats() const {
  std::lock_guard<std::mutex> l(mu_);
  return stats_;
}

void LineLink::run() {
  std::vector<std::string> lines;
  char buf[1024];
  bool connected = false;
  while (running_) {
    if (!connected) {
      std::string err;
      if (!transport_->open(&err)) {
        {
          std::lock_guard<std::mutex> l(mu_);
          ++stats_.open_failures;
          stats_.last_error = err;
        }
        if (cb_.on_link) cb_.on_link(LinkEvent::kOpenFailed, err);
        sleepFor(opt_.reconnect_period_s);
        continue;
      }
      framer_.reset();
      connected = true;
      {
        std::lock_guard<std::mutex> l(mu_);
        stats_.connected = true;
        ++stats_.connects;
        reconnect_why_.clear();
      }
      if (cb_.on_link) cb_.on_link(LinkEvent::kConnected, transport_->describe());
    }

    std::size_t n = 0;
    const ReadStatus rs = transport_->read(buf, sizeof(buf), &n, opt_.read_timeout_s);
    if (rs == ReadStatus::kFinished) {
      {
        std::lock_guard<std::mutex> l(mu_);
        stats_.finished = true;
      }
      sleepFor(0.05);
      continue;
    }
    std::string lost_why = rs == ReadStatus::kLost ? "read failed (EOF, hang-up or I/O error)" : "";
    if (rs == ReadStatus::kData) {
      lines.clear();
      framer_.push(buf, n, &lines);
      const double t = transport_->now();
      {
        std::lock_guard<std::mutex> l(mu_);
        stats_.bytes_rx += n;
        stats_.framer = framer_.stats();
      }
      for (const auto& line : lines) {
        if (cb_.on_line) cb_.on_line(line, t);
      }
    }
    if (lost_why.empty() && cb_.on_cycle) cb_.on_cycle(transport_->now());
    {
      std::lock_guard<std::mutex> l(mu_);
      if (lost_why.empty() && !reconnect_why_.empty()) lost_why = reconnect_why_;
      reconnect_why_.clear();
    }
    if (!lost_why.empty()) {
      transport_->close();
      connected = false;
      {
        std::lock_guard<std::mutex> l(mu_);
        stats_.connected = false;
        ++stats_.disconnects;
        stats_.last_error = lost_why;
      }
      if (cb_.on_link) cb_.on_link(LinkEvent::kLost, lost_why);
      sleepFor(opt_.reconnect_period_s);
    }
  }
}

}  // namespace marine_io
