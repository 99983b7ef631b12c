#include "host/render/world_mesh.h"

#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

namespace meshwave::render {

Mesh world_space_mesh(const io::LoadedMesh& loaded) {
  Mesh mesh = loaded.mesh;
  if (loaded.instances.empty()) return mesh;
  const glm::dmat4& m = loaded.instances.front();
  for (glm::dvec3& p : mesh.positions) p = glm::dvec3(m * glm::dvec4(p, 1.0));
  if (glm::determinant(glm::dmat3(m)) < 0.0)
    for (glm::uvec3& t : mesh.triangles) std::swap(t[1], t[2]);
  return mesh;
}

}  // namespace meshwave::render
