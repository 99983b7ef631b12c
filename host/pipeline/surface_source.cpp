#include "host/pipeline/surface_source.h"

#include "gltf_io/asset.h"
#include "host/common/errors.h"
#include "host/common/timings.h"
#include "host/param/parameterize.h"

namespace meshwave::pipeline {

sampling::SampledSurface parameterized_surface(const Mesh& mesh, int* flipped, StageTimes* times) {
  const param::Parameterization param = param::parameterize(mesh, {}, times);
  sampling::SampledSurface s;
  s.uv = param.uv;
  s.positions = mesh.positions;
  s.triangles = mesh.triangles;
  if (flipped) *flipped = param.flipped;
  return s;
}

LoadedSurface load_sampled_surface(const std::filesystem::path& path, int mesh_index, StageTimes* times) {
  const io::Asset asset = io::load_asset(path);
  const io::LoadedMesh& loaded = io::select_mesh(asset, mesh_index);
  LoadedSurface out;
  out.name = loaded.name;
  out.mesh_index = loaded.index;
  try {
    out.surface = parameterized_surface(loaded.mesh, &out.flipped, times);
  } catch (const TopologyError& e) {
    throw TopologyError(path.string() + " mesh " + std::to_string(loaded.index) + ": " + e.what() +
                        " (sampling needs a disc)");
  } catch (const InputError& e) {
    throw InputError(path.string() + " mesh " + std::to_string(loaded.index) + ": " + e.what());
  }
  return out;
}

}  // namespace meshwave::pipeline
