// A scripted stand-in for a MOOSDB on a loopback port, for the client's link tests. It speaks
// only what the tests need: the protocol string, a welcome, timing echoes, and whatever the
// test asks it to send.
#pragma once

#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "moos_bridge/protocol/moos_client.h"
#include "moos_bridge/protocol/moos_message.h"

class FakeMoosDb {
 public:
  enum class Mode { kNormal, kVanishMidPacket, kPoison, kSilent };

  explicit FakeMoosDb(Mode mode = Mode::kNormal) : mode_(mode) {
    listen_fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    int one = 1;
    setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = 0;
    ::bind(listen_fd_, reinterpret_cast<sockaddr*>(&a), sizeof a);
    ::listen(listen_fd_, 4);
    socklen_t len = sizeof a;
    getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
    thread_ = std::thread([this] { run(); });
  }
  ~FakeMoosDb() {
    running_ = false;
    thread_.join();
    ::close(listen_fd_);
  }
  int port() const { return port_; }
  int accepted() const { return accepted_; }
  std::string clientName() {
    std::lock_guard<std::mutex> lk(m_);
    return client_name_;
  }
  std::vector<moos_bridge::protocol::MoosMessage> received() {
    std::lock_guard<std::mutex> lk(m_);
    return received_;
  }
  /// Queue a packet for the connected client.
  void send(const std::vector<moos_bridge::protocol::MoosMessage>& msgs) {
    std::lock_guard<std::mutex> lk(m_);
    const auto b = moos_bridge::protocol::encodePacket(msgs);
    to_send_.insert(to_send_.end(), b.begin(), b.end());
  }
  /// Drop the current connection (the next one is accepted again).
  void dropClient() { drop_ = true; }

 private:
  void run() {
    using namespace moos_bridge::protocol;
    while (running_) {
      pollfd p{listen_fd_, POLLIN, 0};
      if (::poll(&p, 1, 20) != 1) continue;
      int fd = ::accept(listen_fd_, nullptr, nullptr);
      if (fd < 0) continue;
      ++accepted_;
      serve(fd);
      ::close(fd);
    }
  }
  bool readN(int fd, uint8_t* b, std::size_t n) {
    std::size_t got = 0;
    while (got < n && running_) {
      pollfd p{fd, POLLIN, 0};
      if (::poll(&p, 1, 20) != 1) continue;
      const ssize_t r = ::recv(fd, b + got, n - got, 0);
      if (r <= 0) return false;
      got += static_cast<std::size_t>(r);
    }
    return got == n;
  }
  void serve(int fd) {
    using namespace moos_bridge::protocol;
    uint8_t proto[kProtocolNameBytes];
    if (!readN(fd, proto, sizeof proto)) return;
    PacketFramer fr;
    std::vector<uint8_t> pkt;
    DecodeStatus st;
    while (!fr.next(&pkt, &st)) {
      uint8_t b[512];
      pollfd p{fd, POLLIN, 0};
      if (!running_) return;
      if (::poll(&p, 1, 20) != 1) continue;
      const ssize_t r = ::recv(fd, b, sizeof b, 0);
      if (r <= 0) return;
      fr.feed(b, static_cast<std::size_t>(r));
    }
    std::vector<MoosMessage> hs;
    decodePacket(pkt.data(), pkt.size(), DecodeLimits(), &hs);
    {
      std::lock_guard<std::mutex> lk(m_);
      client_name_ = hs.empty() ? "" : hs[0].text;
    }
    MoosMessage w;
    w.type = mode_ == Mode::kPoison ? kPoison : kWelcome;
    w.value = 0.0;
    w.text = mode_ == Mode::kPoison ? "A client of this name already exists" : "asynchronous";
    w.source_aux = "hostname=fake";
    w.community = "fake";
    auto wb = encodePacket({w});
    ::send(fd, wb.data(), wb.size(), MSG_NOSIGNAL);
    if (mode_ == Mode::kPoison) return;
    if (mode_ == Mode::kVanishMidPacket) {
      const auto b = encodePacket({makeNotify("HALF", 1.0, 1.0)});
      ::send(fd, b.data(), b.size() / 2, MSG_NOSIGNAL);
      usleep(100000);
      return;
    }
    drop_ = false;
    while (running_ && !drop_) {
      {
        std::lock_guard<std::mutex> lk(m_);
        if (!to_send_.empty()) {
          ::send(fd, to_send_.data(), to_send_.size(), MSG_NOSIGNAL);
          to_send_.clear();
        }
      }
      pollfd p{fd, POLLIN, 0};
      if (::poll(&p, 1, 10) != 1) continue;
      uint8_t b[4096];
      const ssize_t r = ::recv(fd, b, sizeof b, 0);
      if (r <= 0) return;
      fr.feed(b, static_cast<std::size_t>(r));
      while (fr.next(&pkt, &st)) {
        std::vector<MoosMessage> msgs;
        decodePacket(pkt.data(), pkt.size(), DecodeLimits(), &msgs);
        std::vector<MoosMessage> reply;
        for (auto& m : msgs) {
          if (m.type == kTiming && mode_ != Mode::kSilent) {
            MoosMessage t = m;
            t.value = systemUnixTime();
            reply.push_back(t);
          }
          std::lock_guard<std::mutex> lk(m_);
          received_.push_back(m);
        }
        if (!reply.empty()) {
          const auto rb = encodePacket(reply);
          ::send(fd, rb.data(), rb.size(), MSG_NOSIGNAL);
        }
      }
    }
  }

  Mode mode_;
  int listen_fd_ = -1;
  int port_ = 0;
  std::atomic<bool> running_{true};
  std::atomic<bool> drop_{false};
  std::atomic<int> accepted_{0};
  std::thread thread_;
  std::mutex m_;
  std::string client_name_;
  std::vector<moos_bridge::protocol::MoosMessage> received_;
  std::vector<uint8_t> to_send_;
};
