/**
 * @file transport.h
 * @brief The byte transport interface the drivers read and write through (ROS-free).
 *
 * A transport also owns the clock of its data: the wall clock (UTC) for a live port, the
 * file's time stamps for a replay, so that replayed sentences take the same path as live ones,
 * with their original times.
 */
#pragma once

#include <cstddef>
#include <string>

namespace marine_io {

/** Result of Transport::read. */
enum class ReadStatus {
  kData,     ///< bytes were read
  kTimeout,  ///< nothing within the timeout
  kLost,     ///< link lost (EOF, hang-up, I/O error): close and reopen
  kFinished  ///< a replay reached its end: nothing more will come
};

/**
 * @brief Abstract byte transport.
 *
 * open(), close() and read() belong to one owner thread. write() may be called from any thread,
 * also while the owner is blocked in read().
 */
class Transport {
 public:
  virtual ~Transport() = default;
  /** @brief Open; @return false with @p error on failure. Never blocks for long. */
  virtual bool open(std::string* error) = 0;
  virtual void close() = 0;
  virtual bool isOpen() const = 0;
  /**
   * @brief Read what is available, waiting at most @p timeout_s (s).
   * @param buf destination of at most @p cap bytes; @p n receives the count.
   */
  virtual ReadStatus read(char* buf, std::size_t cap, std::size_t* n, double timeout_s) = 0;
  /** @brief Write all of @p data; @return false when the link is lost or not open. */
  virtual bool write(const std::string& data) = 0;
  /** @return the data clock, UTC epoch (s): by default the wall clock. */
  virtual double now() const;
  /** @return whether writes reach a device (false for a replay, which drops them). */
  virtual bool writable() const { return true; }
  /** @return a human-readable description (device path, "replay:FILE"). */
  virtual std::string describe() const = 0;
};

}  // namespace marine_io
