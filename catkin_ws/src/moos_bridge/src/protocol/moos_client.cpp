#include "moos_bridge/protocol/moos_client.h"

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
#include <cmath>
#include <cstring>

namespace moos_bridge {
namespace protocol {
namespace {

constexpr const char* kTimingKey = "_async_timing";
// Poll granularity of the worker: bounds the latency of a queued notification.
constexpr int kPollMs = 20;

std::string localHostName() {
  char name[256] = {};
  if (gethostname(name, sizeof(name) - 1) != 0) return "unknown";
  return name;
}

// "hostname=vm,other=x" -> "vm".
std::string valueOf(const std::string& list, const std::string& key) {
  std::size_t pos = 0;
  while (pos <= list.size()) {
    const std::size_t end = std::min(list.find(',', pos), list.size());
    const std::string item = list.substr(pos, end - pos);
    const std::size_t eq = item.find('=');
    if (eq != std::string::npos && item.substr(0, eq) == key) return item.substr(eq + 1);
    pos = end + 1;
  }
  return "";
}

}  // namespace

double systemUnixTime() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

MoosClient::MoosClient(const ClientConfig& cfg, Clock clock)
    : cfg_(cfg), clock_(clock ? std::move(clock) : Clock(systemUnixTime)), framer_(cfg.limits) {}

MoosClient::~MoosClient() {
  stop();
}

void MoosClient::setMailCallback(MailCallback cb) {
  std::lock_guard<std::mutex> lk(mutex_);
  on_mail_ = std::move(cb);
}

void MoosClient::setLinkCallback(LinkCallback cb) {
  std::lock_guard<std::mutex> lk(mutex_);
  on_link_ = std::move(cb);
}

void MoosClient::start() {
  if (running_.exchange(true)) return;
  worker_ = std::thread(&MoosClient::run, this);
}

void MoosClient::stop() {
  if (!running_.exchange(false)) return;
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void MoosClient::subscribe(const std::string& key, double interval_s) {
  if (key.empty()) return;
  std::lock_guard<std::mutex> lk(mutex_);
  subscriptions_[key] = std::max(0.0, interval_s);
  // Sent now when connected; always re-sent after the next handshake.
  if (connected_) outbox_.push_back(makeRegister(key, subscriptions_[key], moosTimeLocked()));
}

void MoosClient::unsubscribe(const std::string& key) {
  std::lock_guard<std::mutex> lk(mutex_);
  if (subscriptions_.erase(key) && connected_) {
    outbox_.push_back(makeUnregister(key, moosTimeLocked()));
  }
}

bool MoosClient::notify(const std::string& key, double value) {
  return queue(makeNotify(key, value, moosTime()));
}

bool MoosClient::notify(const std::string& key, const std::string& text) {
  return queue(makeNotify(key, text, moosTime()));
}

bool MoosClient::notifyAt(const std::string& key, double value, double moos_time_s) {
  return queue(makeNotify(key, value, moos_time_s));
}

bool MoosClient::notifyAt(const std::string& key, const std::string& text, double moos_time_s) {
  return queue(makeNotify(key, text, moos_time_s));
}

bool MoosClient::queue(MoosMessage m) {
  std::lock_guard<std::mutex> lk(mutex_);
  if (!connected_) {
    ++status_.errors["notify_while_disconnected"];
    return false;
  }
  if (outbox_.size() >= cfg_.outbox_limit) {
    outbox_.pop_front();
    ++status_.outbox_dropped;
  }
  outbox_.push_back(std::move(m));
  return true;
}

double MoosClient::moosTime() const {
  std::lock_guard<std::mutex> lk(mutex_);
  return moosTimeLocked();
}

double MoosClient::moosTimeLocked() const {
  return now() + (apply_skew_ ? skew_s_ : 0.0);
}

ClientStatus MoosClient::status() const {
  std::lock_guard<std::mutex> lk(mutex_);
  ClientStatus s = status_;
  s.connected = connected_;
  s.skew_s = apply_skew_ ? skew_s_ : 0.0;
  return s;
}

void MoosClient::countError(const std::string& reason) {
  std::lock_guard<std::mutex> lk(mutex_);
  ++status_.errors[reason];
  status_.last_error = reason;
}

void MoosClient::closeSocket() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void MoosClient::run() {
  double backoff = cfg_.reconnect_min_s;
  while (running_) {
    std::string why;
    if (connectAndHandshake(&why)) {
      backoff = cfg_.reconnect_min_s;
      LinkCallback cb;
      {
        std::lock_guard<std::mutex> lk(mutex_);
        connected_ = true;
        ++status_.connects;
        // Registrations first, so nothing posted right after connecting is missed.
        std::deque<MoosMessage> regs;
        for (const auto& s : subscriptions_) {
          regs.push_back(makeRegister(s.first, s.second, moosTimeLocked()));
        }
        outbox_.insert(outbox_.begin(), regs.begin(), regs.end());
        cb = on_link_;
      }
      if (cb) cb(true, "connected");
      while (running_ && serviceLink(&why)) {
      }
      if (!running_ && why.empty()) why = "stopped";
      closeSocket();
      {
        std::lock_guard<std::mutex> lk(mutex_);
        connected_ = false;
        ++status_.disconnects;
        status_.last_error = why;
        // Queued mail was meant for the lost session; the outbox is not a store-and-forward.
        outbox_.clear();
        cb = on_link_;
      }
      if (cb) cb(false, why);
    } else {
      closeSocket();
      std::lock_guard<std::mutex> lk(mutex_);
      ++status_.connect_failures;
      status_.last_error = why;
    }
    std::unique_lock<std::mutex> lk(mutex_);
    wake_.wait_for(lk, std::chrono::duration<double>(backoff), [this] { return !running_; });
    backoff = std::min(cfg_.reconnect_max_s, 2.0 * backoff);
  }
  closeSocket();
}

bool MoosClient::sendAll(const std::vector<uint8_t>& bytes, std::string* why) {
  std::size_t sent = 0;
  const double deadline = now() + cfg_.link_timeout_s;
  while (sent < bytes.size()) {
    const ssize_t n = ::send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (n > 0) {
      sent += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
      *why = std::string("send failed: ") + std::strerror(errno);
      return false;
    }
    if (now() > deadline) {
      *why = "send timed out";
      return false;
    }
    pollfd p{fd_, POLLOUT, 0};
    ::poll(&p, 1, kPollMs);
  }
  std::lock_guard<std::mutex> lk(mutex_);
  status_.bytes_out += bytes.size();
  ++status_.packets_out;
  return true;
}

bool MoosClient::connectAndHandshake(std::string* why) {
  framer_.clear();
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  const std::string port = std::to_string(cfg_.port);
  if (getaddrinfo(cfg_.host.c_str(), port.c_str(), &hints, &res) != 0 || !res) {
    *why = "cannot resolve " + cfg_.host;
    return false;
  }
  const double deadline = now() + cfg_.connect_timeout_s;
  bool ok = false;
  for (addrinfo* a = res; a && !ok; a = a->ai_next) {
    closeSocket();
    fd_ = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    if (fd_ < 0) continue;
    if (::connect(fd_, a->ai_addr, a->ai_addrlen) == 0) {
      ok = true;
      break;
    }
    if (errno != EINPROGRESS) continue;
    pollfd p{fd_, POLLOUT, 0};
    const int ms = static_cast<int>(std::max(0.0, deadline - now()) * 1000.0);
    if (::poll(&p, 1, ms) == 1) {
      int err = 0;
      socklen_t len = sizeof err;
      getsockopt(fd_, SOL_SOCKET, SO_ERROR, &err, &len);
      ok = (err == 0);
      if (!ok) *why = std::string("connect: ") + std::strerror(err);
    } else {
      *why = "connect timed out";
    }
  }
  freeaddrinfo(res);
  if (!ok) {
    if (why->empty()) *why = "connect failed";
    return false;
  }
  int one = 1;
  setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);

  std::vector<uint8_t> hello(kProtocolNameBytes, 0);
  std::memcpy(hello.data(), kProtocolName, std::strlen(kProtocolName));
  // The DB takes the handshake's key "asynchronous" as "push mail to me unasked" (V10).
  MoosMessage hs;
  hs.type = kData;
  hs.data_type = kString;
  hs.key = "asynchronous";
  hs.text = cfg_.name;
  const double t_hello = now();
  hs.time_sec = t_hello;
  const std::vector<uint8_t> pkt = encodePacket({hs});
  hello.insert(hello.end(), pkt.begin(), pkt.end());
  if (!sendAll(hello, why)) return false;

  std::vector<uint8_t> packet;
  DecodeStatus st;
  while (!framer_.next(&packet, &st)) {
    if (st != DecodeStatus::kOk) {
      *why = std::string("welcome: ") + decodeStatusName(st);
      countError(decodeStatusName(st));
      return false;
    }
    const int ms = static_cast<int>(std::max(0.0, deadline - now()) * 1000.0);
    pollfd p{fd_, POLLIN, 0};
    if (ms <= 0 || ::poll(&p, 1, ms) != 1) {
      *why = "no welcome from the DB";
      return false;
    }
    uint8_t buf[4096];
    const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    if (n <= 0) {
      *why = "DB closed the connection during the handshake";
      return false;
    }
    framer_.feed(buf, static_cast<std::size_t>(n));
  }
  std::vector<MoosMessage> msgs;
  st = decodePacket(packet.data(), packet.size(), cfg_.limits, &msgs);
  if (st != DecodeStatus::kOk || msgs.empty()) {
    *why = std::string("welcome: ") + decodeStatusName(st);
    countError(std::string("welcome_") + decodeStatusName(st));
    return false;
  }
  const MoosMessage& w = msgs.front();
  if (w.type == kPoison) {
    *why = "refused by the DB: " + w.text;
    countError("poisoned");
    return false;
  }
  if (w.type != kWelcome) {
    *why = "no welcome from the DB (message type '" + std::string(1, w.type) + "')";
    countError("bad_welcome");
    return false;
  }
  const double t_rx = now();
  std::lock_guard<std::mutex> lk(mutex_);
  status_.community = w.community;
  status_.db_host = valueOf(w.source_aux, "hostname");
  status_.last_rx_wall = t_rx;
  status_.bytes_in += packet.size();
  ++status_.packets_in;
  switch (cfg_.skew_mode) {
    case SkewMode::kAlways:
      apply_skew_ = true;
      break;
    case SkewMode::kNever:
      apply_skew_ = false;
      break;
    case SkewMode::kAuto:
      apply_skew_ = !status_.db_host.empty() && status_.db_host != localHostName();
      break;
  }
  // The welcome's value is DB time at receipt minus our stamp of the handshake.
  skew_s_ = std::isfinite(w.value) ? w.value : 0.0;
  last_timing_sent_ = -1e9;
  return true;
}

bool MoosClient::serviceLink(std::string* why) {
  const double t = now();
  std::vector<MoosMessage> out;
  std::size_t user = 0;
  {
    std::lock_guard<std::mutex> lk(mutex_);
    if (t - last_timing_sent_ >= cfg_.heartbeat_period_s) {
      MoosMessage tm;
      tm.type = kTiming;
      tm.key = kTimingKey;
      tm.value = 0.0;
      tm.time_sec = t;  // local time: the DB answers with its own, for the skew
      tm.source = cfg_.name;
      out.push_back(tm);
      last_timing_sent_ = t;
    }
    user = outbox_.size();
    for (auto& m : outbox_) {
      m.source = cfg_.name;
      m.id = next_id_++;
      out.push_back(std::move(m));
    }
    outbox_.clear();
  }
  if (!out.empty()) {
    if (!sendAll(encodePacket(out), why)) return false;
    std::lock_guard<std::mutex> lk(mutex_);
    status_.msgs_out += user;
  }

  pollfd p{fd_, POLLIN, 0};
  const int pr = ::poll(&p, 1, kPollMs);
  if (pr == 1) {
    uint8_t buf[65536];
    const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    if (n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
      if (framer_.pending() > 0) countError("truncated_packet");
      *why = n == 0 ? "DB closed the connection" : std::string("recv: ") + std::strerror(errno);
      return false;
    }
    if (n > 0) {
      const double t_rx = now();
      {
        std::lock_guard<std::mutex> lk(mutex_);
        status_.bytes_in += static_cast<std::size_t>(n);
        status_.last_rx_wall = t_rx;
      }
      framer_.feed(buf, static_cast<std::size_t>(n));
      std::vector<uint8_t> packet;
      DecodeStatus st;
      std::vector<MoosMessage> mail;
      bool poisoned = false;
      while (framer_.next(&packet, &st)) {
        std::vector<MoosMessage> msgs;
        const DecodeStatus ds = decodePacket(packet.data(), packet.size(), cfg_.limits, &msgs);
        if (ds != DecodeStatus::kOk) countError(decodeStatusName(ds));
        std::lock_guard<std::mutex> lk(mutex_);
        ++status_.packets_in;
        for (auto& m : msgs) {
          if (m.type == kTiming) {
            // Echo of our heartbeat: time = our send time, value = DB time at receipt.
            const double rtt = t_rx - m.time_sec;
            if (std::isfinite(m.value) && rtt >= 0.0 && rtt < 0.5) {
              skew_s_ = m.value - 0.5 * (m.time_sec + t_rx);
            }
          } else if (m.type == kNotify) {
            mail.push_back(std::move(m));
          } else if (m.type == kPoison) {
            poisoned = true;
          }
        }
        status_.msgs_in += mail.size();
      }
      if (!mail.empty()) {
        MailCallback cb;
        {
          std::lock_guard<std::mutex> lk(mutex_);
          cb = on_mail_;
        }
        if (cb) cb(mail);
      }
      if (poisoned) {
        countError("poisoned");
        *why = "poisoned by the DB";
        return false;
      }
      if (st != DecodeStatus::kOk) {
        countError(std::string("framing_") + decodeStatusName(st));
        *why = std::string("stream lost: ") + decodeStatusName(st);
        return false;
      }
    }
  }
  double last_rx;
  {
    std::lock_guard<std::mutex> lk(mutex_);
    last_rx = status_.last_rx_wall;
  }
  if (now() - last_rx > cfg_.link_timeout_s) {
    countError("link_silent");
    *why = "nothing from the DB for " + std::to_string(cfg_.link_timeout_s) + " s";
    return false;
  }
  return true;
}

}  // namespace protocol
}  // namespace moos_bridge
