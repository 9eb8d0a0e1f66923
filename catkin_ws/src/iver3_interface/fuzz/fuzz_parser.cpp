// libFuzzer target for everything that reads untrusted bytes: the line framer and the log-line
// format (marine_io), every sentence parser (both Remote Helm versions), the JSON renderer, the
// backseat link state and the UVC log reader. The frontseat simulator's command handling is
// fuzzed in can_sim (fuzz/). Built outside catkin: fuzz/build.sh.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "iver3_interface/protocol/frontseat_link.h"
#include "iver3_interface/protocol/json.h"
#include "iver3_interface/protocol/messages.h"
#include "iver3_interface/protocol/uvc_log.h"
#include "marine_io/line_framer.h"
#include "marine_io/log_line.h"

using namespace iver3_interface;
using namespace iver3_interface::protocol;

namespace {
void checkFinite(double v) {
  if (!std::isfinite(v)) std::abort();  // parsers must never produce NaN or infinity
}

// @p framed: the body passed the framer and unframe(), so re-serializing it must round-trip;
// a raw body may hold '*', '$' or control bytes that no framed line can carry.
void checkParsed(const ParseResult& r, bool framed) {
  if (!r.ok) return;
  if (const auto* o = std::get_if<Osi>(&r.data)) {
    checkFinite(o->lat_deg);
    checkFinite(o->lon_deg);
    checkFinite(o->speed_mps);
    checkFinite(o->heading_rad);
    checkFinite(o->depth_m);
  } else if (const auto* c = std::get_if<Compass>(&r.data)) {
    checkFinite(c->heading_rad);
    checkFinite(c->pitch_rad);
    checkFinite(c->roll_rad);
  }
  if (!framed) return;
  // Re-serializing what was parsed must parse again.
  std::string again;
  std::visit(
      [&](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        if constexpr (!std::is_same_v<T, std::monostate>) again = serialize(m, ProtocolOptions());
      },
      r.data);
  if (!again.empty() && again.size() < marine_io::kDefaultMaxLineLength &&
      !parseLine(again, ProtocolOptions()).ok && r.type != SentenceType::kOsi &&
      r.type != SentenceType::kGprmc && r.type != SentenceType::kOmw) {
    // OSI/GPRMC/OMW may carry values (e.g. |lat| near 90 after rounding) that legitimately
    // round out of range; every other round trip must hold.
    std::abort();
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  ProtocolOptions rh4, rh5;
  rh4.remote_helm_version = 4;
  rh5.remote_helm_version = 5;

  marine_io::LineFramer framer;
  std::vector<std::string> lines;
  // Feed in two chunks to exercise lines split across reads.
  framer.push(bytes.data(), size / 2, &lines);
  framer.push(bytes.data() + size / 2, size - size / 2, &lines);

  LinkConfig lc;
  lc.limits.require_nav = false;
  FrontseatLink link(lc, [](const HelmRequest&) { return OmpCommand{}; });
  double t = 1000.0;
  for (const auto& line : lines) {
    for (const auto* o : {&rh4, &rh5}) {
      const ParseResult r = parseLine(line, *o);
      checkParsed(r, true);
      (void)toJson(r, t);
      link.onParsed(r, t);
    }
    (void)link.tick(t);
    t += 0.05;
  }
  // Whole input as a bare body and as a timestamped line.
  checkParsed(parseBody(marine_io::parseLogLine(bytes).text, rh5), false);

  // Whole input as a UVC log.
  std::istringstream in(bytes);
  UvcLogReader reader;
  if (reader.readHeader(in)) {
    UvcLogSample s;
    int rows = 0;
    while (reader.next(in, &s) && rows++ < 1000) (void)toJson(s);
  }
  return 0;
}
