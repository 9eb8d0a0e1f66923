#include "can_nav/core/navigator_bank.h"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>

#include "can_nav/core/geometry.h"

namespace can_nav {
namespace core {
namespace {

// w * (c + d d^T) summed: the covariance of a mixture about its mean.
template <int N>
void addSpread(double w, const Eigen::Matrix<double, N, 1>& d, const Eigen::Matrix<double, N, N>& c,
               Eigen::Matrix<double, N, N>* out) {
  *out += w * (c + d * d.transpose());
}

}  // namespace

// Runs one job at a time on its own thread; run() hands one over, wait() returns when it is done
// and rethrows what it threw.
class NavigatorBank::Worker {
 public:
  Worker() : thread_([this] { loop(); }) {}
  ~Worker() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_one();
    thread_.join();
  }
  void run(std::function<void()> job) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      job_ = std::move(job);
      busy_ = true;
    }
    wake_.notify_one();
  }
  void wait() {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return !busy_; });
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  }

 private:
  void loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [this] { return stop_ || busy_; });
      if (stop_) return;
      std::function<void()> job = std::move(job_);
      lock.unlock();
      std::exception_ptr error;
      try {
        job();
      } catch (...) {
        error = std::current_exception();
      }
      lock.lock();
      error_ = error;
      busy_ = false;
      done_.notify_one();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::function<void()> job_;
  std::exception_ptr error_;
  bool busy_ = false, stop_ = false;
  std::thread thread_;  // last: it starts with everything above constructed
};

NavigatorBank::~NavigatorBank() = default;

NavigatorBank::NavigatorBank(const NavParams& params, const VehicleModel& model) : params_(params) {
  std::vector<CurrentHypothesis> hypotheses =
      params.estimate_current ? params.current_hypotheses : std::vector<CurrentHypothesis>{};
  if (hypotheses.size() < 2) {
    Member m;
    m.name = "single";
    NavParams p = params;
    p.current_hypotheses.clear();
    p.current_hypothesis_weights.clear();
    m.nav.reset(new Navigator(p, model));
    members_.push_back(std::move(m));
  } else {
    double total = 0.0;
    for (size_t i = 0; i < hypotheses.size(); ++i) {
      Member m;
      m.name = currentHypothesisName(hypotheses[i]);
      m.nav.reset(new Navigator(params.forHypothesis(hypotheses[i]), model));
      m.weight = params.current_hypothesis_weights.size() == hypotheses.size()
                     ? params.current_hypothesis_weights[i]
                     : 1.0;
      total += m.weight;
      members_.push_back(std::move(m));
    }
    for (Member& m : members_) m.weight /= total;
  }
  for (size_t i = 0; i < members_.size(); ++i) {
    const std::string& why = members_[i].nav->configError();
    if (!why.empty() && config_error_.empty())
      config_error_ = members_.size() > 1 ? members_[i].name + " current: " + why : why;
    members_[i].nav->setUpdateCallback([this, i](const UpdateRecord& r) {
      Member& m = members_[i];
      const bool scalar = r.innovation_variance.size() == 1 && r.innovation_variance(0) > 0.0;
      if (members_.size() > 1 && scalar &&
          (r.sensor == Sensor::kRange || r.sensor == Sensor::kRangeRate)) {
        // Beyond its gate a filter calls the measurement an outlier, and an outlier says
        // nothing about the current: its likelihood stops falling at the gate. So one late
        // multipath arrival that happens to fit a wrong hypothesis moves the odds by at most
        // exp(gate / 2) (90 for the range gate of 9), never enough to revive a hypothesis that
        // the ranges have ruled out.
        const double s = r.innovation_variance(0);
        const double nis = std::isfinite(r.nis) ? std::min(r.nis, r.gate) : r.gate;
        m.pending.push_back(
            {r.time, r.sensor == Sensor::kRangeRate, -0.5 * (nis + std::log(2.0 * kPi * s))});
      }
      if (i == best_ && on_update_) on_update_(r);
    });
  }
}

