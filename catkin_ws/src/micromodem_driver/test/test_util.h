// Helpers shared by the protocol gtests.
#pragma once

#include <string>

#include "marine_io/nmea.h"

namespace mmtest {

// Appends "*hh" to "$BODY"; marine_io's checksum is checked against published NMEA examples.
inline std::string withCs(const std::string& dollar_body) {
  return marine_io::frame(dollar_body.substr(1));
}

// Replace the checksum with a wrong one.
inline std::string corruptCs(const std::string& line) {
  std::string s = line;
  s[s.size() - 1] = s[s.size() - 1] == '0' ? '1' : '0';
  return s;
}

}  // namespace mmtest
