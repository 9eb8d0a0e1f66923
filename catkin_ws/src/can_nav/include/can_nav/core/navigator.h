#pragma once

/// @file
/// The CAN delayed-state centralized EKF (Harris & Whitcomb 2021, §3). Feed it time-stamped
/// measurements in any order; it fuses them in time order, predicting with the selected process
/// model between them. An input older than what it has processed (within max_input_delay)
/// rewinds it to a checkpoint and re-filters, so the estimate can follow the newest input
/// without a reorder delay. All inputs are NED/FRD,
/// SI units, UTC epoch seconds. Bad inputs are rejected and counted by reason, never thrown.

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "can_nav/core/observations.h"
#include "can_nav/core/params.h"
#include "can_nav/core/process_model.h"
#include "can_nav/core/rts_recorder.h"
#include "can_nav/core/ship_manoeuvre.h"
#include "can_nav/core/state.h"
#include "can_nav/core/vehicle_model.h"
#include "marine_io/sound_speed.h"

namespace can_nav {
namespace core {

/// One OWTT measurement: ship at TOL, vehicle at TOA.
struct RangeMeasurement {
  double toa = 0.0;             ///< time of arrival (s, UTC)
  double tol = 0.0;             ///< time of launch (s, UTC)
  double range = 0.0;           ///< slant range (m)
  double range_variance = 0.0;  ///< (m^2); 0 = NavParams::sigma_range^2
  /// The sound speed the range was computed with (m/s): range / sound_speed is the travel time.
  /// 0 = unknown, the range is used as it is (and a sound-speed profile cannot re-scale it).
  double sound_speed = 0.0;
  bool has_range_rate = false;
  double range_rate = 0.0;           ///< positive when opening (m/s)
  double range_rate_variance = 0.0;  ///< (m^2/s^2); 0 = NavParams::sigma_range_rate^2
  /// True when the range-rate is a Doppler shift the modem turned into m/s with the ranges'
  /// sound speed, so that the same scale error is in it; false for a d(range)/dt that does not
  /// depend on it (a simulator's, a dive file's range_rate_mps).
  bool range_rate_scaled = true;
  bool has_ship_position = false;
  double ship_n = 0.0;       ///< ship transducer at TOL, local NED (m)
  double ship_e = 0.0;       ///< (m)
  double ship_depth = -1.0;  ///< transducer depth, positive down (m); < 0 = default_ship_depth
};

/// A snapshot of the estimate.
struct Estimate {
  double time = 0.0;                                            ///< (s, UTC)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();           ///< vehicle n, e, d (m, NED)
  Eigen::Matrix3d position_cov = Eigen::Matrix3d::Zero();       ///< (m^2)
  Eigen::Vector3d attitude = Eigen::Vector3d::Zero();           ///< roll, pitch, yaw (rad)
  Eigen::Vector3d velocity_ground = Eigen::Vector3d::Zero();    ///< over ground, body FRD (m/s)
  Eigen::Vector3d velocity_water = Eigen::Vector3d::Zero();     ///< through water, FRD (m/s)
  Eigen::Vector3d rates = Eigen::Vector3d::Zero();              ///< p, q, r (rad/s)
  Eigen::Vector4d ship = Eigen::Vector4d::Zero();               ///< ship n, e, v_n, v_e (m, m/s)
  Eigen::Matrix2d ship_position_cov = Eigen::Matrix2d::Zero();  ///< (m^2)
  /// [n e d roll pitch yaw]: position (m, NED) and attitude (rad) covariance.
  Eigen::Matrix<double, 6, 6> pose_cov = Eigen::Matrix<double, 6, 6>::Zero();
  /// [u v w p q r]: velocity over ground (m/s) and body rates (rad/s), body FRD.
  Eigen::Matrix<double, 6, 6> twist_cov = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix4d ship_cov = Eigen::Matrix4d::Zero();  ///< ship n, e, v_n, v_e (m, m/s)
  double heading_bias = 0.0;        ///< measured - true heading (rad); 0 when not estimated
  double heading_bias_sigma = 0.0;  ///< (rad)
  Eigen::Vector2d current = Eigen::Vector2d::Zero();      ///< water current n, e (m/s)
  Eigen::Matrix2d current_cov = Eigen::Matrix2d::Zero();  ///< (m^2/s^2)
  /// The model's velocity error, surge and sway through the water (m/s, body FRD): the model
  /// predicts velocity_water - [du dv 0]. Zero when not estimated.
  Eigen::Vector2d model_error = Eigen::Vector2d::Zero();
  Eigen::Matrix2d model_error_cov = Eigen::Matrix2d::Zero();  ///< (m^2/s^2)
  /// The ranges' scale error s (unitless; a range reads (1 + s) times the distance, so the
  /// sound speed used was (1 + s) times the water's) and its sigma; without the state, 0 and
  /// the sigma each range's variance carries.
  double range_scale = 0.0;
  double range_scale_sigma = 0.0;
  /// The ranges' constant error (m; a range reads that much long) and its sigma; 0 without it.
  double range_bias = 0.0;
  double range_bias_sigma = 0.0;
};

/// Where an input, a measurement update or a rejection comes from.
enum class Sensor {
  kActuators,
  kAttitude,
  kDepth,
  kDvl,
  kVehicleGps,
  kShipGps,
  kRange,
  kShipPacket,  ///< the ship's position sent in a range's packet
  kRangeRate,   ///< the Doppler of a range's packet
  /// The share of a range-rate fused at its TOA when the rest waits (range_rate_split); the
  /// bank scores its hypotheses on the rest, so this one is a sensor of its own.
  kRangeRateAtToa,
  kPropagation,  ///< the prediction step
  kFilter,       ///< the filter as a whole (covariance repair)
  kCount
};

/// "actuators", "attitude", ...: the names in rejections() keys, diagnostics and outputs.
const char* sensorName(Sensor s);

/// One input to the filter: what a caller converts its message to, queues, and hands to
/// Navigator::add (which checks it). Built with the factories below, which say what `v` holds.
struct Measurement {
  Sensor sensor = Sensor::kFilter;  ///< kFilter: none
  double t = 0.0;                   ///< (s, UTC); a range's TOA
  /// attitude [roll pitch heading] (rad, heading clockwise from north); depth [d 0 0] (m,
  /// positive down); DVL bottom-track velocity over ground, FRD (m/s); GPS [n e 0] (m, NED).
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  VehicleInput input;      ///< kActuators
  RangeMeasurement range;  ///< kRange
  /// When the caller received it (s, on the caller's own clock): never read by the filter,
  /// carried to UpdateRecord::measurement so that a caller can time its own latency.
  double received_s = 0.0;

