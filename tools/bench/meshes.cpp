#include "tools/bench/meshes.h"

#include <cmath>
#include <filesystem>

#include "host/generate/generate.h"
#include "gltf_io/asset.h"

namespace meshwave::cli {

std::vector<BenchMesh> bench_meshes(const Args& args, uint32_t n, bool with_grid) {
  std::vector<BenchMesh> out;
  if (!args.positional().empty()) {
    const io::LoadedMesh m = io::load_mesh(args.positional()[0], int(args.int_or("mesh", -1)));
    out.push_back({std::filesystem::path(args.positional()[0]).filename().string(), m.mesh});
    return out;
  }
  const uint32_t side = uint32_t(std::lround(std::sqrt(double(n))));
  const uint32_t rings = uint32_t(std::lround(std::sqrt(double(n) / M_PI)));
  const uint32_t segments = uint32_t(std::lround(2.0 * M_PI * rings));
  if (with_grid) out.push_back({"grid", generate::square_grid(side)});
  out.push_back({"bumpy_disc", generate::bumpy_disc(rings, segments, 12, 1)});
  out.push_back({"sliver_disc", generate::sliver_disc(rings, segments, n / 100, 2)});
  return out;
}

}  // namespace meshwave::cli
