#pragma once

/// @file
/// What the libFuzzer targets of every package share (scripts/fuzz.sh puts this folder on their
/// include path): an invariant check, and a private folder for the loaders that take a path.
/// Header-only and ROS-free; not part of marine_io's library.

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

/// An invariant that does not hold is a crash (libFuzzer keeps the input), with the expression
/// and its line on stderr.
#define FUZZ_CHECK(cond)                                                                 \
  do {                                                                                   \
    if (!(cond)) {                                                                       \
      std::fprintf(stderr, "invariant failed: %s (%s:%d)\n", #cond, __FILE__, __LINE__); \
      std::abort();                                                                      \
    }                                                                                    \
  } while (0)

namespace fuzz_support {

/// A folder of this process under $TMPDIR (or /tmp), made at the first call. It and every file
/// named through tempFile() are removed at exit, so a long run leaves nothing behind.
inline const std::string& tempDir() {
  static std::string dir;
  if (dir.empty()) {
    const char* base = std::getenv("TMPDIR");
    std::string tmpl = std::string(base && *base ? base : "/tmp") + "/fuzz.XXXXXX";
    std::vector<char> buf(tmpl.begin(), tmpl.end());
    buf.push_back('\0');
    if (!mkdtemp(buf.data())) std::abort();
    dir = buf.data();
  }
  return dir;
}

/// The path of a file `name` in tempDir(), removed at exit with the folder.
inline std::string tempFile(const std::string& name) {
  static std::vector<std::string> files;
  const std::string path = tempDir() + "/" + name;
  if (files.empty()) {
    std::atexit([] {
      for (const std::string& f : files) std::remove(f.c_str());
      rmdir(tempDir().c_str());
    });
  }
  if (std::find(files.begin(), files.end(), path) == files.end()) files.push_back(path);
  return path;
}

}  // namespace fuzz_support
