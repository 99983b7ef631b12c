// The mesh a picture shows: a loaded glTF mesh is in its local space (see
// gltf_io/asset.h), which for KHR_mesh_quantization is the raw integer space;
// pictures place it by its first instance's world transform instead, so a
// glTF asset looks as it does in a viewer (y up).
#pragma once

#include "gltf_io/asset.h"
#include "host/mesh/mesh.h"

namespace meshwave::render {

// `loaded.mesh` transformed by `loaded.instances[0]` (unchanged when the mesh
// has no instance). A mirroring transform (negative determinant) also
// reverses each triangle, so triangles stay counter-clockwise seen from outside.
Mesh world_space_mesh(const io::LoadedMesh& loaded);

}  // namespace meshwave::render
