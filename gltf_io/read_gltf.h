// Internal: the glTF 2.0 reader behind load_asset (gltf_io/asset.h).
#pragma once

#include <cstdint>
#include <span>

#include "gltf_io/asset.h"

namespace meshwave::io::gltf {

// Parses `bytes` (the whole .gltf or .glb file at asset.path; asset.format
// set), checks every reference, range and type, and fills asset.json,
// asset.buffers and asset.meshes (primitives decoded, instances set, not yet
// welded). Throws InputError / IoError with messages that start with the path.
void read_gltf(Asset& asset, std::span<const std::uint8_t> bytes);

}  // namespace meshwave::io::gltf
