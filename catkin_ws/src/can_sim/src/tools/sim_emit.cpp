// sim_emit: run the simulated ship and vehicle modems for a few TDMA cycles without ptys or ROS
// and print every line the virtual modems emit, as "<UTC epoch s> <sentence>". The pyacomms
// interop test parses this output with WHOI's library.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "can_sim/core/modem_sim.h"
#include "micromodem_driver/protocol/modem_engine.h"

namespace mp = micromodem_driver::protocol;
namespace ms = can_sim::modem;

int main(int argc, char** argv) {
  int cycles = 2;
  int cst_version = 6;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--cycles") == 0) cycles = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--cst-version") == 0) cst_version = std::atoi(argv[i + 1]);
  }
  const double t0 = 1797076800.0;  // 2026-12-12 12:00:00 UTC: fixed so the output is repeatable
  ms::SimModemConfig ship_cfg;
  ship_cfg.id = 1;
  ms::SimModemConfig veh_cfg;
  veh_cfg.id = 2;
  veh_cfg.cst_version = cst_version;
  ms::ChannelParams ch;
  ms::SimCore sim({ship_cfg, veh_cfg}, ch);
  ms::NodeState ship{true, 39.0, -76.0, 1.0, 0.5, 0.0, 0.0};
  ms::NodeState veh{true, 39.005, -76.004, 10.0, 0.0, -1.0, 0.0};
  sim.setState(0, ship);
  sim.setState(1, veh);

  std::vector<std::pair<std::size_t, std::string>> to_modem;
  mp::EngineParams sp;
  sp.role = mp::Role::kShip;
  sp.modem_id = 1;
  sp.nvram = {{"SRC", "1"}, {"SNV", "1"}, {"CST", "1"}, {"XST", "1"}};
  mp::ModemEngine shipe(
      sp, {[&](const std::string& l) { to_modem.emplace_back(0, l); }, nullptr, nullptr});
  mp::EngineParams vp;
  vp.role = mp::Role::kVehicle;
  vp.modem_id = 2;
  vp.accepted_src = {1};
  vp.nvram = {{"SRC", "2"}, {"CST", "1"}};
  mp::ModemEngine vehe(
      vp, {[&](const std::string& l) { to_modem.emplace_back(1, l); }, nullptr, nullptr});
  shipe.setShipFix({true, t0, ship.lat_deg, ship.lon_deg});
  mp::TdmaScheduler sched{mp::TdmaSchedule(mp::paperTable2(1, 2))};
  const mp::TdmaConfig cfg = mp::paperTable2(1, 2);

  sim.boot(t0);
  for (const auto& l : shipe.startupLines()) to_modem.emplace_back(0, l);
  for (const auto& l : vehe.startupLines()) to_modem.emplace_back(1, l);
  to_modem.emplace_back(0, shipe.clockSetLine(t0 + 1.0));
  to_modem.emplace_back(1, mp::serialize(mp::Tms{t0 + 1.0, 0}));
  to_modem.emplace_back(1, mp::serialize(mp::Tmq{0}));
  mp::Pdt pdt;
  pdt.timeout_ms = 3000;
  pdt.enable = {{1, 1, 0, 0}};
  to_modem.emplace_back(1, mp::serialize(pdt));
  for (double t = t0; t < t0 + 30.0 * cycles; t += 0.01) {
    if (auto ev = sched.poll(t)) {
      shipe.onSlot(cfg.slots[ev->index], *ev, t);
      vehe.onSlot(cfg.slots[ev->index], *ev, t);
    }
    for (const auto& e : sim.poll(t)) {
      std::printf("%.6f %s\n", e.due_s, e.line.c_str());
      (e.modem == 0 ? shipe : vehe).onLine(e.line, e.due_s);
    }
    for (const auto& m : to_modem) sim.onHostLine(m.first, m.second, t);
    to_modem.clear();
  }
  return 0;
}
