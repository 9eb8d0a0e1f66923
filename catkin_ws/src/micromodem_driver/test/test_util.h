// Helpers shared by the protocol gtests.
#pragma once

#include <cstdio>
#include <string>

#include "micromodem_driver/protocol/nmea.h"

namespace mmtest {

// Appends "*hh" to "$BODY"; nmeaChecksum itself is checked against published NMEA examples.
inline std::string withCs(const std::string& dollar_body) {
  char cs[4];
  std::snprintf(cs, sizeof(cs), "%02X",
                micromodem_driver::protocol::nmeaChecksum(dollar_body.substr(1)));
  return dollar_body + "*" + cs;
}

// Replace the checksum with a wrong one.
inline std::string corruptCs(const std::string& line) {
  std::string s = line;
  s[s.size() - 1] = s[s.size() - 1] == '0' ? '1' : '0';
  return s;
}

}  // namespace mmtest
