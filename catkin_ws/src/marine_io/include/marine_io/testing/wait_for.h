/**
 * @file wait_for.h
 * @brief The one polling wait of every package's tests (ROS-free: gtests and rostests alike).
 */
#pragma once

#include <chrono>
#include <thread>

namespace marine_io {
namespace testing {

/**
 * @brief Polls @p cond until it holds or @p timeout_s (wall seconds) has passed.
 * @param poll_s wall seconds between polls. A condition that reads state a callback thread
 * writes takes that state's lock itself.
 * @return whether @p cond held, checked once more at the deadline.
 */
template <typename Cond>
bool waitFor(Cond&& cond, double timeout_s, double poll_s = 0.01) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (cond()) return true;
    std::this_thread::sleep_for(std::chrono::duration<double>(poll_s));
  }
  return cond();
}

}  // namespace testing
}  // namespace marine_io
