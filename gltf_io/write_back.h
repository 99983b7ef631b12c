// New welded positions back onto a mesh's own vertices (DESIGN.md "The
// pipeline", last arrow): every original vertex x_k welded into w moves as w
// moved, x_k + (new_w - old_w), which is exactly new_w when x_k is the welded
// position (exact welding writes new_w bit for bit); a vertex no triangle
// uses keeps its position. Shared by the writer (gltf_io/write.h) and the
// library's vertex arrays (include/meshwave/meshwave.h).
#pragma once

#include <cstddef>
#include <glm/vec3.hpp>
#include <vector>

#include "gltf_io/asset.h"

namespace meshwave::io {

// The new positions of primitive `primitive`'s vertices of `lm`, given one
// new position per welded vertex.
inline std::vector<glm::dvec3> moved_primitive_positions(const LoadedMesh& lm, std::size_t primitive,
                                                         const std::vector<glm::dvec3>& welded) {
  const PrimitiveInfo& info = lm.primitives[primitive];
  std::vector<glm::dvec3> out(info.positions.size());
  for (std::size_t v = 0; v < info.positions.size(); ++v) {
    const std::uint32_t w = lm.source.welded_of[primitive][v];
    const glm::dvec3 x = info.positions[v];
    if (w == kUnreferencedVertex) {
      out[v] = x;
      continue;
    }
    const glm::dvec3 old = lm.mesh.positions[w];
    out[v] = (x == old) ? welded[w] : x + (welded[w] - old);
  }
  return out;
}

}  // namespace meshwave::io
