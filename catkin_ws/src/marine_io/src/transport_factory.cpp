#include "marine_io/transport_factory.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "marine_io/pty.h"

namespace marine_io {

namespace {

struct KindName {
  TransportKind kind;
  const char* name;
};
constexpr KindName kKinds[] = {{TransportKind::kSerial, "serial"},
                               {TransportKind::kReplay, "replay"},
                               {TransportKind::kPty, "pty"},
                               {TransportKind::kTcp, "tcp"}};

int hexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool percentDecode(const std::string& in, std::string* out) {
  out->clear();
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (in[i] != '%') {
      out->push_back(in[i]);
      continue;
    }
    const int hi = i + 2 < in.size() ? hexDigit(in[i + 1]) : -1;
    const int lo = hi >= 0 ? hexDigit(in[i + 2]) : -1;
    if (lo < 0) return false;
    out->push_back(static_cast<char>(hi * 16 + lo));
    i += 2;
  }
  return true;
}

bool parseDouble(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double d = std::strtod(s.c_str(), &end);
  if (errno != 0 || *end != '\0' || !std::isfinite(d)) return false;
  *v = d;
  return true;
}

bool parseInt(const std::string& s, int* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long l = std::strtol(s.c_str(), &end, 10);
  if (errno != 0 || *end != '\0' || l < -2147483647L || l > 2147483647L) return false;
  *v = static_cast<int>(l);
  return true;
}

bool parseBool(const std::string& s, bool* v) {
  if (s == "true" || s == "1") {
    *v = true;
  } else if (s == "false" || s == "0") {
    *v = false;
  } else {
    return false;
  }
  return true;
}

// One URL option: its name, its type, and where it goes.
struct Option {
  const char* name;
  double* number;
  int* integer;
  bool* flag;
};

std::vector<Option> optionsOf(TransportOptions* o) {
  switch (o->kind) {
    case TransportKind::kSerial:
      return {{"baud", nullptr, &o->serial.baud, nullptr},
              {"flush_on_open", nullptr, nullptr, &o->serial.flush_on_open},
              {"deassert_rts", nullptr, nullptr, &o->serial.deassert_rts},
              {"write_timeout_s", &o->serial.write_timeout_s, nullptr, nullptr}};
    case TransportKind::kReplay:
      return {{"rate", &o->replay.rate, nullptr, nullptr},
              {"start_delay_s", &o->replay.start_delay_s, nullptr, nullptr},
              {"gate_timeout_s", &o->replay.gate_timeout_s, nullptr, nullptr}};
    case TransportKind::kTcp:
      return {{"connect_timeout_s", &o->tcp.connect_timeout_s, nullptr, nullptr},
              {"write_timeout_s", &o->tcp.write_timeout_s, nullptr, nullptr}};
    case TransportKind::kPty:
      break;
  }
  return {};
}

std::string optionNames(const std::vector<Option>& opts) {
  if (opts.empty()) return "none";
  std::string s;
  for (const auto& o : opts) s += (s.empty() ? "" : ", ") + std::string(o.name);
  return s;
}

bool setOption(TransportOptions* o, const std::string& key, const std::string& value,
               std::string* error) {
  const std::vector<Option> opts = optionsOf(o);
  for (const auto& opt : opts) {
    if (key != opt.name) continue;
    const bool ok = opt.number    ? parseDouble(value, opt.number)
                    : opt.integer ? parseInt(value, opt.integer)
                                  : parseBool(value, opt.flag);
    if (!ok) {
      *error = "option " + key + ": '" + value + "' is not " +
               (opt.number    ? "a number"
                : opt.integer ? "an integer"
                              : "true or false");
    }
    return ok;
  }
  *error = std::string("unknown option '") + key + "' for " + transportKindName(o->kind) +
           " (known: " + optionNames(opts) + ")";
  return false;
}

bool parseHostPort(const std::string& authority, TcpOptions* tcp, std::string* error) {
  std::string host = authority;
  std::string port;
  if (!host.empty() && host.front() == '[') {  // [::1]:9000
    const std::size_t close = host.find(']');
    if (close == std::string::npos || close + 1 >= host.size() || host[close + 1] != ':') {
      *error = "tcp needs host:port, got '" + authority + "'";
      return false;
    }
    port = host.substr(close + 2);
    host = host.substr(1, close - 1);
  } else {
    const std::size_t colon = host.rfind(':');
    if (colon == std::string::npos) {
      *error = "tcp needs host:port, got '" + authority + "'";
      return false;
    }
    port = host.substr(colon + 1);
    host = host.substr(0, colon);
  }
  int p = 0;
  if (host.empty()) {
    *error = "tcp needs a host, got '" + authority + "'";
    return false;
  }
  if (!parseInt(port, &p)) {
    *error = "tcp port '" + port + "' is not an integer";
    return false;
  }
  tcp->host = host;
  tcp->port = p;
  return true;
}

std::string freshPtyPath() {
  static std::atomic<int> counter{0};
  return "/tmp/marine_io_pty_" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
}

std::string formatNumber(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

}  // namespace

const char* transportKindName(TransportKind k) {
  for (const auto& e : kKinds) {
    if (e.kind == k) return e.name;
  }
  return "unknown";
}

bool transportKindFromName(const std::string& name, TransportKind* k) {
  for (const auto& e : kKinds) {
    if (name == e.name) {
      *k = e.kind;
      return true;
    }
  }
  return false;
}

bool parseTransportUrl(const std::string& url, TransportOptions* options, std::string* error) {
  const auto fail = [&](const std::string& why) {
    *error = "transport URL '" + url + "': " + why;
    return false;
  };
  const std::size_t sep = url.find("://");
  if (sep == std::string::npos) return fail("no scheme (expected e.g. serial:///dev/ttyUSB0)");
  TransportOptions o = *options;
  const std::string scheme = url.substr(0, sep);
  if (!transportKindFromName(scheme, &o.kind)) {
    return fail("unknown scheme '" + scheme + "' (serial, replay, pty or tcp)");
  }
  const std::string rest = url.substr(sep + 3);
  const std::size_t q = rest.find('?');
  std::string path;
  if (!percentDecode(rest.substr(0, q), &path)) return fail("bad %-escape in the path");
  std::string why;
  if (o.kind == TransportKind::kTcp) {
    if (!parseHostPort(path, &o.tcp, &why)) return fail(why);
  } else {
    if (path.empty() && o.kind != TransportKind::kPty) {
      return fail(std::string(transportKindName(o.kind)) + " needs a path");
    }
    o.path = path;
  }
  if (q != std::string::npos) {
    const std::string query = rest.substr(q + 1);
    std::size_t pos = 0;
    while (pos <= query.size()) {
      const std::size_t amp = std::min(query.find('&', pos), query.size());
      const std::string item = query.substr(pos, amp - pos);
      pos = amp + 1;
      if (item.empty()) continue;
      const std::size_t eq = item.find('=');
      std::string key, value;
      if (eq == std::string::npos || !percentDecode(item.substr(0, eq), &key) ||
          !percentDecode(item.substr(eq + 1), &value)) {
        return fail("option '" + item + "' is not key=value");
      }
      if (!setOption(&o, key, value, &why)) return fail(why);
    }
  }
  if (!validateTransportOptions(o, &why)) return fail(why);
  *options = std::move(o);
  return true;
}

bool validateTransportOptions(const TransportOptions& o, std::string* error) {
  switch (o.kind) {
    case TransportKind::kSerial:
      if (o.path.empty()) {
        *error = "serial needs a device path";
      } else if (!SerialPort::validBaud(o.serial.baud)) {
        *error = "unsupported baud rate " + std::to_string(o.serial.baud) +
                 " (4800, 9600, 19200, 38400, 57600, 115200 or 230400)";
      } else if (!(o.serial.write_timeout_s >= 0.0)) {
        *error = "write_timeout_s must be >= 0";
      } else {
        return true;
      }
      return false;
    case TransportKind::kReplay:
      if (o.path.empty()) {
        *error = "replay needs a log file";
      } else if (!(o.replay.rate >= 0.0)) {
        *error = "rate must be >= 0 (0 = as fast as possible)";
      } else if (!(o.replay.start_delay_s >= 0.0) || !(o.replay.gate_timeout_s >= 0.0)) {
        *error = "start_delay_s and gate_timeout_s must be >= 0";
      } else {
        return true;
      }
      return false;
    case TransportKind::kPty:
      return true;
    case TransportKind::kTcp:
      if (o.tcp.host.empty()) {
        *error = "tcp needs a host";
      } else if (o.tcp.port < 1 || o.tcp.port > 65535) {
        *error = "tcp port " + std::to_string(o.tcp.port) + " out of range 1-65535";
      } else if (!(o.tcp.connect_timeout_s > 0.0) || !(o.tcp.write_timeout_s >= 0.0)) {
        *error = "connect_timeout_s must be > 0 and write_timeout_s >= 0";
      } else {
        return true;
      }
      return false;
  }
  *error = "unknown transport kind";
  return false;
}

std::string transportUrl(const TransportOptions& o) {
  std::string u = std::string(transportKindName(o.kind)) + "://";
  const auto flag = [](bool b) { return b ? "true" : "false"; };
  switch (o.kind) {
    case TransportKind::kSerial:
      return u + o.path + "?baud=" + std::to_string(o.serial.baud) +
             "&flush_on_open=" + flag(o.serial.flush_on_open) +
             "&deassert_rts=" + flag(o.serial.deassert_rts) +
             "&write_timeout_s=" + formatNumber(o.serial.write_timeout_s);
    case TransportKind::kReplay:
      return u + o.path + "?rate=" + formatNumber(o.replay.rate) +
             "&start_delay_s=" + formatNumber(o.replay.start_delay_s) +
             "&gate_timeout_s=" + formatNumber(o.replay.gate_timeout_s);
    case TransportKind::kPty:
      return u + o.path;
    case TransportKind::kTcp:
      return u + (o.tcp.host.find(':') != std::string::npos ? "[" + o.tcp.host + "]" : o.tcp.host) +
             ":" + std::to_string(o.tcp.port) +
             "?connect_timeout_s=" + formatNumber(o.tcp.connect_timeout_s) +
             "&write_timeout_s=" + formatNumber(o.tcp.write_timeout_s);
  }
  return u;
}

TransportResult makeTransport(const TransportOptions& o) {
  TransportResult r;
  if (!validateTransportOptions(o, &r.error)) return r;
  switch (o.kind) {
    case TransportKind::kSerial:
      r.transport = std::make_unique<SerialPort>(o.path, o.serial);
      break;
    case TransportKind::kReplay:
      r.transport = std::make_unique<ReplayTransport>(o.path, o.replay);
      break;
    case TransportKind::kPty:
      r.peer = o.path.empty() ? freshPtyPath() : o.path;
      r.transport = std::make_unique<PtyTransport>(r.peer);
      break;
    case TransportKind::kTcp:
      r.transport = std::make_unique<TcpTransport>(o.tcp);
      break;
  }
  return r;
}

TransportResult makeTransport(const std::string& url) {
  TransportOptions o;
  TransportResult r;
  if (!parseTransportUrl(url, &o, &r.error)) return r;
  return makeTransport(o);
}

}  // namespace marine_io
