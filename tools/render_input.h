// Shared by `meshwave render` and `bench --stage render`: which mesh of a file
// is drawn.
#pragma once

#include <filesystem>

#include "host/mesh/io.h"

namespace meshwave::cli {

// The mesh of `path` to draw: --mesh I, else the file's only mesh, else the
// one disc select_mesh() picks (which lists the meshes when ambiguous).
inline LoadedMesh load_for_render(const std::filesystem::path& path, int mesh_index) {
  const Asset asset = load_asset(path);
  if (mesh_index < 0) {
    int with_triangles = 0, last = -1;
    for (const LoadedMesh& lm : asset.meshes)
      if (!lm.mesh.triangles.empty()) ++with_triangles, last = lm.index;
    if (with_triangles == 1) mesh_index = last;
  }
  return select_mesh(asset, mesh_index);
}

}  // namespace meshwave::cli
