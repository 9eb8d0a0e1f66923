#include "micromodem_driver/protocol/tdma.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

#include "micromodem_driver/protocol/time_util.h"

namespace micromodem_driver {
namespace protocol {

namespace {
// Epoch doubles carry ~0.2 us; compare slot boundaries with a margin well above that.
constexpr double kEps = 1e-6;
}  // namespace

const char* slotTypeName(SlotType t) {
  switch (t) {
    case SlotType::kCanDownlink:
      return "can";
    case SlotType::kAuvStatus:
      return "status";
    case SlotType::kTwttPing:
      return "ping";
    case SlotType::kReserved:
      return "reserved";
  }
  return "reserved";
}

bool slotTypeFromName(const std::string& n, SlotType* t) {
  if (n == "can") {
    *t = SlotType::kCanDownlink;
  } else if (n == "status") {
    *t = SlotType::kAuvStatus;
  } else if (n == "ping") {
    *t = SlotType::kTwttPing;
  } else if (n == "reserved") {
    *t = SlotType::kReserved;
  } else {
    return false;
  }
  return true;
}

TdmaConfig paperTable2(int ship_id, int auv_id) {
  TdmaConfig c;
  c.cycle_s = 30.0;
  c.max_skew_s = 2.0;
  c.slots = {
      {0.0, 5.0, SlotType::kAuvStatus, auv_id, ship_id, 1},
      {5.0, 5.0, SlotType::kCanDownlink, ship_id, 0, 1},
      {10.0, 5.0, SlotType::kCanDownlink, ship_id, 0, 1},
      {15.0, 5.0, SlotType::kCanDownlink, ship_id, 0, 1},
      {20.0, 5.0, SlotType::kTwttPing, auv_id, ship_id, 1},
      {25.0, 5.0, SlotType::kReserved, ship_id, auv_id, 1},
  };
  return c;
}

bool fleetPlan(const FleetPlanParams& p, TdmaConfig* out, std::string* error) {
  auto fail = [&](const std::string& m) {
    if (error) *error = "fleet plan: " + m;
    return false;
  };
  const std::size_t n = p.vehicle_ids.size();
  if (n < 1 || n > kMaxFleetVehicles) {
    return fail(std::to_string(n) + " vehicles; 1 to " + std::to_string(kMaxFleetVehicles) +
                " are supported");
  }
  if (p.ship_id < 1 || p.ship_id > 127) return fail("ship id " + std::to_string(p.ship_id));
  std::set<int> seen;
  for (int id : p.vehicle_ids) {
    if (id < 1 || id > 127) return fail("vehicle id " + std::to_string(id) + " is not 1-127");
    if (id == p.ship_id) return fail("vehicle id " + std::to_string(id) + " is the ship's");
    if (!seen.insert(id).second) return fail("vehicle id " + std::to_string(id) + " repeats");
  }
  if (p.can_slots < 1) return fail("can_slots " + std::to_string(p.can_slots) + " < 1");
  if (!(p.slot_s > 0.0)) return fail("slot_s must be > 0");
  const std::size_t slots = static_cast<std::size_t>(p.can_slots) + n;
  const double need_s = static_cast<double>(slots) * p.slot_s;
  if (need_s > p.cycle_s + kEps) {
    char buf[200];
    std::snprintf(buf, sizeof(buf),
                  "%d CAN + %zu status slots of %g s need %g s, more than the %g s cycle",
                  p.can_slots, n, p.slot_s, need_s, p.cycle_s);
    return fail(buf);
  }
  TdmaConfig c;
  c.cycle_s = p.cycle_s;
  c.max_skew_s = p.max_skew_s;
  double offset = 0.0;
  for (int i = 0; i < p.can_slots; ++i, offset += p.slot_s) {
    c.slots.push_back({offset, p.slot_s, SlotType::kCanDownlink, p.ship_id, 0, p.can_rate});
  }
  for (int id : p.vehicle_ids) {
    c.slots.push_back({offset, p.slot_s, SlotType::kAuvStatus, id, p.ship_id, p.status_rate});
    offset += p.slot_s;
  }
  std::string why;
  if (!validateTdma(c, &why)) return fail(why);
  *out = std::move(c);
  return true;
}

bool validateTdma(const TdmaConfig& c, std::string* error) {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(c.cycle_s >= 1.0 && c.cycle_s <= kSecondsPerDay)) return fail("cycle_s out of range");
  if (!(c.max_skew_s > 0.0 && c.max_skew_s < c.cycle_s)) return fail("max_skew_s out of range");
  if (c.slots.empty()) return fail("no slots");
  double prev_end = 0.0;
  for (std::size_t i = 0; i < c.slots.size(); ++i) {
    const Slot& s = c.slots[i];
    const std::string tag = "slot " + std::to_string(i) + ": ";
    if (!(s.offset_s >= 0.0) || !(s.duration_s > 0.0)) return fail(tag + "bad offset/duration");
    if (s.offset_s + kEps < prev_end) return fail(tag + "overlaps the previous slot");
    if (s.offset_s + s.duration_s > c.cycle_s + kEps) return fail(tag + "ends after the cycle");
    if (s.src < 0 || s.src > 127 || s.dest < 0 || s.dest > 127) return fail(tag + "bad src/dest");
    if (s.rate < 0 || s.rate > 6) return fail(tag + "bad rate");
    prev_end = s.offset_s + s.duration_s;
  }
  return true;
}

double TdmaSchedule::cycleStart(double t) const {
  const double day0 = startOfDay(t);
  return day0 + std::floor((t - day0 + kEps) / c_.cycle_s) * c_.cycle_s;
}

SlotEvent TdmaSchedule::nextSlotAtOrAfter(double t) const {
  double day0 = startOfDay(t);
  double k = std::floor((t - day0 + kEps) / c_.cycle_s);
  // Two days of cycles is more than enough to find a slot in any valid config.
  for (int guard = 0; guard < 200000; ++guard) {
    const double cs = day0 + k * c_.cycle_s;
    if (cs >= day0 + kSecondsPerDay - kEps) {
      day0 += kSecondsPerDay;
      k = 0;
      continue;
    }
    for (std::size_t i = 0; i < c_.slots.size(); ++i) {
      const double st = cs + c_.slots[i].offset_s;
      if (st >= day0 + kSecondsPerDay - kEps) break;  // cut by midnight
      if (st + kEps >= t) {
        SlotEvent e;
        e.index = i;
        e.start_s = st;
        e.end_s = std::fmin(st + c_.slots[i].duration_s, day0 + kSecondsPerDay);
        e.cycle_start_s = cs;
        return e;
      }
    }
    k += 1;
  }
  return SlotEvent{};
}

std::optional<SlotEvent> TdmaSchedule::slotAt(double t) const {
  const double cs = cycleStart(t);
  const double day_end = startOfDay(t + kEps) + kSecondsPerDay;
  for (std::size_t i = 0; i < c_.slots.size(); ++i) {
    const double st = cs + c_.slots[i].offset_s;
    const double en = std::fmin(st + c_.slots[i].duration_s, day_end);
    if (t + kEps >= st && t < en - kEps) return SlotEvent{i, st, en, cs};
  }
  return std::nullopt;
}

std::optional<SlotEvent> TdmaScheduler::poll(double now) {
  if (!std::isfinite(now)) return std::nullopt;
  const double skew = s_.config().max_skew_s;
  if (!next_) {
    next_ = s_.nextSlotAtOrAfter(now);
    // Join mid-cycle, but only at a slot we can still start on time.
    if (now - next_->start_s > skew) next_ = s_.nextSlotAtOrAfter(now + kEps);
  }
  // A backwards jump larger than the guard: the pending slot is far in the future.
  if (next_->start_s - now > s_.config().cycle_s + skew) {
    ++stats_.resyncs;
    next_ = s_.nextSlotAtOrAfter(now);
    return std::nullopt;
  }
  if (now + kEps < next_->start_s) return std::nullopt;
  if (now - next_->start_s > skew) {
    ++stats_.resyncs;
    next_ = s_.nextSlotAtOrAfter(now);
    return std::nullopt;
  }
  const SlotEvent fire = *next_;
  next_ = s_.nextSlotAtOrAfter(fire.start_s + 10 * kEps);
  ++stats_.fired;
  return fire;
}

double TdmaScheduler::nextStart() const {
  return next_ ? next_->start_s : std::numeric_limits<double>::quiet_NaN();
}

TdmaRunner::TdmaRunner(TdmaSchedule s, Clock clock, Callback cb)
    : sched_(std::move(s)), clock_(std::move(clock)), cb_(std::move(cb)) {}

TdmaRunner::~TdmaRunner() {
  stop();
}

void TdmaRunner::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread(&TdmaRunner::loop, this);
}

void TdmaRunner::stop() {
  {
    std::lock_guard<std::mutex> lk(mtx_);
    running_ = false;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

SchedulerStats TdmaRunner::stats() const {
  std::lock_guard<std::mutex> lk(mtx_);
  return sched_.stats();
}

void TdmaRunner::loop() {
  std::unique_lock<std::mutex> lk(mtx_);
  while (running_) {
    const double now = clock_();
    std::optional<SlotEvent> ev = sched_.poll(now);
    if (ev) {
      lk.unlock();
      cb_(*ev);
      lk.lock();
      continue;
    }
    double wait = sched_.nextStart() - clock_();
    // Wake at most every 100 ms so clock jumps and stop() are noticed promptly.
    if (!std::isfinite(wait) || wait > 0.1) wait = 0.1;
    if (wait < 0.0) wait = 0.0;
    cv_.wait_for(lk, std::chrono::duration<double>(wait), [this] { return !running_; });
  }
}

}  // namespace protocol
}  // namespace micromodem_driver
