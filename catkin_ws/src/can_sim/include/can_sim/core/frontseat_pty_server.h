/**
 * @file pty_server.h
 * @brief Serves a FrontseatSim on a pseudo-terminal, with fault injection for tests.
 *
 * The slave side is published through a symlink (@p link_path) so that a client can reopen
 * the same path after hangup() replaced the pty, exactly like a serial adapter re-enumerating.
 */
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "can_sim/core/frontseat_sim.h"
#include "marine_io/line_framer.h"
#include "marine_io/pty.h"

namespace can_sim {
namespace frontseat {

/** Threaded pty front end of the simulator. Simulated time is wall-clock UTC. */
class PtySimServer {
 public:
  /**
   * @param sim the simulator (owned).
   * @param link_path symlink to create for the slave (replaced if it exists).
   * @param step_period_s model step and I/O poll period (s).
   */
  PtySimServer(std::unique_ptr<FrontseatSim> sim, const std::string& link_path,
               double step_period_s = 0.02);
  ~PtySimServer();

  /** @brief Create the pty and start serving. @return false with @p error on failure. */
  bool start(std::string* error);
  /** @brief Stop, close the pty and remove the symlink. */
  void stop();

  /** @brief Drop the pty (clients see a hang-up) and serve on a fresh one at the same link. */
  bool hangup(std::string* error);
  /** @brief Stop answering (the UVC went quiet) while still reading. */
  void setMute(bool mute) { mute_ = mute; }
  /** @brief Corrupt the checksum of every reply. */
  void setCorruptChecksums(bool on) { corrupt_ = on; }
  /** @brief Write raw bytes to the client now. */
  void inject(const std::string& bytes);

  /** @brief Run @p f on the simulator under its lock. */
  void withSim(const std::function<void(FrontseatSim&)>& f);
  /** Every line received so far, in order (for tests). */
  std::vector<std::string> received() const;
  const std::string& linkPath() const { return link_path_; }

 private:
  void run();

  std::unique_ptr<FrontseatSim> sim_;
  std::string link_path_;
  double step_period_s_;
  mutable std::mutex mu_;  // guards sim_, pty_, framer_, received_
  marine_io::PtyPair pty_;
  marine_io::LineFramer framer_;
  std::vector<std::string> received_;
  std::atomic<bool> running_{false};
  std::atomic<bool> mute_{false};
  std::atomic<bool> corrupt_{false};
  std::thread worker_;
};

}  // namespace frontseat
}  // namespace can_sim
