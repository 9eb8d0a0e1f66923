/**
 * @file helm_gate.h
 * @brief When MOOS-IvP's DESIRED_HEADING/SPEED/DEPTH may drive the vehicle. Pure: no ROS.
 *
 * The gate forwards a set-point only while the helm state variable (IVPHELM_STATE) holds one
 * of the drive states, all three desired values are fresher than the timeout, and the link to
 * the MOOSDB is up. When any of these stops holding after forwarding began, it asks once for a
 * release, so the frontseat's own timeout takes over. Freshness is measured on the local clock
 * at receipt, not on the MOOS time in the message: a DB clock that is off cannot make stale
 * values look fresh. The gate never bypasses the iver3 safety checker; it only decides whether
 * to ask.
 */
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>

#include "moos_bridge/protocol/moos_message.h"

namespace moos_bridge {
namespace core {

/// Gate settings. Times in seconds.
struct HelmGateConfig {
  std::string heading_var = "DESIRED_HEADING";  ///< degrees clockwise from north
  std::string speed_var = "DESIRED_SPEED";      ///< m/s
  std::string depth_var = "DESIRED_DEPTH";      ///< m, positive down
  std::string state_var = "IVPHELM_STATE";      ///< string
  std::set<std::string> drive_states{"DRIVE"};
  double timeout_s = 3.0;         ///< each desired value must be younger than this
  double forward_period_s = 0.5;  ///< re-forward the set-point at least this often
};

/// A helm set-point, in the core's units.
struct HelmSetpoint {
  double stamp_s = 0.0;      ///< local receipt time of the oldest of the three values (s)
  double heading_rad = 0.0;  ///< NED, clockwise from north, [0, 2 pi)
  double depth_m = 0.0;      ///< positive down
  double speed_mps = 0.0;
};

/// What to do after an update.
struct GateAction {
  enum Kind { kNone, kForward, kRelease } kind = kNone;
  HelmSetpoint setpoint;  ///< for kForward
  std::string reason;     ///< why forwarding stopped (kRelease), or "ok"
};

/// The gate's state machine.
class HelmGate {
 public:
  explicit HelmGate(const HelmGateConfig& cfg) : cfg_(cfg) {}
  /// Names of the variables to subscribe to.
  std::set<std::string> variables() const;
  /// Take one MOOS message received at local time @p now_s (s); others are ignored.
  void onMail(const protocol::MoosMessage& m, double now_s);
  /// The link came up or went down; going down forgets every value.
  void setLink(bool up);
  /// Decide at local time @p now_s.
  GateAction evaluate(double now_s);

  bool forwarding() const { return forwarding_; }
  /// Why the gate is closed ("ok" when open): no_link, helm_state, stale_heading, ...
  const std::string& reason() const { return reason_; }
  /// Age of each desired value at @p now_s (s); negative when never received.
  double age(const std::string& var, double now_s) const;
  /// Refused values by reason (wrong_type, not_finite, negative_speed, ...).
  const std::map<std::string, uint64_t>& refusals() const { return refusals_; }
  uint64_t forwarded() const { return forwarded_; }
  uint64_t releases() const { return releases_; }
  const std::string& helmState() const { return state_; }

 private:
  struct Value {
    double v = 0.0;
    double rx_s = 0.0;
    bool have = false;
  };
  std::string closedReason(double now_s) const;
  HelmGateConfig cfg_;
  Value heading_, speed_, depth_;
  std::string state_;
  bool have_state_ = false;
  bool link_ = false;
  bool forwarding_ = false;
  bool fresh_input_ = false;
  double last_forward_s_ = -1e18;
  std::string reason_ = "no_link";
  std::map<std::string, uint64_t> refusals_;
  uint64_t forwarded_ = 0;
  uint64_t releases_ = 0;
};

}  // namespace core
}  // namespace moos_bridge