  static Measurement actuators(double t, const VehicleInput& in);
  static Measurement attitude(double t, double roll, double pitch, double heading);
  static Measurement depth(double t, double depth);
  static Measurement dvl(double t, const Eigen::Vector3d& velocity_b);
  static Measurement vehicleGps(double t, double n, double e);
  static Measurement shipGps(double t, double n, double e);
  /// t is the range's TOA.
  static Measurement owtt(const RangeMeasurement& m);
};

/// What one measurement update did, for innovation topics, displays and tuning.
struct UpdateRecord {
  /// The input this update fuses, as fused (a range after a profile's re-scaling and a
  /// clock-second repair, so its TOA may differ from the one given). sensor kFilter for an
  /// update no single input caused (a deferred range-rate).
  Measurement measurement;
  double time = 0.0;
  Sensor sensor = Sensor::kFilter;
  Eigen::VectorXd innovation;
  Eigen::VectorXd innovation_variance;  ///< diagonal of S
  double nis = 0.0;
  double gate = 0.0;
  bool accepted = false;
  std::string reason;
};

class Navigator {
 public:
  /// @param model used only by the dynamic variants; validated there.
  Navigator(const NavParams& params, const VehicleModel& model);

  /// Empty when the parameters and the model are usable. A Navigator with a configuration
  /// error stays uninitialized and rejects everything with reason "config".
  const std::string& configError() const { return config_error_; }

