/**
 * @file tdma.h
 * @brief UTC-aligned TDMA cycle (paper Table 2, protocols.md Part C), ROS-free.
 *
 * Cycles are counted from UTC midnight of the current day (goby REFERENCE_START_OF_DAY), so a
 * 30 s cycle starts at hh:mm:00 and hh:mm:30. If the cycle length does not divide one day the
 * last cycle of the day is cut short at midnight.
 */
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace micromodem_driver {
namespace protocol {

/// What happens in a slot.
enum class SlotType {
  kCanDownlink,  ///< ship broadcasts a CAN packet (TOL + position); receivers get OWTT
  kAuvStatus,    ///< vehicle uplinks a status packet (not used for navigation)
  kTwttPing,     ///< two-way ping $CCMPC from src to dest
  kReserved,     ///< nothing is transmitted (commands, spare)
};

/// Text name used in YAML: "can", "status", "ping", "reserved".
const char* slotTypeName(SlotType t);
/// Parse a YAML slot type name. @return false when unknown.
bool slotTypeFromName(const std::string& name, SlotType* t);

/// One slot of the cycle.
struct Slot {
  double offset_s = 0.0;    ///< start, seconds after the cycle start
  double duration_s = 5.0;  ///< length (s)
  SlotType type = SlotType::kReserved;
  int src = 0;   ///< transmitting modem id
  int dest = 0;  ///< destination id, 0 = broadcast
  int rate = 1;  ///< Micro-Modem packet rate 0-6
};

/// Whole TDMA configuration.
struct TdmaConfig {
  double cycle_s = 30.0;    ///< cycle length (s)
  double max_skew_s = 2.0;  ///< a slot more than this late (or a clock jump) re-syncs instead
  std::vector<Slot> slots;  ///< ordered by offset, non-overlapping
};

/**
 * @brief Paper Table 2: 30 s cycle, six 5 s slots.
 * @param ship_id modem id of the ship, @param auv_id modem id of the vehicle
 */
TdmaConfig paperTable2(int ship_id, int auv_id);

/// A fleet's cycle: the ship's CAN broadcasts, then one status uplink slot per vehicle.
struct FleetPlanParams {
  int ship_id = 1;               ///< modem id of the ship
  std::vector<int> vehicle_ids;  ///< modem ids of the vehicles, 1-8 of them, in slot order
  double cycle_s = 30.0;         ///< cycle length (s)
  double slot_s = 5.0;           ///< length of every slot (s)
  int can_slots = 3;             ///< CAN broadcasts per cycle (paper Table 2: three)
  int can_rate = 1;              ///< Micro-Modem rate of the CAN slots (64-byte frame)
  /// Rate of the status slots: 0, the smallest data frame (32 bytes, protocols.md B.3), the
  /// most robust one and all the status packet needs.
  int status_rate = 0;
  double max_skew_s = 2.0;  ///< as TdmaConfig::max_skew_s (s)
};

/// Most vehicles a fleet plan serves.
constexpr std::size_t kMaxFleetVehicles = 8;

/**
 * @brief The fleet's cycle: can_slots CAN downlinks from the ship (src ship, dest broadcast)
 * from offset 0, then one status slot per vehicle in @p p.vehicle_ids order (src the vehicle,
 * dest the ship), each slot_s long, back to back; whatever is left of the cycle stays silent.
 * @return false with @p error naming the numbers when the ids are bad (count, range, repeats,
 * the ship's) or the slots do not fit the cycle; @p out is unchanged then.
 */
bool fleetPlan(const FleetPlanParams& p, TdmaConfig* out, std::string* error);

/// Check ordering, overlap and bounds. @return false with @p error on the first problem.
bool validateTdma(const TdmaConfig& c, std::string* error);

/// One scheduled occurrence of a slot.
struct SlotEvent {
  std::size_t index = 0;       ///< index into TdmaConfig::slots
  double start_s = 0.0;        ///< scheduled start, UTC epoch (s)
  double end_s = 0.0;          ///< scheduled end, UTC epoch (s)
  double cycle_start_s = 0.0;  ///< start of the containing cycle, UTC epoch (s)
};

/// Pure slot arithmetic.
class TdmaSchedule {
 public:
  /// @param c must pass validateTdma()
  explicit TdmaSchedule(TdmaConfig c) : c_(std::move(c)) {}

  const TdmaConfig& config() const { return c_; }

  /// Start of the cycle containing @p t (UTC epoch s).
  double cycleStart(double t) const;

  /// First slot whose start is at or after @p t (UTC epoch s). Requires at least one slot.
  SlotEvent nextSlotAtOrAfter(double t) const;

  /// Slot in progress at @p t, if any.
  std::optional<SlotEvent> slotAt(double t) const;

 private:
  TdmaConfig c_;
};

/// Counters of the stateful scheduler.
struct SchedulerStats {
  uint64_t fired = 0;    ///< slots started on time
  uint64_t resyncs = 0;  ///< skew guard trips (late slot or clock jump)
};

/**
 * @brief Stateful scheduler: decide, from the current host UTC time, which slot to start.
 *
 * A slot fires when the clock has passed its scheduled start by at most max_skew_s; the
 * event carries the scheduled time, not the time poll() ran. Later than that, or when the clock
 * jumps backwards, the schedule re-syncs to the next future slot (goby AMAC 2 s rule).
 */
class TdmaScheduler {
 public:
  explicit TdmaScheduler(TdmaSchedule s) : s_(std::move(s)) {}

  /// @param now_s host UTC epoch (s). @return the slot to start now, if any.
  std::optional<SlotEvent> poll(double now_s);

  /// Scheduled start of the next slot (UTC epoch s), or NaN before the first poll().
  double nextStart() const;

  const SchedulerStats& stats() const { return stats_; }
  const TdmaSchedule& schedule() const { return s_; }

 private:
  TdmaSchedule s_;
  std::optional<SlotEvent> next_;
  SchedulerStats stats_;
};

/**
 * @brief Runs a TdmaScheduler on its own thread against a clock function, so slot starts do not
 * wait for any ROS callback queue.
 */
class TdmaRunner {
 public:
  using Clock = std::function<double()>;
  using Callback = std::function<void(const SlotEvent&)>;

  /// @param clock returns host UTC epoch seconds, @param cb called on the runner thread
  TdmaRunner(TdmaSchedule s, Clock clock, Callback cb);
  ~TdmaRunner();

  void start();
  /// Stop and join; safe to call twice.
  void stop();

  /// Snapshot of the counters.
  SchedulerStats stats() const;

 private:
  void loop();

  TdmaScheduler sched_;
  Clock clock_;
  Callback cb_;
  mutable std::mutex mtx_;
  std::condition_variable cv_;
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace protocol
}  // namespace micromodem_driver
