#include "iver3_interface/driver/transport.h"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <thread>

#include "iver3_interface/protocol/sentence.h"

namespace iver3_interface {
namespace driver {

double wallNow() {
  using namespace std::chrono;
  return duration_cast<duration<double>>(system_clock::now().time_since_epoch()).count();
}

double Transport::now() const {
  return wallNow();
}

namespace {
speed_t baudConstant(int baud) {
  switch (baud) {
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
      return 0;
  }
}
}  // namespace

SerialTransport::SerialTransport(const std::string& device, int baud)
    : device_(device), baud_(baud) {}

SerialTransport::~SerialTransport() {
  close();
}

bool SerialTransport::validBaud(int baud) {
  return baudConstant(baud) != 0;
}

bool SerialTransport::open(std::string* error) {
  close();
  const speed_t speed = baudConstant(baud_);
  if (speed == 0) {
    *error = "unsupported baud rate " + std::to_string(baud_);
    return false;
  }
  // O_NONBLOCK so that open never waits for carrier; reads then go through poll().
  const int fd = ::open(device_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    *error = device_ + ": " + std::strerror(errno);
    return false;
  }
  termios tio;
  if (tcgetattr(fd, &tio) != 0) {
    *error = device_ + ": tcgetattr: " + std::strerror(errno);
    ::close(fd);
    return false;
  }
  cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~(CSTOPB | PARENB | CRTSCTS);
  tio.c_cflag = (tio.c_cflag & ~CSIZE) | CS8;
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  cfsetispeed(&tio, speed);
  cfsetospeed(&tio, speed);
  if (tcsetattr(fd, TCSANOW, &tio) != 0) {
    *error = device_ + ": tcsetattr: " + std::strerror(errno);
    ::close(fd);
    return false;
  }
  tcflush(fd, TCIOFLUSH);
  fd_ = fd;
  return true;
}

void SerialTransport::close() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

ReadStatus SerialTransport::read(char* buf, std::size_t cap, std::size_t* n, double timeout_s) {
  *n = 0;
  if (fd_ < 0) return ReadStatus::kLost;
  pollfd p{fd_, POLLIN, 0};
  const int ms = static_cast<int>(std::max(0.0, timeout_s) * 1000.0);
  const int r = ::poll(&p, 1, ms);
  if (r < 0) return errno == EINTR ? ReadStatus::kTimeout : ReadStatus::kLost;
  if (r == 0) return ReadStatus::kTimeout;
  if (p.revents & POLLIN) {
    const ssize_t got = ::read(fd_, buf, cap);
    if (got > 0) {
      *n = static_cast<std::size_t>(got);
      return ReadStatus::kData;
    }
    if (got < 0 && (errno == EAGAIN || errno == EINTR)) return ReadStatus::kTimeout;
    return ReadStatus::kLost;  // 0 = EOF, or EIO when a pty master went away
  }
  if (p.revents & (POLLHUP | POLLERR | POLLNVAL)) return ReadStatus::kLost;
  return ReadStatus::kTimeout;
}

bool SerialTransport::write(const std::string& data) {
  if (fd_ < 0) return false;
  std::size_t off = 0;
  int spins = 0;
  while (off < data.size()) {
    const ssize_t w = ::write(fd_, data.data() + off, data.size() - off);
    if (w > 0) {
      off += static_cast<std::size_t>(w);
      continue;
    }
    if (w < 0 && (errno == EAGAIN || errno == EINTR) && ++spins < 100) {
      // Output buffer full: wait briefly rather than drop half a sentence.
      pollfd p{fd_, POLLOUT, 0};
      ::poll(&p, 1, 10);
      continue;
    }
    return false;
  }
  return true;
}

// ---------------------------------------------------------------------------------------------

ReplayTransport::ReplayTransport(const std::string& path, double rate, double start_delay_s)
    : path_(path), rate_(rate), start_delay_s_(start_delay_s) {}

bool ReplayTransport::open(std::string* error) {
  if (open_) return true;
  in_.open(path_);
  if (!in_) {
    *error = "cannot open replay file " + path_;
    return false;
  }
  open_ = true;
  first_wall_sec_ = wallNow() + start_delay_s_;
  loadNext();
  return true;
}

void ReplayTransport::close() {
  // A replay is never "reconnected": closing keeps the position so a reopen continues.
}

bool ReplayTransport::loadNext() {
  std::string line;
  while (std::getline(in_, line)) {
    const std::string t = protocol::trim(line);
    if (t.empty() || t[0] == '#') continue;
    std::optional<double> stamp;
    const std::string s = protocol::splitTimestamped(t, &stamp);
    next_line_ = s;
    next_stamp_ = stamp ? stamp : (next_stamp_ ? next_stamp_ : std::optional<double>(0.0));
    return true;
  }
  next_line_.reset();
  return false;
}

ReadStatus ReplayTransport::read(char* buf, std::size_t cap, std::size_t* n, double timeout_s) {
  *n = 0;
  if (!open_) return ReadStatus::kLost;
  if (pending_.empty()) {
    if (!next_line_) return ReadStatus::kFinished;
    if (!first_file_sec_) first_file_sec_ = *next_stamp_;
    if (rate_ > 0 || lines_ == 0) {
      const double due_wall =
          first_wall_sec_ + (rate_ > 0 ? (*next_stamp_ - *first_file_sec_) / rate_ : 0.0);
      const double wait = due_wall - wallNow();
      if (wait > 0) {
        std::this_thread::sleep_for(std::chrono::duration<double>(std::min(wait, timeout_s)));
        if (wait > timeout_s) return ReadStatus::kTimeout;
      }
    }
    pending_ = *next_line_ + "\r\n";
    file_now_ = *next_stamp_;
    ++lines_;
    loadNext();
  }
  const std::size_t k = std::min(cap, pending_.size());
  std::memcpy(buf, pending_.data(), k);
  pending_.erase(0, k);
  *n = k;
  return ReadStatus::kData;
}

bool ReplayTransport::write(const std::string&) {
  return true;
}

}  // namespace driver
}  // namespace iver3_interface
