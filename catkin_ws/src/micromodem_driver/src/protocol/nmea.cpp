#include "micromodem_driver/protocol/nmea.h"

#include <cctype>

#include "marine_io/fields.h"

namespace micromodem_driver {
namespace protocol {

marine_io::FrameError parseNmea(const std::string& line, NmeaSentence* out, bool require_checksum,
                                std::size_t max_line_length) {
  const marine_io::Unframed u = marine_io::unframe(line, require_checksum, max_line_length);
  if (u.error != marine_io::FrameError::kOk) return u.error;
  std::vector<std::string> parts = marine_io::splitFields(u.body);
  const std::string& ident = parts[0];
  if (ident.size() < 5 || ident.size() > 8) return marine_io::FrameError::kBadIdentifier;
  for (char c : ident) {
    if (!std::isupper(static_cast<unsigned char>(c))) return marine_io::FrameError::kBadIdentifier;
  }
  out->talker = ident.substr(0, 2);
  out->type = ident.substr(2);
  out->fields.assign(parts.begin() + 1, parts.end());
  out->had_checksum = u.had_checksum;
  return marine_io::FrameError::kOk;
}

std::string buildNmea(const std::string& id, const std::vector<std::string>& fields) {
  std::string body = id;
  for (const auto& f : fields) {
    body += ',';
    body += f;
  }
  return marine_io::frame(body);
}

}  // namespace protocol
}  // namespace micromodem_driver
