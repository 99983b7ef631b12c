#include "host/sampling/equalize.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <complex>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <numbers>
#include <sstream>

#include "host/common/errors.h"
#include "host/common/parallel.h"
#include "host/common/progress.h"
#include "host/common/timings.h"
#include "host/sampling/fold_guard.h"
#include "host/sampling/measures.h"

namespace meshwave::sampling {
namespace {

using Complex = std::complex<double>;

// Radix-2 complex FFT of one size with precomputed twiddles; inverse without the 1/n scale.
class Fft {
 public:
  explicit Fft(std::size_t n) : n_(n), twiddle_(n / 2) {
    for (std::size_t k = 0; k < n / 2; ++k) {
      const double angle = -2 * std::numbers::pi * double(k) / double(n);
      twiddle_[k] = Complex(std::cos(angle), std::sin(angle));
    }
  }
  void run(Complex* a, bool inverse) const {
    for (std::size_t i = 1, j = 0; i < n_; ++i) {
      std::size_t bit = n_ >> 1;
      for (; j & bit; bit >>= 1) j ^= bit;
      j ^= bit;
      if (i < j) std::swap(a[i], a[j]);
    }
    for (std::size_t len = 2; len <= n_; len <<= 1) {
      const std::size_t half = len / 2, stride = n_ / len;
      for (std::size_t i = 0; i < n_; i += len)
        for (std::size_t j = 0; j < half; ++j) {
          const Complex w = inverse ? std::conj(twiddle_[j * stride]) : twiddle_[j * stride];
          const Complex x = a[i + j], y = a[i + j + half] * w;
          a[i + j] = x + y;
          a[i + j + half] = x - y;
        }
    }
  }

 private:
  std::size_t n_;
  std::vector<Complex> twiddle_;
};

// DCT-II of length r, X_k = sum_n x_n cos(pi (n + 1/2) k / r), and its inverse, two real lines
// at a time through one r-point complex FFT (Makhoul 1980).
class Dct {
 public:
  explicit Dct(std::size_t r) : r_(r), fft_(r), shift_(r) {
    for (std::size_t k = 0; k < r; ++k) {
      const double angle = -std::numbers::pi * double(k) / double(2 * r);
      shift_[k] = Complex(std::cos(angle), std::sin(angle));
    }
  }
  // In place on lines a and b (b may be null).
  void forward(double* a, double* b, std::vector<Complex>& z) const {
    z.resize(r_);
    for (std::size_t i = 0; i < r_ / 2; ++i) {
      z[i] = Complex(a[2 * i], b ? b[2 * i] : 0.0);
      z[r_ - 1 - i] = Complex(a[2 * i + 1], b ? b[2 * i + 1] : 0.0);
    }
    fft_.run(z.data(), false);
    for (std::size_t k = 0; k < r_; ++k) {
      const Complex zk = z[k], zm = std::conj(z[(r_ - k) % r_]);
      const Complex va = 0.5 * (zk + zm), vb = Complex(0, -0.5) * (zk - zm);
      a[k] = (shift_[k] * va).real();
      if (b) b[k] = (shift_[k] * vb).real();
    }
  }
  void inverse(double* a, double* b, std::vector<Complex>& z) const {
    z.resize(r_);
    for (std::size_t k = 0; k < r_; ++k) {
      const double ak = a[k], am = k ? a[r_ - k] : 0.0;
      const double bk = b ? b[k] : 0.0, bm = b && k ? b[r_ - k] : 0.0;
      const Complex va = std::conj(shift_[k]) * Complex(ak, -am);
      const Complex vb = std::conj(shift_[k]) * Complex(bk, -bm);
      z[k] = va + Complex(0, 1) * vb;
    }
    fft_.run(z.data(), true);
    const double scale = 1.0 / double(r_);
    for (std::size_t i = 0; i < r_ / 2; ++i) {
      a[2 * i] = z[i].real() * scale;
      a[2 * i + 1] = z[r_ - 1 - i].real() * scale;
      if (b) {
        b[2 * i] = z[i].imag() * scale;
        b[2 * i + 1] = z[r_ - 1 - i].imag() * scale;
      }
    }
  }

