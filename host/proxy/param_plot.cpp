#include "host/proxy/param_plot.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "host/param/parameterize.h"

namespace meshwave::proxy {

plot::Image draw_parameterization(std::span<const glm::dvec2> uv, std::span<const glm::uvec3> triangles,
                                  const Proxy* proxy, const ParamPlotOptions& options) {
  plot::Image image(options.size, options.size, plot::kWhite);
  const plot::UvFrame frame{options.size, 24};
  // Fainter edges when there are many, so dense meshes stay readable.
  const double density = std::sqrt(double(triangles.size())) / options.size;
  const double alpha = std::clamp(0.9 / (1.0 + 4.0 * density), 0.08, 0.9);
  int flipped = 0;
  for (const glm::uvec3& t : triangles) {
    if (param::signed_uv_area(uv, t) > 0.0) continue;
    ++flipped;
    image.fill_triangle(frame.px(uv[t.x].x), frame.py(uv[t.x].y), frame.px(uv[t.y].x), frame.py(uv[t.y].y),
                        frame.px(uv[t.z].x), frame.py(uv[t.z].y), plot::kRed);
  }
  // Each edge once: from the triangle that runs it from its lower to its higher vertex (in a
  // consistently oriented disc every interior edge has one such triangle; a boundary edge
  // that runs the other way lies on the square's outline, drawn below).
  for (const glm::uvec3& t : triangles)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = t[k], b = t[(k + 1) % 3];
      if (a > b) continue;
      image.line(frame.px(uv[a].x), frame.py(uv[a].y), frame.px(uv[b].x), frame.py(uv[b].y), plot::kGray,
                 alpha * 0.75);  // as two strokes of alpha * 0.5 blended
    }
  if (proxy) {
    for (const glm::uvec3& t : proxy->mesh.triangles)
      for (int k = 0; k < 3; ++k) {
        const glm::dvec2 a = proxy->uv[t[k]], b = proxy->uv[t[(k + 1) % 3]];
        image.line(frame.px(a.x), frame.py(a.y), frame.px(b.x), frame.py(b.y), plot::kBlue, 0.9);
      }
  }
  // Square outline and corner labels 0..3 at (0,0), (1,0), (1,1), (0,1).
  const glm::dvec2 corner[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int k = 0; k < 4; ++k) {
    const glm::dvec2 a = corner[k], b = corner[(k + 1) % 4];
    image.line(frame.px(a.x), frame.py(a.y), frame.px(b.x), frame.py(b.y), plot::kBlack, 1.0);
    image.text(int(frame.px(a.x)) + (a.x > 0.5 ? 4 : -14), int(frame.py(a.y)) + (a.y > 0.5 ? -16 : 4),
               std::to_string(k), plot::kBlack, 2);
  }
  std::string caption = std::to_string(uv.size()) + " V  " + std::to_string(triangles.size()) + " F";
  if (proxy) caption += "   PROXY " + std::to_string(proxy->mesh.positions.size()) + " V";
  if (flipped) caption += "   " + std::to_string(flipped) + " FLIPPED";
  image.text(frame.margin + 30, 4, caption, flipped ? plot::kRed : plot::kBlack, 2);
  return image;
}

}  // namespace meshwave::proxy
