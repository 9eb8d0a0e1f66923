// frontseat_sim: the simulated Iver3 UVC on a pty. See README "Frontseat simulator".
#include <ros/package.h>

#include <csignal>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#include "can_sim/core/frontseat_pty_server.h"
#include "can_sim/core/frontseat_sim_setup.h"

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
  if (cl.model_file.empty()) {
    // Looked up at run time so that the default works from devel, install or another machine.
    const std::string can_nav = ros::package::getPath("can_nav");
    if (can_nav.empty()) {
      std::cerr << "frontseat_sim: package can_nav not found (is the workspace sourced?); "
                   "pass --model FILE\n";
      return 1;
    }
    cl.model_file = can_nav + "/config/remus_prior_model.yaml";
  }
  std::string err;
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