  /// The one way in, and the one place inputs are checked (README.md, "Validation"): the
  /// stamp, finite values, a pitch inside (-pi/2, pi/2), a range that is positive, after its TOL
  /// and within clone_max_age, an input the configuration uses, and one not older than
  /// max_input_delay behind what was processed. @return false when it is rejected on entry,
  /// counted by reason in rejections(); an accepted input is buffered until processed.
  bool add(const Measurement& m);
  /// The water's sound-speed profile, for the ranges processed from now on: each is re-scaled
  /// from the speed it was computed with (RangeMeasurement::sound_speed) to the profile's
  /// harmonic mean between the ship's transducer and the vehicle's estimated depth, and the
  /// range scale's prior becomes sigma_sound_speed_profile. A profile that arrives after the
  /// filter started restarts the scale state from that prior (its old estimate was of the old
  /// speed's error). An empty profile goes back to the ranges' own speed and
  /// sigma_sound_speed_constant. @return false (counted, nothing changed) when the profile is
  /// not valid (marine_io::makeSoundSpeedProfile's checks).
  bool setSoundSpeedProfile(const marine_io::SoundSpeedProfile& profile);
  bool hasSoundSpeedProfile() const { return profile_ != nullptr; }

  /// Processes every buffered input with a time <= t, in time order.
  void processUntil(double t);
  /// Online use: processes inputs older than the newest input minus reorder_window.
  void processReady();
  /// Predicts the filter forward to t (no-op when t is not after time()).
  void predictTo(double t);

  bool initialized() const { return initialized_; }
  /// True once a ship fix (or a packet's ship position) has placed the ship; before that it
  /// sits on the vehicle with a wide prior.
  bool shipInitialized() const { return ship_initialized_; }
  double time() const { return time_; }
  Estimate estimate() const;
  const Eigen::VectorXd& state() const { return x_; }
  const Eigen::MatrixXd& covariance() const { return P_; }
  const StateLayout& layout() const { return layout_; }
  int numClones() const { return static_cast<int>(clones_.size()); }
  /// Checkpoints held for re-filtering (bounded by max_input_delay / checkpoint_period + 2).
  int numCheckpoints() const { return static_cast<int>(checkpoints_.size()); }
  /// The ship clone taken at a time of launch, as the filter now believes it (for display).
  /// @param tol (s, UTC); @param ship_ne ship n, e at tol (m, NED).
  /// @return false when no clone matches tol within clone_match_tolerance.
  bool shipAtLaunch(double tol, Eigen::Vector2d* ship_ne) const;

  /// What a display draws for a range, as the filter now believes it (call it inside the
  /// range's update for the state right after it).
  struct RangeGeometry {
    bool have_ship = false;         ///< false when no ship clone matches the launch time
    Eigen::Vector2d ship_ne;        ///< ship at launch (m, NED)
    double vehicle_depth = 0.0;     ///< (m, down)
    double horizontal_range = 0.0;  ///< the range projected on the horizontal (m)
    Eigen::Vector2d position_ne;    ///< vehicle position (m, NED)
    Eigen::Matrix2d position_cov;   ///< its covariance (m^2)
  };
  RangeGeometry rangeGeometry(const RangeMeasurement& m) const;
  const NavParams& params() const { return params_; }

