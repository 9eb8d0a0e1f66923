#include "iver3_interface/driver/frontseat_driver.h"

#include <chrono>
#include <utility>
#include <vector>

namespace iver3_interface {
namespace driver {

using protocol::LinkEvent;

FrontseatDriver::FrontseatDriver(const DriverConfig& cfg, std::unique_ptr<Transport> transport,
                                 protocol::FrontseatLink::OmpEncoder encoder, Callbacks callbacks)
    : cfg_(cfg),
      transport_(std::move(transport)),
      cb_(std::move(callbacks)),
      link_(cfg.link, std::move(encoder)) {
  status_.transport = transport_->describe();
}

FrontseatDriver::~FrontseatDriver() {
  stop();
}

void FrontseatDriver::start() {
  if (running_.exchange(true)) return;
  worker_ = std::thread([this] { run(); });
}

void FrontseatDriver::stop() {
  running_ = false;
  if (worker_.joinable()) worker_.join();
  transport_->close();
}

protocol::HelmDecision FrontseatDriver::submit(const protocol::HelmRequest& req) {
  protocol::HelmDecision d;
  {
    std::lock_guard<std::mutex> l(mu_);
    if (!transport_->writable()) {
      d.reason = "transport_read_only";
    } else if (!status_.connected) {
      d.reason = "not_connected";
    } else {
      d = link_.submit(req, transport_->now());
    }
  }
  if (!d.accepted && (d.reason == "transport_read_only" || d.reason == "not_connected")) {
    if (cb_.on_event) cb_.on_event({LinkEvent::Level::kWarn, "refused helm command: " + d.reason});
  }
  emitEvents();
  return d;
}

std::string FrontseatDriver::sendCommand(protocol::SentenceType type, const std::string& line) {
  std::lock_guard<std::mutex> l(mu_);
  if (!transport_->writable()) return "transport_read_only";
  if (!status_.connected) return "not_connected";
  link_.sendCommand(type, line, transport_->now());
  return "ok";
}

void FrontseatDriver::release(const std::string& why) {
  {
    std::lock_guard<std::mutex> l(mu_);
    link_.release(why);
  }
  emitEvents();
}

DriverStatus FrontseatDriver::status() const {
  std::lock_guard<std::mutex> l(mu_);
  DriverStatus s = status_;
  s.link = link_.counters();
  s.commanding = link_.commanding();
  s.last_release_reason = link_.lastReleaseReason();
  s.seconds_since_rx = link_.secondsSinceRx(transport_->now());
  return s;
}

std::optional<protocol::Osi> FrontseatDriver::lastOsi() const {
  std::lock_guard<std::mutex> l(mu_);
  return link_.lastOsi();
}

void FrontseatDriver::emitEvents() {
  std::vector<LinkEvent> ev;
  {
    std::lock_guard<std::mutex> l(mu_);
    ev = link_.takeEvents();
  }
  if (cb_.on_event) {
    for (const auto& e : ev) cb_.on_event(e);
  }
}

void FrontseatDriver::run() {
  using Clock = std::chrono::steady_clock;
  auto next_attempt = Clock::now();
  std::optional<double> connected_since;
  char buf[1024];
  while (running_) {
    if (!transport_->isOpen()) {
      if (Clock::now() < next_attempt) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        continue;
      }
      std::string err;
      const bool ok = transport_->open(&err);
      {
        std::lock_guard<std::mutex> l(mu_);
        status_.connected = ok;
        if (!ok) status_.last_error = err;
      }
      if (!ok) {
        next_attempt = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(cfg_.reconnect_period_s));
        if (cb_.on_event) cb_.on_event({LinkEvent::Level::kWarn, "open failed: " + err});
        continue;
      }
      framer_.reset();
      connected_since = transport_->now();
      if (cb_.on_event) {
        cb_.on_event({LinkEvent::Level::kInfo, "connected to " + transport_->describe()});
      }
    }

    std::size_t n = 0;
    const ReadStatus rs = transport_->read(buf, sizeof(buf), &n, cfg_.io_period_s);
    if (rs == ReadStatus::kFinished) {
      {
        std::lock_guard<std::mutex> l(mu_);
        status_.finished = true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      continue;
    }
    bool lost = rs == ReadStatus::kLost;
    std::vector<std::string> lines;
    if (rs == ReadStatus::kData) framer_.push(buf, n, &lines);

    const double t = transport_->now();
    std::vector<std::pair<protocol::ParseResult, std::string>> parsed;
    std::vector<std::string> out;
    {
      std::lock_guard<std::mutex> l(mu_);
      // The framer belongs to this thread; status() reads these copies.
      status_.framer_garbage_bytes = framer_.garbageBytes();
      status_.framer_overflow_lines = framer_.overflowLines();
      for (const auto& line : lines) {
        protocol::ParseResult r = protocol::parseLine(line, cfg_.link.proto);
        if (!r.ok) ++status_.rx_errors[r.error];
        link_.onParsed(r, t);
        parsed.emplace_back(std::move(r), line);
      }
      if (transport_->writable()) out = link_.tick(t);
      // A silent link is reopened: a USB adapter that re-enumerated or a UVC restart leaves
      // the old fd open but dead.
      const double since = link_.secondsSinceRx(t).value_or(t - connected_since.value_or(t));
      if (!lost && cfg_.silence_reconnect_s > 0 && since > cfg_.silence_reconnect_s &&
          t - connected_since.value_or(t) > cfg_.silence_reconnect_s) {
        lost = true;
        status_.last_error = "silent for " + std::to_string(since) + " s";
      }
    }
    for (const auto& p : parsed) {
      if (cb_.on_rx) cb_.on_rx(p.first, p.second, t);
    }
    for (const auto& line : out) {
      const bool ok = transport_->write(line);
      std::lock_guard<std::mutex> l(mu_);
      if (ok) {
        ++status_.tx_lines;
      } else {
        ++status_.write_failures;
        lost = true;
      }
    }
    if (cb_.on_tx) {
      for (const auto& line : out) cb_.on_tx(protocol::trim(line), t);
    }
    emitEvents();
    if (lost) {
      transport_->close();
      {
        std::lock_guard<std::mutex> l(mu_);
        status_.connected = false;
        ++status_.reconnects;
        link_.release("link lost");
      }
      emitEvents();
      if (cb_.on_event) {
        cb_.on_event(
            {LinkEvent::Level::kWarn, "link to " + transport_->describe() + " lost, reopening"});
      }
      next_attempt = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(cfg_.reconnect_period_s));
    }
  }
}

}  // namespace driver
}  // namespace iver3_interface
