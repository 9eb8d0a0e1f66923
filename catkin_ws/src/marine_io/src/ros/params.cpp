#include "marine_io/ros/params.h"

namespace marine_io {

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

}  // namespace marine_io
