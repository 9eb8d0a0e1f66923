#include "marine_io/ros/time.h"

#include <cmath>
#include <cstdint>
#include <limits>

namespace marine_io {

bool toRosTime(double sec, ::ros::Time* t) {
  if (!std::isfinite(sec) || sec < 0.0 ||
      sec >= static_cast<double>(std::numeric_limits<uint32_t>::max())) {
    return false;
  }
  *t = ::ros::Time(sec);
  return true;
}

::ros::Time toRosTimeOr(double sec, const ::ros::Time& fallback) {
  ::ros::Time t = fallback;
  toRosTime(sec, &t);
  return t;
}

}  // namespace marine_io
