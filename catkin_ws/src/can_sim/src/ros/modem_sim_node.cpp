// modem_sim: two or more virtual Micro-Modems on ptys with an acoustic channel between them.
// Positions come from sensor_msgs/NavSatFix topics (altitude = -depth), one per modem.
#include <poll.h>
#include <ros/ros.h>
#include <sensor_msgs/NavSatFix.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "can_sim/core/modem_sim.h"
#include "marine_io/civil_time.h"
#include "marine_io/line_framer.h"
#include "marine_io/log_line.h"
#include "marine_io/pty.h"
#include "marine_io/ros/params.h"

namespace ms = can_sim::modem;

namespace {

const char* const kLog = "modem_sim";

struct Pty {
  marine_io::PtyPair pair;
  marine_io::LineFramer framer{4096};
};

double num(XmlRpc::XmlRpcValue& v, const char* k, double def) {
  double x = def;
  if (v.getType() != XmlRpc::XmlRpcValue::TypeStruct || !v.hasMember(k)) return def;
  return marine_io::xmlNumber(v[k], &x) ? x : def;
}

struct SimParams {
  std::vector<ms::SimModemConfig> modems;
  ms::ChannelParams channel;
  std::string record_file;
};

bool loadSimParams(const ros::NodeHandle& pnh, SimParams* out, std::string* error) {
  marine_io::ParamReader r(pnh, kLog);
  SimParams p;
  // A list, or a map of name -> modem (a launch file adding one modem per include), taken in
  // id order.
  XmlRpc::XmlRpcValue modems = r.required<XmlRpc::XmlRpcValue>("modems");
  std::vector<std::pair<std::string, XmlRpc::XmlRpcValue>> entries;
  if (modems.getType() == XmlRpc::XmlRpcValue::TypeArray) {
    for (int i = 0; i < modems.size(); ++i) {
      entries.emplace_back("[" + std::to_string(i) + "]", modems[i]);
    }
  } else if (modems.getType() == XmlRpc::XmlRpcValue::TypeStruct) {
    for (auto& kv : modems) entries.emplace_back("/" + kv.first, kv.second);
  } else {
    r.fail(pnh.resolveName("modems") + ": a list or map of {id, link, ...} is required");
  }
  for (std::size_t i = 0; i < entries.size(); ++i) {
    XmlRpc::XmlRpcValue& m = entries[i].second;
    ms::SimModemConfig c;
    c.id = static_cast<int>(num(m, "id", static_cast<double>(i + 1)));
    c.link = "/tmp/micromodem_sim_" + std::to_string(c.id);
    if (m.getType() == XmlRpc::XmlRpcValue::TypeStruct && m.hasMember("link") &&
        m["link"].getType() == XmlRpc::XmlRpcValue::TypeString) {
      c.link = static_cast<std::string>(m["link"]);
    }
    c.clock_mode = static_cast<int>(num(m, "clock_mode", 3));
    // Members renamed to the unit-suffix convention are read under their old names too.
    const std::string where = pnh.resolveName("modems") + entries[i].first;
    c.clock_offset_s = 0.0;
    marine_io::xmlRenamedNumber(m, "clock_offset_s", "clock_offset", where, kLog,
                                &c.clock_offset_s);
    c.cst_version = static_cast<int>(num(m, "cst_version", 6));
    c.launch_latency_s = 0.0;
    marine_io::xmlRenamedNumber(m, "launch_latency_s", "launch_latency", where, kLog,
                                &c.launch_latency_s);
    p.modems.push_back(c);
  }
  std::sort(p.modems.begin(), p.modems.end(),
            [](const ms::SimModemConfig& a, const ms::SimModemConfig& b) { return a.id < b.id; });
  for (std::size_t i = 1; i < p.modems.size(); ++i) {
    r.check(p.modems[i].id != p.modems[i - 1].id, "modems",
            "modem id " + std::to_string(p.modems[i].id) + " appears twice");
  }
  ms::ChannelParams& ch = p.channel;
  ch.sound_speed_mps = r.renamed("sound_speed_mps", "sound_speed", ch.sound_speed_mps);
  ch.range_noise_sd_m = r.renamed("range_noise_sd_m", "range_noise_sd", ch.range_noise_sd_m);
  ch.loss_probability = r.optional("loss_probability", ch.loss_probability);
  ch.max_range_m = r.renamed("max_range_m", "max_range", ch.max_range_m);
  ch.doppler_noise_sd_mps =
      r.renamed("doppler_noise_sd_mps", "doppler_noise_sd", ch.doppler_noise_sd_mps);
  ch.processing_delay_s =
      r.renamed("processing_delay_s", "processing_delay", ch.processing_delay_s);
  ch.seed = static_cast<uint32_t>(r.optional("seed", 1));
  p.record_file = r.optional<std::string>("record_file", "");
  if (!r.finish(error)) return false;
  *out = std::move(p);
  return true;
}

class SimNode {
 public:
  SimNode(ros::NodeHandle nh, ros::NodeHandle pnh) {
    SimParams params;
    std::string error;
    if (!loadSimParams(pnh, &params, &error)) throw std::runtime_error(error);
    const std::vector<ms::SimModemConfig>& cfgs = params.modems;
    const ms::ChannelParams& ch = params.channel;
    if (!params.record_file.empty()) record_.open(params.record_file);
    core_.reset(new ms::SimCore(cfgs, ch));
    ptys_ = std::vector<Pty>(cfgs.size());
    last_fix_.resize(cfgs.size());
    for (std::size_t i = 0; i < cfgs.size(); ++i) {
      std::string err;
      if (!ptys_[i].pair.open(cfgs[i].link, &err)) {
        throw std::runtime_error("cannot create pty for " + cfgs[i].link + ": " + err);
      }
      subs_.push_back(nh.subscribe<sensor_msgs::NavSatFix>(
          "sim/modem_" + std::to_string(cfgs[i].id) + "/fix", 10,
          [this, i](const sensor_msgs::NavSatFixConstPtr& m) { onFix(i, *m); }));
      ROS_INFO_STREAM("modem_sim: modem " << cfgs[i].id << " on " << cfgs[i].link);
    }
    core_->boot(marine_io::wallNow());
    running_ = true;
    thread_ = std::thread(&SimNode::loop, this);
  }

