#include "can_sim/core/frontseat_pty_server.h"

#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

#include "iver3_interface/driver/transport.h"

namespace can_sim {
namespace frontseat {

PtySimServer::PtySimServer(std::unique_ptr<FrontseatSim> sim, const std::string& link_path,
                           double step_period_s)
    : sim_(std::move(sim)), link_path_(link_path), step_period_s_(step_period_s) {}

PtySimServer::~PtySimServer() {
  stop();
}

bool PtySimServer::openPty(std::string* error) {
  const int m = posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (m < 0 || grantpt(m) != 0 || unlockpt(m) != 0) {
    *error = std::string("posix_openpt: ") + std::strerror(errno);
    if (m >= 0) ::close(m);
    return false;
  }
  char name[128];
  if (ptsname_r(m, name, sizeof(name)) != 0) {
    *error = "ptsname_r failed";
    ::close(m);
    return false;
  }
  const int s = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (s < 0) {
    *error = std::string("open slave: ") + std::strerror(errno);
    ::close(m);
    return false;
  }
  // Raw on the slave: no echo, no CR/LF translation, whatever the client does.
  termios tio;
  tcgetattr(s, &tio);
  cfmakeraw(&tio);
  tcsetattr(s, TCSANOW, &tio);
  fcntl(m, F_SETFL, fcntl(m, F_GETFL) | O_NONBLOCK);
  ::unlink(link_path_.c_str());
  if (::symlink(name, link_path_.c_str()) != 0) {
    *error = "symlink " + link_path_ + ": " + std::strerror(errno);
    ::close(s);
    ::close(m);
    return false;
  }
  master_ = m;
  slave_keep_ = s;
  framer_.reset();
  return true;
}

void PtySimServer::closePty() {
  if (slave_keep_ >= 0) ::close(slave_keep_);
  if (master_ >= 0) ::close(master_);
  slave_keep_ = -1;
  master_ = -1;
}

bool PtySimServer::start(std::string* error) {
  {
    std::lock_guard<std::mutex> l(mu_);
    if (!openPty(error)) return false;
  }
  running_ = true;
  worker_ = std::thread([this] { run(); });
  return true;
}

void PtySimServer::stop() {
  running_ = false;
  if (worker_.joinable()) worker_.join();
  std::lock_guard<std::mutex> l(mu_);
  if (master_ >= 0) {
    closePty();
    ::unlink(link_path_.c_str());
  }
}

bool PtySimServer::hangup(std::string* error) {
  std::lock_guard<std::mutex> l(mu_);
  closePty();
  return openPty(error);
}

void PtySimServer::inject(const std::string& bytes) {
  std::lock_guard<std::mutex> l(mu_);
  if (master_ >= 0) {
    const ssize_t w = ::write(master_, bytes.data(), bytes.size());
    (void)w;  // best effort: a full buffer just loses injected noise
  }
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
  double last = driver::wallNow();
  char buf[1024];
  while (running_) {
    int fd;
    {
      std::lock_guard<std::mutex> l(mu_);
      fd = master_;
    }
    if (fd >= 0) {
      pollfd p{fd, POLLIN, 0};
      ::poll(&p, 1, static_cast<int>(step_period_s_ * 1000));
    } else {
      std::this_thread::sleep_for(std::chrono::duration<double>(step_period_s_));
    }
    std::lock_guard<std::mutex> l(mu_);
    const double now = driver::wallNow();
    if (master_ >= 0) {
      const ssize_t n = ::read(master_, buf, sizeof(buf));
      std::vector<std::string> lines;
      if (n > 0) framer_.push(buf, static_cast<std::size_t>(n), &lines);
      for (const auto& line : lines) {
        received_.push_back(line);
        auto replies = sim_->handleLine(line, now);
        if (mute_) continue;
        for (auto& r : replies) {
          if (corrupt_ && r.size() > 4) {
            // Flip the last checksum digit so the framing is intact but the sum is wrong.
            char& c = r[r.size() - 3];
            c = (c == '0') ? '1' : '0';
          }
          const ssize_t w = ::write(master_, r.data(), r.size());
          (void)w;  // the pty buffer is far larger than one poll's replies
        }
      }
    }
    if (now > last) sim_->step(now - last, now);
    last = now;
  }
}

}  // namespace frontseat
}  // namespace can_sim
