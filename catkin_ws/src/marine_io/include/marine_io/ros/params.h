/**
 * @file params.h
 * @brief Parameter helpers of the drivers' ROS glue: required keys fail loudly, optional keys
 * log their resolved name and value (STYLE.md 2.5, pitfall 16).
 */
#pragma once

#include <ros/ros.h>

#include <stdexcept>
#include <string>

namespace marine_io {

/** A required parameter is missing or a value is out of range; what() names the resolved key. */
struct ParamError : std::runtime_error {
  explicit ParamError(const std::string& what) : std::runtime_error(what) {}
};

/**
 * @brief Read a required parameter.
 * @param pnh handle the key is relative to (usually the private one).
 * @throws ParamError naming the resolved key when it is not set or has the wrong type.
 */
template <typename T>
T requiredParam(const ::ros::NodeHandle& pnh, const std::string& key) {
  T v;
  if (!pnh.getParam(key, v)) {
    throw ParamError("required parameter " + pnh.resolveName(key) +
                     " is not set (or has the wrong type)");
  }
  return v;
}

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
    ROS_INFO_STREAM_NAMED(log_name, pnh.resolveName(key) << " not set, using " << def);
    return def;
  }
  ROS_DEBUG_STREAM_NAMED(log_name, pnh.resolveName(key) << " = " << v);
  return v;
}

/** @throws ParamError "parameter <resolved key>: <why>" unless @p ok. */
inline void checkParam(bool ok, const ::ros::NodeHandle& pnh, const std::string& key,
                       const std::string& why) {
  if (!ok) throw ParamError("parameter " + pnh.resolveName(key) + ": " + why);
}

/** @return whether @p v is an int or a double; sets @p out to its value then. */
bool xmlNumber(const XmlRpc::XmlRpcValue& v, double* out);

}  // namespace marine_io