  ~SimNode() {
    running_ = false;
    if (thread_.joinable()) thread_.join();
    ptys_.clear();  // closes the ptys and removes their links
  }

 private:
  void onFix(std::size_t i, const sensor_msgs::NavSatFix& f) {
    if (!std::isfinite(f.latitude) || !std::isfinite(f.longitude)) return;
    const double t = marine_io::wallNow();
    ms::NodeState s;
    s.valid = true;
    s.lat_deg = f.latitude;
    s.lon_deg = f.longitude;
    s.depth_m = std::isfinite(f.altitude) ? -f.altitude : 0.0;
    auto& last = last_fix_[i];
    if (last.first.valid && t - last.second > 0.2) {
      // Velocity from successive fixes: enough for the channel's Doppler.
      const double dt = t - last.second;
      const double kR = 6371008.8;
      s.vel_north_mps = (s.lat_deg - last.first.lat_deg) * M_PI / 180.0 * kR / dt;
      s.vel_east_mps = (s.lon_deg - last.first.lon_deg) * M_PI / 180.0 * kR *
                       std::cos(s.lat_deg * M_PI / 180.0) / dt;
      s.vel_down_mps = (s.depth_m - last.first.depth_m) / dt;
      last = {s, t};
    } else if (!last.first.valid) {
      last = {s, t};
    } else {
      s.vel_north_mps = last.first.vel_north_mps;
      s.vel_east_mps = last.first.vel_east_mps;
      s.vel_down_mps = last.first.vel_down_mps;
    }
    std::lock_guard<std::mutex> lk(mtx_);
    core_->setState(i, s);
  }

  void loop() {
    std::vector<struct pollfd> pfds(ptys_.size());
    std::vector<std::string> lines;
    char buf[512];
    while (running_) {
      for (std::size_t i = 0; i < ptys_.size(); ++i) pfds[i] = {ptys_[i].pair.master(), POLLIN, 0};
      ::poll(pfds.data(), pfds.size(), 10);
      const double now = marine_io::wallNow();
      std::lock_guard<std::mutex> lk(mtx_);
      for (std::size_t i = 0; i < ptys_.size(); ++i) {
        if (!(pfds[i].revents & POLLIN)) continue;
        const long n = ptys_[i].pair.readMaster(buf, sizeof(buf));
        if (n <= 0) continue;
        lines.clear();
        ptys_[i].framer.push(buf, static_cast<std::size_t>(n), &lines);
        for (const auto& l : lines) core_->onHostLine(i, l, now);
      }
      for (const auto& e : core_->poll(now)) {
        // With nobody reading, the output queues in the pty or is lost, as on a real serial
        // line with no host attached.
        (void)ptys_[e.modem].pair.writeMaster(e.line + marine_io::kCrLf);
        if (record_) record_ << marine_io::formatLogLine(e.due_s, e.line) << '\n' << std::flush;
      }
    }
  }

  std::unique_ptr<ms::SimCore> core_;
  std::vector<Pty> ptys_;
  std::vector<std::pair<ms::NodeState, double>> last_fix_;
  std::vector<ros::Subscriber> subs_;
  std::ofstream record_;
  std::mutex mtx_;
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "modem_sim");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    SimNode node(nh, pnh);
    ros::spin();
  } catch (const std::exception& e) {
    // Nothing is served: a simulator without its modems must not look alive.
    ROS_FATAL_STREAM("modem_sim: " << e.what());
    return 1;
  }
  return 0;
}
