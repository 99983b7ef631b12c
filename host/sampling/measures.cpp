#include "host/sampling/measures.h"

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "host/common/errors.h"

namespace meshwave::sampling {

std::vector<double> quad_density_of_areas(std::span<const double> quad_area, uint32_t n) {
  if (n < 2 || quad_area.size() != std::size_t(n - 1) * (n - 1))
    throw InputError("quad density: " + std::to_string(quad_area.size()) + " quad areas for a " +
                     std::to_string(n) + "^2 grid");
  double total = 0;
  for (double a : quad_area) total += a;
  std::vector<double> density(std::size_t(n) * n);
  const double scale = total / double(quad_area.size());
  for (uint32_t y = 0; y < n; ++y)
    for (uint32_t x = 0; x < n; ++x) {
      double area = 0, quads = 0;
      for (int cy = int(y) - 1; cy <= int(y); ++cy)
        for (int cx = int(x) - 1; cx <= int(x); ++cx) {
          if (cx < 0 || cy < 0 || cx >= int(n) - 1 || cy >= int(n) - 1) continue;
          area += quad_area[std::size_t(cy) * (n - 1) + cx];
          quads += 1;
        }
      density[std::size_t(y) * n + x] = quads / std::max(area, 1e-300) * scale;
    }
  return density;
}

double uniformity_of_areas(std::span<const double> quad_area, uint32_t n) {
  const std::vector<double> d = quad_density_of_areas(quad_area, n);
  double mean = 0;
  for (double x : d) mean += x;
  mean /= double(d.size());
  double sum = 0;
  for (double x : d) sum += std::abs(x - mean);
  return sum / double(d.size()) / mean;
}

namespace {

std::vector<double> chord_quad_areas(std::span<const glm::dvec3> v, uint32_t n) {
  if (n < 2 || v.size() != std::size_t(n) * n)
    throw InputError("quad density: " + std::to_string(v.size()) + " points for a " + std::to_string(n) +
                     "^2 grid");
  std::vector<double> quad_area(std::size_t(n - 1) * (n - 1));
  for (uint32_t y = 0; y + 1 < n; ++y)
    for (uint32_t x = 0; x + 1 < n; ++x) {
      const std::size_t a = std::size_t(y) * n + x, b = a + 1, c = a + n + 1, d = a + n;
      quad_area[std::size_t(y) * (n - 1) + x] = 0.5 * glm::length(glm::cross(v[c] - v[a], v[d] - v[b]));
    }
  return quad_area;
}

}  // namespace

std::vector<double> quad_density(std::span<const glm::dvec3> v, uint32_t n) {
  return quad_density_of_areas(chord_quad_areas(v, n), n);
}

double uniformity(std::span<const glm::dvec3> v, uint32_t n) {
  return uniformity_of_areas(chord_quad_areas(v, n), n);
}

double edge_cv(std::span<const glm::dvec3> v, uint32_t n) {
  double sum = 0, sum2 = 0, count = 0;
  auto add = [&](std::size_t a, std::size_t b) {
    const double l = glm::length(v[a] - v[b]);
    sum += l;
    sum2 += l * l;
    count += 1;
  };
  for (uint32_t y = 0; y < n; ++y)
    for (uint32_t x = 0; x < n; ++x) {
      const std::size_t i = std::size_t(y) * n + x;
      if (x + 1 < n) add(i, i + 1);
      if (y + 1 < n) add(i, i + n);
    }
  const double mean = sum / count;
  const double variance = std::max(0.0, sum2 / count - mean * mean);
  return mean > 0 ? std::sqrt(variance) / mean : 0.0;
}

uint64_t folded_cells(std::span<const glm::dvec2> u, uint32_t n) {
  uint64_t folded = 0;
  auto area = [&](std::size_t a, std::size_t b, std::size_t c) {
    return (u[b].x - u[a].x) * (u[c].y - u[a].y) - (u[b].y - u[a].y) * (u[c].x - u[a].x);
  };
  for (uint32_t y = 0; y + 1 < n; ++y)
    for (uint32_t x = 0; x + 1 < n; ++x) {
      const std::size_t a = std::size_t(y) * n + x, b = a + 1, c = a + n + 1, d = a + n;
      if (!(area(a, b, c) > 0)) ++folded;
      if (!(area(a, c, d) > 0)) ++folded;
    }
  return folded;
}

SamplingMeasures measure(const SampledSurface& surface, const SamplingGrid& grid, bool fidelity) {
  SamplingMeasures m;
  const uint32_t n = grid.resolution;
  m.uniformity = uniformity(grid.positions, n);
  m.edge_cv = edge_cv(grid.positions, n);
  m.folded_cells = folded_cells(grid.uv, n);
  if (!fidelity) return m;
  glm::dvec3 lo(1e300), hi(-1e300);
  for (const auto& p : surface.positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  const double diagonal = std::max(glm::length(hi - lo), 1e-300);
  double sum2 = 0, worst = 0, count = 0;
  auto add = [&](double d) {
    d /= diagonal;
    sum2 += d * d;
    worst = std::max(worst, d);
    count += 1;
  };
  // M's vertices located in R's triangulation.
  const std::vector<glm::uvec3> grid_triangles = grid.triangles();
  {
    const LocateIndex index = build_locate_index(grid.uv, grid_triangles);
    std::vector<glm::vec2> points(surface.uv.size());
    for (std::size_t i = 0; i < points.size(); ++i) points[i] = glm::vec2(surface.uv[i]);
    std::vector<Location> locations(points.size(), Location{kNoTriangle, 0, 0, 0});
    locate_cpu(locations, points, index, false);
    const std::vector<glm::dvec3> on_grid = gather(locations, grid_triangles, grid.positions);
    for (std::size_t i = 0; i < points.size(); ++i) add(glm::length(on_grid[i] - surface.positions[i]));
  }
  // Centroids of R's triangles located in M (walking from the triangle of their first sample).
  {
    const LocateIndex index = build_locate_index(surface.uv, surface.triangles);
    std::vector<glm::vec2> points(grid_triangles.size());
    std::vector<Location> locations(grid_triangles.size());
    for (std::size_t t = 0; t < grid_triangles.size(); ++t) {
      const glm::uvec3 tri = grid_triangles[t];
      points[t] = glm::vec2((grid.uv[tri[0]] + grid.uv[tri[1]] + grid.uv[tri[2]]) / 3.0);
      locations[t] = grid.locations[tri[0]];
    }
    locate_cpu(locations, points, index, true);
    const std::vector<glm::dvec3> on_mesh = gather(locations, surface.triangles, surface.positions);
    for (std::size_t t = 0; t < grid_triangles.size(); ++t) {
      const glm::uvec3 tri = grid_triangles[t];
      const glm::dvec3 on_r =
          (grid.positions[tri[0]] + grid.positions[tri[1]] + grid.positions[tri[2]]) / 3.0;
      add(glm::length(on_r - on_mesh[t]));
    }
  }
  m.fidelity_rms = std::sqrt(sum2 / std::max(1.0, count));
  m.fidelity_max = worst;
  return m;
}

}  // namespace meshwave::sampling
