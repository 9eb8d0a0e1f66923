#include "can_sim/core/frontseat_pty_server.h"

#include <poll.h>

#include <chrono>

#include "marine_io/civil_time.h"
#include "marine_io/nmea.h"

namespace can_sim {
namespace frontseat {

PtySimServer::PtySimServer(std::unique_ptr<FrontseatSim> sim, const std::string& link_path,
                           double step_period_s)
    : sim_(std::move(sim)), link_path_(link_path), step_period_s_(step_period_s) {}

PtySimServer::~PtySimServer() {
  stop();
}

bool PtySimServer::start(std::string* error) {
  {
    std::lock_guard<std::mutex> l(mu_);
    if (!pty_.open(link_path_, error)) return false;
    framer_.reset();
  }
  running_ = true;
  worker_ = std::thread([this] { run(); });
  return true;
}

void PtySimServer::stop() {
  running_ = false;
  if (worker_.joinable()) worker_.join();
  std::lock_guard<std::mutex> l(mu_);
  pty_.close();
}

bool PtySimServer::hangup(std::string* error) {
  std::lock_guard<std::mutex> l(mu_);
  framer_.reset();
  return pty_.open(link_path_, error);
}

void PtySimServer::inject(const std::string& bytes) {
  std::lock_guard<std::mutex> l(mu_);
  (void)pty_.writeMaster(bytes);  // best effort: a full buffer just loses injected noise
}

void PtySimServer::withSim(const std::function<void(FrontseatSim&)>& f) {
  std::lock_guard<std::mutex> l(mu_);
  f(*sim_);
}

std::vector<std::string> PtySimServer::received() const {
  std::lock_guard<std::mutex> l(mu_);
  return received_;
}

void PtySimServer::run() {
  double last = marine_io::wallNow();
  char buf[1024];
  while (running_) {
    int fd;
    {
      std::lock_guard<std::mutex> l(mu_);
      fd = pty_.master();
    }
    if (fd >= 0) {
      pollfd p{fd, POLLIN, 0};
      ::poll(&p, 1, static_cast<int>(step_period_s_ * 1000));
    } else {
      std::this_thread::sleep_for(std::chrono::duration<double>(step_period_s_));
    }
    std::lock_guard<std::mutex> l(mu_);
    const double now = marine_io::wallNow();
    if (pty_.isOpen()) {
      const long n = pty_.readMaster(buf, sizeof(buf));
      std::vector<std::string> lines;
      if (n > 0) framer_.push(buf, static_cast<std::size_t>(n), &lines);
      for (const auto& line : lines) {
        received_.push_back(line);
        auto replies = sim_->handleLine(line, now);
        if (mute_) continue;
        for (auto& r : replies) {
          if (corrupt_ && r.size() > 2) {
            // Flip the last checksum digit so the framing is intact but the sum is wrong.
            char& c = r.back();
            c = (c == '0') ? '1' : '0';
          }
          // Replies come without a line end, as every serializer's; this is the link, it adds
          // the CR LF. The pty buffer is far larger than one poll's replies.
          (void)pty_.writeMaster(r + marine_io::kCrLf);
        }
      }
    }
    if (now > last) sim_->step(now - last, now);
    last = now;
  }
}

}  // namespace frontseat
}  // namespace can_sim