  uint64_t rangesUsed() const { return ranges_used_; }
  /// Ranges that arrived after the filter had passed their TOA (within max_input_delay).
  uint64_t lateRanges() const { return late_ranges_; }
  /// Inputs of any kind that arrived late and were fused by re-filtering.
  uint64_t refiltered() const { return refiltered_; }
  uint64_t rangesRejected() const { return ranges_rejected_; }
  /// Ranges whose TOA was a whole second off and was repaired (NavParams::clock_second_check).
  uint64_t clockSecondRepairs() const;
  /// The ship's manoeuvres seen so far (NavParams::ship_manoeuvre_detection), and how many
  /// times one began or resumed and re-filtered the past (a resumed one adds no interval).
  const ShipManoeuvreDetector& shipManoeuvres() const { return ship_manoeuvres_; }
  uint64_t shipManoeuvreRefilters() const { return ship_manoeuvre_refilters_; }
  /// Counts of every rejected input, keyed "reason:sensor".
  std::map<std::string, uint64_t> rejections() const;
  /// Mean NIS of the last nis_window ranges (1 when consistent), and the divergence flag.
  double rangeNisMean() const;
  bool diverged() const;

  void setUpdateCallback(std::function<void(const UpdateRecord&)> cb) {
    on_update_ = std::move(cb);
  }

  /// Records what an RTS backward pass needs (rts_recorder.h; issue 23): a snapshot each time
  /// the prediction reaches a multiple of period_s (s; 0 = off, the default). The prediction
  /// stops at those times; the filter's outputs do not change (its arithmetic is untouched
  /// and the stops fall on a caller's output times). Call before the first input. A
  /// re-filter takes its snapshots again.
  void enableRtsRecording(double period_s) {
    rts_on_ = period_s > 0.0;
    rts_period_ = period_s;
  }
  const std::vector<RtsSnapshot>& rtsSnapshots() const { return rts_snaps_; }
  /// Ends the recording and hands it over: the last snapshot closed with the inputs after it
  /// (RtsSnapshot::closed), the recorder emptied.
  std::vector<RtsSnapshot> takeRtsRecording();

 private:
  static constexpr size_t kNumSensors = static_cast<size_t>(Sensor::kCount);
  struct Event : Measurement {
    Event() = default;
    explicit Event(const Measurement& m) : Measurement(m) {}
    bool replay = false;  ///< re-filtered after a late input: already reported once
  };
  /// A range-rate waiting for the ship fixes after its TOL (NavParams::range_rate_lag).
  struct DeferredRangeRate {
    double fuse_at = 0.0;   ///< filter time at which to fuse it (s, UTC)
    double toa = 0.0;       ///< its time of arrival (s, UTC)
    double z = 0.0;         ///< the range-rate (m/s)
    double variance = 0.0;  ///< its noise plus that of the vertical part taken as known (m^2/s^2)
    double vertical_offset = 0.0;                ///< vehicle depth minus ship depth at TOA (m)
    double vertical_velocity = 0.0;              ///< vehicle velocity down at TOA (m/s)
    bool scaled = true;                          ///< RangeMeasurement::range_rate_scaled
    uint64_t vehicle_clone = 0, ship_clone = 0;  ///< CloneInfo::id of the two clones
  };

  /// Everything processing an input changes, taken before the first input at or after `time`:
  /// it holds every input stamped before `time` and none after.
  struct Checkpoint {
    double time = 0.0;
    double processed_until = 0.0;
    bool initialized = false, ship_initialized = false;
    double filter_time = 0.0;
    Eigen::VectorXd x;
    Eigen::MatrixXd P;
    std::vector<CloneInfo> clones;
    std::vector<DeferredRangeRate> deferred;
    VehicleInput input;
    bool have_attitude = false, have_depth = false, have_gps = false, have_dvl = false;
    Eigen::Vector3d last_attitude, last_dvl;
    double last_depth = 0.0, last_gps_time = 0.0, last_dvl_time = 0.0;
    Eigen::Vector2d last_gps;
    uint64_t ranges_used = 0, ranges_rejected = 0;
    std::array<int, kNumSensors> consecutive_rejects;
    std::deque<double> range_nis;
    std::map<std::string, uint64_t> rejections;
    RtsInterval rts;
  };

