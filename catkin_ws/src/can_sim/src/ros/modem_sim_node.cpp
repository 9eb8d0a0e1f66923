// modem_sim: two or more virtual Micro-Modems on ptys with an acoustic channel between them.
// Positions come from sensor_msgs/NavSatFix topics (altitude = -depth), one per modem.
#include <fcntl.h>
#include <poll.h>
#include <ros/ros.h>
#include <sensor_msgs/NavSatFix.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <thread>

#include "micromodem_driver/protocol/nmea.h"
#include "micromodem_driver/protocol/tdma.h"
#include "can_sim/core/modem_sim.h"

namespace ms = can_sim::modem;
namespace mp = micromodem_driver::protocol;

namespace {

struct Pty {
  int master = -1;
  int slave = -1;  // held open so the master never sees EIO while the driver reconnects
  std::string link;
  mp::LineFramer framer{4096};
};

bool openPty(Pty* p) {
  p->master = posix_openpt(O_RDWR | O_NOCTTY);
  if (p->master < 0 || grantpt(p->master) != 0 || unlockpt(p->master) != 0) return false;
  const char* name = ptsname(p->master);
  if (!name) return false;
  p->slave = ::open(name, O_RDWR | O_NOCTTY);
  if (p->slave < 0) return false;
  struct termios t;
  tcgetattr(p->slave, &t);
  cfmakeraw(&t);  // no echo: the sim must not read back what it wrote
  tcsetattr(p->slave, TCSANOW, &t);
  fcntl(p->master, F_SETFL, O_NONBLOCK);
  ::unlink(p->link.c_str());
  return ::symlink(name, p->link.c_str()) == 0;
}

double num(XmlRpc::XmlRpcValue& v, const char* k, double def) {
  if (v.getType() != XmlRpc::XmlRpcValue::TypeStruct || !v.hasMember(k)) return def;
  XmlRpc::XmlRpcValue& x = v[k];
  if (x.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(x);
  if (x.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(x);
  return def;
}

class SimNode {
 public:
  SimNode(ros::NodeHandle nh, ros::NodeHandle pnh) {
    XmlRpc::XmlRpcValue list;
    std::vector<ms::SimModemConfig> cfgs;
    if (!pnh.getParam("modems", list) || list.getType() != XmlRpc::XmlRpcValue::TypeArray) {
      ROS_FATAL("modem_sim: ~modems (list of {id, link, ...}) is required");
      return;
    }
    for (int i = 0; i < list.size(); ++i) {
      ms::SimModemConfig c;
      c.id = static_cast<int>(num(list[i], "id", i + 1));
      c.link = "/tmp/micromodem_sim_" + std::to_string(c.id);
      if (list[i].getType() == XmlRpc::XmlRpcValue::TypeStruct && list[i].hasMember("link") &&
          list[i]["link"].getType() == XmlRpc::XmlRpcValue::TypeString) {
        c.link = static_cast<std::string>(list[i]["link"]);
      }
      c.clock_mode = static_cast<int>(num(list[i], "clock_mode", 3));
      c.clock_offset_sec = num(list[i], "clock_offset", 0.0);
      c.cst_version = static_cast<int>(num(list[i], "cst_version", 6));
      c.launch_latency_sec = num(list[i], "launch_latency", 0.0);
      cfgs.push_back(c);
    }
    ms::ChannelParams ch;
    pnh.param("sound_speed", ch.sound_speed_mps, ch.sound_speed_mps);
    pnh.param("range_noise_sd", ch.range_noise_sd_m, ch.range_noise_sd_m);
    pnh.param("loss_probability", ch.loss_probability, ch.loss_probability);
    pnh.param("max_range", ch.max_range_m, ch.max_range_m);
    pnh.param("doppler_noise_sd", ch.doppler_noise_sd_mps, ch.doppler_noise_sd_mps);
    pnh.param("processing_delay", ch.processing_delay_sec, ch.processing_delay_sec);
    int seed = 1;
    pnh.param("seed", seed, seed);
    ch.seed = static_cast<uint32_t>(seed);
    std::string record;
    pnh.param<std::string>("record_file", record, "");
    if (!record.empty()) record_.open(record);
    core_.reset(new ms::SimCore(cfgs, ch));
    ptys_.resize(cfgs.size());
    last_fix_.resize(cfgs.size());
    for (std::size_t i = 0; i < cfgs.size(); ++i) {
      ptys_[i].link = cfgs[i].link;
      if (!openPty(&ptys_[i])) {
        ROS_FATAL_STREAM("modem_sim: cannot create pty for " << cfgs[i].link);
        return;
      }
      subs_.push_back(nh.subscribe<sensor_msgs::NavSatFix>(
          "sim/modem_" + std::to_string(cfgs[i].id) + "/fix", 10,
          [this, i](const sensor_msgs::NavSatFixConstPtr& m) { onFix(i, *m); }));
      ROS_INFO_STREAM("modem_sim: modem " << cfgs[i].id << " on " << cfgs[i].link);
    }
    core_->boot(mp::systemNowSec());
    running_ = true;
    thread_ = std::thread(&SimNode::loop, this);
  }

  ~SimNode() {
    running_ = false;
    if (thread_.joinable()) thread_.join();
    for (auto& p : ptys_) {
      if (p.master >= 0) ::close(p.master);
      if (p.slave >= 0) ::close(p.slave);
      ::unlink(p.link.c_str());
    }
  }

 private:
  void onFix(std::size_t i, const sensor_msgs::NavSatFix& f) {
    if (!std::isfinite(f.latitude) || !std::isfinite(f.longitude)) return;
    const double t = mp::systemNowSec();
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
      for (std::size_t i = 0; i < ptys_.size(); ++i) pfds[i] = {ptys_[i].master, POLLIN, 0};
      ::poll(pfds.data(), pfds.size(), 10);
      const double now = mp::systemNowSec();
      std::lock_guard<std::mutex> lk(mtx_);
      for (std::size_t i = 0; i < ptys_.size(); ++i) {
        if (!(pfds[i].revents & POLLIN)) continue;
        const ssize_t n = ::read(ptys_[i].master, buf, sizeof(buf));
        if (n <= 0) continue;
        lines.clear();
        ptys_[i].framer.feed(buf, static_cast<std::size_t>(n), &lines);
        for (const auto& l : lines) core_->onHostLine(i, l, now);
      }
      for (const auto& e : core_->poll(now)) {
        const std::string out = e.line + "\r\n";
        if (::write(ptys_[e.modem].master, out.data(), out.size()) < 0) {
          // Nobody has the slave open for reading yet; the modem's output is lost, as on a
          // real serial line with no host attached.
        }
        if (record_) {
          char ts[32];
          std::snprintf(ts, sizeof(ts), "%.6f ", e.due_sec);
          record_ << ts << e.line << '\n' << std::flush;
        }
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
  SimNode node(nh, pnh);
  ros::spin();
  return 0;
}
