/**
 * @file tcp_transport.h
 * @brief A TCP client connection behind the Transport interface (ROS-free).
 */
#pragma once

#include <atomic>
#include <mutex>
#include <string>

#include "marine_io/transport.h"

namespace marine_io {

/** Where and how to connect. */
struct TcpOptions {
  std::string host;                ///< name or address
  int port = 0;                    ///< 1-65535
  double connect_timeout_s = 2.0;  ///< longest wait for the connection in open() (s)
  double write_timeout_s = 0.5;    ///< longest wait for a full send buffer in write() (s)
};

/**
 * @brief A stream socket to host:port, non-blocking + poll, TCP_NODELAY (small messages are
 * latency-bound). open() blocks at most connect_timeout_s. A peer that closes is kLost.
 */
class TcpTransport : public Transport {
 public:
  explicit TcpTransport(const TcpOptions& options);
  ~TcpTransport() override;
  bool open(std::string* error) override;
  void close() override;
  bool isOpen() const override { return fd_ >= 0; }
  ReadStatus read(char* buf, std::size_t cap, std::size_t* n, double timeout_s) override;
  bool write(const std::string& data) override;
  /** write() of raw bytes (binary protocols). */
  bool write(const void* data, std::size_t size);
  std::string describe() const override;
  /** Why the latest read or write reported a loss (for the owner's log). */
  std::string lastError() const;

 private:
  void setError(const std::string& e);

  TcpOptions opt_;
  mutable std::mutex mu_;  // writers vs. close(), and last_error_
  std::atomic<int> fd_{-1};
  std::string last_error_;
};

}  // namespace marine_io