template <class F>
bool NavigatorBank::forEach(F f) {
  bool first = false;
  for (size_t i = 0; i < members_.size(); ++i) {
    const bool ok = f(*members_[i].nav);
    if (i == 0) first = ok;
  }
  return first;
}

template <class F>
void NavigatorBank::forEachParallel(F f) {
  if (members_.size() < 2 || !params_.parallel_hypotheses) {
    for (Member& m : members_) f(*m.nav);
    return;
  }
  // The first member on its own thread, the rest here: with the variant's bank the changing
  // current (the largest state) against the steady one and still water, 1.23 s instead of
  // 1.55 s for lawnmower_a (alternating members between the threads gave 1.46 s).
  if (!worker_) worker_.reset(new Worker);
  worker_->run([&] { f(*members_.front().nav); });
  try {
    for (size_t i = 1; i < members_.size(); ++i) f(*members_[i].nav);
  } catch (...) {
    worker_->wait();  // the job refers to this frame
    throw;
  }
  worker_->wait();
}

bool NavigatorBank::add(const Measurement& m) {
  return forEach([&](Navigator& n) { return n.add(m); });
}

bool NavigatorBank::setSoundSpeedProfile(const marine_io::SoundSpeedProfile& profile) {
  return forEach([&](Navigator& n) { return n.setSoundSpeedProfile(profile); });
}
bool NavigatorBank::hasSoundSpeedProfile() const {
  return members_.front().nav->hasSoundSpeedProfile();
}

void NavigatorBank::processUntil(double t) {
  forEachParallel([t](Navigator& n) { n.processUntil(t); });
  reweigh();
}

void NavigatorBank::processReady() {
  forEachParallel([](Navigator& n) { n.processReady(); });
  reweigh();
}

void NavigatorBank::predictTo(double t) {
  forEachParallel([t](Navigator& n) { n.predictTo(t); });
}

void NavigatorBank::advanceTo(double t) {
  forEachParallel([t](Navigator& n) {
    n.processUntil(t);
    n.predictTo(t);
  });
  reweigh();
}

void NavigatorBank::reweigh() {
  if (members_.size() < 2) return;
  // Members see the same measurements in the same order, but one may gate out what another
  // takes or not yet be initialized; weigh only by what every member scored.
  using Key = std::pair<double, bool>;
  std::vector<std::map<Key, double>> scored(members_.size());
  for (size_t i = 1; i < members_.size(); ++i) {
    for (const Likelihood& l : members_[i].pending)
      scored[i][Key(l.time, l.range_rate)] = l.log_likelihood;
  }
  const size_t n = members_.size();
  const double p = params_.hypothesis_switch;
  std::vector<double> ll(n);
  for (const Likelihood& l0 : members_[0].pending) {
    const Key key(l0.time, l0.range_rate);
    ll[0] = l0.log_likelihood;
    bool everyone = true;
    for (size_t i = 1; i < n && everyone; ++i) {
      auto it = scored[i].find(key);
      everyone = (it != scored[i].end());
      if (everyone) ll[i] = it->second;
    }
    if (!everyone) continue;
    const double top = *std::max_element(ll.begin(), ll.end());
    double total = 0.0;
    for (size_t i = 0; i < n; ++i) {
      Member& m = members_[i];
      const double prior = (1.0 - p) * m.weight + p * (1.0 - m.weight) / (n - 1);
      m.weight = prior * std::exp(ll[i] - top);
      total += m.weight;
    }
    for (Member& m : members_) m.weight /= total;
  }
  for (Member& m : members_) m.pending.clear();
  best_ = 0;
  for (size_t i = 1; i < n; ++i) {
    if (members_[i].weight > members_[best_].weight) best_ = i;
  }
}

std::vector<double> NavigatorBank::weights() const {
  std::vector<double> w;
  for (const Member& m : members_) w.push_back(m.weight);
  return w;
}

