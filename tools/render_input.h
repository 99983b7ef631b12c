// Shared by `meshwave render` and `bench --stage render`: which mesh of a file
// is drawn.
#pragma once

#include <filesystem>

#include "gltf_io/asset.h"

namespace meshwave::cli {

// The mesh of `path` to draw: --mesh I, else the file's only mesh, else the
// one disc io::select_mesh() picks (which lists the meshes when ambiguous).
inline io::LoadedMesh load_for_render(const std::filesystem::path& path, int mesh_index) {
  const io::Asset asset = io::load_asset(path);
  if (mesh_index < 0) {
    int with_triangles = 0, last = -1;
    for (const io::LoadedMesh& lm : asset.meshes)
      if (!lm.mesh.triangles.empty()) ++with_triangles, last = lm.index;
    if (with_triangles == 1) mesh_index = last;
  }
  return io::select_mesh(asset, mesh_index);
}

}  // namespace meshwave::cli
