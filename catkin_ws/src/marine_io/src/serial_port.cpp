#include "marine_io/serial_port.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>

namespace marine_io {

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

SerialPort::SerialPort(const std::string& device, const SerialOptions& options)
    : device_(device), opt_(options) {}

SerialPort::~SerialPort() {
  close();
}

bool SerialPort::validBaud(int baud) {
  return baudConstant(baud) != B0;
}

bool SerialPort::open(std::string* error) {
  close();
  const speed_t speed = baudConstant(opt_.baud);
  if (speed == B0) {
    *error = "unsupported baud rate " + std::to_string(opt_.baud);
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
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS);
  tio.c_cflag = (tio.c_cflag & ~static_cast<tcflag_t>(CSIZE)) | CS8;
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  cfsetispeed(&tio, speed);
  cfsetospeed(&tio, speed);
  if (tcsetattr(fd, TCSANOW, &tio) != 0) {
    *error = device_ + ": tcsetattr: " + std::strerror(errno);
    ::close(fd);
    return false;
  }
  if (opt_.deassert_rts) {
    int rts = TIOCM_RTS;
    (void)ioctl(fd, TIOCMBIC, &rts);
  }
  if (opt_.flush_on_open) tcflush(fd, TCIOFLUSH);
  std::lock_guard<std::mutex> l(write_mu_);
  fd_ = fd;
  return true;
}

void SerialPort::close() {
  std::lock_guard<std::mutex> l(write_mu_);
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

ReadStatus SerialPort::read(char* buf, std::size_t cap, std::size_t* n, double timeout_s) {
  *n = 0;
  const int fd = fd_;
  if (fd < 0) return ReadStatus::kLost;
  pollfd p{fd, POLLIN, 0};
  const int ms = static_cast<int>(std::max(0.0, timeout_s) * 1000.0);
  const int r = ::poll(&p, 1, ms);
  if (r < 0) return errno == EINTR ? ReadStatus::kTimeout : ReadStatus::kLost;
  if (r == 0) return ReadStatus::kTimeout;
  // Data first: drain what is left before acting on a hang-up.
  if (p.revents & POLLIN) {
    const ssize_t got = ::read(fd, buf, cap);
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

bool SerialPort::write(const std::string& data) {
  std::lock_guard<std::mutex> l(write_mu_);
  if (fd_ < 0) return false;
  std::size_t off = 0;
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(opt_.write_timeout_s));
  while (off < data.size()) {
    const ssize_t w = ::write(fd_, data.data() + off, data.size() - off);
    if (w > 0) {
      off += static_cast<std::size_t>(w);
      continue;
    }
    if (w < 0 && (errno == EAGAIN || errno == EINTR) &&
        std::chrono::steady_clock::now() < deadline) {
      // Output buffer full: wait briefly rather than drop half a sentence.
      pollfd p{fd_, POLLOUT, 0};
      (void)::poll(&p, 1, 20);
      continue;
    }
    return false;
  }
  return true;
}

}  // namespace marine_io
