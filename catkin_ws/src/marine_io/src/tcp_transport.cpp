#include "marine_io/tcp_transport.h"

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>

namespace marine_io {

namespace {
double steadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
int msLeft(double deadline) {
  return static_cast<int>(std::max(0.0, deadline - steadyNow()) * 1000.0);
}
}  // namespace

TcpTransport::TcpTransport(const TcpOptions& options) : opt_(options) {}

TcpTransport::~TcpTransport() {
  close();
}

std::string TcpTransport::describe() const {
  return "tcp:" + opt_.host + ":" + std::to_string(opt_.port);
}

std::string TcpTransport::lastError() const {
  std::lock_guard<std::mutex> l(mu_);
  return last_error_;
}

void TcpTransport::setError(const std::string& e) {
  std::lock_guard<std::mutex> l(mu_);
  last_error_ = e;
}

bool TcpTransport::open(std::string* error) {
  close();
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  const std::string port = std::to_string(opt_.port);
  if (getaddrinfo(opt_.host.c_str(), port.c_str(), &hints, &res) != 0 || !res) {
    *error = "cannot resolve " + opt_.host;
    return false;
  }
  const double deadline = steadyNow() + opt_.connect_timeout_s;
  int fd = -1;
  std::string why = "connect failed";
  for (addrinfo* a = res; a && fd < 0; a = a->ai_next) {
    const int s =
        ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    if (s < 0) continue;
    bool ok = ::connect(s, a->ai_addr, a->ai_addrlen) == 0;
    if (!ok && errno == EINPROGRESS) {
      pollfd p{s, POLLOUT, 0};
      if (::poll(&p, 1, msLeft(deadline)) == 1) {
        int err = 0;
        socklen_t len = sizeof err;
        getsockopt(s, SOL_SOCKET, SO_ERROR, &err, &len);
        ok = err == 0;
        if (!ok) why = std::string("connect: ") + std::strerror(err);
      } else {
        why = "connect timed out";
      }
    } else if (!ok) {
      why = std::string("connect: ") + std::strerror(errno);
    }
    if (ok) {
      fd = s;
    } else {
      ::close(s);
    }
  }
  freeaddrinfo(res);
  if (fd < 0) {
    *error = describe() + ": " + why;
    return false;
  }
  int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  std::lock_guard<std::mutex> l(mu_);
  fd_ = fd;
  last_error_.clear();
  return true;
}

void TcpTransport::close() {
  std::lock_guard<std::mutex> l(mu_);
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

ReadStatus TcpTransport::read(char* buf, std::size_t cap, std::size_t* n, double timeout_s) {
  *n = 0;
  const int fd = fd_;
  if (fd < 0) return ReadStatus::kLost;
  pollfd p{fd, POLLIN, 0};
  const int r = ::poll(&p, 1, static_cast<int>(std::max(0.0, timeout_s) * 1000.0));
  if (r < 0) return errno == EINTR ? ReadStatus::kTimeout : ReadStatus::kLost;
  if (r == 0) return ReadStatus::kTimeout;
  const ssize_t got = ::recv(fd, buf, cap, 0);
  if (got > 0) {
    *n = static_cast<std::size_t>(got);
    return ReadStatus::kData;
  }
  if (got < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
    return ReadStatus::kTimeout;
  }
  setError(got == 0 ? "peer closed the connection" : std::string("recv: ") + std::strerror(errno));
  return ReadStatus::kLost;
}

bool TcpTransport::write(const std::string& data) {
  return write(data.data(), data.size());
}

bool TcpTransport::write(const void* data, std::size_t size) {
  std::unique_lock<std::mutex> l(mu_);
  if (fd_ < 0) return false;
  const char* bytes = static_cast<const char*>(data);
  const double deadline = steadyNow() + opt_.write_timeout_s;
  std::size_t off = 0;
  while (off < size) {
    const ssize_t w = ::send(fd_, bytes + off, size - off, MSG_NOSIGNAL);
    if (w > 0) {
      off += static_cast<std::size_t>(w);
      continue;
    }
    if (w < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
      last_error_ = std::string("send failed: ") + std::strerror(errno);
      return false;
    }
    if (steadyNow() > deadline) {
      last_error_ = "send timed out";
      return false;
    }
    pollfd p{fd_, POLLOUT, 0};
    (void)::poll(&p, 1, 20);
  }
  return true;
}

}  // namespace marine_io
