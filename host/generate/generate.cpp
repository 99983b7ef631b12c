#include "host/generate/generate.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <string>

#include "host/common/errors.h"

namespace meshwave::generate {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Uniform double in [0,1) from the raw 64-bit engine output (std::uniform_real_distribution
// is implementation-defined; this is the same everywhere).
double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

void require(bool ok, const std::string& what) {
  if (!ok) throw InputError("generate: " + what);
}

// Regular nx x ny grid; `place(s, t)` maps grid coordinates in [0,1]^2 to a position.
Mesh grid(uint32_t nx, uint32_t ny, const std::function<glm::dvec3(double, double)>& place) {
  Mesh mesh;
  mesh.positions.reserve(size_t(nx) * ny);
  for (uint32_t j = 0; j < ny; ++j)
    for (uint32_t i = 0; i < nx; ++i)
      mesh.positions.push_back(place(double(i) / (nx - 1), double(j) / (ny - 1)));
  mesh.triangles.reserve(size_t(nx - 1) * (ny - 1) * 2);
  for (uint32_t j = 0; j + 1 < ny; ++j)
    for (uint32_t i = 0; i + 1 < nx; ++i) {
      const uint32_t a = j * nx + i, b = a + 1, c = a + nx + 1, d = a + nx;
      mesh.triangles.push_back({a, b, c});
      mesh.triangles.push_back({a, c, d});
    }
  return mesh;
}

// Polar disc connectivity: a centre vertex (index 0) and `rings` rings, ring r (1-based) holding
// max(3, round(segments * r / rings)) vertices, so triangles are about equilateral. Consecutive
// rings are zipped by angle. `place(rho, theta)` maps the normalized radius rho in [0,1] and the
// angle to a position. Returns the mesh; ring_start[r] is the first index of ring r.
Mesh polar(uint32_t rings, uint32_t segments, const std::function<glm::dvec3(double, double)>& place,
           std::vector<uint32_t>* ring_start_out = nullptr, std::vector<uint32_t>* ring_count_out = nullptr) {
  require(rings >= 1, "a polar disc needs at least 1 ring");
  require(segments >= 3, "a polar disc needs at least 3 segments on its outer ring");
  Mesh mesh;
  std::vector<uint32_t> start(rings + 1), count(rings + 1);
  start[0] = 0;
  count[0] = 1;
  mesh.positions.push_back(place(0.0, 0.0));
  for (uint32_t r = 1; r <= rings; ++r) {
    count[r] = std::max<uint32_t>(3, uint32_t(std::lround(double(segments) * r / rings)));
    start[r] = uint32_t(mesh.positions.size());
    for (uint32_t k = 0; k < count[r]; ++k)
      mesh.positions.push_back(place(double(r) / rings, 2.0 * kPi * k / count[r]));
  }
  for (uint32_t k = 0; k < count[1]; ++k)
    mesh.triangles.push_back({0, start[1] + k, start[1] + (k + 1) % count[1]});
  for (uint32_t r = 2; r <= rings; ++r) {
    const uint32_t a = count[r - 1], b = count[r];
    auto A = [&](uint32_t i) { return start[r - 1] + i % a; };
    auto B = [&](uint32_t j) { return start[r] + j % b; };
    uint32_t i = 0, j = 0;
    while (i < a || j < b) {
      // Advance the ring whose next vertex comes first by angle (ties: the outer one).
      const bool take_outer = j < b && (i == a || uint64_t(j + 1) * a <= uint64_t(i + 1) * b);
      if (take_outer) {
        mesh.triangles.push_back({A(i), B(j), B(j + 1)});
        ++j;
      } else {
        mesh.triangles.push_back({A(i), B(j), A(i + 1)});
        ++i;
      }
    }
  }
  if (ring_start_out) *ring_start_out = start;
  if (ring_count_out) *ring_count_out = count;
  return mesh;
}

double signed_area_xy(const Mesh& m, const glm::uvec3& t) {
  const glm::dvec3 a = m.positions[t.x], b = m.positions[t.y], c = m.positions[t.z];
  return 0.5 * ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
}

}  // namespace

Mesh square_grid(uint32_t n) {
  require(n >= 2, "square_grid needs n >= 2, got " + std::to_string(n));
  return grid(n, n, [](double s, double t) { return glm::dvec3(s, t, 0.0); });
}

Mesh spherical_cap(uint32_t rings, uint32_t segments, double angle) {
  require(angle > 0.0 && angle < kPi, "spherical_cap angle must be in (0, pi)");
  return polar(rings, segments, [angle](double rho, double theta) {
    const double phi = rho * angle;
    return glm::dvec3(std::sin(phi) * std::cos(theta), std::sin(phi) * std::sin(theta), std::cos(phi));
  });
}

Mesh bump_disc(uint32_t rings, uint32_t segments, double height, double width) {
  require(width > 0.0, "bump_disc width must be > 0");
  return polar(rings, segments, [=](double rho, double theta) {
    return glm::dvec3(rho * std::cos(theta), rho * std::sin(theta),
                      height * std::exp(-rho * rho / (2.0 * width * width)));
  });
}

Mesh thin_strip(uint32_t nx, uint32_t ny, double length) {
  require(nx >= 2 && ny >= 2, "thin_strip needs nx, ny >= 2");
  require(length > 0.0, "thin_strip length must be > 0");
  return grid(nx, ny, [length](double s, double t) { return glm::dvec3(s * length, t, 0.0); });
}

Mesh sliver_disc(uint32_t rings, uint32_t segments, uint32_t slivers, uint64_t seed) {
  require(rings >= 2, "sliver_disc needs at least 2 rings");
  std::mt19937_64 rng(seed);
  std::vector<uint32_t> start, count;
  Mesh mesh = polar(
      rings, segments,
      [](double rho, double theta) { return glm::dvec3(rho * std::cos(theta), rho * std::sin(theta), 0); },
      &start, &count);
  // vertex -> incident triangles
  std::vector<std::vector<uint32_t>> incident(mesh.positions.size());
  for (uint32_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) incident[mesh.triangles[t][k]].push_back(t);
  auto ring_ok = [&](uint32_t v) {
    for (uint32_t t : incident[v])
      if (signed_area_xy(mesh, mesh.triangles[t]) <= 0.0) return false;
    return true;
  };
  // Jitter every interior vertex (not the centre, not the outer ring) by up to a quarter spacing.
  for (uint32_t r = 1; r < rings; ++r)
    for (uint32_t k = 0; k < count[r]; ++k) {
      const uint32_t v = start[r] + k;
      const glm::dvec3 old = mesh.positions[v];
      const double rho = double(r) / rings + (uniform01(rng) - 0.5) * 0.5 / rings;
      const double theta = 2.0 * kPi * (k + (uniform01(rng) - 0.5) * 0.5) / count[r];
      mesh.positions[v] = glm::dvec3(rho * std::cos(theta), rho * std::sin(theta), 0.0);
      if (!ring_ok(v)) mesh.positions[v] = old;
    }
  // Slivers: move a vertex to within 1% of the opposite edge of one of its triangles.
  const uint32_t interior_first = start[1], interior_end = start[rings];
  uint32_t made = 0;
  for (uint32_t attempt = 0; made < slivers && attempt < 100 * (slivers + 1); ++attempt) {
    const uint32_t v = interior_first + uint32_t(uniform01(rng) * (interior_end - interior_first));
    const glm::uvec3 tri = mesh.triangles[incident[v][uint32_t(uniform01(rng) * incident[v].size())]];
    uint32_t a = tri.x, b = tri.y;
    if (tri.x == v)
      a = tri.y, b = tri.z;
    else if (tri.y == v)
      a = tri.z, b = tri.x;
    const glm::dvec3 old = mesh.positions[v];
    const glm::dvec3 target = 0.5 * (mesh.positions[a] + mesh.positions[b]);
    mesh.positions[v] = old + 0.99 * (target - old);
    if (ring_ok(v))
      ++made;
    else
      mesh.positions[v] = old;
  }
  return mesh;
}

Mesh corner_refined_square(uint32_t n, double grading) {
  require(n >= 2, "corner_refined_square needs n >= 2");
  require(grading >= 1.0, "corner_refined_square grading must be >= 1");
  return grid(n, n, [grading](double s, double t) {
    return glm::dvec3(std::pow(s, grading), std::pow(t, grading), 0.0);
  });
}

Mesh bumpy_disc(uint32_t rings, uint32_t segments, uint32_t bumps, uint64_t seed, double amplitude) {
  std::mt19937_64 rng(seed);
  struct Bump {
    double x, y, width, height;
  };
  std::vector<Bump> list(bumps);
  for (Bump& b : list) {
    const double r = 0.7 * std::sqrt(uniform01(rng)), th = 2.0 * kPi * uniform01(rng);
    b = {r * std::cos(th), r * std::sin(th), 0.08 + 0.2 * uniform01(rng),
         amplitude * (2.0 * uniform01(rng) - 1.0)};
  }
  return polar(rings, segments, [&](double rho, double theta) {
    const double x = rho * std::cos(theta), y = rho * std::sin(theta);
    double z = 0.0;
    for (const Bump& b : list)
      z += b.height * std::exp(-((x - b.x) * (x - b.x) + (y - b.y) * (y - b.y)) / (2.0 * b.width * b.width));
    return glm::dvec3(x, y, z);
  });
}

}  // namespace meshwave::generate
