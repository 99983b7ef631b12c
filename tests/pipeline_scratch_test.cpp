#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>

#include "host/mesh/io.h"
#include "host/mesh/normals.h"
#include "host/mesh/surface_change.h"
#include "host/pipeline/session.h"
#include "host/synth/filter.h"
namespace meshwave {
namespace {
std::vector<double> per_vertex(const Mesh& m) {
  const auto normals = angle_weighted_normals(m);
  std::vector<glm::dvec3> sum(m.positions.size(), glm::dvec3(0));
  std::vector<int> cnt(m.positions.size(), 0);
  std::vector<std::pair<uint32_t, uint32_t>> e;
  for (auto t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      uint32_t a = t[k], b = t[(k + 1) % 3];
      e.push_back({std::min(a, b), std::max(a, b)});
    }
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end()), e.end());
  for (auto [a, b] : e) {
    sum[a] += m.positions[b];
    sum[b] += m.positions[a];
    cnt[a]++;
    cnt[b]++;
  }
  std::vector<double> r(m.positions.size());
  for (size_t v = 0; v < r.size(); ++v)
    r[v] = cnt[v] ? glm::dot(sum[v] / double(cnt[v]) - m.positions[v], normals[v]) : 0;
  return r;
}
TEST(Scratch, Rough) {
  const char* name = std::getenv("MESH");
  const Asset asset = load_asset(name);
  const Mesh& mesh = asset.meshes[0].mesh;
  pipeline::SessionOptions o;
  o.backend = Backend::cpu;
  o.sampling.resolution = std::atoi(std::getenv("N"));
  pipeline::EditSession s(mesh, o);
  s.set_filter(synth::preset_filter(std::getenv("F")));
  auto out = s.edit(s.proxy().mesh.positions);
  Mesh after{out, mesh.triangles};
  auto r0 = per_vertex(mesh), r1 = per_vertex(after);
  std::vector<size_t> idx(r0.size());
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::sort(idx.begin(), idx.end(), [&](size_t a, size_t b) {
    return r1[a] * r1[a] - r0[a] * r0[a] > r1[b] * r1[b] - r0[b] * r0[b];
  });
  double tot0 = 0, tot1 = 0;
  for (size_t i = 0; i < r0.size(); ++i) {
    tot0 += r0[i] * r0[i];
    tot1 += r1[i] * r1[i];
  }
  std::printf("total before %.3g after %.3g\n", tot0, tot1);
  // grid cell size in uv vs mesh edge in uv around the vertex
  const auto& uv = s.parameterization().uv;
  for (int k = 0; k < 12; ++k) {
    size_t v = idx[k];
    double e = 0;
    int c = 0;
    for (auto t : mesh.triangles)
      for (int j = 0; j < 3; ++j)
        if (t[j] == v) {
          e += glm::length(uv[t[(j + 1) % 3]] - uv[v]);
          c++;
        }
    std::printf(
        "v %zu uv (%.3f %.3f) r %.3g -> %.3g move %.3g, mean uv edge %.4f (grid cell ~%.4f), 3d edge?\n", v,
        uv[v].x, uv[v].y, r0[v], r1[v], glm::length(out[v] - mesh.positions[v]), e / c,
        1.0 / o.sampling.resolution);
  }
}
}  // namespace
}  // namespace meshwave