  /// How one measurement is fused (see update()).
  struct UpdateOptions {
    double gate;                  ///< NIS above which the measurement is rejected
    std::vector<int> angle_rows;  ///< rows of the innovation wrapped to (-pi, pi]
    int reopen_after = 0;         ///< gate rejections in a row before a reopen; 0: gate_reopen
    std::vector<int> consider;    ///< states left uncorrected (Schmidt), ascending
    double soft_gate = 0.0;       ///< NIS up to which a gate miss is fused, down-weighted
  };

  /// The reason add() refuses m on entry, or null.
  const char* entryCheck(const Measurement& m) const;
  Checkpoint checkpoint(double t) const;
  void restore(const Checkpoint& c);
  /// Rewinds to the newest checkpoint at or before t and re-queues what came after.
  /// @return false when no checkpoint reaches back to t.
  bool rewindTo(double t);
  void forgetOldHistory();
  void process(const Event& e);
  void tryInitialize(double t);
  void initializeVehicle(double t);
  void propagate(double dt);
  void propagateModelError(double dt);
  /// The ship's acceleration noise over [t0, t1] (m/s^2 / sqrt(Hz)): the manoeuvre's when the
  /// interval touches one, else the straight run's; q_ship_accel without detection.
  double shipAccelNoise(double t0, double t1) const;
  /// The compass bias (when with_bias), the current, its rate and the model's velocity error:
  /// states that only many measurements together teach. Never widened by a gate reopen.
  /// With with_scale, the range scale too (a gate reopen must not widen it; a surface fix may
  /// correct it).
  std::vector<int> slowStates(bool with_bias, bool with_scale = true) const;
  bool isSlowState(int i) const;
  /// Appends a clone of the ship block taken now, at launch time t.
  void addClone(double t);
  void addExtrapolatedClone(double tol);
  /// Appends a vehicle clone: predictVehicleMotion's first kShipDim rows, shifted by
  /// position_offset (m, NED; a late range's vehicle at TOA). @return its id.
  uint64_t addVehicleClone(double toa, const Prediction& motion,
                           const Eigen::Vector2d& position_offset);
  void removeClone(size_t i);
  /// Removes the clone with this id unless a deferred range-rate still refers to it.
  void releaseClone(uint64_t id);
  void marginalizeOldClones();
  /// The ship clone taken at tol, or -1.
  int findClone(double tol) const;
  /// The clone with this id, or -1 (marginalized).
  int cloneById(uint64_t id) const;
  /// Defers the range-rate of a fused range: clones the vehicle at TOA (the filter is there, or
  /// `back` (m, NED) after it, as in processRange) and keeps the ship clone at index ship_clone.
  /// @param ship_depth (m, down); @param variance the range-rate's noise (m^2/s^2).
  void deferRangeRate(const RangeMeasurement& m, int ship_clone, double ship_depth,
                      const Eigen::Vector3d& back, double variance);
  /// Fuses the deferred range-rates that are due at the filter's time.
  void fuseDueRangeRates();
  void processRange(const RangeMeasurement& m);
  /// Recognizes a range whose TOA second is wrong from its miss of the prior at the ship clone
  /// whose state starts at `clone`, and repairs its TOA and range when one whole second
  /// explains it. @return false when it is refused (counted) as ambiguous.
  bool checkTravelSecond(RangeMeasurement* m, int clone);
  /// The ship transducer's depth for a range: its own, else default_ship_depth (m).
  double shipDepth(const RangeMeasurement& m) const;
  /// The relative uncertainty of the sound speed the ranges use (unitless): the profile's when
  /// one is set, else the configured constant's.
  double soundSpeedSigma() const;
  /// The gated (extended) Kalman update of one measurement z with noise R (units of z) at time t
  /// (s); reports an UpdateRecord. @return accepted.
  bool update(Sensor sensor, double t, const Prediction& pred, const Eigen::VectorXd& z,
              const Eigen::MatrixXd& R, const UpdateOptions& options);
  /// The states an update from this sensor must leave alone (Schmidt), ascending.
  std::vector<int> consideredBy(Sensor sensor) const;
  void reject(const char* reason, Sensor sensor);
  void repairCovariance();

