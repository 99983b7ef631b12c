// Closed, higher-genus and multi-part test meshes (generate.h, second part).
#include <algorithm>
#include <cmath>
#include <functional>
#include <glm/geometric.hpp>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>

#include "host/common/errors.h"
#include "host/generate/generate.h"

namespace meshwave::generate {
namespace {

constexpr double kPi = 3.14159265358979323846;

void require(bool ok, const std::string& what) {
  if (!ok) throw InputError(what);
}

// A grid of nu x nv vertices wrapped in u (and in v when wrap_v): quads split
// along one diagonal, CCW seen from the side `place` bulges to.
Mesh wrapped_grid(uint32_t nu, uint32_t nv, bool wrap_v,
                  const std::function<glm::dvec3(double, double)>& place) {
  Mesh mesh;
  const uint32_t rows = wrap_v ? nv : nv;
  for (uint32_t j = 0; j < rows; ++j)
    for (uint32_t i = 0; i < nu; ++i)
      mesh.positions.push_back(place(double(i) / nu, wrap_v ? double(j) / nv : double(j) / (nv - 1)));
  const uint32_t quads_v = wrap_v ? nv : nv - 1;
  for (uint32_t j = 0; j < quads_v; ++j)
    for (uint32_t i = 0; i < nu; ++i) {
      const uint32_t i1 = (i + 1) % nu, j1 = (j + 1) % nv;
      const uint32_t a = j * nu + i, b = j * nu + i1, c = j1 * nu + i1, d = j1 * nu + i;
      mesh.triangles.push_back({a, b, c});
      mesh.triangles.push_back({a, c, d});
    }
  return mesh;
}

// Removes unreferenced vertices.
Mesh compact(const Mesh& mesh) {
  Mesh out;
  std::vector<uint32_t> index(mesh.positions.size(), 0xffffffffu);
  for (const glm::uvec3& t : mesh.triangles) {
    glm::uvec3 r;
    for (int k = 0; k < 3; ++k) {
      if (index[t[k]] == 0xffffffffu)
        index[t[k]] = uint32_t(out.positions.size()), out.positions.push_back(mesh.positions[t[k]]);
      r[k] = index[t[k]];
    }
    out.triangles.push_back(r);
  }
  return out;
}

}  // namespace

Mesh uv_sphere(uint32_t rings, uint32_t segments, uint32_t bumps, uint64_t seed, double amplitude) {
  require(rings >= 2 && segments >= 3, "uv_sphere needs rings >= 2 and segments >= 3");
  std::mt19937_64 rng(seed);
  auto u01 = [](std::mt19937_64& engine) { return double(engine() >> 11) * 0x1.0p-53; };
  std::vector<std::tuple<glm::dvec3, double, double>> bump;  // centre direction, width, height
  for (uint32_t b = 0; b < bumps; ++b) {
    const double z = 2 * u01(rng) - 1, phi = 2 * kPi * u01(rng), r = std::sqrt(1 - z * z);
    bump.push_back({glm::dvec3(r * std::cos(phi), r * std::sin(phi), z), 0.15 + 0.25 * u01(rng),
                    amplitude * (u01(rng) < 0.5 ? -1.0 : 1.0) * (0.5 + u01(rng))});
  }
  auto place = [&](glm::dvec3 d) {
    double scale = 1.0;
    for (const auto& [c, w, h] : bump) {
      const double a = std::acos(std::clamp(glm::dot(c, d), -1.0, 1.0));
      scale += h * std::exp(-a * a / (2 * w * w));
    }
    return d * scale;
  };
  Mesh mesh;
  mesh.positions.push_back(place({0, 0, 1}));
  for (uint32_t r = 1; r <= rings; ++r) {
    const double theta = kPi * r / (rings + 1);
    for (uint32_t k = 0; k < segments; ++k) {
      const double phi = 2 * kPi * (k + 0.5 * (r % 2)) / segments;
      mesh.positions.push_back(
          place({std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)}));
    }
  }
  mesh.positions.push_back(place({0, 0, -1}));
  const uint32_t south = uint32_t(mesh.positions.size() - 1);
  auto at = [&](uint32_t r, uint32_t k) { return 1 + (r - 1) * segments + k % segments; };
  for (uint32_t k = 0; k < segments; ++k) mesh.triangles.push_back({0, at(1, k), at(1, k + 1)});
  for (uint32_t r = 1; r < rings; ++r)
    for (uint32_t k = 0; k < segments; ++k) {
      mesh.triangles.push_back({at(r, k), at(r + 1, k), at(r + 1, k + 1)});
      mesh.triangles.push_back({at(r, k), at(r + 1, k + 1), at(r, k + 1)});
    }
  for (uint32_t k = 0; k < segments; ++k) mesh.triangles.push_back({south, at(rings, k + 1), at(rings, k)});
  return mesh;
}

Mesh torus(uint32_t segments, uint32_t tube, double major, double minor, double ripple) {
  require(segments >= 3 && tube >= 3 && minor > 0 && major > minor,
          "torus needs segments, tube >= 3 and major > minor > 0");
  return wrapped_grid(segments, tube, true, [=](double s, double t) {
    const double u = 2 * kPi * s, v = 2 * kPi * t;
    const double r = minor * (1 + ripple * std::sin(5 * u) * std::sin(3 * v));
    return glm::dvec3((major + r * std::cos(v)) * std::cos(u), (major + r * std::cos(v)) * std::sin(u),
                      r * std::sin(v));
  });
}

