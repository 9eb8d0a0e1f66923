#include "micromodem_driver/transport/line_transport.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <vector>

#include "micromodem_driver/protocol/tdma.h"

namespace micromodem_driver {
namespace transport {

namespace {

speed_t baudConstant(int baud) {
  switch (baud) {
    case 4800:
      return B4800;
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    default:
      return B0;
  }
}

}  // namespace

bool SerialTransport::validBaud(int baud) {
  return baudConstant(baud) != B0;
}

SerialTransport::SerialTransport(std::string path, int baud, double reconnect_period_sec,
                                 std::size_t max_line_length)
    : path_(std::move(path)),
      baud_(baud),
      reconnect_sec_(reconnect_period_sec),
      framer_(max_line_length) {}

SerialTransport::~SerialTransport() {
  stop();
}

void SerialTransport::start(LineCallback on_line, LinkCallback on_link) {
  if (running_.exchange(true)) return;
  on_line_ = std::move(on_line);
  on_link_ = std::move(on_link);
  thread_ = std::thread(&SerialTransport::loop, this);
}

void SerialTransport::stop() {
  {
    std::lock_guard<std::mutex> lk(mtx_);
    running_ = false;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  closePort(false);
}

bool SerialTransport::openPort() {
  const int fd = ::open(path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return false;
  struct termios tio;
  if (tcgetattr(fd, &tio) != 0) {
    ::close(fd);
    return false;
  }
  cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  cfsetispeed(&tio, baudConstant(baud_));
  cfsetospeed(&tio, baudConstant(baud_));
  if (tcsetattr(fd, TCSANOW, &tio) != 0) {
    ::close(fd);
    return false;
  }
  // MM2 garbles its output if RTS is asserted while hardware flow control is off (goby).
  int rts = TIOCM_RTS;
  (void)ioctl(fd, TIOCMBIC, &rts);  // a pty has no modem lines; failure is harmless
  std::lock_guard<std::mutex> lk(mtx_);
  fd_ = fd;
  stats_.connected = true;
  ++stats_.connects;
  return true;
}

void SerialTransport::closePort(bool count_disconnect) {
  std::lock_guard<std::mutex> lk(mtx_);
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
    if (count_disconnect) ++stats_.disconnects;
  }
  stats_.connected = false;
}

void SerialTransport::loop() {
  std::vector<std::string> lines;
  char buf[512];
  while (running_) {
    int fd;
    {
      std::lock_guard<std::mutex> lk(mtx_);
      fd = fd_;
    }
    if (fd < 0) {
      if (openPort()) {
        framer_.reset();
        if (on_link_) on_link_(true);
        continue;
      }
      {
        std::lock_guard<std::mutex> lk(mtx_);
        ++stats_.open_failures;
      }
      std::unique_lock<std::mutex> lk(mtx_);
      cv_.wait_for(lk, std::chrono::duration<double>(reconnect_sec_), [this] { return !running_; });
      continue;
    }
    struct pollfd pfd {
      fd, POLLIN, 0
    };
    const int pr = ::poll(&pfd, 1, 100);
    if (pr < 0 && errno != EINTR) {
      closePort(true);
      if (on_link_) on_link_(false);
      continue;
    }
    if (pr <= 0) continue;
    bool lost = (pfd.revents & (POLLERR | POLLHUP | POLLNVAL)) != 0;
    if (pfd.revents & POLLIN) {
      const ssize_t n = ::read(fd, buf, sizeof(buf));
      if (n > 0) {
        const double now = protocol::systemNowSec();
        lines.clear();
        framer_.feed(buf, static_cast<std::size_t>(n), &lines);
        {
          std::lock_guard<std::mutex> lk(mtx_);
          stats_.bytes_rx += static_cast<uint64_t>(n);
          stats_.framer = framer_.stats();
        }
        for (const auto& l : lines) {
          if (on_line_) on_line_(l, now);
        }
        lost = false;  // drain what is left before acting on a hang-up
      } else if (n == 0 || (errno != EAGAIN && errno != EINTR)) {
        lost = true;  // EOF or EIO: the device went away
      }
    }
    if (lost) {
      closePort(true);
      if (on_link_) on_link_(false);
      std::unique_lock<std::mutex> lk(mtx_);
      cv_.wait_for(lk, std::chrono::duration<double>(reconnect_sec_), [this] { return !running_; });
    }
  }
}

bool SerialTransport::write(const std::string& line) {
  std::unique_lock<std::mutex> lk(mtx_);
  if (fd_ < 0) {
    ++stats_.write_failures;
    return false;
  }
  const std::string out = line + "\r\n";
  std::size_t off = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
  while (off < out.size()) {
    const ssize_t n = ::write(fd_, out.data() + off, out.size() - off);
    if (n > 0) {
      off += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EINTR) &&
        std::chrono::steady_clock::now() < deadline) {
      struct pollfd pfd {
        fd_, POLLOUT, 0
      };
      (void)::poll(&pfd, 1, 20);
      continue;
    }
    // The reader thread notices the dead fd and reconnects; just drop this line.
    ++stats_.write_failures;
    return false;
  }
  stats_.bytes_tx += out.size();
  return true;
}

TransportStats SerialTransport::stats() const {
  std::lock_guard<std::mutex> lk(mtx_);
  return stats_;
}

ReplayTransport::ReplayTransport(std::string path, bool realtime, double rate,
                                 std::size_t max_line_length, std::function<bool()> start_gate,
                                 double gate_timeout_sec)
    : path_(std::move(path)),
      realtime_(realtime),
      rate_(rate > 0.0 ? rate : 1.0),
      gate_(std::move(start_gate)),
      gate_timeout_(gate_timeout_sec),
      framer_(max_line_length) {}

ReplayTransport::~ReplayTransport() {
  stop();
}

void ReplayTransport::start(LineCallback on_line, LinkCallback on_link) {
  if (running_.exchange(true)) return;
  on_line_ = std::move(on_line);
  on_link_ = std::move(on_link);
  thread_ = std::thread(&ReplayTransport::loop, this);
}

void ReplayTransport::stop() {
  {
    std::lock_guard<std::mutex> lk(mtx_);
    running_ = false;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

bool ReplayTransport::sleepFor(double sec) {
  std::unique_lock<std::mutex> lk(mtx_);
  if (sec > 0.0) {
    cv_.wait_for(lk, std::chrono::duration<double>(sec), [this] { return !running_; });
  }
  return running_;
}

void ReplayTransport::loop() {
  std::ifstream in(path_, std::ios::binary);
  if (!in) {
    std::lock_guard<std::mutex> lk(mtx_);
    ++stats_.open_failures;
    stats_.finished = true;
    return;
  }
  if (gate_) {
    const double t_end = protocol::systemNowSec() + gate_timeout_;
    while (running_ && !gate_() && protocol::systemNowSec() < t_end) sleepFor(0.05);
  }
  {
    std::lock_guard<std::mutex> lk(mtx_);
    stats_.connected = true;
    ++stats_.connects;
  }
  if (on_link_) on_link_(true);
  const double wall0 = protocol::systemNowSec();
  double log0 = NAN;
  std::string raw;
  std::vector<std::string> lines;
  while (running_ && std::getline(in, raw)) {
    double stamp = protocol::systemNowSec();
    std::string text = raw;
    const std::size_t sp = raw.find(' ');
    if (!raw.empty() && raw[0] >= '0' && raw[0] <= '9' && sp != std::string::npos) {
      char* end = nullptr;
      const std::string ts = raw.substr(0, sp);
      const double v = std::strtod(ts.c_str(), &end);
      if (end != ts.c_str() && *end == '\0' && std::isfinite(v)) {
        stamp = v;
        text = raw.substr(sp + 1);
        if (std::isnan(log0)) log0 = v;
        if (realtime_) {
          const double due = wall0 + (v - log0) / rate_;
          if (!sleepFor(due - protocol::systemNowSec())) break;
        }
      }
    }
    text.push_back('\n');
    lines.clear();
    framer_.feed(text.data(), text.size(), &lines);
    {
      std::lock_guard<std::mutex> lk(mtx_);
      stats_.bytes_rx += text.size();
      stats_.framer = framer_.stats();
    }
    for (const auto& l : lines) {
      if (on_line_) on_line_(l, stamp);
    }
  }
  std::lock_guard<std::mutex> lk(mtx_);
  stats_.finished = true;
}

bool ReplayTransport::write(const std::string& line) {
  std::lock_guard<std::mutex> lk(mtx_);
  stats_.bytes_tx += line.size() + 2;
  return true;
}

TransportStats ReplayTransport::stats() const {
  std::lock_guard<std::mutex> lk(mtx_);
  return stats_;
}

}  // namespace transport
}  // namespace micromodem_driver
