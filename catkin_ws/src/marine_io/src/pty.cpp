#include "marine_io/pty.h"

#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace marine_io {

PtyPair::~PtyPair() {
  close();
}

bool PtyPair::open(const std::string& link_path, std::string* error) {
  close();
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
    *error = std::string("open ") + name + ": " + std::strerror(errno);
    ::close(m);
    return false;
  }
  // Raw on the slave: no echo, no CR/LF translation, whatever the client sets up.
  termios tio;
  if (tcgetattr(s, &tio) == 0) {
    cfmakeraw(&tio);
    tcsetattr(s, TCSANOW, &tio);
  }
  fcntl(m, F_SETFL, fcntl(m, F_GETFL) | O_NONBLOCK);
  ::unlink(link_path.c_str());
  if (::symlink(name, link_path.c_str()) != 0) {
    *error = "symlink " + link_path + ": " + std::strerror(errno);
    ::close(s);
    ::close(m);
    return false;
  }
  master_ = m;
  slave_keep_ = s;
  link_path_ = link_path;
  slave_name_ = name;
  return true;
}

void PtyPair::close(bool remove_link) {
  if (master_ < 0) return;
  ::close(slave_keep_);
  ::close(master_);
  slave_keep_ = -1;
  master_ = -1;
  if (remove_link) ::unlink(link_path_.c_str());
}

long PtyPair::readMaster(char* buf, std::size_t cap) {
  if (master_ < 0) return -1;
  const ssize_t n = ::read(master_, buf, cap);
  if (n < 0) return (errno == EAGAIN || errno == EINTR) ? 0 : -1;
  return static_cast<long>(n);
}

bool PtyPair::writeMaster(const std::string& bytes) {
  if (master_ < 0) return false;
  const ssize_t w = ::write(master_, bytes.data(), bytes.size());
  return w == static_cast<ssize_t>(bytes.size());
}

bool PtyTransport::open(std::string* error) {
  std::lock_guard<std::mutex> l(write_mu_);
  return pair_.open(link_path_, error);
}

void PtyTransport::close() {
  std::lock_guard<std::mutex> l(write_mu_);
  pair_.close();
}

ReadStatus PtyTransport::read(char* buf, std::size_t cap, std::size_t* n, double timeout_s) {
  *n = 0;
  const int fd = pair_.master();
  if (fd < 0) return ReadStatus::kLost;
  pollfd p{fd, POLLIN, 0};
  const int r = ::poll(&p, 1, static_cast<int>(std::max(0.0, timeout_s) * 1000.0));
  if (r < 0) return errno == EINTR ? ReadStatus::kTimeout : ReadStatus::kLost;
  if (r == 0 || !(p.revents & POLLIN)) return ReadStatus::kTimeout;
  const long got = pair_.readMaster(buf, cap);
  if (got < 0) return ReadStatus::kLost;
  *n = static_cast<std::size_t>(got);
  return got > 0 ? ReadStatus::kData : ReadStatus::kTimeout;
}

bool PtyTransport::write(const std::string& data) {
  std::lock_guard<std::mutex> l(write_mu_);
  return pair_.writeMaster(data);
}

}  // namespace marine_io
