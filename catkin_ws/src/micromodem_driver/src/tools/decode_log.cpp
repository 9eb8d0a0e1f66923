// decode_log: one JSON object per record of a Micro-Modem log (see README).
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>

#include "marine_io/log_line.h"
#include "micromodem_driver/protocol/decode.h"
#include "micromodem_driver/protocol/time_util.h"

namespace mp = micromodem_driver::protocol;

int main(int argc, char** argv) {
  mp::DecodeOptions opt;
  std::string path;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--date") == 0 && i + 1 < argc) {
      if (!mp::parseIso8601(std::string(argv[++i]) + "T00:00:00Z", &opt.default_date_s)) {
        std::fprintf(stderr, "decode_log: --date wants YYYY-MM-DD\n");
        return 2;
      }
    } else if (std::strcmp(argv[i], "--no-checksum") == 0) {
      opt.require_checksum = false;
    } else if (std::strcmp(argv[i], "-h") == 0 || std::strcmp(argv[i], "--help") == 0) {
      std::printf("usage: decode_log [--date YYYY-MM-DD] [--no-checksum] FILE|-\n");
      return 0;
    } else {
      path = argv[i];
    }
  }
  if (path.empty()) {
    std::fprintf(stderr, "usage: decode_log [--date YYYY-MM-DD] [--no-checksum] FILE|-\n");
    return 2;
  }
  std::ifstream file;
  std::istream* in = &std::cin;
  if (path != "-") {
    file.open(path, std::ios::binary);
    if (!file) {
      std::fprintf(stderr, "decode_log: cannot open %s\n", path.c_str());
      return 1;
    }
    in = &file;
  }
  std::string line;
  while (std::getline(*in, line)) {
    // Blank and comment lines are not records: nothing to print (marine_io/log_line.h).
    const auto kind = marine_io::parseLogLine(line).kind;
    if (kind == marine_io::LogLine::Kind::kBlank || kind == marine_io::LogLine::Kind::kComment) {
      continue;
    }
    std::cout << mp::decodeLineToJson(line, opt) << '\n';
  }
  return 0;
}
