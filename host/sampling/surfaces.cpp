#include "host/sampling/surfaces.h"

#include <cmath>
#include <random>

#include "host/common/enum_names.h"
#include "host/common/errors.h"

namespace meshwave::sampling {
namespace {

double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

}  // namespace

TestSurface parse_test_surface(const std::string& name) {
  if (name == "bump") return TestSurface::bump;
  if (name == "cap") return TestSurface::cap;
  if (name == "corner-refined") return TestSurface::corner_refined;
  if (name == "strip") return TestSurface::strip;
  if (name == "bumpy") return TestSurface::bumpy;
  throw InputError("unknown test surface '" + name + "' (one of: bump, cap, corner-refined, strip, bumpy)");
}

const char* to_string(TestSurface surface) {
  static constexpr EnumName<TestSurface> kNames[] = {{TestSurface::bump, "bump"},
                                                     {TestSurface::cap, "cap"},
                                                     {TestSurface::corner_refined, "corner-refined"},
                                                     {TestSurface::strip, "strip"},
                                                     {TestSurface::bumpy, "bumpy"}};
  return name_of<TestSurface>(kNames, surface);
}

SampledSurface make_test_surface(TestSurface kind, uint32_t side, uint64_t seed, double jitter) {
  if (side < 3) throw InputError("test surface: side " + std::to_string(side) + " is below 3");
  std::mt19937_64 rng(seed);
  struct Bump {
    double x, y, width, height;
  };
  std::vector<Bump> bumps;
  if (kind == TestSurface::bumpy)
    for (int k = 0; k < 6; ++k)
      bumps.push_back({0.15 + 0.7 * uniform01(rng), 0.15 + 0.7 * uniform01(rng), 0.06 + 0.1 * uniform01(rng),
                       (uniform01(rng) - 0.5) * 0.4});
  SampledSurface s;
  const double h = 1.0 / double(side - 1);
  for (uint32_t j = 0; j < side; ++j)
    for (uint32_t i = 0; i < side; ++i) {
      double x = i * h, y = j * h;
      const bool interior = i > 0 && j > 0 && i + 1 < side && j + 1 < side;
      if (interior && kind != TestSurface::corner_refined) {
        x += (uniform01(rng) - 0.5) * jitter * h;
        y += (uniform01(rng) - 0.5) * jitter * h;
      }
      if (kind == TestSurface::corner_refined) {
        x = x * x * x;
        y = y * y * y;
      }
      s.uv.push_back({x, y});
      const double dx = x - 0.5, dy = y - 0.5, r2 = dx * dx + dy * dy;
      glm::dvec3 p(x, y, 0.0);
      switch (kind) {
        case TestSurface::bump:
          p.z = 0.5 * std::exp(-r2 / (2 * 0.06 * 0.06));
          break;
        case TestSurface::cap:
          p.z = std::sqrt(std::max(0.0, 0.72 * 0.72 - r2));
          break;
        case TestSurface::corner_refined:
          break;
        case TestSurface::strip:
          p.x = 8.0 * (std::exp(2.0 * x) - 1.0) / (std::exp(2.0) - 1.0);
          break;
        case TestSurface::bumpy:
          for (const Bump& b : bumps)
            p.z += b.height *
                   std::exp(-((x - b.x) * (x - b.x) + (y - b.y) * (y - b.y)) / (2 * b.width * b.width));
          break;
      }
      s.positions.push_back(p);
    }
  for (uint32_t j = 0; j + 1 < side; ++j)
    for (uint32_t i = 0; i + 1 < side; ++i) {
      const uint32_t a = j * side + i, b = a + 1, c = a + side + 1, d = a + side;
      if ((i + j) % 2 == 0) {
        s.triangles.push_back({a, b, c});
        s.triangles.push_back({a, c, d});
      } else {
        s.triangles.push_back({a, b, d});
        s.triangles.push_back({b, c, d});
      }
    }
  return s;
}

std::vector<glm::vec2> jittered_sampling_grid(uint32_t n, uint32_t seed, float jitter) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> offset(-jitter, jitter);
  std::vector<glm::vec2> u(std::size_t(n) * n);
  const float h = 1.0f / float(n - 1);
  for (uint32_t y = 0; y < n; ++y)
    for (uint32_t x = 0; x < n; ++x) {
      glm::vec2 p(x * h, y * h);
      if (x > 0 && x + 1 < n) p.x += offset(rng) * h;
      if (y > 0 && y + 1 < n) p.y += offset(rng) * h;
      u[std::size_t(y) * n + x] = p;
    }
  return u;
}

}  // namespace meshwave::sampling
