// Internal: the OFF, OBJ and PLY readers behind load_asset (gltf_io/asset.h):
// meshwave's own bounded readers, with OpenMesh's importer building the mesh
// (so faces are kept or dropped as OpenMesh's readers did).
#pragma once

#include "gltf_io/asset.h"

namespace meshwave::io {

// Reads the OFF, OBJ or PLY file at asset.path (asset.format set) into one
// LoadedMesh of one primitive: the file's vertices in its order and number,
// its faces as triangles (instances set, not yet welded). Throws InputError /
// IoError with messages that start with the path.
void read_off_obj_ply(Asset& asset);

}  // namespace meshwave::io
