// libFuzzer harness: the glTF / .glb asset loader (gltf_io/asset.h
// load_gltf_bytes: container, JSON, buffers, views, accessors, sparse,
// primitives, node hierarchy, welding), then what every command does next
// with a loaded asset: topology and picking the disc, and welding with a
// tolerance. Relative buffer URIs resolve in a scratch folder holding
// "buffer.bin" (the grid of the seed corpus), so external buffers are reached.
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <span>

#include "gltf_io/asset.h"
#include "host/mesh/topology.h"
#include "tests/fuzz/fuzz_support.h"
#include "tests/io_test_gltf.h"

namespace {
std::filesystem::path asset_path() {
  static const std::filesystem::path path = [] {
    const auto dir = meshwave::fuzz::scratch_dir();
    meshwave::test::write_bytes(dir / "buffer.bin", meshwave::test::grid_gltf().bin);
    return dir / "fuzz.gltf";
  }();
  return path;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path path = asset_path();
  meshwave::fuzz::guarded([&] {
    meshwave::io::LoadOptions options;
    options.require_triangles = false;
    meshwave::io::Asset asset = meshwave::io::load_gltf_bytes(std::span(data, size), path, options);
    for (meshwave::io::LoadedMesh& lm : asset.meshes) {
      (void)meshwave::topology(lm.mesh);
      meshwave::io::weld_loaded_mesh(lm, 1e-3);
    }
    (void)meshwave::io::select_mesh(asset, -1);
  });
  return 0;
}
