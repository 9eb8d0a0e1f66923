/**
 * @file pty.h
 * @brief A pseudo-terminal pair whose slave is reachable through a symlink, as a fake serial
 * device for simulators and tests (ROS-free).
 *
 * The slave end is held open in raw mode by the pair itself, so that the master never sees EIO
 * while no client has the device open (a driver reconnecting) and nothing written by the client
 * is echoed back. Publishing the slave through a fixed symlink lets a client reopen the same
 * path after close() and open() replaced the pty, like a USB serial adapter re-enumerating.
 */
#pragma once

#include <cstddef>
#include <mutex>
#include <string>

#include "marine_io/transport.h"

namespace marine_io {

/** One pty: the master side for the simulated device, the slave behind a symlink. */
class PtyPair {
 public:
  PtyPair() = default;
  /** Closes both ends and removes the link. */
  ~PtyPair();
  PtyPair(const PtyPair&) = delete;
  PtyPair& operator=(const PtyPair&) = delete;

  /**
   * @brief Create the pty (closing any previous one) and point @p link_path at its slave.
   * @param link_path symlink to create; an existing file or link there is replaced.
   * @return false with @p error on failure (nothing is left open then).
   */
  bool open(const std::string& link_path, std::string* error);
  /**
   * @brief Close both ends: a client sees a hang-up.
   * @param remove_link also remove the symlink (false: leave it dangling, as an unplugged
   *        adapter leaves its path).
   */
  void close(bool remove_link = true);
  bool isOpen() const { return master_ >= 0; }

  /** Non-blocking master fd, for poll(); -1 when closed. */
  int master() const { return master_; }
  /** @return bytes read from the master (what the client wrote), 0 when none, -1 on error. */
  long readMaster(char* buf, std::size_t cap);
  /**
   * @brief Write to the client, best effort: with no reader the bytes queue in the pty (up to
   * its buffer) or are lost, as on a serial line with no host attached.
   * @return whether all bytes were accepted.
   */
  bool writeMaster(const std::string& bytes);
  const std::string& linkPath() const { return link_path_; }
  /** The slave device the link points at, e.g. /dev/pts/7. */
  const std::string& slaveName() const { return slave_name_; }

 private:
  int master_ = -1;
  int slave_keep_ = -1;
  std::string link_path_;
  std::string slave_name_;
};

/**
 * @brief The device side of a PtyPair behind the Transport interface: a simulator (or a test)
 * reads what its peer writes and writes what the peer reads. The peer opens peerPath() (e.g.
 * as `serial://PEER`); open() creates the pty and the link, close() removes both, so a reopen
 * looks to the peer like an adapter that was unplugged and plugged back in.
 */
class PtyTransport : public Transport {
 public:
  /** @param link_path symlink the peer opens; replaced when it exists. */
  explicit PtyTransport(const std::string& link_path) : link_path_(link_path) {}
  ~PtyTransport() override { close(); }
  bool open(std::string* error) override;
  void close() override;
  bool isOpen() const override { return pair_.isOpen(); }
  ReadStatus read(char* buf, std::size_t cap, std::size_t* n, double timeout_s) override;
  /** Best effort, as PtyPair::writeMaster: with no peer reading, the pty buffer fills. */
  bool write(const std::string& data) override;
  std::string describe() const override { return "pty:" + link_path_; }
  /** The path the peer opens (the symlink to the slave). */
  const std::string& peerPath() const { return link_path_; }

 private:
  std::string link_path_;
  std::mutex write_mu_;  // writers vs. close(); the owner's read() uses the fd without it
  PtyPair pair_;
};

}  // namespace marine_io
