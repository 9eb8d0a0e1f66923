#include "marine_io/transport.h"

#include "marine_io/civil_time.h"

namespace marine_io {

double Transport::now() const {
  return wallNow();
}

}  // namespace marine_io
