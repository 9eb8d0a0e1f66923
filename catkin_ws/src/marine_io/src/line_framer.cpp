#include "marine_io/line_framer.h"

namespace marine_io {

void LineFramer::push(const char* data, std::size_t n, std::vector<std::string>* out) {
  stats_.bytes += n;
  for (std::size_t i = 0; i < n; ++i) {
    const char c = data[i];
    if (c == '$') {
      if (in_line_) {
        // An overflowing line cut by '$' was still too long: count it as such.
        if (overflow_) {
          ++stats_.overflow_lines;
        } else {
          ++stats_.restarted_lines;
        }
      }
      buf_.assign(1, c);
      in_line_ = true;
      overflow_ = false;
      continue;
    }
    const bool line_end = c == '\r' || c == '\n';
    if (!in_line_) {
      if (!line_end) ++stats_.garbage_bytes;
      continue;
    }
    if (line_end) {
      if (overflow_) {
        ++stats_.overflow_lines;
      } else {
        ++stats_.lines;
        out->push_back(buf_);
      }
      buf_.clear();
      in_line_ = false;
      overflow_ = false;
      continue;
    }
    if (overflow_) continue;
    if (buf_.size() >= max_len_) {
      overflow_ = true;
      buf_.clear();
      continue;
    }
    buf_.push_back(c);
  }
}

void LineFramer::reset() {
  buf_.clear();
  in_line_ = false;
  overflow_ = false;
}

}  // namespace marine_io
