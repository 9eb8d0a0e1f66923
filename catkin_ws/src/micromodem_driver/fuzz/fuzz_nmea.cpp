// libFuzzer target: arbitrary bytes through the framer, the typed parser, the JSON decoder and
// both role engines. Built outside catkin; see README "Fuzzing".
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "marine_io/line_framer.h"
#include "micromodem_driver/protocol/decode.h"
#include "micromodem_driver/protocol/modem_engine.h"
#include "micromodem_driver/protocol/nmea.h"

namespace mp = micromodem_driver::protocol;

namespace {
mp::ModemEngine& engine(mp::Role role) {
  static mp::ModemEngine* ship = nullptr;
  static mp::ModemEngine* veh = nullptr;
  if (!ship) {
    mp::EngineParams p;
    p.role = mp::Role::kShip;
    p.modem_id = 1;
    ship = new mp::ModemEngine(p, {[](const std::string&) {}, nullptr, nullptr});
    p.role = mp::Role::kVehicle;
    p.modem_id = 2;
    p.accepted_src = {1};
    veh = new mp::ModemEngine(p, {[](const std::string&) {}, [](const mp::OwttResult&) {},
                                  [](const std::string&, const std::string&) {}});
  }
  return role == mp::Role::kShip ? *ship : *veh;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  marine_io::LineFramer framer(1024);
  std::vector<std::string> lines;
  framer.push(reinterpret_cast<const char*>(data), size, &lines);
  framer.push("\n", 1, &lines);
  const double host = 1797076806.5;
  for (const auto& l : lines) {
    mp::Sentence s;
    std::string err;
    if (mp::parseLine(l, &s, &err, false)) {
      (void)mp::serialize(s);
      (void)mp::sentenceToJson(s, host);
      if (const auto* r = std::get_if<mp::Rxd>(&s)) {
        mp::CanPacket p;
        (void)mp::decodeCanPacket(r->data, &p);
      }
    }
    (void)mp::decodeLineToJson(l, mp::DecodeOptions{});
    (void)mp::decodeLineToJson("1797076806.5 " + l, mp::DecodeOptions{});
    engine(mp::Role::kShip).onLine(l, host);
    engine(mp::Role::kVehicle).onLine(l, host);
  }
  // Raw bytes as a CAN frame too.
  mp::CanPacket p;
  (void)mp::decodeCanPacket(std::vector<uint8_t>(data, data + size), &p);
  return 0;
}
