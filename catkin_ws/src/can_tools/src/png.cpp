#include "can_tools/png.h"

#include <cstdint>
#include <fstream>
#include <vector>

#include <zlib.h>

namespace can_tools {
namespace {

void put32(std::vector<unsigned char>* out, uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8)
    out->push_back(static_cast<unsigned char>(v >> shift));
}

// One chunk: length, type, data, and the CRC of type and data (PNG spec, section 5.3).
void chunk(std::ofstream& f, const char type[4], const std::vector<unsigned char>& data) {
  std::vector<unsigned char> head;
  put32(&head, static_cast<uint32_t>(data.size()));
  head.insert(head.end(), type, type + 4);
  uLong crc = crc32(0L, reinterpret_cast<const Bytef*>(type), 4);
  if (!data.empty()) crc = crc32(crc, data.data(), static_cast<uInt>(data.size()));
  std::vector<unsigned char> tail;
  put32(&tail, static_cast<uint32_t>(crc));
  f.write(reinterpret_cast<const char*>(head.data()), head.size());
  f.write(reinterpret_cast<const char*>(data.data()), data.size());
  f.write(reinterpret_cast<const char*>(tail.data()), tail.size());
}

}  // namespace

bool writePng(const std::string& path, const cv::Mat& image, std::string* error) {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 3 && image.channels() != 1))
    return fail(path + ": only 8-bit BGR or grey images are written");
  const int channels = image.channels();
  // Scanlines, each led by filter type 0 (none); PNG stores RGB, OpenCV BGR.
  std::vector<unsigned char> raw;
  raw.reserve(static_cast<size_t>(image.rows) * (1 + image.cols * channels));
  for (int y = 0; y < image.rows; ++y) {
    raw.push_back(0);
    const unsigned char* row = image.ptr<unsigned char>(y);
    for (int x = 0; x < image.cols; ++x) {
      if (channels == 3) {
        raw.push_back(row[3 * x + 2]);
        raw.push_back(row[3 * x + 1]);
        raw.push_back(row[3 * x]);
      } else {
        raw.push_back(row[x]);
      }
    }
  }
  uLongf packed_size = compressBound(static_cast<uLong>(raw.size()));
  std::vector<unsigned char> packed(packed_size);
  if (compress2(packed.data(), &packed_size, raw.data(), static_cast<uLong>(raw.size()), 6) != Z_OK)
    return fail(path + ": zlib could not compress the image");
  packed.resize(packed_size);

  std::ofstream f(path, std::ios::binary);
  if (!f) return fail("cannot write " + path);
  const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  f.write(reinterpret_cast<const char*>(signature), sizeof(signature));
  std::vector<unsigned char> ihdr;
  put32(&ihdr, static_cast<uint32_t>(image.cols));
  put32(&ihdr, static_cast<uint32_t>(image.rows));
  ihdr.push_back(8);                      // bit depth
  ihdr.push_back(channels == 3 ? 2 : 0);  // colour type: truecolour or greyscale
  ihdr.push_back(0);                      // compression: deflate
  ihdr.push_back(0);                      // filter method 0
  ihdr.push_back(0);                      // no interlace
  chunk(f, "IHDR", ihdr);
  chunk(f, "IDAT", packed);
  chunk(f, "IEND", {});
  if (!f) return fail("write failed: " + path);
  return true;
}

}  // namespace can_tools
