#include "micromodem_driver/driver/modem_driver.h"

#include <chrono>
#include <cmath>
#include <utility>

#include "marine_io/civil_time.h"

namespace micromodem_driver {
namespace driver {

using namespace protocol;

marine_io::TransportOptions modemTransportDefaults() {
  marine_io::TransportOptions t;
  t.kind = marine_io::TransportKind::kSerial;
  t.path = "/dev/ttyUSB0";
  t.serial.baud = 19200;
  t.serial.flush_on_open = false;
  t.serial.deassert_rts = true;
  return t;
}

namespace {
bool validate(const ModemDriverOptions& o, std::string* error) {
  std::string why;
  if (!(o.reconnect_period_s > 0.0)) {
    *error = "reconnect_period_s must be > 0";
  } else if (!(o.keepalive_period_s >= 0.0)) {
    *error = "keepalive_period_s must be >= 0 (0 = never)";
  } else if (!(o.allowed_clock_skew_s >= 0.0)) {
    *error = "allowed_clock_skew_s must be >= 0";
  } else if (o.tdma_enabled && !validateTdma(o.tdma, &why)) {
    *error = "tdma: " + why;
  } else {
    return true;
  }
  return false;
}
}  // namespace

std::unique_ptr<ModemDriver> ModemDriver::create(const ModemDriverOptions& options,
                                                 Callbacks callbacks, std::string* error) {
  marine_io::TransportResult t = marine_io::makeTransport(options.transport);
  if (!t.ok()) {
    *error = "transport: " + t.error;
    return nullptr;
  }
  return create(options, std::move(t.transport), std::move(callbacks), error);
}

std::unique_ptr<ModemDriver> ModemDriver::create(const ModemDriverOptions& options,
                                                 std::unique_ptr<marine_io::Transport> transport,
                                                 Callbacks callbacks, std::string* error) {
  if (!transport) {
    *error = "no transport";
    return nullptr;
  }
  if (!validate(options, error)) return nullptr;
  return std::unique_ptr<ModemDriver>(
      new ModemDriver(options, std::move(transport), std::move(callbacks)));
}

ModemDriver::ModemDriver(const ModemDriverOptions& options,
                         std::unique_ptr<marine_io::Transport> transport, Callbacks callbacks)
    : opt_(options), cb_(std::move(callbacks)), live_(transport->writable()) {
  EngineOutput out;
  // The engine is only called with engine_mtx_ held: writes happen in its order, and whatever
  // reaches a callback waits in pending_ until the lock is released.
  out.send = [this](const std::string& l) { sendLine(l); };
  out.range = [this](const OwttResult& r) {
    Output o{Output::Kind::kRange, {}, {}, r, {}};
    pending_.push_back(std::move(o));
  };
  out.uplink = [this](const UplinkFrame& f) {
    pending_.push_back(Output{Output::Kind::kUplink, {}, {}, {}, f});
  };
  out.status = [this](const std::string& level, const std::string& text) {
    pending_.push_back(Output{Output::Kind::kStatus, text, level, {}, {}});
  };
  engine_ = std::make_unique<ModemEngine>(opt_.engine, out);
  marine_io::LineLinkOptions lo;
  lo.reconnect_period_s = opt_.reconnect_period_s;
  lo.max_line_length = opt_.engine.max_line_length;
  link_ = std::make_unique<marine_io::LineLink>(std::move(transport), lo);
  if (live_ && opt_.tdma_enabled) {
    tdma_ = std::make_unique<TdmaRunner>(TdmaSchedule(opt_.tdma), marine_io::wallNow,
                                         [this](const SlotEvent& ev) { onSlot(ev); });
  }
}

ModemDriver::~ModemDriver() {
  stop();
}

void ModemDriver::start() {
  if (running_.exchange(true)) return;
  if (live_ && opt_.set_clock) clock_thread_ = std::thread(&ModemDriver::clockLoop, this);
  marine_io::LineLink::Callbacks cb;
  cb.on_line = [this](const std::string& l, double t) { onLine(l, t); };
  cb.on_link = [this](marine_io::LinkEvent e, const std::string& d) { onLink(e, d); };
  cb.on_cycle = [this](double t) { onCycle(t); };
  link_->start(std::move(cb));
  if (tdma_) tdma_->start();
}

void ModemDriver::stop() {
  {
    // Under the mutex, so the clock thread cannot miss the wake-up between test and wait.
    std::lock_guard<std::mutex> lk(clock_mtx_);
    running_ = false;
  }
  clock_cv_.notify_all();
  if (tdma_) tdma_->stop();
  link_->stop();
  if (clock_thread_.joinable()) clock_thread_.join();
}

std::vector<ModemDriver::Output> ModemDriver::takeOutput() {
  std::vector<Output> out;
  out.swap(pending_);
  return out;
}

void ModemDriver::flush(std::vector<Output>* out) {
  for (const auto& o : *out) {
    switch (o.kind) {
      case Output::Kind::kSend:
        if (cb_.on_tx) cb_.on_tx(o.text, link_->now());
        break;
      case Output::Kind::kRange:
        if (cb_.on_range) cb_.on_range(o.range);
        break;
      case Output::Kind::kStatus:
        if (cb_.on_status) cb_.on_status(o.level, o.text);
        break;
      case Output::Kind::kUplink:
        if (cb_.on_uplink) cb_.on_uplink(o.uplink);
        break;
    }
  }
  out->clear();
}

void ModemDriver::sendLine(const std::string& line) {
  ++tx_lines_;
  link_->writeLine(line);
  pending_.push_back(Output{Output::Kind::kSend, line, {}, {}, {}});
}

void ModemDriver::sendStartup() {
  std::vector<Output> out;
  {
    std::lock_guard<std::mutex> lk(engine_mtx_);
    for (const auto& l : engine_->startupLines()) sendLine(l);
    ++startup_configs_;
    last_keepalive_s_ = marine_io::wallNow();  // the start-up lines end with a query
    out = takeOutput();
  }
  flush(&out);
  if (opt_.set_clock) requestClockSet(true);
}

void ModemDriver::onLine(const std::string& line, double stamp_s) {
  if (cb_.on_rx) cb_.on_rx(line, stamp_s);
  bool clock_set = false;
  bool rebooted = false;
  std::vector<Output> out;
  {
    std::lock_guard<std::mutex> lk(engine_mtx_);
    const double skew_before = engine_->stats().modem_clock_skew_s;
    const uint64_t reboots_before = engine_->stats().reboots;
    engine_->onLine(line, stamp_s);
    const double skew = engine_->stats().modem_clock_skew_s;
    clock_set = skew != skew_before && std::fabs(skew) > opt_.allowed_clock_skew_s;
    rebooted = engine_->stats().reboots != reboots_before;
    out = takeOutput();
  }
  flush(&out);
  if (!live_) return;
  // A rebooted modem may have lost volatile settings and its clock (goby does the same).
  if (rebooted) {
    sendStartup();
  } else if (clock_set && opt_.set_clock) {
    requestClockSet(false);
  }
}

void ModemDriver::onLink(marine_io::LinkEvent e, const std::string& detail) {
  if (e == marine_io::LinkEvent::kOpenFailed) return;  // retried; counted in the link stats
  const bool up = e == marine_io::LinkEvent::kConnected;
  if (cb_.on_link) cb_.on_link(up, detail);
  if (up && live_) sendStartup();
}

void ModemDriver::onCycle(double) {
  if (!live_ || !(opt_.keepalive_period_s > 0.0)) return;
  const double now = marine_io::wallNow();
  std::vector<Output> out;
  {
    std::lock_guard<std::mutex> lk(engine_mtx_);
    if (now - last_keepalive_s_ < opt_.keepalive_period_s) return;
    last_keepalive_s_ = now;
    ++keepalives_;
    sendLine(engine_->keepAliveLine());
    out = takeOutput();
  }
  flush(&out);
}

void ModemDriver::onSlot(const SlotEvent& ev) {
  std::vector<Output> out;
  {
    std::lock_guard<std::mutex> lk(engine_mtx_);
    engine_->onSlot(opt_.tdma.slots[ev.index], ev, marine_io::wallNow());
    out = takeOutput();
  }
  flush(&out);
}

void ModemDriver::requestClockSet(bool reset_attempts) {
  std::lock_guard<std::mutex> lk(clock_mtx_);
  if (reset_attempts) clock_attempts_ = 0;
  // goby gives up too; diagnostics keep showing the skew.
  if (clock_attempts_ >= opt_.max_clock_attempts) return;
  clock_request_ = true;
  clock_cv_.notify_all();
}

void ModemDriver::clockLoop() {
  std::unique_lock<std::mutex> lk(clock_mtx_);
  while (running_) {
    clock_cv_.wait(lk, [this] { return clock_request_ || !running_; });
    if (!running_) break;
    clock_request_ = false;
    ++clock_attempts_;
    // WHOI's sync-nav note: send 50-100 ms after a second boundary, carrying the next second.
    const double now = marine_io::wallNow();
    const double boundary = std::floor(now) + 1.0;
    clock_cv_.wait_for(lk, std::chrono::duration<double>(boundary + 0.075 - now),
                       [this] { return !running_; });
    if (!running_) break;
    // clock_mtx_ is never held across the engine lock, so the two have no order to keep.
    lk.unlock();
    std::vector<Output> out;
    {
      std::lock_guard<std::mutex> elk(engine_mtx_);
      sendLine(engine_->clockSetLine(boundary + 1.0));
      engine_->onClockSetSent();
      ++clock_sets_;
      out = takeOutput();
    }
    flush(&out);
    lk.lock();
  }
}

void ModemDriver::setShipFix(const ShipFix& fix) {
  std::lock_guard<std::mutex> lk(engine_mtx_);
  engine_->setShipFix(fix);
}

void ModemDriver::setUplinkPayload(const UplinkPayload& payload) {
  std::lock_guard<std::mutex> lk(engine_mtx_);
  engine_->setUplinkPayload(payload);
}

bool ModemDriver::setSoundSpeed(double c_mps) {
  std::lock_guard<std::mutex> lk(engine_mtx_);
  return engine_->setSoundSpeed(c_mps);
}

ModemDriverStatus ModemDriver::status() const {
  ModemDriverStatus s;
  s.transport = link_->describe();
  s.live = live_;
  s.link = link_->stats();
  if (tdma_) s.tdma = tdma_->stats();
  std::lock_guard<std::mutex> lk(engine_mtx_);
  s.engine = engine_->stats();
  s.engine.tx_lines = tx_lines_.load();
  s.sound_speed_mps = engine_->soundSpeed();
  s.startup_configs = startup_configs_;
  s.clock_sets = clock_sets_;
  s.keepalives = keepalives_;
  return s;
}

}  // namespace driver
}  // namespace micromodem_driver
