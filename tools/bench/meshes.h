// The inputs of `meshwave bench --stage param` and `--stage proxy`: generated
// discs, or the mesh of IN.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "host/mesh/mesh.h"
#include "tools/cli.h"

namespace meshwave::cli {

struct BenchMesh {
  std::string name;
  Mesh mesh;
};

// Generated discs of about `n` vertices: a regular grid (without it when
// `with_grid` is false), a polar disc with bumps, and an irregular jittered
// disc with slivers; or the mesh of IN (--mesh I) when one is given.
std::vector<BenchMesh> bench_meshes(const Args& args, uint32_t n, bool with_grid = true);

}  // namespace meshwave::cli
