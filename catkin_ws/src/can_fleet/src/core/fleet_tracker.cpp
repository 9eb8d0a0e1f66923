#include "can_fleet/core/fleet_tracker.h"

#include <cctype>
#include <cmath>
#include <set>
#include <sstream>

namespace can_fleet {
namespace core {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

bool validName(const std::string& n) {
  if (n.empty() || !std::isalpha(static_cast<unsigned char>(n[0]))) return false;
  for (char c : n) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  }
  return true;
}

}  // namespace

bool parseVehicleList(const std::string& text, std::vector<VehicleId>* out, std::string* error) {
  std::vector<VehicleId> list;
  std::set<std::string> names;
  std::set<int> ids;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item = trim(item);
    const auto colon = item.find(':');
    if (colon == std::string::npos) {
      *error = "vehicle '" + item + "' is not name:modem_id";
      return false;
    }
    VehicleId v;
    v.name = trim(item.substr(0, colon));
    const std::string id = trim(item.substr(colon + 1));
    if (!validName(v.name)) {
      *error = "vehicle name '" + v.name + "' must be [A-Za-z][A-Za-z0-9_]*";
      return false;
    }
    std::size_t used = 0;
    try {
      v.modem_id = std::stoi(id, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (id.empty() || used != id.size() || v.modem_id < 0 || v.modem_id > 255) {
      *error = "modem id '" + id + "' of " + v.name + " must be an integer in [0, 255]";
      return false;
    }
    if (!names.insert(v.name).second || !ids.insert(v.modem_id).second) {
      *error = "vehicle " + v.name + ":" + id + " repeats a name or a modem id";
      return false;
    }
    list.push_back(v);
  }
  if (list.empty()) {
    *error = "no vehicle in '" + text + "'";
    return false;
  }
  *out = list;
  return true;
}

FleetTracker::FleetTracker(std::vector<VehicleId> vehicles, double cycle_s, int stale_cycles,
                           double start_s)
    : cycle_s_(cycle_s), stale_cycles_(stale_cycles), start_s_(start_s) {
  for (auto& v : vehicles) {
    VehicleTrack t;
    t.id = v;
    tracks_.push_back(t);
  }
}

UplinkOutcome FleetTracker::onUplink(int src, const uint8_t* data, std::size_t n, double rx_s) {
  UplinkOutcome o;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    if (tracks_[i].id.modem_id == src) o.vehicle = static_cast<int>(i);
  }
  if (o.vehicle < 0) {
    o.kind = UplinkOutcome::kForeign;
    ++foreign_;
    ++dropped_["foreign_src"];
    return o;
  }
  VehicleTrack& t = tracks_[o.vehicle];
  StatusReport r;
  o.error = decodeStatus(data, n, rx_s, &r);
  if (o.error != StatusError::kNone) {
    o.kind = UplinkOutcome::kMalformed;
    ++t.packets_bad;
    ++t.bad_reasons[statusErrorName(o.error)];
    ++dropped_[statusErrorName(o.error)];
    return o;
  }
  // The modem driver resends its latest payload when no newer one came: not a new report.
  if (t.received && r.seq == t.last.seq && r.time_s == t.last.time_s) {
    o.kind = UplinkOutcome::kDuplicate;
    ++t.duplicates;
    ++dropped_["duplicate"];
    return o;
  }
  if (t.received) {
    const double gap_cycles = (rx_s - t.last_rx_s) / cycle_s_;
    if (gap_cycles > 1.5) t.missed_cycles += static_cast<uint64_t>(std::lround(gap_cycles)) - 1;
    t.ranges_used_since = rangesSince(t.last.ranges_used, r.ranges_used);
    t.ranges_rejected_since = rangesSince(t.last.ranges_rejected, r.ranges_rejected);
    t.ranges_used_total += t.ranges_used_since;
    t.ranges_rejected_total += t.ranges_rejected_since;
  }
  t.received = true;
  t.last = r;
  t.last_rx_s = rx_s;
  ++t.packets_ok;
  o.kind = UplinkOutcome::kAccepted;
  return o;
}

bool FleetTracker::stale(std::size_t i, double now_s) const {
  const double since = tracks_[i].received ? now_s - tracks_[i].last_rx_s : now_s - start_s_;
  return since > staleAfterS();
}

double FleetTracker::rxAge(std::size_t i, double now_s) const {
  return tracks_[i].received ? now_s - tracks_[i].last_rx_s : -1.0;
}

}  // namespace core
}  // namespace can_fleet
