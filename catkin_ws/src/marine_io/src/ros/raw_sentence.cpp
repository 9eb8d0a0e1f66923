#include "marine_io/ros/raw_sentence.h"

#include <can_msgs/RawSentence.h>

#include "marine_io/ros/time.h"

namespace marine_io {

RawSentencePublisher::RawSentencePublisher(::ros::NodeHandle& nh, const std::string& topic,
                                           const std::string& frame_id, uint32_t queue_size)
    : pub_(nh.advertise<can_msgs::RawSentence>(topic, queue_size)), frame_id_(frame_id) {}

void RawSentencePublisher::publish(const std::string& line, bool outgoing, double stamp_s) const {
  can_msgs::RawSentence::Ptr m(new can_msgs::RawSentence);
  m->header.stamp = toRosTimeOr(stamp_s);
  m->header.frame_id = frame_id_;
  m->outgoing = outgoing;
  std::string s = line;
  while (!s.empty() && (s.back() == '\r' || s.back() == '\n')) s.pop_back();
  m->sentence = std::move(s);
  pub_.publish(m);
}

}  // namespace marine_io
