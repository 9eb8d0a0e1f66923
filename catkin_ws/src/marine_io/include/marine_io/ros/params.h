/**
 * @file params.h
 * @brief Parameter helpers of every package's ROS glue: optional keys log their resolved name
 * and value (STYLE.md 2.5, pitfall 16); ParamReader is the one way a glue loader is written
 * (CONTRIBUTING.md 4: `bool loadX(..., Out* out, std::string* error)`, no exceptions).
 */
#pragma once

#include <ros/ros.h>

#include <functional>
#include <string>
#include <type_traits>
#include <utility>

namespace marine_io {

/**
 * @return @p key resolved against @p pnh, for messages. A name ROS cannot resolve (a list member
 * such as `slots[0]/offset_s`; resolveName throws on it) is joined to the namespace as written.
 */
std::string paramName(const ::ros::NodeHandle& pnh, const std::string& key);

/**
 * @brief Read an optional parameter. A key that is set is logged at debug level, a default
 * at info level with its resolved name, so that a misspelt key shows in the log.
 * @param log_name named logger (the nodelet's getName() or the node's name).
 */
template <typename T>
T optionalParam(const ::ros::NodeHandle& pnh, const std::string& key, const T& def,
                const std::string& log_name) {
  T v;
  if (!pnh.getParam(key, v)) {
    ROS_INFO_STREAM_NAMED(log_name, paramName(pnh, key) << " not set, using " << def);
    return def;
  }
  ROS_DEBUG_STREAM_NAMED(log_name, paramName(pnh, key) << " = " << v);
  return v;
}

/**
 * A parameter renamed to the unit-suffix convention (CONTRIBUTING.md). @p key is its name now;
 * @p old_key, its name before, is still read, with a warning naming @p key, so that launch files
 * written before the rename keep working. @p from_old converts a value given under the old name
 * (e.g. degreesToRadians, hertzToPeriod); empty means the same unit.
 */
struct Renamed {
  std::string key;
  std::string old_key;
  std::function<double(double)> from_old;
};

/** @return @p deg (degrees) in radians: the from_old of a `*_deg` key renamed `*_rad`. */
inline double degreesToRadians(double deg) {
  return deg * 0.017453292519943295;
}
/** @return the period (s) of a rate @p hz (Hz): the from_old of a `*_rate` key renamed
 * `*_period_s`; a rate <= 0 gives 0 (the range checks of the new key refuse it). */
inline double hertzToPeriod(double hz) {
  return hz > 0.0 ? 1.0 / hz : 0.0;
}

/** @return the message logged when @p r is read under its old name (tested). */
std::string renamedWarning(const ::ros::NodeHandle& pnh, const Renamed& r);

/**
 * @brief Read a renamed parameter: the old key when it is set (converted, with a ROS_WARN naming
 * the new key), else the new key. The old key wins when both are set: the shipped default files
 * use the new names only, so an old name comes from the user's own launch or overlay file,
 * loaded on top of the defaults, and must not be overridden by a default.
 * @return whether either key was set; @p v is unchanged otherwise.
 */
template <typename T>
bool getRenamedParam(const ::ros::NodeHandle& pnh, const Renamed& r, T* v,
                     const std::string& log_name) {
  T old{};
  if (!pnh.getParam(r.old_key, old)) return pnh.getParam(r.key, *v);
  if constexpr (std::is_floating_point<T>::value) {
    if (r.from_old) old = static_cast<T>(r.from_old(old));
  }
  *v = old;
  ROS_WARN_STREAM_NAMED(log_name, renamedWarning(pnh, r) << " (read as " << *v << ")");
  return true;
}

/** getRenamedParam() for numbers given as int or double in YAML (e.g. `cycle: 30`). */
template <>
bool getRenamedParam<double>(const ::ros::NodeHandle& pnh, const Renamed& r, double* v,
                             const std::string& log_name);

/** optionalParam() for a renamed key: @p def when neither name is set. */
template <typename T>
T optionalParam(const ::ros::NodeHandle& pnh, const Renamed& r, const T& def,
                const std::string& log_name) {
  T v;
  if (!getRenamedParam(pnh, r, &v, log_name)) {
    ROS_INFO_STREAM_NAMED(log_name, paramName(pnh, r.key) << " not set, using " << def);
    return def;
  }
  ROS_DEBUG_STREAM_NAMED(log_name, paramName(pnh, r.key) << " = " << v);
  return v;
}

/**
 * @brief A number in a struct of a list parameter (e.g. a TDMA slot), under its new member name
 * @p key or its old one @p old_key (converted by @p from_old, with a warning naming @p where).
 * @return false when the member is missing or not a number; @p out is unchanged then.
 */
bool xmlRenamedNumber(const XmlRpc::XmlRpcValue& row, const std::string& key,
                      const std::string& old_key, const std::string& where,
                      const std::string& log_name, double* out,
                      const std::function<double(double)>& from_old = {});

/** @return whether @p v is an int or a double; sets @p out to its value then. */
bool xmlNumber(const XmlRpc::XmlRpcValue& v, double* out);

/**
 * @brief The reader a glue loader is written with: optional keys with logged defaults, renamed
 * keys, required keys and range checks, the first failure kept as the loader's error message.
 *
 * Reading goes on after a failure (each later read still returns a value), so a loader is a
 * straight list of reads and checks, and finish() turns it into the CONTRIBUTING.md loader
 * result. The error names the resolved key, as a user at sea needs it to fix a launch file.
 */
class ParamReader {
 public:
  /** @param log_name named logger (the nodelet's getName() or the node's name). */
  ParamReader(const ::ros::NodeHandle& pnh, std::string log_name)
      : pnh_(pnh), log_name_(std::move(log_name)) {}

