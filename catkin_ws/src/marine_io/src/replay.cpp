#include "marine_io/replay.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <thread>

#include "marine_io/civil_time.h"
#include "marine_io/log_line.h"
#include "marine_io/nmea.h"

namespace marine_io {

ReplayTransport::ReplayTransport(const std::string& path, const ReplayOptions& options)
    : path_(path), opt_(options), clock_(options.rate) {}

bool ReplayTransport::open(std::string* error) {
  if (open_) return true;
  in_.open(path_, std::ios::binary);
  if (!in_) {
    *error = "cannot open replay file " + path_;
    return false;
  }
  open_ = true;
  open_wall_s_ = wallNow();
  loadNext();
  return true;
}

double ReplayTransport::now() const {
  return have_stamp_ ? file_now_.load() : wallNow();
}

bool ReplayTransport::loadNext() {
  std::string raw;
  while (std::getline(in_, raw)) {
    const LogLine l = parseLogLine(raw);
    if (l.kind == LogLine::Kind::kBadStamp) ++bad_stamp_lines_;
    if (l.kind != LogLine::Kind::kSentence) continue;
    next_line_ = l.text;
    if (l.stamp_s) last_stamp_ = l.stamp_s;
    next_stamp_ = last_stamp_;
    return true;
  }
  next_line_.reset();
  return false;
}

bool ReplayTransport::waitUntil(double wall_s, double timeout_s) {
  const double wait = wall_s - wallNow();
  if (wait <= 0.0) return true;
  std::this_thread::sleep_for(std::chrono::duration<double>(std::min(wait, timeout_s)));
  return wait <= timeout_s;
}

ReadStatus ReplayTransport::read(char* buf, std::size_t cap, std::size_t* n, double timeout_s) {
  *n = 0;
  if (!open_) return ReadStatus::kLost;
  if (!started_) {
    if (!waitUntil(open_wall_s_ + opt_.start_delay_s, timeout_s)) return ReadStatus::kTimeout;
    const double gate_end = open_wall_s_ + opt_.start_delay_s + opt_.gate_timeout_s;
    if (opt_.start_gate && !opt_.start_gate() && wallNow() < gate_end) {
      std::this_thread::sleep_for(std::chrono::duration<double>(std::min(0.05, timeout_s)));
      return ReadStatus::kTimeout;
    }
    started_ = true;
    clock_.start(wallNow());
  }
  if (pending_.empty()) {
    if (!next_line_) return ReadStatus::kFinished;
    // Unstamped lines before the first stamp are due at once.
    if (next_stamp_ && !waitUntil(clock_.due(*next_stamp_), timeout_s)) {
      return ReadStatus::kTimeout;
    }
    pending_ = *next_line_ + kCrLf;
    if (next_stamp_) {
      file_now_ = *next_stamp_;
      have_stamp_ = true;
    }
    ++lines_;
    loadNext();
  }
  const std::size_t k = std::min(cap, pending_.size());
  std::memcpy(buf, pending_.data(), k);
  pending_.erase(0, k);
  *n = k;
  return ReadStatus::kData;
}

bool ReplayTransport::write(const std::string&) {
  return true;
}

}  // namespace marine_io
