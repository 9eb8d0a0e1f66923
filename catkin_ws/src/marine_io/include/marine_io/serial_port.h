/**
 * @file serial_port.h
 * @brief termios serial port, raw 8N1 without flow control; works on a pty slave too
 * (ROS-free).
 */
#pragma once

#include <atomic>
#include <mutex>
#include <string>

#include "marine_io/transport.h"

namespace marine_io {

/** How to set up the port. */
struct SerialOptions {
  int baud = 19200;  ///< one of the rates validBaud() accepts (bit/s)
  /** Discard whatever the device sent before the port was opened. */
  bool flush_on_open = true;
  /** Clear RTS after opening: the Micro-Modem 2 garbles its output when RTS is asserted while
   * hardware flow control is off (goby). A pty has no modem lines; failure is ignored. */
  bool deassert_rts = false;
  /** Longest wait for a full output buffer to drain before a write gives up (s). */
  double write_timeout_s = 0.5;
};

/** A serial device behind the Transport interface. Reads and writes are non-blocking + poll. */
class SerialPort : public Transport {
 public:
  /** @param device path, e.g. /dev/ttyUSB0, or a symlink to a pty slave. */
  SerialPort(const std::string& device, const SerialOptions& options);
  ~SerialPort() override;
  bool open(std::string* error) override;
  void close() override;
  bool isOpen() const override { return fd_ >= 0; }
  ReadStatus read(char* buf, std::size_t cap, std::size_t* n, double timeout_s) override;
  bool write(const std::string& data) override;
  std::string describe() const override { return device_; }

  /** @return whether @p baud (bit/s) is supported: 4800, 9600, 19200, 38400, 57600, 115200,
   * 230400. */
  static bool validBaud(int baud);

 private:
  std::string device_;
  SerialOptions opt_;
  std::mutex write_mu_;  // writers vs. close(); the owner's read() uses fd_ without it
  std::atomic<int> fd_{-1};
};

}  // namespace marine_io
