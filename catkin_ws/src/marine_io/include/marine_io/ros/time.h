/**
 * @file time.h
 * @brief The one seconds -> ros::Time conversion of every package's glue.
 *
 * The cores keep time as double seconds (DESIGN.md); ros::Time throws on a negative value and
 * overflows past 2^32 s, so a bad stamp from a device or a dive file must be caught here rather
 * than take a driver thread down.
 */
#pragma once

#include <ros/time.h>

#include <string>

namespace marine_io {

/**
 * @param sec seconds since the epoch of the clock in use (UTC for wall time, the replay's clock
 * for a replay); finite, >= 0 and below 2^32.
 * @return false, leaving @p t unchanged, when @p sec cannot be a ros::Time.
 */
bool toRosTime(double sec, ::ros::Time* t);

/** @return toRosTime() of @p sec, or @p fallback (ros::Time(0) by default) when it cannot be. */
::ros::Time toRosTimeOr(double sec, const ::ros::Time& fallback = ::ros::Time());

/** @return @p t in seconds (the cores' time). */
inline double toSec(const ::ros::Time& t) {
  return t.toSec();
}

/** @return a message of type M (any with a std_msgs/Header `header`) stamped @p stamp in frame
 * @p frame_id: every message a driver or tool publishes carries both. */
template <typename M>
M stampedMessage(const ::ros::Time& stamp, const std::string& frame_id) {
  M m;
  m.header.stamp = stamp;
  m.header.frame_id = frame_id;
  return m;
}

}  // namespace marine_io
