// Files for tests: a private temporary folder, and specimens that are expensive to build and
// are shared by the tests of one ctest run.
//
// Every gtest case runs in its own process (gtest_discover_tests), so a bed that several tests
// load is built once and cached in SCARP_TEST_CACHE_DIR, a folder of the build tree that the
// `clear_test_cache` ctest fixture empties at the start of every ctest run: a cached bed is
// never older than the code that made it, and release and sanitize builds never share one.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

#include "engine/errors.h"
#include "engine/world.h"
#include "experiment/specimen.h"

#ifndef SCARP_TEST_CACHE_DIR
#error "SCARP_TEST_CACHE_DIR is set by CMakeLists.txt for the test binaries"
#endif

namespace scarp::test {

namespace fs = std::filesystem;

// A fresh folder under the system's temporary folder, removed (with whatever a test made
// read-only) when the test ends.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() /
             ("scarp_test_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ec;
    fs::permissions(path, fs::perms::owner_all, ec);
    fs::remove_all(path, ec);
  }
  std::string str() const { return path.string(); }
};

// The whole file as bytes; empty when it cannot be read (a log a killed run never wrote).
inline std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// The path of the cached specimen `name`, made by `make(path)` (which writes the specimen file
// at `path`) when it is missing or unreadable.  Test processes that run at the same time may
// each make it; each publishes its identical file atomically.
template <class Make>
std::string cached_specimen(const std::string& name, Make make) {
  const fs::path dir = SCARP_TEST_CACHE_DIR;
  const fs::path cache = dir / (name + ".scarp");
  try {
    (void)load_specimen(cache.string());
    return cache.string();
  } catch (const InputError&) {
  }
  fs::create_directories(dir);
  const fs::path tmp = cache.string() + "." + std::to_string(::getpid());
  make(tmp.string());
  fs::rename(tmp, cache);
  return cache.string();
}

}  // namespace scarp::test
