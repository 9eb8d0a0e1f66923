// decode_log: print one JSON object per record of a Remote Helm sentence log (bare or
// timestamped "<sec> <sentence>", marine_io/log_line.h), or per data row of a UVC mission log
// (--uvc-log).
#include <fstream>
#include <iostream>
#include <string>

#include "iver3_interface/protocol/json.h"
#include "iver3_interface/protocol/messages.h"
#include "iver3_interface/protocol/uvc_log.h"
#include "marine_io/fields.h"
#include "marine_io/json_writer.h"
#include "marine_io/log_line.h"

namespace {
void usage() {
  std::cerr << "usage: decode_log [--remote-helm N] [--require-checksum] [--uvc-log "
               "[--utc-offset S]] FILE|-\n"
               "  Prints one JSON object per record (blank and # lines are skipped). Units\n"
               "  are SI, angles in degrees.\n"
               "  --remote-helm N    Remote Helm major version (default 5): $OMS depth units,\n"
               "                     $OSI fields 16+.\n"
               "  --altitude-unit-m U, --depth-unit-m U, --compass-depth-unit-m U\n"
               "                     metres per wire unit (default 0.3048, feet).\n";
}
}  // namespace

int main(int argc, char** argv) {
  using namespace iver3_interface::protocol;
  ProtocolOptions opts;
  UvcLogOptions uvc_opts;
  bool uvc = false;
  std::string path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> std::optional<double> {
      if (i + 1 >= argc) {
        std::cerr << name << " needs a value\n";
        return std::nullopt;
      }
      auto v = marine_io::parseDouble(argv[++i]);
      if (!v) std::cerr << name << ": not a number: " << argv[i] << "\n";
      return v;
    };
    std::optional<double> v;
    if (a == "--remote-helm") {
      if (!(v = value("--remote-helm"))) return 2;
      opts.remote_helm_version = static_cast<int>(*v);
    } else if (a == "--altitude-unit-m") {
      if (!(v = value("--altitude-unit-m"))) return 2;
      opts.osi_altitude_unit_m = *v;
    } else if (a == "--depth-unit-m") {
      if (!(v = value("--depth-unit-m"))) return 2;
      opts.osi_depth_unit_m = *v;
    } else if (a == "--compass-depth-unit-m") {
      if (!(v = value("--compass-depth-unit-m"))) return 2;
      opts.compass_depth_unit_m = *v;
    } else if (a == "--utc-offset") {
      if (!(v = value("--utc-offset"))) return 2;
      uvc_opts.utc_offset_s = *v;
    } else if (a == "--require-checksum") {
      opts.require_checksum = true;
    } else if (a == "--uvc-log") {
      uvc = true;
    } else if (a == "-h" || a == "--help") {
      usage();
      return 0;
    } else if (path.empty() && (a == "-" || a[0] != '-')) {
      path = a;
    } else {
      usage();
      return 2;
    }
  }
  if (path.empty()) {
    usage();
    return 2;
  }
  std::ifstream file;
  std::istream* in = &std::cin;
  if (path != "-") {
    file.open(path);
    if (!file) {
      std::cerr << "decode_log: cannot open " << path << "\n";
      return 1;
    }
    in = &file;
  }
  if (uvc) {
    UvcLogReader reader(uvc_opts);
    if (!reader.readHeader(*in)) {
      std::cerr << "decode_log: " << reader.error() << "\n";
      return 1;
    }
    UvcLogSample s;
    while (reader.next(*in, &s)) std::cout << toJson(s) << "\n";
    if (reader.badRows() > 0) std::cerr << "decode_log: skipped " << reader.badRows() << " rows\n";
    return 0;
  }
  std::string line;
  while (std::getline(*in, line)) {
    const marine_io::LogLine l = marine_io::parseLogLine(line);
    if (l.kind == marine_io::LogLine::Kind::kBlank ||
        l.kind == marine_io::LogLine::Kind::kComment) {
      continue;
    }
    if (l.kind == marine_io::LogLine::Kind::kBadStamp) {
      std::cout << marine_io::JsonObject().add("ok", false).add("error", "bad_timestamp").str()
                << "\n";
      continue;
    }
    std::cout << toJson(parseLine(l.text, opts), l.stamp_s) << "\n";
  }
  return 0;
}