Mesh annulus(uint32_t rings, uint32_t segments, double inner, double ripple) {
  require(rings >= 2 && segments >= 3 && inner > 0 && inner < 1,
          "annulus needs rings >= 2, segments >= 3, 0 < inner < 1");
  return wrapped_grid(segments, rings, false, [=](double s, double t) {
    const double a = 2 * kPi * s, r = inner + (1 - inner) * t;
    return glm::dvec3(r * std::cos(a), r * std::sin(a), ripple * std::sin(3 * a) * std::sin(kPi * t));
  });
}

Mesh pants(uint32_t rings, uint32_t segments, double hole_angle) {
  const Mesh sphere = uv_sphere(rings, segments);
  const glm::dvec3 holes[3] = {{0, 0, 1}, {1, 0, 0}, {-0.5, std::sqrt(3.0) / 2, 0}};
  Mesh cut;
  cut.positions = sphere.positions;
  for (const glm::uvec3& t : sphere.triangles) {
    const glm::dvec3 c =
        glm::normalize(sphere.positions[t.x] + sphere.positions[t.y] + sphere.positions[t.z]);
    bool keep = true;
    for (const glm::dvec3& h : holes)
      keep = keep && std::acos(std::clamp(glm::dot(c, h), -1.0, 1.0)) > hole_angle;
    if (keep) cut.triangles.push_back(t);
  }
  return compact(cut);
}

Mesh voxel_surface(uint32_t nx, uint32_t ny, uint32_t nz, const std::vector<char>& filled,
                   uint32_t subdivisions, uint32_t smoothing) {
  require(filled.size() == std::size_t(nx) * ny * nz && subdivisions >= 1, "voxel_surface: bad voxel grid");
  auto full = [&](int x, int y, int z) {
    return x >= 0 && y >= 0 && z >= 0 && x < int(nx) && y < int(ny) && z < int(nz) &&
           filled[std::size_t(x) + nx * (std::size_t(y) + ny * std::size_t(z))];
  };
  const int s = int(subdivisions);
  std::map<std::tuple<int, int, int>, uint32_t> index;
  Mesh mesh;
  auto vertex = [&](glm::ivec3 p) {
    auto [it, added] = index.try_emplace({p.x, p.y, p.z}, uint32_t(mesh.positions.size()));
    if (added) mesh.positions.push_back(glm::dvec3(p));
    return it->second;
  };
  // Outward normal n and face axes (a, b) with a x b = n.
  const glm::ivec3 dirs[6][3] = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
                                 {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}}, {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
                                 {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}}, {{0, 0, -1}, {0, 1, 0}, {1, 0, 0}}};
  for (int z = 0; z < int(nz); ++z)
    for (int y = 0; y < int(ny); ++y)
      for (int x = 0; x < int(nx); ++x) {
        if (!full(x, y, z)) continue;
        for (const auto& d : dirs) {
          const glm::ivec3 n = d[0], a = d[1], b = d[2];
          if (full(x + n.x, y + n.y, z + n.z)) continue;
          // The face's corner with the smallest a and b coordinates, in lattice units.
          glm::ivec3 origin = glm::ivec3(x, y, z) * s;
          if (n.x + n.y + n.z > 0) origin += n * s;
          for (int j = 0; j < s; ++j)
            for (int i = 0; i < s; ++i) {
              const uint32_t p00 = vertex(origin + a * i + b * j), p10 = vertex(origin + a * (i + 1) + b * j);
              const uint32_t p11 = vertex(origin + a * (i + 1) + b * (j + 1)),
                             p01 = vertex(origin + a * i + b * (j + 1));
              mesh.triangles.push_back({p00, p10, p11});
              mesh.triangles.push_back({p00, p11, p01});
            }
        }
      }
  const double scale = 1.0 / (double(std::max({nx, ny, nz})) * s);
  const glm::dvec3 centre = 0.5 * glm::dvec3(nx, ny, nz) * double(s);
  for (glm::dvec3& p : mesh.positions) p = (p - centre) * scale;
  if (smoothing > 0) {
    std::vector<std::vector<uint32_t>> ring(mesh.positions.size());
    for (const glm::uvec3& t : mesh.triangles)
      for (int k = 0; k < 3; ++k) ring[t[k]].push_back(t[(k + 1) % 3]);
    for (uint32_t it = 0; it < smoothing; ++it) {
      std::vector<glm::dvec3> next = mesh.positions;
      for (std::size_t v = 0; v < ring.size(); ++v) {
        glm::dvec3 mean(0);
        for (uint32_t w : ring[v]) mean += mesh.positions[w];
        next[v] = 0.5 * mesh.positions[v] + 0.5 * mean / double(ring[v].size());
      }
      mesh.positions = std::move(next);
    }
  }
  return mesh;
}

Mesh sharp_cube(uint32_t subdivisions) {
  return voxel_surface(1, 1, 1, {1}, subdivisions, 0);
}

Mesh double_torus(uint32_t subdivisions, uint32_t smoothing) {
  std::vector<char> filled(5 * 3, 1);
  filled[1 + 5 * 1] = 0;
  filled[3 + 5 * 1] = 0;
  return voxel_surface(5, 3, 1, filled, subdivisions, smoothing);
}

Mesh concatenate(const std::vector<Mesh>& meshes) {
  Mesh out;
  for (const Mesh& m : meshes) {
    const uint32_t offset = uint32_t(out.positions.size());
    out.positions.insert(out.positions.end(), m.positions.begin(), m.positions.end());
    for (const glm::uvec3& t : m.triangles) out.triangles.push_back(t + glm::uvec3(offset));
  }
  return out;
}

}  // namespace meshwave::generate
