#include "moos_bridge/protocol/moos_client.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>

#include "marine_io/tcp_transport.h"

namespace moos_bridge {
namespace protocol {
namespace {

constexpr const char* kTimingKey = "_async_timing";
// Read wait of the worker (s): bounds the latency of a queued notification.
constexpr double kPollS = 0.02;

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

void MoosClient::closeLink() {
  if (link_) link_->close();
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
      closeLink();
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
      closeLink();
      std::lock_guard<std::mutex> lk(mutex_);
      ++status_.connect_failures;
      status_.last_error = why;
    }
    std::unique_lock<std::mutex> lk(mutex_);
    wake_.wait_for(lk, std::chrono::duration<double>(backoff), [this] { return !running_; });
    backoff = std::min(cfg_.reconnect_max_s, 2.0 * backoff);
  }
  closeLink();
}

bool MoosClient::sendAll(const std::vector<uint8_t>& bytes, std::string* why) {
  if (!link_->write(bytes.data(), bytes.size())) {
    *why = link_->lastError();
    if (why->empty()) *why = "send failed";
    return false;
  }
  std::lock_guard<std::mutex> lk(mutex_);
  status_.bytes_out += bytes.size();
  ++status_.packets_out;
  return true;
}

bool MoosClient::connectAndHandshake(std::string* why) {
  framer_.clear();
  const double deadline = now() + cfg_.connect_timeout_s;
  marine_io::TcpOptions to;
  to.host = cfg_.host;
  to.port = cfg_.port;
  to.connect_timeout_s = cfg_.connect_timeout_s;
  to.write_timeout_s = cfg_.link_timeout_s;
  link_ = std::make_unique<marine_io::TcpTransport>(to);
  if (!link_->open(why)) return false;

  std::vector<uint8_t> hello(kProtocolNameBytes, 0);
  std::memcpy(hello.data(), kProtocolName, std::strlen(kProtocolName));
  // The DB takes the handshake's key "asynchronous" as "push mail to me unasked" (V10).
  MoosMessage hs;
  hs.type = kData;
  hs.data_type = kString;
  hs.key = "asynchronous";
  hs.text = cfg_.name;
  const double t_hello = now();
  hs.time_s = t_hello;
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
    const double left = deadline - now();
    char buf[4096];
    std::size_t n = 0;
    const marine_io::ReadStatus rs =
        left > 0.0 ? link_->read(buf, sizeof buf, &n, left) : marine_io::ReadStatus::kTimeout;
    if (rs == marine_io::ReadStatus::kLost) {
      *why = "DB closed the connection during the handshake";
      return false;
    }
    if (rs != marine_io::ReadStatus::kData) {
      *why = "no welcome from the DB";
      return false;
    }
    framer_.feed(reinterpret_cast<const uint8_t*>(buf), n);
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
      tm.time_s = t;  // local time: the DB answers with its own, for the skew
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

  char buf[65536];
  std::size_t n = 0;
  const marine_io::ReadStatus rs = link_->read(buf, sizeof buf, &n, kPollS);
  if (rs == marine_io::ReadStatus::kLost) {
    if (framer_.pending() > 0) countError("truncated_packet");
    const std::string e = link_->lastError();
    *why = e.empty() || e == "peer closed the connection" ? "DB closed the connection" : e;
    return false;
  }
  if (rs == marine_io::ReadStatus::kData) {
    const double t_rx = now();
    {
      std::lock_guard<std::mutex> lk(mutex_);
      status_.bytes_in += static_cast<std::size_t>(n);
      status_.last_rx_wall = t_rx;
    }
    framer_.feed(reinterpret_cast<const uint8_t*>(buf), n);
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
          const double rtt = t_rx - m.time_s;
          if (std::isfinite(m.value) && rtt >= 0.0 && rtt < 0.5) {
            skew_s_ = m.value - 0.5 * (m.time_s + t_rx);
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
