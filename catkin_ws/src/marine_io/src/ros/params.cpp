#include "marine_io/ros/params.h"

namespace marine_io {

std::string paramName(const ::ros::NodeHandle& pnh, const std::string& key) {
  try {
    return pnh.resolveName(key);
  } catch (const ::ros::InvalidNameException&) {
    return pnh.getNamespace() + "/" + key;
  }
}

bool xmlNumber(const XmlRpc::XmlRpcValue& v, double* out) {
  // XmlRpcValue's conversion operators are non-const.
  auto& x = const_cast<XmlRpc::XmlRpcValue&>(v);
  if (x.getType() == XmlRpc::XmlRpcValue::TypeDouble) {
    *out = static_cast<double>(x);
    return true;
  }
  if (x.getType() == XmlRpc::XmlRpcValue::TypeInt) {
    *out = static_cast<int>(x);
    return true;
  }
  return false;
}

std::string renamedWarning(const ::ros::NodeHandle& pnh, const Renamed& r) {
  return paramName(pnh, r.old_key) + " is deprecated: use " + paramName(pnh, r.key) +
         (r.from_old ? " (the new name has a different unit, see CONTRIBUTING.md)" : "") +
         (pnh.hasParam(r.key) ? "; it overrides " + paramName(pnh, r.key) + " until renamed" : "");
}

template <>
bool getRenamedParam<double>(const ::ros::NodeHandle& pnh, const Renamed& r, double* v,
                             const std::string& log_name) {
  XmlRpc::XmlRpcValue x;
  double d = 0.0;
  if (!pnh.getParam(r.old_key, x) || !xmlNumber(x, &d)) {
    if (!pnh.getParam(r.key, x) || !xmlNumber(x, &d)) return false;
    *v = d;
    return true;
  }
  *v = r.from_old ? r.from_old(d) : d;
  ROS_WARN_STREAM_NAMED(log_name, renamedWarning(pnh, r) << " (read as " << *v << ")");
  return true;
}

bool xmlRenamedNumber(const XmlRpc::XmlRpcValue& row, const std::string& key,
                      const std::string& old_key, const std::string& where,
                      const std::string& log_name, double* out,
                      const std::function<double(double)>& from_old) {
  auto& x = const_cast<XmlRpc::XmlRpcValue&>(row);
  if (x.getType() != XmlRpc::XmlRpcValue::TypeStruct) return false;
  double d = 0.0;
  if (!x.hasMember(old_key) || !xmlNumber(x[old_key], &d)) {
    return x.hasMember(key) && xmlNumber(x[key], out);
  }
  *out = from_old ? from_old(d) : d;
  ROS_WARN_STREAM_NAMED(log_name, where << ": " << old_key << " is deprecated: use " << key);
  return true;
}

}  // namespace marine_io