 private:
  std::size_t r_;
  Fft fft_;
  std::vector<Complex> shift_;
};

// The 2D transform: rows in pairs, then columns in pairs (through a transposed copy).
void transform_2d(std::span<double> a, uint32_t r, const Dct& dct, bool inverse) {
  auto lines = [&](std::span<double> data) {
    parallel_for(
        r / 2,
        [&](std::size_t begin, std::size_t end) {
          std::vector<Complex> z;
          for (std::size_t pair = begin; pair < end; ++pair) {
            double* first = data.data() + 2 * pair * r;
            if (inverse)
              dct.inverse(first, first + r, z);
            else
              dct.forward(first, first + r, z);
          }
        },
        16);
  };
  lines(a);
  std::vector<double> transposed(a.size());
  for (uint32_t y = 0; y < r; ++y)
    for (uint32_t x = 0; x < r; ++x) transposed[std::size_t(x) * r + y] = a[std::size_t(y) * r + x];
  lines(transposed);
  for (uint32_t y = 0; y < r; ++y)
    for (uint32_t x = 0; x < r; ++x) a[std::size_t(y) * r + x] = transposed[std::size_t(x) * r + y];
}

// 1D overlaps of r equal raster cells with m equal lattice cells over [0, 1]: for raster
// cell k, the lattice cells it meets and the fraction of the raster cell each covers.
struct Overlap {
  std::vector<uint32_t> start;  // r + 1 offsets
  std::vector<uint32_t> cell;
  std::vector<double> weight;
};

Overlap overlaps(uint32_t r, uint32_t m) {
  Overlap o;
  o.start.push_back(0);
  for (uint32_t k = 0; k < r; ++k) {
    const double lo = double(k) / r, hi = double(k + 1) / r;
    for (uint32_t i = std::min<uint32_t>(uint32_t(lo * m), m - 1); i < m && double(i) / m < hi; ++i) {
      const double a = std::max(lo, double(i) / m), b = std::min(hi, double(i + 1) / m);
      if (b <= a) continue;
      o.cell.push_back(i);
      o.weight.push_back((b - a) * r);
    }
    o.start.push_back(uint32_t(o.cell.size()));
  }
  return o;
}

// 3D chord-quad areas of the (n-1)^2 cells of an n x n grid of points.
std::vector<double> quad_areas(std::span<const glm::vec4> v, uint32_t n) {
  std::vector<double> area(std::size_t(n - 1) * (n - 1));
  for (uint32_t y = 0; y + 1 < n; ++y)
    for (uint32_t x = 0; x + 1 < n; ++x) {
      const std::size_t a = std::size_t(y) * n + x, b = a + 1, c = a + n + 1, d = a + n;
      const glm::dvec3 ac = glm::dvec3(v[c]) - glm::dvec3(v[a]), bd = glm::dvec3(v[d]) - glm::dvec3(v[b]);
      area[std::size_t(y) * (n - 1) + x] = 0.5 * glm::length(glm::cross(ac, bd));
    }
  return area;
}

// mean |log(a / mean a)| over the cells: the spread of g on a log scale, the same for the
// cells' areas and for their density (1 / area), so that neither a few tiny nor a few huge
// cells dominate it.
double log_spread(std::span<const double> area) {
  double mean = 0;
  for (double a : area) mean += a;
  mean /= double(area.size());
  if (!(mean > 0)) return 0;
  double sum = 0;
  for (double a : area) sum += std::abs(std::log(std::max(a / mean, 1e-12)));
  return sum / double(area.size());
}

// The map of an n x n node grid (piecewise linear over its triangles) at p in [0,1]^2.
glm::dvec2 map_point(std::span<const glm::vec2> u, uint32_t n, glm::dvec2 p) {
  const double side = double(n - 1);
  const glm::dvec2 e = glm::clamp(p, 0.0, 1.0) * side;
  const uint32_t cx = std::min<uint32_t>(uint32_t(e.x), n - 2), cy = std::min<uint32_t>(uint32_t(e.y), n - 2);
  const double s = e.x - cx, t = e.y - cy;
  const std::size_t a = std::size_t(cy) * n + cx, b = a + 1, c = a + n + 1, d = a + n;
  const glm::dvec2 ua(u[a]), ub(u[b]), uc(u[c]), ud(u[d]);
  return s >= t ? ua + s * (ub - ua) + t * (uc - ub) : ua + s * (uc - ud) + t * (ud - ua);
}

// Node (x, y) of an m-side grid at uv q, kept exactly on its side of the square.
glm::vec2 on_square(glm::dvec2 q, uint32_t x, uint32_t y, uint32_t m) {
  if (x == 0) q.x = 0;
  if (x == m - 1) q.x = 1;
  if (y == 0) q.y = 0;
  if (y == m - 1) q.y = 1;
  return glm::vec2(glm::clamp(q, 0.0, 1.0));
}

// The map of an n x n node grid at the m x m lattice xi = (i, j) / (m - 1).
void map_lattice(std::span<glm::vec2> out, std::span<const glm::vec2> u, uint32_t n, uint32_t m) {
  const double side = double(m - 1);
  parallel_for(
      m,
      [&](std::size_t begin, std::size_t end) {
        for (uint32_t y = uint32_t(begin); y < end; ++y)
          for (uint32_t x = 0; x < m; ++x)
            out[std::size_t(y) * m + x] = on_square(map_point(u, n, glm::dvec2(x / side, y / side)), x, y, m);
      },
      64);
}

bool folds(std::span<const glm::vec2> u, uint32_t n) {
  auto area = [&](std::size_t a, std::size_t b, std::size_t c) {
    const glm::dvec2 pa(u[a]), pb(u[b]), pc(u[c]);
    return (pb.x - pa.x) * (pc.y - pa.y) - (pb.y - pa.y) * (pc.x - pa.x);
  };
  for (uint32_t y = 0; y + 1 < n; ++y)
    for (uint32_t x = 0; x + 1 < n; ++x) {
      const std::size_t a = std::size_t(y) * n + x, b = a + 1, c = a + n + 1, d = a + n;
      if (!(area(a, b, c) > 0) || !(area(a, c, d) > 0)) return true;
    }
  return false;
}

// Signed uv areas (x2) of the grid's triangles: cell (x, y) holds (a, b, c) at 2 (y (n-1) + x)
// and (a, c, d) after it, a = (x, y), b = a + 1, c = a + n + 1, d = a + n.
std::vector<double> triangle_areas(std::span<const glm::vec2> u, uint32_t n) {
  std::vector<double> out(2 * std::size_t(n - 1) * (n - 1));
  for (uint32_t y = 0; y + 1 < n; ++y)
    for (uint32_t x = 0; x + 1 < n; ++x) {
      const std::size_t a = std::size_t(y) * n + x, b = a + 1, c = a + n + 1, d = a + n;
      const std::size_t t = 2 * (std::size_t(y) * (n - 1) + x);
      const glm::dvec2 pa(u[a]), pb(u[b]), pc(u[c]), pd(u[d]);
      out[t] = (pb.x - pa.x) * (pc.y - pa.y) - (pb.y - pa.y) * (pc.x - pa.x);
      out[t + 1] = (pc.x - pa.x) * (pd.y - pa.y) - (pc.y - pa.y) * (pd.x - pa.x);
    }
  return out;
}

// Moves the grid `u` (fold-free) toward `target`, node by node in colour order ((x + y) mod 3:
// no triangle has two nodes of one colour, so each check sees its triangles as they will be),
// each step halved up to max_halvings times while one of the node's 6 triangles would keep less
// than `keep` of its area in `floor_area` (the grid's before the round), else not taken; at most
// `passes` passes, until nothing moves. Corners stay.
void move_toward_guarded(std::span<glm::vec2> u, std::span<const glm::vec2> target, uint32_t n,
                         std::span<const double> floor_area, double keep, uint32_t max_halvings,
                         uint32_t passes) {
  const int last = int(n) - 1;
  auto ok = [&](int x, int y, glm::dvec2 p) {
    auto area = [&](glm::dvec2 pa, glm::dvec2 pb, glm::dvec2 pc) {
      return (pb.x - pa.x) * (pc.y - pa.y) - (pb.y - pa.y) * (pc.x - pa.x);
    };
    auto at = [&](int xx, int yy, bool self) { return self ? p : glm::dvec2(u[std::size_t(yy) * n + xx]); };
    for (int cy = y - 1; cy <= y; ++cy)
      for (int cx = x - 1; cx <= x; ++cx) {
        if (cx < 0 || cy < 0 || cx >= last || cy >= last) continue;
        const std::size_t t = 2 * (std::size_t(cy) * (n - 1) + cx);
        const bool is_a = cx == x && cy == y, is_b = cx + 1 == x && cy == y;
        const bool is_c = cx + 1 == x && cy + 1 == y, is_d = cx == x && cy + 1 == y;
        const glm::dvec2 pa = at(cx, cy, is_a), pb = at(cx + 1, cy, is_b), pc = at(cx + 1, cy + 1, is_c),
                         pd = at(cx, cy + 1, is_d);
        if ((is_a || is_b || is_c) && !(area(pa, pb, pc) > keep * floor_area[t])) return false;
        if ((is_a || is_c || is_d) && !(area(pa, pc, pd) > keep * floor_area[t + 1])) return false;
      }
    return true;
  };
  for (uint32_t pass = 0; pass < passes; ++pass) {
    bool moved = false;
    for (uint32_t colour = 0; colour < 3; ++colour)
      for (uint32_t i = 0; i < n * n; ++i) {
        const int x = int(i % n), y = int(i / n);
        if (uint32_t(x + y) % 3u != colour || ((x == 0 || x == last) && (y == 0 || y == last))) continue;
        if (u[i] == target[i]) continue;
        glm::dvec2 step = glm::dvec2(target[i]) - glm::dvec2(u[i]);
        for (uint32_t h = 0; h <= max_halvings; ++h, step *= 0.5) {
          const glm::vec2 candidate = h == 0 ? target[i] : glm::vec2(glm::dvec2(u[i]) + step);
          if (candidate != u[i] && ok(x, y, glm::dvec2(candidate))) {
            u[i] = candidate;
            moved = true;
            break;
          }
        }
      }
    if (!moved) break;
  }
}

// d|n|/dv for the chord quad (a, b, c, d) with n = (v_c - v_a) x (v_d - v_b), at corner k
// (0 = a, 1 = b, 2 = c, 3 = d): the area's gradient is half of it.
glm::dvec3 quad_area_gradient(const glm::dvec3& va, const glm::dvec3& vb, const glm::dvec3& vc,
                              const glm::dvec3& vd, int corner) {
  const glm::dvec3 f = vc - va, e = vd - vb, normal = glm::cross(f, e);
  const double length = glm::length(normal);
  if (!(length > 0)) return glm::dvec3(0.0);
  const glm::dvec3 unit = normal / length;
  switch (corner) {
    case 0:
      return 0.5 * glm::cross(unit, e);
    case 1:
      return -0.5 * glm::cross(unit, f);
    case 2:
      return 0.5 * glm::cross(e, unit);
    default:
      return 0.5 * glm::cross(unit, f);
  }
}

}  // namespace

double smooth_areas(std::span<glm::vec2> u, std::span<Location> locations, std::span<glm::vec4> points,
                    const SurfaceData& surface, uint32_t n, uint32_t sweeps, double lambda,
                    uint32_t max_halvings) {
  const uint32_t cells = n - 1;
  std::vector<double> area = quad_areas(points, n);
  const auto& tri = surface.index.triangles;
  for (uint32_t sweep = 0; sweep < sweeps; ++sweep) {
    double mean = 0;
    for (double a : area) mean += a;
    mean /= double(area.size());
    for (uint32_t y = 0; y < n; ++y)
      for (uint32_t x = 0; x < n; ++x) {
        const bool x_border = x == 0 || x == n - 1, y_border = y == 0 || y == n - 1;
        if (x_border && y_border) continue;
        const std::size_t i = std::size_t(y) * n + x;
        const Location l = locations[i];
        if (l.triangle == kNoTriangle) continue;
        // The surface's Jacobian dS/du in the triangle that holds the sample.
        const std::size_t t = 3 * std::size_t(l.triangle);
        const glm::dvec2 p0(surface.index.uv[tri[t]]);
        const glm::dvec2 e1 = glm::dvec2(surface.index.uv[tri[t + 1]]) - p0;
        const glm::dvec2 e2 = glm::dvec2(surface.index.uv[tri[t + 2]]) - p0;
        const glm::dvec3 q0(surface.vertex_values[tri[t]]);
        const glm::dvec3 f1 = glm::dvec3(surface.vertex_values[tri[t + 1]]) - q0;
        const glm::dvec3 f2 = glm::dvec3(surface.vertex_values[tri[t + 2]]) - q0;
        const double det = e1.x * e2.y - e1.y * e2.x;
        if (!(det > 0)) continue;
        const glm::dvec3 ju = (f1 * e2.y - f2 * e1.y) / det, jv = (f2 * e1.x - f1 * e2.x) / det;
        // Gauss-Newton on sum over the 4 quads of (A_q - mean)^2, the node's uv as unknowns.
        double h00 = 0, h01 = 0, h11 = 0, b0 = 0, b1 = 0;
        for (int cy = int(y) - 1; cy <= int(y); ++cy)
          for (int cx = int(x) - 1; cx <= int(x); ++cx) {
            if (cx < 0 || cy < 0 || cx >= int(cells) || cy >= int(cells)) continue;
            const std::size_t a = std::size_t(cy) * n + cx, b = a + 1, c = a + n + 1, d = a + n;
            const int corner = i == a ? 0 : i == b ? 1 : i == c ? 2 : 3;
            const glm::dvec3 g = quad_area_gradient(glm::dvec3(points[a]), glm::dvec3(points[b]),
                                                    glm::dvec3(points[c]), glm::dvec3(points[d]), corner);
            const double gu = glm::dot(g, ju), gv = glm::dot(g, jv);
            const double r = area[std::size_t(cy) * cells + cx] - mean;
            h00 += gu * gu;
            h01 += gu * gv;
            h11 += gv * gv;
            b0 += gu * r;
            b1 += gv * r;
          }
        if (x_border) h01 = 0, b0 = 0, h00 = 1;  // along its side only
        if (y_border) h01 = 0, b1 = 0, h11 = 1;
        const double mu = 1e-3 * (h00 + h11) + 1e-300;
        const double d00 = h00 + mu, d11 = h11 + mu, determinant = d00 * d11 - h01 * h01;
        if (!(determinant > 0)) continue;
        glm::dvec2 step(-(d11 * b0 - h01 * b1) / determinant, -(d00 * b1 - h01 * b0) / determinant);
        step *= lambda;
        // No more than a third of the distance to the nearest axis neighbour.
        double reach = 1e30;
        if (x > 0) reach = std::min(reach, double(glm::length(u[i] - u[i - 1])));
        if (x + 1 < n) reach = std::min(reach, double(glm::length(u[i] - u[i + 1])));
        if (y > 0) reach = std::min(reach, double(glm::length(u[i] - u[i - n])));
        if (y + 1 < n) reach = std::min(reach, double(glm::length(u[i] - u[i + n])));
        const double length = glm::length(step);
        if (length > reach / 3) step *= reach / 3 / length;
        if (x_border) step.x = 0;
        if (y_border) step.y = 0;
        const glm::vec2 accepted = guarded_position(u, n, uint32_t(i), glm::vec2(step), max_halvings);
        if (accepted == u[i]) continue;
        u[i] = accepted;
        locations[i] = locate_one(surface.index, accepted, l.triangle, true);
        gather_cpu(points.subspan(i, 1), std::span<const Location>(&locations[i], 1), surface.index,
                   surface.vertex_values);
        for (int cy = int(y) - 1; cy <= int(y); ++cy)
          for (int cx = int(x) - 1; cx <= int(x); ++cx) {
            if (cx < 0 || cy < 0 || cx >= int(cells) || cy >= int(cells)) continue;
            const std::size_t a = std::size_t(cy) * n + cx, b = a + 1, c = a + n + 1, d = a + n;
            const glm::dvec3 ac = glm::dvec3(points[c]) - glm::dvec3(points[a]);
            const glm::dvec3 bd = glm::dvec3(points[d]) - glm::dvec3(points[b]);
            area[std::size_t(cy) * cells + cx] = 0.5 * glm::length(glm::cross(ac, bd));
          }
      }
  }
  return uniformity_of_areas(area, n);
}

uint32_t EqualizeResult::rounds() const {
  uint32_t total = 0;
  for (const EqualizeLevel& level : levels) total += level.rounds;
  return total;
}

glm::dvec2 FlowField::gradient_at(glm::dvec2 p) const {
  const double fx = std::clamp(p.x * r, 0.0, double(r)), fy = std::clamp(p.y * r, 0.0, double(r));
  const uint32_t kx = std::min<uint32_t>(uint32_t(fx), r - 1), ky = std::min<uint32_t>(uint32_t(fy), r - 1);
  const double tx = fx - kx, ty = fy - ky;
  const std::size_t a = std::size_t(ky) * (r + 1) + kx;
  return (gradient[a] * (1 - tx) + gradient[a + 1] * tx) * (1 - ty) +
         (gradient[a + r + 1] * (1 - tx) + gradient[a + r + 2] * tx) * ty;
}

double FlowField::g_at(glm::dvec2 p) const {
  const double fx = std::clamp(p.x * r - 0.5, 0.0, double(r - 1));
  const double fy = std::clamp(p.y * r - 0.5, 0.0, double(r - 1));
  const uint32_t kx = std::min<uint32_t>(uint32_t(fx), r - 2), ky = std::min<uint32_t>(uint32_t(fy), r - 2);
  const double tx = fx - kx, ty = fy - ky;
  const std::size_t a = std::size_t(ky) * r + kx;
  return (g[a] * (1 - tx) + g[a + 1] * tx) * (1 - ty) + (g[a + r] * (1 - tx) + g[a + r + 1] * tx) * ty;
}

void solve_neumann_poisson(std::span<double> out, std::span<const double> rhs, uint32_t r) {
  if (r < 2 || (r & (r - 1)) != 0 || rhs.size() != std::size_t(r) * r || out.size() != rhs.size())
    throw InputError("poisson: an r x r raster with r a power of two >= 2, got " +
                     std::to_string(rhs.size()) + " values for r = " + std::to_string(r));
  std::copy(rhs.begin(), rhs.end(), out.begin());
  const Dct dct(r);
  transform_2d(out, r, dct, false);
  const double h2 = 1.0 / (double(r) * r);
  std::vector<double> eigen(r);
  for (uint32_t k = 0; k < r; ++k) eigen[k] = 2 * std::cos(std::numbers::pi * k / r) - 2;
  for (uint32_t l = 0; l < r; ++l)
    for (uint32_t k = 0; k < r; ++k) {
      double& value = out[std::size_t(l) * r + k];
      value = (k == 0 && l == 0) ? 0.0 : value * h2 / (eigen[k] + eigen[l]);
    }
  transform_2d(out, r, dct, true);
}

FlowField flow_field(std::span<const double> area, uint32_t m, uint32_t r, double clip) {
  const uint32_t cells = m - 1;
  assert(area.size() == std::size_t(cells) * cells);
  double mean = 0;
  for (double a : area) mean += a;
  mean = std::max(mean / double(area.size()), 1e-300);
  // g on the raster: the exact box average of the piecewise constant a / mean(a).
  const Overlap o = overlaps(r, cells);
  FlowField field;
  field.r = r;
  field.g.assign(std::size_t(r) * r, 0.0);
  parallel_for(
      r,
      [&](std::size_t begin, std::size_t end) {
        for (uint32_t l = uint32_t(begin); l < end; ++l)
          for (uint32_t k = 0; k < r; ++k) {
            double sum = 0;
            for (uint32_t j = o.start[l]; j < o.start[l + 1]; ++j)
              for (uint32_t i = o.start[k]; i < o.start[k + 1]; ++i)
                sum += o.weight[j] * o.weight[i] * area[std::size_t(o.cell[j]) * cells + o.cell[i]];
            field.g[std::size_t(l) * r + k] = sum / mean;
          }
      },
      16);
  // One round moves the density by a bounded factor: where the surface is stretched
  // thousands of times (a cut closed surface), the full map in one round folds. g is clipped to
  // [1/clip, clip], and the side of 1 with the larger total excess is scaled down to the other's,
  // so that the field h keeps mean 1 and lies between 1 and g everywhere. The round's map Psi
  // gives the new density g(Psi) / h(Psi): every cell moves towards 1, none past it. (Clipping
  // and renormalizing instead moves the mean of the clipped field below 1 when a few cells hold
  // most of the area, and every cell with g between that mean and 1 is then shrunk, away from 1:
  // on a cap of 0.98 pi even a clip of 1.3 raised the criterion.)
  if (clip > 1) {
    double above = 0, below = 0;
    for (double g : field.g) {
      const double clipped = std::clamp(g, 1 / clip, clip);
      if (clipped > 1)
        above += clipped - 1;
      else
        below += 1 - clipped;
    }
    const double scale_above = above > below ? below / above : 1.0;
    const double scale_below = below > above ? above / below : 1.0;
    for (double& g : field.g) {
      const double clipped = std::clamp(g, 1 / clip, clip);
      g = clipped > 1 ? 1 + (clipped - 1) * scale_above : 1 - (1 - clipped) * scale_below;
    }
  }
  std::vector<double> psi(field.g.size());
  solve_neumann_poisson(psi, field.g, r);
  // Gradient at the nodes: central differences of the cell values, zero normal component on
  // the border (Neumann).
  field.gradient.assign(std::size_t(r + 1) * (r + 1), glm::dvec2(0.0));
  for (uint32_t l = 0; l <= r; ++l)
    for (uint32_t k = 0; k <= r; ++k) {
      glm::dvec2 gradient(0.0);
      const uint32_t l0 = l ? l - 1 : 0, l1 = std::min(l, r - 1), k0 = k ? k - 1 : 0, k1 = std::min(k, r - 1);
      if (k > 0 && k < r)
        gradient.x = 0.5 * double(r) *
                     (psi[std::size_t(l0) * r + k] - psi[std::size_t(l0) * r + k - 1] +
                      psi[std::size_t(l1) * r + k] - psi[std::size_t(l1) * r + k - 1]);
      if (l > 0 && l < r)
        gradient.y = 0.5 * double(r) *
                     (psi[std::size_t(l) * r + k0] - psi[std::size_t(l - 1) * r + k0] +
                      psi[std::size_t(l) * r + k1] - psi[std::size_t(l - 1) * r + k1]);
      field.gradient[std::size_t(l) * (r + 1) + k] = gradient;
    }
  const auto [min_g, max_g] = std::minmax_element(field.g.begin(), field.g.end());
  field.min_g = *min_g;
  field.max_g = *max_g;
  return field;
}

void flow_nodes(std::span<glm::vec2> out, std::span<const glm::vec2> nodes, uint32_t n,
                const FlowField& field, double alpha, const EqualizeOptions& options) {
  assert(out.size() == std::size_t(n) * n && nodes.size() == out.size());
  const double side = double(n - 1), reach = options.max_cells_per_step / side;
  const double min_dt = 1.0 / double(std::max<uint32_t>(options.max_steps, 1));
  auto velocity = [&](glm::dvec2 p, double t) {
    const double g = std::max(1 + alpha * (field.g_at(p) - 1), 1e-6);
    return -alpha * field.gradient_at(p) / ((1 - t) + t * g);
  };
  parallel_for(
      n,
      [&](std::size_t begin, std::size_t end) {
        for (uint32_t y = uint32_t(begin); y < end; ++y)
          for (uint32_t x = 0; x < n; ++x) {
            glm::dvec2 p(x / side, y / side);
            // RK4 with steps sized by the node's own speed (no more than `reach` per step).
            double t = 0;
            while (t < 1) {
              const glm::dvec2 k1 = velocity(p, t);
              const double speed = glm::length(k1);
              double dt = speed > 0 ? std::max(min_dt, reach / speed) : 1.0;
              if (t + dt > 1 - 1e-12) dt = 1 - t;
              const glm::dvec2 k2 = velocity(p + 0.5 * dt * k1, t + 0.5 * dt);
              const glm::dvec2 k3 = velocity(p + 0.5 * dt * k2, t + 0.5 * dt);
              const glm::dvec2 k4 = velocity(p + dt * k3, t + dt);
              p = glm::clamp(p + dt / 6 * (k1 + 2.0 * k2 + 2.0 * k3 + k4), 0.0, 1.0);
              t += dt;
            }
            if (x == 0 || x == n - 1) p.x = x / side;
            if (y == 0 || y == n - 1) p.y = y / side;
            out[std::size_t(y) * n + x] = on_square(map_point(nodes, n, p), x, y, n);
          }
      },
      8);
}

double density_criterion(std::span<const glm::vec4> points, uint32_t n) {
  if (n < 2 || points.size() != std::size_t(n) * n)
    throw InputError("density criterion: " + std::to_string(points.size()) + " points for a " +
                     std::to_string(n) + "^2 grid");
  return uniformity_of_areas(quad_areas(points, n), n);
}

namespace {

// One pass of the flow coarse to fine (equalize_density). allow_hard: levels may turn hard
// (EqualizeOptions::hard_g); else the pass is aborted (u and locations not written) at a coarse
// level that keeps no round where a hard one would start.
EqualizeResult equalize_pass(std::span<glm::vec2> u, std::span<Location> locations,
                             const SurfaceData& surface, uint32_t n, const EqualizeOptions& options,
                             bool allow_hard, bool* aborted, std::vector<double>& level_ms) {
  EqualizeResult result;
  *aborted = false;
  bool would_be_hard = false;  // the plain pass met a level that would turn hard
  // The map's nodes, coarse to fine, each level measured on the n x n lattice.
  uint32_t nodes_n = std::clamp<uint32_t>(options.first_nodes, 2, n);
  std::vector<glm::vec2> nodes(std::size_t(nodes_n) * nodes_n);
  for (uint32_t y = 0; y < nodes_n; ++y)
    for (uint32_t x = 0; x < nodes_n; ++x)
      nodes[std::size_t(y) * nodes_n + x] =
          glm::vec2(float(x) / float(nodes_n - 1), float(y) / float(nodes_n - 1));
  std::vector<glm::vec2> lattice(u.size()), trial(nodes.size()), target;
  std::vector<glm::vec4> points(u.size()), saved_points;
  std::vector<glm::vec2> saved_nodes;
  std::vector<Location> saved_locations;
  std::vector<Location> trial_locations(u.size(), Location{kNoTriangle, 0, 0, 0});
  std::fill(locations.begin(), locations.end(), Location{kNoTriangle, 0, 0, 0});
  std::vector<double> area, trial_area;
  auto measure = [&](std::span<const glm::vec2> map, uint32_t map_n, std::span<Location> where,
                     std::vector<double>& areas) {
    map_lattice(lattice, map, map_n, n);
    locate_cpu(where, lattice, surface.index, true);
    gather_cpu(points, where, surface.index, surface.vertex_values);
    areas = quad_areas(points, n);
    return uniformity_of_areas(areas, n);
  };
  double error = measure(nodes, nodes_n, locations, area);
  result.first_error = error;
  // A level went hard (below): the next levels start hard.
  bool hard_surface = false;
  while (true) {
    const bool finest = nodes_n == n;
    EqualizeLevel level;
    level.nodes = nodes_n;
    level.raster = 2;
    while (level.raster < 2 * nodes_n && level.raster < options.max_raster) level.raster <<= 1;
    level.first_error = error;
    Stopwatch watch;
    // Flow rounds; on the finest level, cycles of flow rounds then area sweeps.
    bool hard = hard_surface;  // see flow_rounds below
    // A round on `field`: the trial map (alpha halved while its grid folds, and on a hard level
    // while it does not lower the criterion), measured. Returns whether some step did not fold;
    // trial_error is then the trial grid's criterion.
    double trial_error = error;
    bool first_folded = false;  // the last try_round's full step folded
    // Whether the trial grid is better than the level's: a lower criterion; on a hard coarse
    // level a lower log_spread. (Where g spans decades the criterion, on the density 1 / area,
    // is ruled by the few smallest cells: on a cap of 0.95 pi at N = 256 every step of the
    // flow raised it at 32 nodes, however small, while the cells' areas moved towards equal.
    // A coarse level only seeds the next; the finest keeps the criterion.)
    auto better = [&] {
      if (!hard || finest) return trial_error < error;
      return log_spread(trial_area) < log_spread(area);
    };
    auto try_round = [&](const FlowField& field, double alpha) {
      trial.resize(nodes.size());
      first_folded = false;
      for (uint32_t attempt = 0; attempt <= options.max_halvings; ++attempt, alpha *= 0.5) {
        flow_nodes(trial, nodes, nodes_n, field, alpha, options);
        bool unfolded = !folds(trial, nodes_n);
        if (!unfolded && hard && options.guard_rounds > 0) {
          // A hard level's round that folds is taken as far as it does not: every node moved
          // towards its flowed position, colour by colour, none so far that one of its
          // triangles keeps less than guard_keep of its area. So the few cells that the
          // composed map turns over (next to a cell far smaller than its neighbour) do not
          // stop the whole round. (With the relaxation's guard, a floor of 1e-6 of a regular
          // cell, the kept rounds left slivers that later rounds could not move.)
          target.assign(trial.begin(), trial.end());
          std::copy(nodes.begin(), nodes.end(), trial.begin());
          move_toward_guarded(trial, target, nodes_n, triangle_areas(nodes, nodes_n), options.guard_keep,
                              options.max_halvings, options.guard_rounds);
          ++level.guarded;
          unfolded = true;
        }
        if (unfolded) {
          std::copy(locations.begin(), locations.end(), trial_locations.begin());
          trial_error = measure(trial, nodes_n, trial_locations, trial_area);
          // A hard level's step that does not help is halved too.
          if (!hard || better() || attempt == options.max_halvings) return true;
        }
        ++level.halvings;
        if (attempt == 0) first_folded = true;
      }
      return false;
    };
    // Once a round's full step folds where g exceeds hard_g, the level is "hard" (g spans
    // decades: a cut closed scan; EqualizeOptions::hard_g): its rounds move g only as far as the
    // map can take, g clipped to [1/c, c] (flow_field: every cell towards 1, none past it), and
    // they run while they gain.
    double level_clip = options.fold_clip;  // the clip of the level's next clipped round
    // g's largest value on the n x n lattice (the raster's box average hides the extremes:
    // on a cap of 0.95 pi it stays under 8 at 32 nodes while the lattice's reaches 165).
    auto lattice_max_g = [&] {
      double sum = 0, largest = 0;
      for (double a : area) sum += a, largest = std::max(largest, a);
      return sum > 0 ? largest * double(area.size()) / sum : 0.0;
    };
    auto flow_rounds = [&](uint32_t rounds, bool damped) {
      for (uint32_t round = 0;
           round < (hard ? std::max(rounds, options.max_hard_rounds) : rounds) && error > options.epsilon;
           ++round) {
        const double alpha = damped || (finest && round > 0) ? options.damping : 1.0;
        bool kept = false, clipped = false, just_hard = false;
        // A hard level's round tries the clipped field first (clip level_clip, doubled after a
        // round it helped, up to max_fold_clip).
        if (hard && try_round(flow_field(area, n, level.raster, level_clip), alpha) && better()) {
          kept = clipped = true;
          level_clip = std::min(options.max_fold_clip, 2 * level_clip);
        }
        // The full field; if its round folds at every step or does not help, the field with g
        // clipped to [1/(2 round_clip), 2 round_clip], then to [1/round_clip, round_clip].
        for (double clip : {0.0, 2 * options.round_clip, options.round_clip}) {
          if (kept || (clip > 0 && options.round_clip <= 1)) break;
          const bool unfolded = try_round(flow_field(area, n, level.raster, clip), alpha);
          kept = unfolded && better();
          if (clip == 0 && first_folded && !hard && options.fold_clip > 1 &&
              lattice_max_g() > options.hard_g) {
            if (allow_hard)
              hard = hard_surface = just_hard = true;
            else
              would_be_hard = true;
          }
        }
        // Then clipped (at level_clip if the level just turned hard) and tighter: the square root
        // of the clip while the round folds or does not help.
        if (!kept && hard) {
          for (double clip = just_hard ? level_clip : std::sqrt(level_clip); clip >= options.min_fold_clip;
               clip = std::sqrt(clip))
            if (try_round(flow_field(area, n, level.raster, clip), alpha) && better()) {
              kept = clipped = true;
              level_clip = clip;
              break;
            }
        }
        if (!kept) return;  // a round that does not help is not kept
        const bool small_gain = !hard || finest
                                    ? trial_error > (1 - options.min_gain) * error
                                    : log_spread(trial_area) > (1 - options.min_gain) * log_spread(area);
        std::swap(nodes, trial);
        std::copy(trial_locations.begin(), trial_locations.end(), locations.begin());
        std::swap(area, trial_area);
        error = trial_error;
        ++level.rounds;
        if (clipped) ++level.clipped;
        if (small_gain) return;
      }
    };
    if (!finest) {
      flow_rounds(options.coarse_rounds, false);
      // The plain pass ends at a coarse level that keeps no round where a hard one would start
      // (the cut bunny at N = 256: no round at any level, 17 s in the relaxation after): the
      // hard pass follows at once.
      if (would_be_hard && level.rounds == 0) {
        *aborted = true;
        return result;
      }
    } else {
      for (uint32_t cycle = 0; cycle < options.max_cycles && error > options.epsilon; ++cycle) {
        const double cycle_start = error;
        flow_rounds(options.max_rounds, cycle > 0);
        // The flow's field is smooth at the raster's scale; what it leaves is cell-scale (rows
        // of cells across a crease of the surface): Gauss-Newton sweeps on the cells' areas.
        if (error > options.epsilon && options.smoothing_sweeps > 0) {
          locate_cpu(locations, nodes, surface.index, true);
          gather_cpu(points, locations, surface.index, surface.vertex_values);
          for (uint32_t done = 0; done < options.smoothing_sweeps && error > options.epsilon;
               done += options.sweeps_per_check) {
            // Sweeps that raise the criterion are undone (on the cut bunny at N = 512 two
            // sweeps took 0.072 to 0.70).
            saved_nodes.assign(nodes.begin(), nodes.end());
            saved_locations.assign(locations.begin(), locations.end());
            saved_points.assign(points.begin(), points.end());
            const double smoothed =
                smooth_areas(nodes, locations, points, surface, n, options.sweeps_per_check,
                             options.smoothing_step, options.max_halvings);
            level.sweeps += options.sweeps_per_check;
            if (smoothed > error) {
              std::copy(saved_nodes.begin(), saved_nodes.end(), nodes.begin());
              std::copy(saved_locations.begin(), saved_locations.end(), locations.begin());
              std::copy(saved_points.begin(), saved_points.end(), points.begin());
              break;
            }
            const bool small_gain = smoothed > (1 - options.smoothing_min_gain) * error;
            error = smoothed;
            if (small_gain) break;
          }
          area = quad_areas(points, n);
        }
        if (error > (1 - options.min_gain) * cycle_start) break;
      }
    }
    level.error = error;
    level_ms.push_back(watch.ms());
    result.levels.push_back(level);
    std::ostringstream line;
    line << "flow " << nodes_n << "x" << nodes_n << " nodes: " << level.rounds << " rounds"
         << (level.clipped ? " (" + std::to_string(level.clipped) + " clipped)" : "")
         << (level.halvings ? " (" + std::to_string(level.halvings) + " retried against folds)" : "")
         << (level.guarded ? " (" + std::to_string(level.guarded) + " guarded)" : "") << ", criterion "
         << level.first_error << " -> " << level.error << " (" << level_ms.back() << " ms)";
    progress("sampling", line.str());
    if (finest) break;
    // The same map on twice the nodes per side.
    const uint32_t next_n = std::min(n, 2 * nodes_n);
    std::vector<glm::vec2> next(std::size_t(next_n) * next_n);
    map_lattice(next, nodes, nodes_n, next_n);
    // The new nodes sample the map, so a new triangle that straddles a kink of a very
    // anisotropic map could turn over: undone as the relaxation undoes an upsampled fold.
    // Only a true fold (uv area <= 0) is untangled: where the map packs nodes a hundred times
    // closer than the regular grid (the cut bunny at N = 512), its triangles fall below the
    // relaxation guard's floor (1e-6 of a regular cell) without folding, and untangling them
    // from the regular grid took the criterion from 0.14 to 0.72.
    const bool untangled = folds(next, next_n);
    if (untangled && !untangle_from_map(next, next_n)) untangle_grid(next, next_n, options.max_halvings);
    nodes = std::move(next);
    nodes_n = next_n;
    if (untangled) error = measure(nodes, nodes_n, locations, area);
  }
  // The grid is the finest map at the lattice, as the last measure located it.
  map_lattice(u, nodes, nodes_n, n);
  locate_cpu(locations, u, surface.index, true);
  result.error = error;
  result.converged = error <= options.epsilon;
  return result;
}

}  // namespace

bool untangle_from_map(std::vector<glm::vec2>& u, uint32_t n, uint32_t max_rings, uint32_t max_rounds) {
  const auto& ring = kGridStarRing;  // node (x, y)'s 6 triangles (x, y, A, B)
  const int last = int(n) - 1;
  struct Edge {
    glm::dvec2 a, b;
  };
  auto star = [&](int x, int y, Edge* edges) {
    int count = 0;
    for (int k = 0; k < 6; ++k) {
      const int ax = x + ring[2 * k][0], ay = y + ring[2 * k][1];
      const int bx = x + ring[2 * k + 1][0], by = y + ring[2 * k + 1][1];
      if (ax < 0 || ay < 0 || ax > last || ay > last || bx < 0 || by < 0 || bx > last || by > last) continue;
      edges[count++] = {glm::dvec2(u[std::size_t(ay) * n + ax]), glm::dvec2(u[std::size_t(by) * n + bx])};
    }
    return count;
  };
  auto left_of = [](const Edge& e, glm::dvec2 p) {
    return (e.b.x - e.a.x) * (p.y - e.a.y) - (e.b.y - e.a.y) * (p.x - e.a.x);
  };
  auto star_ok = [&](const Edge* edges, int count, glm::vec2 p) {
    for (int k = 0; k < count; ++k)
      if (!(left_of(edges[k], glm::dvec2(p)) > 0)) return false;
    return true;
  };
  // The kernel's centroid and the farthest point towards `target` that keeps every triangle
  // positive (the node's new place), or false when the kernel is empty. Side nodes move along
  // their side only.
  auto place = [&](int x, int y, const glm::vec2* target, glm::vec2& out) {
    Edge edges[6];
    const int count = star(x, y, edges);
    const bool x_side = x == 0 || x == last, y_side = y == 0 || y == last;
    glm::dvec2 centroid;
    if (x_side || y_side) {
      // The side's line p(t) = origin + t dir, t in [0, 1]; each triangle bounds t on one side.
      const glm::dvec2 origin = x_side ? glm::dvec2(x == 0 ? 0 : 1, 0) : glm::dvec2(0, y == 0 ? 0 : 1);
      const glm::dvec2 dir = x_side ? glm::dvec2(0, 1) : glm::dvec2(1, 0);
      double lo = 0, hi = 1;
      for (int k = 0; k < count; ++k) {
        // left_of(origin + t dir) = c0 + c1 t > 0.
        const double c0 = left_of(edges[k], origin);
        const double c1 = left_of(edges[k], origin + dir) - c0;
        if (c1 > 0)
          lo = std::max(lo, -c0 / c1);
        else if (c1 < 0)
          hi = std::min(hi, -c0 / c1);
        else if (!(c0 > 0))
          return false;
      }
      if (!(hi > lo)) return false;
      centroid = origin + 0.5 * (lo + hi) * dir;
    } else {
      // The square clipped by each triangle's half-plane (Sutherland-Hodgman).
      std::vector<glm::dvec2> polygon = {{0, 0}, {1, 0}, {1, 1}, {0, 1}}, clipped;
      for (int k = 0; k < count && !polygon.empty(); ++k) {
        clipped.clear();
        for (std::size_t i = 0; i < polygon.size(); ++i) {
          const glm::dvec2 p = polygon[i], q = polygon[(i + 1) % polygon.size()];
          const double sp = left_of(edges[k], p), sq = left_of(edges[k], q);
          if (sp > 0) clipped.push_back(p);
          if ((sp > 0) != (sq > 0)) clipped.push_back(p + (sp / (sp - sq)) * (q - p));
        }
        polygon.swap(clipped);
      }
      if (polygon.size() < 3) return false;
      double area = 0;
      glm::dvec2 sum(0);
      for (std::size_t i = 0; i < polygon.size(); ++i) {
        const glm::dvec2 p = polygon[i], q = polygon[(i + 1) % polygon.size()];
        const double w = p.x * q.y - q.x * p.y;
        area += w;
        sum += w * (p + q);
      }
      if (!(area > 0)) return false;
      centroid = sum / (3 * area);
    }
    // From the centroid towards the target: the whole way, else halves of it.
    if (target) {
      const glm::dvec2 step = glm::dvec2(*target) - centroid;
      for (double t = 1; t > 1e-3; t *= 0.5) {
        const glm::vec2 candidate = on_square(centroid + t * step, uint32_t(x), uint32_t(y), n);
        if (star_ok(edges, count, candidate)) {
          out = candidate;
          return true;
        }
      }
    }
    const glm::vec2 candidate = on_square(centroid, uint32_t(x), uint32_t(y), n);
    if (!star_ok(edges, count, candidate)) return false;  // float rounding of a sliver kernel
    out = candidate;
    return true;
  };
  std::vector<uint8_t> folded(std::size_t(n) * n), chosen(std::size_t(n) * n);
  uint32_t rings = 0;
  for (uint32_t round = 0; round < max_rounds; ++round) {
    // Nodes on a triangle of area <= 0.
    std::fill(folded.begin(), folded.end(), 0);
    bool any = false;
    const std::vector<double> area = triangle_areas(u, n);
    for (uint32_t y = 0; y + 1 < n; ++y)
      for (uint32_t x = 0; x + 1 < n; ++x) {
        const std::size_t a = std::size_t(y) * n + x, b = a + 1, c = a + n + 1, d = a + n;
        const std::size_t t = 2 * (std::size_t(y) * (n - 1) + x);
        if (!(area[t] > 0)) folded[a] = folded[b] = folded[c] = 1, any = true;
        if (!(area[t + 1] > 0)) folded[a] = folded[c] = folded[d] = 1, any = true;
      }
    if (!any) return true;
    // The nodes to move: the folded ones and `rings` rings around them.
    chosen = folded;
    for (uint32_t r = 0; r < rings; ++r) {
      std::vector<uint8_t> grown = chosen;
      for (int y = 0; y <= last; ++y)
        for (int x = 0; x <= last; ++x)
          if (chosen[std::size_t(y) * n + x])
            for (int dy = -1; dy <= 1; ++dy)
              for (int dx = -1; dx <= 1; ++dx)
                if (dx != -dy || dx == 0) {  // the grid's 6 neighbours (no (1,-1), (-1,1))
                  const int xx = x + dx, yy = y + dy;
                  if (xx >= 0 && yy >= 0 && xx <= last && yy <= last) grown[std::size_t(yy) * n + xx] = 1;
                }
      chosen.swap(grown);
    }
    bool moved_folded = false;
    for (uint32_t colour = 0; colour < 3; ++colour)
      for (int y = 0; y <= last; ++y)
        for (int x = 0; x <= last; ++x) {
          const std::size_t i = std::size_t(y) * n + x;
          if (!chosen[i] || uint32_t(x + y) % 3u != colour ||
              ((x == 0 || x == last) && (y == 0 || y == last)))
            continue;
          Edge edges[6];
          const int count = star(x, y, edges);
          const bool ok = star_ok(edges, count, u[i]);
          if (ok && folded[i]) continue;  // an earlier move of this round unfolded its triangles
          glm::vec2 p;
          // A folded node goes to its kernel near its mapped place; an unfolded one of the rings
          // to its kernel's centroid (it makes room for its folded neighbours).
          const glm::vec2 mapped = u[i];
          if (!place(x, y, ok ? nullptr : &mapped, p)) continue;
          if (p != u[i]) {
            u[i] = p;
            if (folded[i]) moved_folded = true;
          }
        }
    if (!moved_folded) {
      if (++rings > max_rings) return false;
    }
  }
  return !folds(u, n);
}

EqualizeResult equalize_density(std::span<glm::vec2> u, std::span<Location> locations,
                                const SurfaceData& surface, uint32_t n, const EqualizeOptions& options,
                                StageTimes* times) {
  if (n < 2 || u.size() != std::size_t(n) * n || locations.size() != u.size())
    throw InputError("equalize: " + std::to_string(u.size()) + " samples and " +
                     std::to_string(locations.size()) + " locations for a " + std::to_string(n) + "^2 grid");
  // The flow as it was first; only where it does not reach the criterion, a second pass whose
  // levels may turn hard (the cut bunny, a sphere cut at a small hole). A surface the first pass
  // equalizes gets exactly its grid: the Duck's g also reaches 50 at N = 128 and its full
  // rounds fold, but the plain flow equalizes it, and its hard grid moved the filters' seam
  // figures (tests/pipeline_mesh_session_test.cpp, enhance-details=2: seam p90 0.321 -> 0.375).
  // Each reported level's time (the levels' times add up to the whole flow's).
  const auto report_times = [times](const std::vector<double>& level_ms) {
    for (std::size_t k = 0; k < level_ms.size(); ++k) add_time(times, indexed_stage("level", k), level_ms[k]);
  };
  bool aborted = false;
  std::vector<double> level_ms;
  EqualizeResult result = equalize_pass(u, locations, surface, n, options, false, &aborted, level_ms);
  if (!aborted && (result.converged || !(options.fold_clip > 1))) {
    report_times(level_ms);
    return result;
  }
  std::vector<glm::vec2> hard_u(u.size());
  std::vector<Location> hard_locations(u.size());
  bool unused = false;
  std::vector<double> hard_ms;
  EqualizeResult hard = equalize_pass(hard_u, hard_locations, surface, n, options, true, &unused, hard_ms);
  if (!aborted && !(hard.error < result.error)) {
    // The plain pass's grid is kept; its levels are reported, the hard pass's time added.
    for (const double ms : hard_ms) level_ms.back() += ms;
    report_times(level_ms);
    return result;
  }
  std::copy(hard_u.begin(), hard_u.end(), u.begin());
  std::copy(hard_locations.begin(), hard_locations.end(), locations.begin());
  double first_pass_ms = 0;
  for (const double ms : level_ms) first_pass_ms += ms;
  hard_ms.front() += first_pass_ms;  // the levels' times add up to the whole flow's
  report_times(hard_ms);
  return hard;
}

}  // namespace meshwave::sampling
