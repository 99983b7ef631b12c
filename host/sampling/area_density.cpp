#include "host/sampling/area_density.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <string>

#include "host/common/errors.h"

namespace meshwave::sampling {
namespace {

// Weights of the exact overlaps of `to` equal intervals with `from` equal intervals of [0, 1]:
// out[j] = sum_i w(i, j) in[i] / (1 / to) -> the mean of the piecewise-constant input over out interval j.
std::vector<std::vector<std::pair<uint32_t, double>>> box_weights(uint32_t from, uint32_t to) {
  std::vector<std::vector<std::pair<uint32_t, double>>> weights(to);
  for (uint32_t j = 0; j < to; ++j) {
    const double lo = double(j) / to, hi = double(j + 1) / to;
    const uint32_t i0 = std::min<uint32_t>(from - 1, uint32_t(std::floor(lo * from)));
    const uint32_t i1 = std::min<uint32_t>(from - 1, uint32_t(std::ceil(hi * from)));
    for (uint32_t i = i0; i <= i1; ++i) {
      const double overlap = std::min(hi, double(i + 1) / from) - std::max(lo, double(i) / from);
      if (overlap > 0) weights[j].push_back({i, overlap * to});
    }
  }
  return weights;
}

}  // namespace

AreaDensityRaster regular_grid_area_density(const LocateIndex& index,
                                            std::span<const glm::vec4> vertex_values, uint32_t n) {
  if (n < 2) throw InputError("area density: grid side " + std::to_string(n) + " is below 2");
  if (vertex_values.size() != index.vertex_count())
    throw InputError("area density: " + std::to_string(vertex_values.size()) + " vertex values for " +
                     std::to_string(index.vertex_count()) + " vertices");
  const std::size_t count = std::size_t(n) * n;
  std::vector<glm::vec2> u(count);
  for (uint32_t y = 0; y < n; ++y)
    for (uint32_t x = 0; x < n; ++x)
      u[std::size_t(y) * n + x] = glm::vec2(float(x) / float(n - 1), float(y) / float(n - 1));
  // Row by row, each walk starting where the previous sample was found.
  std::vector<Location> locations(count, Location{kNoTriangle, 0, 0, 0});
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t hint = i % n ? i - 1 : (i >= n ? i - n : i);
    if (hint != i) locations[i].triangle = locations[hint].triangle;
    locate_cpu(std::span<Location>(&locations[i], 1), std::span<const glm::vec2>(&u[i], 1), index, true);
  }
  std::vector<glm::vec4> v(count);
  gather_cpu(v, locations, index, vertex_values);
  AreaDensityRaster raster;
  raster.side = n - 1;
  raster.sigma.resize(std::size_t(n - 1) * (n - 1));
  const double cell_uv_area = 1.0 / (double(n - 1) * double(n - 1));
  for (uint32_t y = 0; y + 1 < n; ++y)
    for (uint32_t x = 0; x + 1 < n; ++x) {
      const std::size_t a = std::size_t(y) * n + x, b = a + 1, c = a + n + 1, d = a + n;
      const glm::dvec3 va(v[a]), vb(v[b]), vc(v[c]), vd(v[d]);
      const double area = 0.5 * glm::length(glm::cross(vc - va, vd - vb));
      raster.sigma[std::size_t(y) * (n - 1) + x] = float(area / cell_uv_area);
    }
  return raster;
}

AreaDensityRaster resample_area_density(const AreaDensityRaster& raster, uint32_t side) {
  if (side == 0 || raster.side == 0) throw InputError("area density: raster side 0");
  const uint32_t from = raster.side;
  const auto w = box_weights(from, side);
  std::vector<double> rows(std::size_t(from) * side, 0.0);  // from rows x side columns
  for (uint32_t y = 0; y < from; ++y)
    for (uint32_t x = 0; x < side; ++x) {
      double sum = 0;
      for (const auto& [i, weight] : w[x]) sum += weight * raster.sigma[std::size_t(y) * from + i];
      rows[std::size_t(y) * side + x] = sum;
    }
  AreaDensityRaster out;
  out.side = side;
  out.sigma.resize(std::size_t(side) * side);
  for (uint32_t y = 0; y < side; ++y)
    for (uint32_t x = 0; x < side; ++x) {
      double sum = 0;
      for (const auto& [i, weight] : w[y]) sum += weight * rows[std::size_t(i) * side + x];
      out.sigma[std::size_t(y) * side + x] = float(sum);
    }
  return out;
}

float sample_area_density(const AreaDensityRaster& raster, glm::vec2 uv) {
  const int side = int(raster.side);
  const float fx = std::clamp(uv.x * float(side) - 0.5f, 0.0f, float(side - 1));
  const float fy = std::clamp(uv.y * float(side) - 0.5f, 0.0f, float(side - 1));
  const int x0 = std::min(int(fx), std::max(side - 2, 0)), y0 = std::min(int(fy), std::max(side - 2, 0));
  const int x1 = std::min(x0 + 1, side - 1), y1 = std::min(y0 + 1, side - 1);
  const float tx = fx - float(x0), ty = fy - float(y0);
  const float* s = raster.sigma.data();
  const float a = s[y0 * side + x0], b = s[y0 * side + x1], c = s[y1 * side + x0], d = s[y1 * side + x1];
  return (a * (1.0f - tx) + b * tx) * (1.0f - ty) + (c * (1.0f - tx) + d * tx) * ty;
}

}  // namespace meshwave::sampling
