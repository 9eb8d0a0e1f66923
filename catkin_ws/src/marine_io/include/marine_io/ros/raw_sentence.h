/**
 * @file raw_sentence.h
 * @brief The raw-sentence topic every driver publishes (can_msgs/RawSentence), so that a bag
 * holds the wire traffic and can be re-parsed offline (DESIGN.md, drivers).
 */
#pragma once

#include <ros/ros.h>

#include <cstdint>
#include <string>

namespace marine_io {

/** Publishes lines read from or written to a device. */
class RawSentencePublisher {
 public:
  RawSentencePublisher() = default;
  /**
   * @param nh handle the (relative) topic is advertised on.
   * @param frame_id header.frame_id of every message (the device's frame).
   */
  RawSentencePublisher(::ros::NodeHandle& nh, const std::string& topic, const std::string& frame_id,
                       uint32_t queue_size = 100);

  /**
   * @brief Publish one line.
   * @param line the line without its line end (trailing CR/LF are stripped).
   * @param outgoing true when written to the device.
   * @param stamp_s when it was read or written, UTC epoch (s), on the driver's data clock;
   *        a negative or non-finite stamp is published as 0 (unknown).
   */
  void publish(const std::string& line, bool outgoing, double stamp_s) const;

 private:
  ::ros::Publisher pub_;
  std::string frame_id_;
};

}  // namespace marine_io
