#pragma once

/// @file
/// A multiple-model bank of Navigators over hypotheses about the water current
/// (NavParams::current_hypotheses): still water, a steady current, a changing one. Every member
/// runs on the same inputs; their ranges' and range-rates' likelihoods weigh them (a Bayesian
/// mixture with a Markov switch, Bar-Shalom et al. 2001, §11.6 without the interaction step:
/// the members' states differ in size), and the estimate is the mixture: the weighted mean,
/// and a covariance that includes the spread of the members' means. With fewer than two
/// hypotheses the bank is one Navigator and the estimate is exactly its own.
///
/// Inputs, outputs and units are those of Navigator (NED/FRD, SI, UTC epoch seconds).

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "can_nav/core/navigator.h"

namespace can_nav {
namespace core {

class NavigatorBank {
 public:
  NavigatorBank(const NavParams& params, const VehicleModel& model);
  ~NavigatorBank();
  NavigatorBank(const NavigatorBank&) = delete;
  NavigatorBank& operator=(const NavigatorBank&) = delete;

  /// Empty when every member is usable (see Navigator::configError).
  const std::string& configError() const { return config_error_; }

  /// Navigator::add for every member; the return value and the rejection counts are the
  /// first's (the entry checks do not depend on the hypothesis).
  bool add(const Measurement& m);
  /// Navigator::setSoundSpeedProfile for every member.
  bool setSoundSpeedProfile(const marine_io::SoundSpeedProfile& profile);
  bool hasSoundSpeedProfile() const;

  void processUntil(double t);
  void processReady();
  void predictTo(double t);
  /// processUntil(t) then predictTo(t), in one pass over the members (one hand-over to the
  /// second thread instead of two).
  void advanceTo(double t);

  bool initialized() const { return members_.front().nav->initialized(); }
  bool shipInitialized() const { return members_.front().nav->shipInitialized(); }
  double time() const { return members_.front().nav->time(); }
  /// The mixture of the members' estimates (Estimate's fields; attitude mixed about the most
  /// probable member's, heading wrapped).
  Estimate estimate() const;

  /// The member with the highest weight: the one whose updates the callback reports and whose
  /// raw state (clones, the ship at a launch) a display reads. It changes only between
  /// processing calls, never inside one.
  const Navigator& best() const { return *members_[best_].nav; }
  int size() const { return static_cast<int>(members_.size()); }
  const Navigator& member(int i) const { return *members_[i].nav; }
  /// Navigator::enableRtsRecording on every member.
  void enableRtsRecording(double period_s) {
    for (auto& m : members_) m.nav->enableRtsRecording(period_s);
  }
  /// Navigator::takeRtsRecording of member i.
  std::vector<RtsSnapshot> takeRtsRecording(int i) { return members_[i].nav->takeRtsRecording(); }
  /// "changing", "steady", "none"; "single" for a bank of one.
  const std::string& hypothesisName(int i) const { return members_[i].name; }
  /// Posterior probabilities, summing to 1 (unitless).
  std::vector<double> weights() const;

  // Counters and monitors are the most probable member's.
  const NavParams& params() const { return params_; }
  uint64_t rangesUsed() const { return best().rangesUsed(); }
  uint64_t lateRanges() const { return best().lateRanges(); }
  uint64_t rangesRejected() const { return best().rangesRejected(); }
  std::map<std::string, uint64_t> rejections() const { return best().rejections(); }
  uint64_t refiltered() const { return best().refiltered(); }
  /// The ship's manoeuvres seen so far (every member sees the same fixes).
  size_t shipManoeuvres() const { return best().shipManoeuvres().intervals().size(); }
  uint64_t shipManoeuvreRefilters() const { return best().shipManoeuvreRefilters(); }
  double rangeNisMean() const { return best().rangeNisMean(); }
  bool diverged() const { return best().diverged(); }

  /// Receives the most probable member's update records, from inside its update (its state is
  /// the one right after the measurement, as with Navigator).
  void setUpdateCallback(std::function<void(const UpdateRecord&)> cb) {
    on_update_ = std::move(cb);
  }

 private:
  struct Likelihood {
    double time;
    bool range_rate;
    double log_likelihood;
  };
  struct Member {
    std::string name;
    std::unique_ptr<Navigator> nav;
    double weight = 1.0;
    std::vector<Likelihood> pending;  ///< this processing call's measurement likelihoods
  };

  template <class F>
  bool forEach(F f);
  /// f on every member, on two threads when parallel_hypotheses (members share nothing until
  /// reweigh(); only the reporting member calls the update callback).
  template <class F>
  void forEachParallel(F f);
  /// Folds the pending likelihoods into the weights, in time order, and picks the best.
  void reweigh();

  /// The second thread of forEachParallel, kept for the bank's life: starting a std::thread
  /// per call cost more than many of the calls' work.
  class Worker;

  NavParams params_;
  std::unique_ptr<Worker> worker_;
  std::vector<Member> members_;
  size_t best_ = 0;
  std::string config_error_;
  std::function<void(const UpdateRecord&)> on_update_;
};

}  // namespace core
}  // namespace can_nav
