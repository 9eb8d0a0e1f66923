/**
 * @file transport.h
 * @brief Byte transports for the frontseat link: termios serial (also a pty) and log replay.
 *
 * ROS-free. A transport also owns the clock of its data: wall-clock UTC for a live port, the
 * file's timestamps for a replay, so that replayed sentences go through the same path with
 * their original times.
 */
#pragma once

#include <atomic>
#include <cstddef>
#include <fstream>
#include <optional>
#include <string>

namespace iver3_interface {
namespace driver {

/** Result of Transport::read. */
enum class ReadStatus {
  kData,     ///< bytes were read
  kTimeout,  ///< nothing within the timeout
  kLost,     ///< link lost (EOF, hang-up, I/O error): close and reopen
  kFinished  ///< replay reached its end
};

/** Abstract byte transport. Not thread-safe: one reader/writer thread owns it. */
class Transport {
 public:
  virtual ~Transport() = default;
  /** @brief Open; @return false with @p error on failure. Must not block for long. */
  virtual bool open(std::string* error) = 0;
  virtual void close() = 0;
  virtual bool isOpen() const = 0;
  /**
   * @brief Read what is available.
   * @param buf destination.
   * @param cap capacity (bytes).
   * @param n bytes read.
   * @param timeout_s longest wait (s).
   */
  virtual ReadStatus read(char* buf, std::size_t cap, std::size_t* n, double timeout_s) = 0;
  /** @brief Write all of @p data; @return false when the link is lost. */
  virtual bool write(const std::string& data) = 0;
  /** @return the data clock, UTC epoch (s). */
  virtual double now() const;
  /** @return whether writes reach a device (false for replay). */
  virtual bool writable() const { return true; }
  /** @return a human-readable description (device path, file). */
  virtual std::string describe() const = 0;
};

/** @return wall-clock UTC epoch (s). */
double wallNow();

/** termios serial port, raw 8N1, no flow control. Works for pty slaves too. */
class SerialTransport : public Transport {
 public:
  /**
   * @param device path, e.g. /dev/ttyUSB0 or a symlink to a pty.
   * @param baud one of the standard rates (9600 ... 230400).
   */
  SerialTransport(const std::string& device, int baud);
  ~SerialTransport() override;
  bool open(std::string* error) override;
  void close() override;
  bool isOpen() const override { return fd_ >= 0; }
  ReadStatus read(char* buf, std::size_t cap, std::size_t* n, double timeout_s) override;
  bool write(const std::string& data) override;
  std::string describe() const override { return device_; }

  /** @return whether @p baud is supported. */
  static bool validBaud(int baud);

 private:
  std::string device_;
  int baud_;
  int fd_ = -1;
};

/**
 * @brief Replays a timestamped sentence file ("<UTC epoch s> <sentence>" per line).
 *
 * Lines come out at their recorded pace scaled by @p rate (2 = twice as fast; 0 = as fast as
 * possible). now() returns the file time of the latest line. Writes are accepted and dropped.
 * Lines without a stamp take the previous stamp.
 */
class ReplayTransport : public Transport {
 public:
  /**
   * @param path timestamped sentence file.
   * @param rate speed factor (0 = as fast as possible).
   * @param start_delay_s wait before the first line (s), so that subscribers can connect.
   */
  ReplayTransport(const std::string& path, double rate, double start_delay_s = 0.0);
  bool open(std::string* error) override;
  void close() override;
  bool isOpen() const override { return open_; }
  ReadStatus read(char* buf, std::size_t cap, std::size_t* n, double timeout_s) override;
  bool write(const std::string& data) override;
  double now() const override { return file_now_.load(); }
  bool writable() const override { return false; }
  std::string describe() const override { return "replay:" + path_; }
  /** Lines replayed so far. */
  std::size_t linesReplayed() const { return lines_; }

 private:
  bool loadNext();
  std::string path_;
  double rate_;
  double start_delay_s_;
  std::ifstream in_;
  bool open_ = false;
  std::optional<std::string> next_line_;
  std::optional<double> next_stamp_;
  // Read by the helm callbacks and the status timer while the reader thread advances it.
  std::atomic<double> file_now_{0.0};
  std::optional<double> first_file_sec_;
  double first_wall_sec_ = 0.0;
  std::string pending_;  // bytes of the current line not yet handed out
  std::size_t lines_ = 0;
};

}  // namespace driver
}  // namespace iver3_interface