  NavParams params_;
  VehicleModel model_;
  std::string config_error_;
  std::unique_ptr<ProcessModel> process_;
  std::unique_ptr<ProcessModel> fallback_;  ///< kinematic, for a step the model cannot take
  StateLayout layout_;
  /// Runs on ship fixes as they arrive, never rewound: what it has seen of the ship stays seen.
  ShipManoeuvreDetector ship_manoeuvres_;
  bool detect_ship_manoeuvres_ = false;
  uint64_t ship_manoeuvre_refilters_ = 0;

  std::multimap<double, Event> buffer_;
  double newest_input_ = -1e300;
  double processed_until_ = -1e300;
  std::deque<Checkpoint> checkpoints_;  ///< oldest first, spanning max_input_delay
  std::deque<Event> history_;           ///< processed inputs since the oldest checkpoint
  bool replaying_ = false;              ///< processing an input already reported once
  /// The input process() is fusing, for UpdateRecord::measurement; null outside it.
  const Measurement* current_ = nullptr;
  bool processing_ = false;  ///< inside process(): rejections are the filter's

  bool initialized_ = false;
  bool ship_initialized_ = false;
  double time_ = 0.0;
  Eigen::VectorXd x_;
  Eigen::MatrixXd P_;
  std::vector<CloneInfo> clones_;
  uint64_t next_clone_id_ = 0;
  std::vector<DeferredRangeRate> deferred_;  ///< in TOA order
  VehicleInput input_;
  // Work space of the prediction, kept between steps so that a step allocates nothing.
  Eigen::MatrixXd F_, FP_;
  // Work space of the update: its n x m products and the state change.
  std::vector<double> update_work_;
  // A measurement has at most this many rows, and its prediction reads at most this many
  // states (observations.cpp's Jets carry 20): the update's small matrices live on the stack.
  // A larger one is refused as "numerical", never written past.
  static constexpr int kMaxMeasurementDim = 4;
  static constexpr int kMaxObservedStates = 24;
  using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxMeasurementDim,
                                    kMaxMeasurementDim>;
  using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxMeasurementDim, 1>;

  // Latest raw inputs, for initialization and the surface test.
  bool have_attitude_ = false, have_depth_ = false, have_gps_ = false, have_dvl_ = false;
  Eigen::Vector3d last_attitude_ = Eigen::Vector3d::Zero();
  double last_depth_ = 0.0, last_gps_time_ = 0.0, last_dvl_time_ = -1e300;
  Eigen::Vector2d last_gps_ = Eigen::Vector2d::Zero();
  Eigen::Vector3d last_dvl_ = Eigen::Vector3d::Zero();

  uint64_t ranges_used_ = 0, ranges_rejected_ = 0, late_ranges_ = 0, refiltered_ = 0;
  std::array<int, kNumSensors> consecutive_rejects_{};  ///< gate rejections in a row, per sensor
  std::deque<double> range_nis_;
  std::map<std::string, uint64_t> rejections_;        ///< by the filter: rewound with it
  std::map<std::string, uint64_t> input_rejections_;  ///< on entry: never rewound
  std::function<void(const UpdateRecord&)> on_update_;
  std::shared_ptr<const marine_io::SoundSpeedProfile> profile_;
  // RTS recording: off unless enableRtsRecording.
  bool rts_on_ = false;
  RtsInterval rts_;
  std::vector<RtsSnapshot> rts_snaps_;
  double rts_period_ = 0.0;
  bool rtsActive() const { return rts_on_ && rts_.open; }
  /// Closes the interval since the last snapshot and takes one of the filter as it is now.
  void rtsSnapshot();
};

}  // namespace core
}  // namespace can_nav