Estimate NavigatorBank::estimate() const {
  if (members_.size() < 2) return members_.front().nav->estimate();
  std::vector<Estimate> e;
  for (const Member& m : members_) e.push_back(m.nav->estimate());
  const Estimate& ref = e[best_];
  if (!initialized()) return ref;
  using Vector6d = Eigen::Matrix<double, 6, 1>;
  // Attitude about the best member's, so a mixture of 359 and 1 deg is 0, not 180.
  auto pose = [&ref](const Estimate& x) {
    Vector6d v;
    v << x.position, ref.attitude + Eigen::Vector3d(wrapAngle(x.attitude(0) - ref.attitude(0)),
                                                    wrapAngle(x.attitude(1) - ref.attitude(1)),
                                                    wrapAngle(x.attitude(2) - ref.attitude(2)));
    return v;
  };
  auto twist = [](const Estimate& x) {
    Vector6d v;
    v << x.velocity_ground, x.rates;
    return v;
  };
  Estimate out = ref;
  Vector6d pose_mean = Vector6d::Zero(), twist_mean = Vector6d::Zero();
  Eigen::Vector4d ship_mean = Eigen::Vector4d::Zero();
  Eigen::Vector2d current_mean = Eigen::Vector2d::Zero(), error_mean = Eigen::Vector2d::Zero();
  Eigen::Vector3d water_mean = Eigen::Vector3d::Zero();
  double bias_mean = 0.0, scale_mean = 0.0, offset_mean = 0.0;
  for (size_t i = 0; i < e.size(); ++i) {
    const double w = members_[i].weight;
    scale_mean += w * e[i].range_scale;
    offset_mean += w * e[i].range_bias;
    pose_mean += w * pose(e[i]);
    twist_mean += w * twist(e[i]);
    ship_mean += w * e[i].ship;
    current_mean += w * e[i].current;
    error_mean += w * e[i].model_error;
    water_mean += w * e[i].velocity_water;
    bias_mean += w * e[i].heading_bias;
  }
  out.pose_cov.setZero();
  out.twist_cov.setZero();
  out.ship_cov.setZero();
  out.current_cov.setZero();
  out.model_error_cov.setZero();
  double bias_var = 0.0, scale_var = 0.0, offset_var = 0.0;
  for (size_t i = 0; i < e.size(); ++i) {
    const double w = members_[i].weight;
    const double ds = e[i].range_scale - scale_mean;
    scale_var += w * (e[i].range_scale_sigma * e[i].range_scale_sigma + ds * ds);
    const double dof = e[i].range_bias - offset_mean;
    offset_var += w * (e[i].range_bias_sigma * e[i].range_bias_sigma + dof * dof);
    addSpread<6>(w, pose(e[i]) - pose_mean, e[i].pose_cov, &out.pose_cov);
    addSpread<6>(w, twist(e[i]) - twist_mean, e[i].twist_cov, &out.twist_cov);
    addSpread<4>(w, e[i].ship - ship_mean, e[i].ship_cov, &out.ship_cov);
    addSpread<2>(w, e[i].current - current_mean, e[i].current_cov, &out.current_cov);
    addSpread<2>(w, e[i].model_error - error_mean, e[i].model_error_cov, &out.model_error_cov);
    const double db = e[i].heading_bias - bias_mean;
    bias_var += w * (e[i].heading_bias_sigma * e[i].heading_bias_sigma + db * db);
  }
  out.position = pose_mean.head<3>();
  out.attitude = pose_mean.tail<3>();
  out.attitude(2) = wrapAngle(out.attitude(2));
  out.position_cov = out.pose_cov.topLeftCorner<3, 3>();
  out.velocity_ground = twist_mean.head<3>();
  out.rates = twist_mean.tail<3>();
  out.velocity_water = water_mean;
  out.ship = ship_mean;
  out.ship_position_cov = out.ship_cov.topLeftCorner<2, 2>();
  out.current = current_mean;
  out.model_error = error_mean;
  out.heading_bias = bias_mean;
  out.heading_bias_sigma = std::sqrt(bias_var);
  out.range_scale = scale_mean;
  out.range_scale_sigma = std::sqrt(scale_var);
  out.range_bias = offset_mean;
  out.range_bias_sigma = std::sqrt(offset_var);
  return out;
}

}  // namespace core
}  // namespace can_nav
