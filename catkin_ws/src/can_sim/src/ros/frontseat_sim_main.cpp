// frontseat_sim: the simulated Iver3 UVC on a pty. See README "Frontseat simulator".
#include <csignal>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#include "can_sim/core/frontseat_pty_server.h"
#include "can_sim/core/frontseat_sim_setup.h"
#include "can_sim/ros/default_model.h"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) {
  g_stop = 1;
}
}  // namespace

int main(int argc, char** argv) {
  namespace fs = can_sim::frontseat;
  fs::SimCommandLine cl;
  if (!fs::parseSimCommandLine(argc, argv, &cl)) {
    std::cerr << fs::simUsage("frontseat_sim");
    return 2;
  }
  std::string err;
  if (cl.model_file.empty() && (cl.model_file = fs::defaultVehicleModelFile(&err)).empty()) {
    std::cerr << "frontseat_sim: " << err << "\n";
    return 1;
  }
  fs::CanNavModelOptions mo;
  auto simulator = fs::makeFrontseatSim(cl, &mo, &err);
  if (!simulator) {
    std::cerr << "frontseat_sim: " << err << "\n";
    return 1;
  }
  const int rh = simulator->config().proto.remote_helm_version;
  fs::PtySimServer server(std::move(simulator), cl.link);
  if (!server.start(&err)) {
    std::cerr << "frontseat_sim: " << err << "\n";
    return 1;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::cout << "frontseat_sim: serving the simulated UVC at " << cl.link << " (Remote Helm " << rh
            << ", vehicle model " << cl.model_file << ")" << std::endl;
  while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  server.stop();
  return 0;
}
