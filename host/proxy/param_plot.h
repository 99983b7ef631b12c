// The picture `meshwave prepare` writes as DIR/param.png: the mesh's uv triangulation
// (P, thin gray edges) with the proxy's edges (P_i, blue) over it, flipped uv triangles
// filled red, and the four corners marked. Drawn with the shared raster (host/plot).
#pragma once

#include <glm/vec2.hpp>
#include <span>

#include "host/mesh/mesh.h"
#include "host/plot/image.h"
#include "host/proxy/proxy.h"

namespace meshwave::proxy {

struct ParamPlotOptions {
  int size = 1024;  // width and height in pixels
};

// Draws the uv triangulation `triangles` over `uv`, then the proxy's edges, into a new image.
plot::Image draw_parameterization(std::span<const glm::dvec2> uv, std::span<const glm::uvec3> triangles,
                                  const Proxy* proxy, const ParamPlotOptions& options = {});

}  // namespace meshwave::proxy
