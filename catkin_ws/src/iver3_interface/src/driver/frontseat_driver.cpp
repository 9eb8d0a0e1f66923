#include "iver3_interface/driver/frontseat_driver.h"

#include <utility>
#include <vector>

namespace iver3_interface {
namespace driver {

using protocol::LinkEvent;

namespace {
marine_io::LineLinkOptions ioOptions(const DriverConfig& cfg) {
  marine_io::LineLinkOptions o;
  o.reconnect_period_s = cfg.reconnect_period_s;
  o.read_timeout_s = cfg.io_period_s;
  return o;
}
}  // namespace

std::unique_ptr<FrontseatDriver> FrontseatDriver::create(
    const DriverConfig& cfg, protocol::FrontseatLink::OmpEncoder encoder, Callbacks callbacks,
    std::string* error) {
  marine_io::TransportResult t = marine_io::makeTransport(cfg.transport);
  if (!t.ok()) {
    *error = "transport: " + t.error;
    return nullptr;
  }
  return std::make_unique<FrontseatDriver>(cfg, std::move(t.transport), std::move(encoder),
                                           std::move(callbacks));
}

FrontseatDriver::FrontseatDriver(const DriverConfig& cfg,
                                 std::unique_ptr<marine_io::Transport> transport,
                                 protocol::FrontseatLink::OmpEncoder encoder, Callbacks callbacks)
    : cfg_(cfg),
      cb_(std::move(callbacks)),
      link_(cfg.link, std::move(encoder)),
      io_(std::move(transport), ioOptions(cfg)) {
  status_.transport = io_.describe();
}

FrontseatDriver::~FrontseatDriver() {
  stop();
}

void FrontseatDriver::start() {
  marine_io::LineLink::Callbacks cb;
  cb.on_line = [this](const std::string& l, double t) { onLine(l, t); };
  cb.on_link = [this](marine_io::LinkEvent e, const std::string& d) { onLink(e, d); };
  cb.on_cycle = [this](double t) { onCycle(t); };
  io_.start(std::move(cb));
}

void FrontseatDriver::stop() {
  io_.stop();
}

protocol::HelmDecision FrontseatDriver::submit(const protocol::HelmRequest& req) {
  protocol::HelmDecision d;
  {
    std::lock_guard<std::mutex> l(mu_);
    if (!io_.writable()) {
      d.reason = "transport_read_only";
    } else if (!status_.connected) {
      d.reason = "not_connected";
    } else {
      d = link_.submit(req, io_.now());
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
  if (!io_.writable()) return "transport_read_only";
  if (!status_.connected) return "not_connected";
  link_.sendCommand(type, line, io_.now());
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
  const marine_io::LinkStats io = io_.stats();
  std::lock_guard<std::mutex> l(mu_);
  DriverStatus s = status_;
  s.finished = io.finished;
  s.framer_garbage_bytes = io.framer.garbage_bytes;
  s.framer_overflow_lines = io.framer.overflow_lines;
  s.framer_restarted_lines = io.framer.restarted_lines;
  s.link = link_.counters();
  s.commanding = link_.commanding();
  s.last_release_reason = link_.lastReleaseReason();
  s.seconds_since_rx = link_.secondsSinceRx(io_.now());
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

void FrontseatDriver::onLink(marine_io::LinkEvent e, const std::string& detail) {
  switch (e) {
    case marine_io::LinkEvent::kConnected: {
      {
        std::lock_guard<std::mutex> l(mu_);
        status_.connected = true;
        connected_since_ = io_.now();
      }
      if (cb_.on_event) cb_.on_event({LinkEvent::Level::kInfo, "connected to " + detail});
      break;
    }
    case marine_io::LinkEvent::kOpenFailed: {
      {
        std::lock_guard<std::mutex> l(mu_);
        status_.connected = false;
        status_.last_error = detail;
      }
      if (cb_.on_event) cb_.on_event({LinkEvent::Level::kWarn, "open failed: " + detail});
      break;
    }
    case marine_io::LinkEvent::kLost: {
      {
        std::lock_guard<std::mutex> l(mu_);
        status_.connected = false;
        ++status_.reconnects;
        link_.release("link lost");
      }
      emitEvents();
      if (cb_.on_event) {
        cb_.on_event({LinkEvent::Level::kWarn, "link to " + io_.describe() + " lost, reopening"});
      }
      break;
    }
  }
}

void FrontseatDriver::onLine(const std::string& line, double t) {
  protocol::ParseResult r = protocol::parseLine(line, cfg_.link.proto);
  {
    std::lock_guard<std::mutex> l(mu_);
    if (!r.ok) ++status_.rx_errors[r.error];
    link_.onParsed(r, t);
  }
  if (cb_.on_rx) cb_.on_rx(r, line, t);
}

void FrontseatDriver::onCycle(double t) {
  std::vector<std::string> out;
  std::string reconnect_why;
  {
    std::lock_guard<std::mutex> l(mu_);
    if (io_.writable()) out = link_.tick(t);
    // A silent link is reopened: a USB adapter that re-enumerated or a UVC restart leaves
    // the old fd open but dead.
    const double up_for = t - connected_since_.value_or(t);
    const double since = link_.secondsSinceRx(t).value_or(up_for);
    if (cfg_.silence_reconnect_s > 0 && since > cfg_.silence_reconnect_s &&
        up_for > cfg_.silence_reconnect_s) {
      reconnect_why = "silent for " + std::to_string(since) + " s";
      status_.last_error = reconnect_why;
    }
  }
  for (const auto& line : out) {
    const bool ok = io_.writeLine(line);
    std::lock_guard<std::mutex> l(mu_);
    if (ok) {
      ++status_.tx_lines;
    } else {
      ++status_.write_failures;
      if (reconnect_why.empty()) reconnect_why = "write failed";
    }
  }
  if (cb_.on_tx) {
    for (const auto& line : out) cb_.on_tx(line, t);
  }
  emitEvents();
  if (!reconnect_why.empty()) io_.reconnect(reconnect_why);
}

}  // namespace driver
}  // namespace iver3_interface