  /** @return the value of @p key, or @p def (logged at info level) when it is not set. */
  template <typename T>
  T optional(const std::string& key, const T& def) const {
    return optionalParam<T>(pnh_, key, def, log_name_);
  }

  /** @return a key renamed to the unit convention, read under its old name too (converted by
   * @p from_old, with a warning), or @p def. */
  template <typename T>
  T renamed(const std::string& key, const std::string& old_key, const T& def,
            const std::function<double(double)>& from_old = {}) const {
    return optionalParam<T>(pnh_, Renamed{key, old_key, from_old}, def, log_name_);
  }

  /** @return the value of a required @p key; a default-built T and a recorded error when it is
   * not set or has the wrong type. */
  template <typename T>
  T required(const std::string& key) {
    T v{};
    if (!pnh_.getParam(key, v)) {
      fail("required parameter " + paramName(pnh_, key) + " is not set (or has the wrong type)");
    }
    return v;
  }

  /** required() for a renamed key; the error names the new key. */
  template <typename T>
  T required(const Renamed& r) {
    T v{};
    if (!getRenamedParam(pnh_, r, &v, log_name_)) {
      fail("required parameter " + paramName(pnh_, r.key) + " is not set (or has the wrong type)");
    }
    return v;
  }

  /** Records "parameter <resolved key>: <why>" unless @p ok. @return @p ok. */
  bool check(bool ok, const std::string& key, const std::string& why) {
    if (!ok) fail("parameter " + paramName(pnh_, key) + ": " + why);
    return ok;
  }

  /** Records a failure worded by the caller (e.g. a list member). Only the first one is kept:
   * later ones are often its consequences. */
  void fail(const std::string& message) {
    if (error_.empty()) error_ = message;
  }

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }

  /** @return ok(); copies the first error into @p error (when not null) otherwise. */
  bool finish(std::string* error) const {
    if (!ok() && error) *error = error_;
    return ok();
  }

  const ::ros::NodeHandle& handle() const { return pnh_; }
  const std::string& logName() const { return log_name_; }

 private:
  ::ros::NodeHandle pnh_;
  std::string log_name_;
  std::string error_;
};

}  // namespace marine_io
