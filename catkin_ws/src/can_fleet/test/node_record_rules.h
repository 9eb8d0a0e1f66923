/**
 * @file node_record_rules.h
 * @brief Test-side reading of a NODE_REPORT by the rules of MOOS-IvP's NodeRecord
 * (lib_contacts/NodeRecordUtils.cpp string2NodeRecordCSP, MBUtils isNumber, NodeRecord::valid,
 * ContactLedger::processNodeReport), written from their documented behaviour, to check the
 * formatter against an independent reader.
 */
#pragma once

#include <cctype>
#include <map>
#include <sstream>
#include <string>

namespace can_fleet {
namespace testing {

/// MBUtils' isNumber (blanks not allowed): digits, at most one '.', '-' only before any digit
/// or '.', one leading '+' skipped, at least one digit.
inline bool moosIsNumber(std::string s) {
  if (s.size() > 1 && s[0] == '+') s = s.substr(1);
  int digits = 0, dots = 0;
  for (char c : s) {
    if (c >= '0' && c <= '9') {
      ++digits;
    } else if (c == '.') {
      if (++dots > 1) return false;
    } else if (c == '-') {
      if (digits > 0 || dots > 0) return false;
    } else {
      return false;
    }
  }
  return digits > 0;
}

inline std::string trimBlanks(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

/// What NodeRecord kept of a report: text fields, numeric fields it accepted, and the keys of
/// numeric fields it ignored because isNumber refused their value.
struct ParsedNodeRecord {
  std::map<std::string, std::string> text;
  std::map<std::string, double> numbers;
  std::map<std::string, std::string> refused;
};

/// string2NodeRecordCSP's reading (no braces in our reports, so a plain split on ',').
inline ParsedNodeRecord parseNodeRecord(const std::string& report) {
  static const char* kNumeric[] = {"TIME", "UTC_TIME", "X",   "Y",       "LAT", "LON",
                                   "SPD",  "SPEED",    "HDG", "HEADING", "DEP", "DEPTH"};
  ParsedNodeRecord r;
  std::stringstream ss(report);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto eq = item.find('=');
    std::string key = trimBlanks(item.substr(0, eq));
    const std::string value = eq == std::string::npos ? "" : trimBlanks(item.substr(eq + 1));
    for (char& c : key) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    if (key == "NAME" || key == "TYPE" || key == "MODE") {
      r.text[key] = value;
      continue;
    }
    bool numeric = false;
    for (const char* k : kNumeric) numeric = numeric || key == k;
    if (!numeric) continue;
    if (moosIsNumber(value)) {
      r.numbers[key] = std::stod(value);
    } else {
      r.refused[key] = value;
    }
  }
  return r;
}

/// NodeRecord::valid() (name, x, y, speed, heading) and ContactLedger::processNodeReport's
/// checks (a timestamp; an underwater type needs a depth). @return "" or what is missing.
inline std::string nodeRecordMissing(const ParsedNodeRecord& r) {
  std::string missing;
  auto has = [&](const char* a, const char* b) {
    return r.numbers.count(a) > 0 || (b && r.numbers.count(b) > 0);
  };
  if (r.text.count("NAME") == 0 || r.text.at("NAME").empty()) missing += "name,";
  if (!has("X", nullptr) || !has("Y", nullptr)) missing += "x/y,";
  if (!has("SPD", "SPEED")) missing += "speed,";
  if (!has("HDG", "HEADING")) missing += "heading,";
  if (!has("TIME", "UTC_TIME")) missing += "time,";
  std::string type = r.text.count("TYPE") ? r.text.at("TYPE") : "";
  for (char& c : type) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if ((type == "uuv" || type == "auv" || type == "glider") && !has("DEP", "DEPTH")) {
    missing += "depth,";
  }
  return missing;
}

}  // namespace testing
}  // namespace can_fleet
