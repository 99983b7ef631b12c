// Shared by the libFuzzer harnesses in tests/fuzz (see docs/TESTING.md).
//
// Each harness hands the fuzzer's bytes to one of the library's parse entry
// points inside guarded(): the library's own errors (meshwave::Error and its
// subclasses, host/common/errors.h) are the expected answer to bad input;
// any other exception aborts the process, so libFuzzer records the input as a
// finding, as it does for a crash, a leak, a sanitizer report or a timeout.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <typeinfo>

#include "host/common/errors.h"
#include "host/mesh/mesh.h"

namespace meshwave::fuzz {

template <class F>
void guarded(F&& body) {
  try {
    body();
  } catch (const meshwave::Error&) {
    // The library refused the input with one of its own errors: fine.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "meshwave fuzz: escaped exception %s: %s\n", typeid(e).name(), e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "meshwave fuzz: escaped exception of a non-std type\n");
    std::abort();
  }
}

// A private folder for files a harness writes (created once per process,
// under $TMPDIR or /tmp, removed at exit).
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/meshwave-fuzz-XXXXXX";
    if (!mkdtemp(pattern.data())) {
      std::perror("meshwave fuzz: mkdtemp");
      std::abort();
    }
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(scratch_dir(), ec);
    });
    return std::filesystem::path(pattern);
  }();
  return dir;
}

// The key the prepare-cache harness expects (and its seed is written with).
inline constexpr std::uint64_t kPrepareCacheInputHash = 0x6d65736877617665ull;
inline constexpr const char* kPrepareCacheOptions = "param=meanvalue;fuzz";

// The mesh the prepare-cache harness decodes entries for, and its seed was
// written for: a 3 x 3 vertex grid (8 triangles) in the z = 0 plane.
inline Mesh prepare_cache_mesh() {
  Mesh mesh;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) mesh.positions.push_back({0.5 * x, 0.5 * y, 0.0});
  for (unsigned y = 0; y < 2; ++y)
    for (unsigned x = 0; x < 2; ++x) {
      const unsigned a = y * 3 + x, b = a + 1, c = a + 3, d = a + 4;
      mesh.triangles.push_back({a, b, d});
      mesh.triangles.push_back({a, d, c});
    }
  return mesh;
}

}  // namespace meshwave::fuzz
