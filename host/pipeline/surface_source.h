// A SampledSurface from a mesh or a mesh file: read + weld (gltf_io/asset.h),
// then the parameterization of step 1 (host/param/parameterize.h, mean-value
// map onto the square), the input of sampling (host/sampling/sample.h).
#pragma once

#include <filesystem>
#include <string>

#include "host/common/timings.h"
#include "host/mesh/mesh.h"
#include "host/sampling/sample.h"

namespace meshwave::pipeline {

struct LoadedSurface {
  sampling::SampledSurface surface;
  std::string name;    // glTF mesh name or file stem
  int mesh_index = 0;  // the mesh picked
  int flipped = 0;     // parameterization triangles with non-positive uv area (ears are zero-area)
};

// Parameterizes `mesh`; TopologyError when it is not a disc. With `times`, adds the
// parameterization's wall time to stage "parameterize".
sampling::SampledSurface parameterized_surface(const Mesh& mesh, int* flipped = nullptr,
                                               StageTimes* times = nullptr);

// Loads `path`, picks mesh `mesh_index` (-1: the only disc) and parameterizes it.
// Errors name the file and the mesh. With `times`, as parameterized_surface.
LoadedSurface load_sampled_surface(const std::filesystem::path& path, int mesh_index = -1,
                                   StageTimes* times = nullptr);

}  // namespace meshwave::pipeline
