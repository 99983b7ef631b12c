#include "host/mesh/cut.h"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <functional>
#include <glm/geometric.hpp>
#include <limits>
#include <numeric>
#include <queue>
#include <span>
#include <unordered_map>

#include "host/common/errors.h"
#include "host/common/timings.h"
#include "host/mesh/union_find.h"

namespace meshwave {
namespace {

constexpr uint32_t kNone = 0xffffffffu;

using Edge = MeshEdge;
using EdgeTable = MeshEdgeTable;

// Half-edges bucketed by their lower vertex (a counting sort), then each bucket sorted by
// (upper vertex, half-edge index): the order of sorting (a, b, half-edge) pairs, so the
// table is the one a full sort gives, in linear time and half the memory.
EdgeTable edge_table(const Mesh& mesh) {
  const std::size_t nf = mesh.triangles.size();
  const std::size_t nv = mesh.positions.size();
  std::vector<uint32_t> start(nv + 2, 0);
  for (const glm::uvec3& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++start[std::min(t[k], t[(k + 1) % 3]) + 2];
  for (std::size_t v = 0; v + 2 < start.size(); ++v) start[v + 2] += start[v + 1];
  // bucket[start[a + 1] ...]: (upper vertex, half-edge index) of the half-edges with lower vertex a.
  std::vector<std::pair<uint32_t, uint32_t>> bucket(nf * 3);
  for (std::size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = mesh.triangles[f][k], b = mesh.triangles[f][(k + 1) % 3];
      bucket[start[std::min(a, b) + 1]++] = {std::max(a, b), uint32_t(f * 3 + k)};
    }
  // start[a] .. start[a + 1] is now vertex a's bucket.
  EdgeTable table;
  table.face_edges.resize(nf * 3);
  table.edges.reserve(nf * 3 / 2 + nv / 8 + 16);
  for (std::size_t a = 0; a < nv; ++a) {
    const auto first = bucket.begin() + start[a], last = bucket.begin() + start[a + 1];
    std::sort(first, last);  // small buckets (a vertex's higher neighbours, twice)
    for (auto i = first; i != last;) {
      Edge e;
      e.a = uint32_t(a);
      e.b = i->first;
      auto j = i;
      for (; j != last && j->first == i->first; ++j) {
        const uint32_t f = j->second / 3, k = j->second % 3;
        if (e.count < 2) {
          e.face[e.count] = f;
          e.forward[e.count] = mesh.triangles[f][k] == e.a;
        }
        ++e.count;
        table.face_edges[j->second] = uint32_t(table.edges.size());
      }
      table.edges.push_back(e);
      i = j;
    }
  }
  return table;
}

// Corner index of vertex v in face f.
uint32_t corner_of(const Mesh& mesh, uint32_t f, uint32_t v) {
  const glm::uvec3 t = mesh.triangles[f];
  return f * 3 + (t.x == v ? 0 : t.y == v ? 1 : 2);
}

std::string edge_name(const Edge& e) {
  return "(" + std::to_string(e.a) + ", " + std::to_string(e.b) + ")";
}

// Union of the corners around each vertex across the interior edges `joined`
// accepts: each class is one wedge (one vertex of the cut mesh).
UnionFind corner_wedges(const Mesh& mesh, const EdgeTable& table,
                        const std::function<bool(uint32_t)>& joined) {
  UnionFind corners(mesh.triangles.size() * 3);
  for (uint32_t e = 0; e < table.edges.size(); ++e) {
    const Edge& edge = table.edges[e];
    if (edge.count != 2 || !joined(e)) continue;
    for (uint32_t v : {edge.a, edge.b})
      corners.unite(corner_of(mesh, edge.face[0], v), corner_of(mesh, edge.face[1], v));
  }
  return corners;
}

// Per vertex, the number of distinct corner classes (fans) around it.
std::vector<uint32_t> fans_per_vertex(const Mesh& mesh, UnionFind& corners) {
  std::vector<uint32_t> fans(mesh.positions.size(), 0);
  for (uint32_t c = 0; c < mesh.triangles.size() * 3; ++c)
    if (corners.find(c) == c) ++fans[mesh.triangles[c / 3][c % 3]];
  return fans;
}

std::string manifold_problem(const Mesh& mesh, const EdgeTable& table) {
  for (const Edge& e : table.edges)
    if (e.count > 2)
      return "non-manifold edge " + edge_name(e) + ": " + std::to_string(e.count) +
             " triangles share it (at most two may)";
  for (const Edge& e : table.edges)
    if (e.count == 2 && e.forward[0] == e.forward[1])
      return "inconsistent orientation at edge " + edge_name(e) + ": triangles " + std::to_string(e.face[0]) +
             " and " + std::to_string(e.face[1]) + " both traverse it the same way";
  UnionFind corners = corner_wedges(mesh, table, [](uint32_t) { return true; });
  const std::vector<uint32_t> fans = fans_per_vertex(mesh, corners);
  for (uint32_t v = 0; v < fans.size(); ++v)
    if (fans[v] > 1)
      return "non-manifold vertex " + std::to_string(v) + ": its triangles form " + std::to_string(fans[v]) +
             " separate fans";
  return {};
}

// Vertex -> incident edges (CSR).
struct VertexEdges {
  std::vector<uint32_t> offsets, edges;
  std::span<const uint32_t> of(uint32_t v) const {
    return {edges.data() + offsets[v], edges.data() + offsets[v + 1]};
  }
};

VertexEdges vertex_edges(std::size_t vertices, const std::vector<Edge>& edges) {
  VertexEdges ve;
  ve.offsets.assign(vertices + 1, 0);
  for (const Edge& e : edges) ++ve.offsets[e.a + 1], ++ve.offsets[e.b + 1];
  for (std::size_t v = 0; v < vertices; ++v) ve.offsets[v + 1] += ve.offsets[v];
  ve.edges.resize(ve.offsets.back());
  std::vector<uint32_t> fill(ve.offsets.begin(), ve.offsets.end() - 1);
  for (uint32_t i = 0; i < edges.size(); ++i)
    ve.edges[fill[edges[i].a]++] = i, ve.edges[fill[edges[i].b]++] = i;
  return ve;
}

// Lowers `dist` (and `via`) for new sources at distance 0, leaving the rest of a
// previous search as it is (distances only fall when sources are added).
void dijkstra_update(const std::vector<Edge>& edges, const VertexEdges& ve, const std::vector<double>& weight,
                     const std::vector<uint32_t>& sources, std::vector<double>& dist,
                     std::vector<uint32_t>& via) {
  using Item = std::pair<double, uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (uint32_t v : sources)
    if (dist[v] > 0) dist[v] = 0, via[v] = kNone, queue.push({0.0, v});
  while (!queue.empty()) {
    auto [d, v] = queue.top();
    queue.pop();
    if (d > dist[v]) continue;
    for (uint32_t e : ve.of(v)) {
      const uint32_t w = edges[e].a == v ? edges[e].b : edges[e].a;
      const double nd = d + weight[e];
      if (nd < dist[w]) dist[w] = nd, via[w] = e, queue.push({nd, w});
    }
  }
}

// Dijkstra from every vertex with source[v] over edge weights; returns
// distances and, per vertex, the edge it was reached through (kNone at sources).
void dijkstra(const std::vector<Edge>& edges, const VertexEdges& ve, const std::vector<double>& weight,
              const std::vector<char>& source, std::vector<double>& dist, std::vector<uint32_t>& via) {
  const std::size_t n = ve.offsets.size() - 1;
  dist.assign(n, std::numeric_limits<double>::infinity());
  via.assign(n, kNone);
  std::vector<uint32_t> sources;
  for (uint32_t v = 0; v < n; ++v)
    if (source[v]) sources.push_back(v);
  dijkstra_update(edges, ve, weight, sources, dist, via);
}

// The cheapest path (edges) from `from` to the nearest vertex with in_set[v],
// found by a search from `from` that stops there.
std::vector<uint32_t> path_to_set(const std::vector<Edge>& edges, const VertexEdges& ve,
                                  const std::vector<double>& weight, uint32_t from,
                                  const std::vector<uint32_t>& in_set) {
  std::unordered_map<uint32_t, std::pair<double, uint32_t>> seen;  // vertex -> (distance, edge in)
  using Item = std::pair<double, uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  seen[from] = {0.0, kNone};
  queue.push({0.0, from});
  while (!queue.empty()) {
    auto [d, v] = queue.top();
    queue.pop();
    if (d > seen[v].first) continue;
    if (in_set[v]) {
      std::vector<uint32_t> path;
      for (uint32_t x = v; seen[x].second != kNone;) {
        const uint32_t e = seen[x].second;
        path.push_back(e);
        x = edges[e].a == x ? edges[e].b : edges[e].a;
      }
      return path;
    }
    for (uint32_t e : ve.of(v)) {
      const uint32_t w = edges[e].a == v ? edges[e].b : edges[e].a;
      const double nd = d + weight[e];
      auto it = seen.find(w);
      if (it == seen.end() || nd < it->second.first) seen[w] = {nd, e}, queue.push({nd, w});
    }
  }
  return {};
}

uint32_t farthest(const std::vector<double>& dist, const std::vector<char>& referenced) {
  uint32_t best = 0;
  double best_d = -1;
  for (uint32_t v = 0; v < dist.size(); ++v)
    if (referenced[v] && std::isfinite(dist[v]) && dist[v] > best_d) best_d = dist[v], best = v;
  return best;
}

// Splits every interior edge of `disc` whose ends are both on its boundary at
// its midpoint; returns the number of vertices inserted. `on_boundary` flags
// the disc's boundary vertices (and grows with the inserted, interior, ones).
// Only triangles with two boundary corners can hold a chord, so only their
// edges are looked at; splitting a chord adds edges at an interior vertex
// only, so a second round is needed only where one triangle held two chords.
std::size_t split_chords(Mesh& disc, std::vector<uint32_t>& original_of, std::vector<char>& on_boundary) {
  std::size_t inserted = 0;
  for (int round = 0; round < 64; ++round) {
    // Candidate edges (both ends on the boundary) with the faces that use them.
    std::vector<std::pair<uint64_t, uint32_t>> candidates;
    for (uint32_t f = 0; f < disc.triangles.size(); ++f) {
      const glm::uvec3 t = disc.triangles[f];
      if (on_boundary[t.x] + on_boundary[t.y] + on_boundary[t.z] < 2) continue;
      for (int k = 0; k < 3; ++k) {
        const uint32_t a = t[k], b = t[(k + 1) % 3];
        if (on_boundary[a] && on_boundary[b])
          candidates.push_back({uint64_t(std::min(a, b)) << 32 | std::max(a, b), f});
      }
    }
    std::sort(candidates.begin(), candidates.end());
    std::vector<char> face_used(disc.triangles.size(), 0);
    std::size_t split = 0, pending = 0;
    for (std::size_t i = 0; i + 1 < candidates.size(); ++i) {
      if (candidates[i].first != candidates[i + 1].first) continue;  // one face: a boundary edge
      const uint32_t a = uint32_t(candidates[i].first >> 32), b = uint32_t(candidates[i].first & 0xffffffffu);
      const uint32_t faces[2] = {candidates[i].second, candidates[i + 1].second};
      ++i;
      if (face_used[faces[0]] || face_used[faces[1]]) {
        ++pending;
        continue;
      }
      const uint32_t m = uint32_t(disc.positions.size());
      disc.positions.push_back(0.5 * (disc.positions[a] + disc.positions[b]));
      original_of.push_back(kNoVertex);
      on_boundary.push_back(0);
      for (uint32_t f : faces) {
        face_used[f] = 1;
        glm::uvec3 t = disc.triangles[f];
        // Rotate so that the edge is t.x -> t.y, then (x, m, z) and (m, y, z).
        while (!((t.x == a || t.x == b) && (t.y == a || t.y == b))) t = glm::uvec3(t.y, t.z, t.x);
        disc.triangles[f] = glm::uvec3(t.x, m, t.z);
        disc.triangles.push_back(glm::uvec3(m, t.y, t.z));
      }
      ++split;
    }
    inserted += split;
    if (split == 0 && pending == 0) break;
  }
  return inserted;
}

// Throws InputError on a triangle index out of range or a triangle that repeats a vertex.
void check_indices(const Mesh& mesh) {
  const std::size_t n = mesh.positions.size();
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const glm::uvec3 t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k)
      if (t[k] >= n)
        throw InputError("triangle " + std::to_string(f) + " references vertex " + std::to_string(t[k]) +
                         " of " + std::to_string(n));
    if (t.x == t.y || t.y == t.z || t.x == t.z)
      throw InputError("triangle " + std::to_string(f) + " repeats vertex " +
                       std::to_string(t.x == t.y || t.x == t.z ? t.x : t.y));
  }
}

}  // namespace

std::vector<MeshPart> split_parts(const Mesh& mesh) {
  const std::size_t n = mesh.positions.size();
  UnionFind sets(n);
  for (const glm::uvec3& t : mesh.triangles) {
    if (t.x >= n || t.y >= n || t.z >= n) throw InputError("split_parts: a triangle index is out of range");
    sets.unite(t.x, t.y), sets.unite(t.x, t.z);
  }
  // Parts in the order of their first triangle; each part's vertices in ascending order (so a
  // mesh of one part, every vertex referenced, is its own part vertex for vertex).
  std::vector<uint32_t> part_of_root(n, kNone);
  std::vector<MeshPart> parts;
  for (uint32_t f = 0; f < mesh.triangles.size(); ++f) {
    const uint32_t root = sets.find(mesh.triangles[f].x);
    if (part_of_root[root] == kNone) part_of_root[root] = uint32_t(parts.size()), parts.emplace_back();
    parts[part_of_root[root]].triangle_of.push_back(f);
  }
  std::vector<char> referenced(n, 0);
  for (const glm::uvec3& t : mesh.triangles) referenced[t.x] = referenced[t.y] = referenced[t.z] = 1;
  if (parts.size() == 1 && std::find(referenced.begin(), referenced.end(), 0) == referenced.end()) {
    // One part with every vertex: the mesh itself, index for index.
    parts[0].mesh = mesh;
    parts[0].vertex_of.resize(n);
    std::iota(parts[0].vertex_of.begin(), parts[0].vertex_of.end(), 0u);
    return parts;
  }
  std::vector<uint32_t> local(n, kNone);
  for (uint32_t v = 0; v < n; ++v) {
    if (!referenced[v]) continue;
    MeshPart& part = parts[part_of_root[sets.find(v)]];
    local[v] = uint32_t(part.vertex_of.size());
    part.vertex_of.push_back(v);
    part.mesh.positions.push_back(mesh.positions[v]);
  }
  for (MeshPart& part : parts)
    for (uint32_t f : part.triangle_of) {
      const glm::uvec3 t = mesh.triangles[f];
      part.mesh.triangles.push_back(glm::uvec3(local[t.x], local[t.y], local[t.z]));
    }
  return parts;
}

std::string first_manifold_problem(const Mesh& mesh) {
  check_indices(mesh);
  return manifold_problem(mesh, edge_table(mesh));
}

MeshEdgeTable mesh_edge_table(const Mesh& mesh) {
  check_indices(mesh);
  return edge_table(mesh);
}

std::string first_manifold_problem(const Mesh& mesh, const MeshEdgeTable& table) {
  return manifold_problem(mesh, table);
}

DiscCut cut_to_disc(const Mesh& part, const CutOptions& options, StageTimes* times) {
  if (part.triangles.empty()) throw TopologyError("cut_to_disc: the part has no triangles");
  if (!options.manifold_checked) check_indices(part);
  const auto start = std::chrono::steady_clock::now();
  const EdgeTable table = edge_table(part);
  if (!options.manifold_checked)
    if (std::string problem = manifold_problem(part, table); !problem.empty()) throw TopologyError(problem);
  const double table_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  DiscCut cut = cut_to_disc(part, table, options, times);
  add_time(times, "cut", table_ms);
  return cut;
}

DiscCut cut_to_disc(const Mesh& part, const MeshEdgeTable& table, const CutOptions& options,
                    StageTimes* times) {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t n = part.positions.size(), nf = part.triangles.size();
  if (nf == 0) throw TopologyError("cut_to_disc: the part has no triangles");
  if (table.face_edges.size() != 3 * nf)
    throw Error("cut_to_disc: the edge table has " + std::to_string(table.face_edges.size()) +
                " half-edges for " + std::to_string(nf) + " triangles");
#ifndef NDEBUG
  // The table is the part's own: each corner's edge joins that corner's two vertices.
  for (std::size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const MeshEdge& e = table.edges[table.face_edges[3 * f + k]];
      const uint32_t a = part.triangles[f][k], b = part.triangles[f][(k + 1) % 3];
      assert(e.a == std::min(a, b) && e.b == std::max(a, b));
    }
#endif
  const std::vector<Edge>& edges = table.edges;

  std::vector<char> referenced(n, 0);
  for (const glm::uvec3& t : part.triangles) referenced[t.x] = referenced[t.y] = referenced[t.z] = 1;
  {
    UnionFind faces(nf);
    for (const Edge& e : edges)
      if (e.count == 2) faces.unite(e.face[0], e.face[1]);
    for (uint32_t f = 1; f < nf; ++f)
      if (faces.find(f) != 0)
        throw TopologyError("cut_to_disc: the part is not connected through edges (triangle " +
                            std::to_string(f) + " is in another piece)");
  }

  DiscCut cut;
  // Boundary loops: components of the boundary-edge graph (every boundary
  // vertex has two boundary edges on a manifold mesh).
  const std::size_t vertices = std::size_t(std::count(referenced.begin(), referenced.end(), 1));
  std::size_t boundary_edges = 0;
  UnionFind loops(n);
  std::vector<char> on_boundary(n, 0);
  for (const Edge& e : edges)
    if (e.count == 1) ++boundary_edges, loops.unite(e.a, e.b), on_boundary[e.a] = on_boundary[e.b] = 1;
  for (uint32_t v = 0; v < n; ++v)
    if (on_boundary[v] && loops.find(v) == v) ++cut.boundary_loops;
  const long long euler = (long long)vertices - (long long)edges.size() + (long long)nf;
  cut.genus = int((2 - (long long)cut.boundary_loops - euler) / 2);
  (void)boundary_edges;

  if (cut.boundary_loops == 1 && cut.genus == 0) {
    cut.disc = part;
    cut.original_of.resize(n);
    std::iota(cut.original_of.begin(), cut.original_of.end(), 0u);
    add_time(times, "cut",
             std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    return cut;
  }
  cut.was_cut = true;

  // Face normals, edge lengths and seam costs.
  std::vector<glm::dvec3> normal(nf);
  double area = 0;
  for (uint32_t f = 0; f < nf; ++f) {
    const glm::uvec3 t = part.triangles[f];
    const glm::dvec3 c =
        glm::cross(part.positions[t.y] - part.positions[t.x], part.positions[t.z] - part.positions[t.x]);
    const double l = glm::length(c);
    area += 0.5 * l;
    normal[f] = l > 0 ? c / l : glm::dvec3(0);
  }
  std::vector<double> length(edges.size()), cost(edges.size());
  for (uint32_t e = 0; e < edges.size(); ++e) {
    length[e] = glm::length(part.positions[edges[e].a] - part.positions[edges[e].b]);
    const double cos_theta =
        edges[e].count == 2 ? glm::dot(normal[edges[e].face[0]], normal[edges[e].face[1]]) : 1.0;
    cost[e] = length[e] * (0.1 + 0.5 * (1.0 + std::clamp(cos_theta, -1.0, 1.0)));
  }

  // The dual tree: grown from face 0 by shortest distance between face centroids, crossing a
  // crease costs up to 1.8x a flat edge; the edges it crosses are not cut. Where its fronts
  // meet (the edges left) lie the handles' loops and the paths between boundary loops.
  std::vector<char> in_cut(edges.size(), 0);  // interior edges of the cut graph
  {
    std::vector<glm::dvec3> centroid(nf);
    for (uint32_t f = 0; f < nf; ++f) {
      const glm::uvec3 t = part.triangles[f];
      centroid[f] = (part.positions[t.x] + part.positions[t.y] + part.positions[t.z]) / 3.0;
    }
    std::vector<double> face_dist(nf, std::numeric_limits<double>::infinity());
    std::vector<char> done(nf, 0);
    using Item = std::pair<double, uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    face_dist[0] = 0;
    queue.push({0.0, 0});
    std::vector<uint32_t> via_edge(nf, kNone);
    while (!queue.empty()) {
      auto [d, f] = queue.top();
      queue.pop();
      if (done[f]) continue;
      done[f] = 1;
      if (via_edge[f] != kNone) in_cut[via_edge[f]] = 2;  // crossed by the tree
      for (int k = 0; k < 3; ++k) {
        const uint32_t e = table.face_edges[f * 3 + k];
        if (edges[e].count != 2) continue;
        const uint32_t g = edges[e].face[0] == f ? edges[e].face[1] : edges[e].face[0];
        if (done[g]) continue;
        const double w = glm::length(centroid[g] - centroid[f]) * length[e] / std::max(cost[e], 1e-300) / 1.1;
        if (d + w < face_dist[g]) face_dist[g] = d + w, via_edge[g] = e, queue.push({d + w, g});
      }
    }
    for (uint32_t e = 0; e < edges.size(); ++e) in_cut[e] = edges[e].count == 2 && in_cut[e] != 2;
  }
  const VertexEdges ve = vertex_edges(n, edges);
  // Prune dangling branches (the boundary edges always stay).
  std::vector<uint32_t> degree(n, 0);
  for (uint32_t e = 0; e < edges.size(); ++e)
    if (in_cut[e] || edges[e].count == 1) ++degree[edges[e].a], ++degree[edges[e].b];
  {
    std::vector<uint32_t> stack;
    for (uint32_t v = 0; v < n; ++v)
      if (degree[v] == 1) stack.push_back(v);
    while (!stack.empty()) {
      const uint32_t v = stack.back();
      stack.pop_back();
      if (degree[v] != 1) continue;
      for (uint32_t e : ve.of(v)) {
        if (!in_cut[e]) continue;
        in_cut[e] = 0;
        const uint32_t w = edges[e].a == v ? edges[e].b : edges[e].a;
        --degree[v];
        if (--degree[w] == 1) stack.push_back(w);
        break;
      }
    }
  }
  std::vector<double> dist;
  std::vector<uint32_t> via;
  auto add_path_to = [&](uint32_t target) {
    for (uint32_t v = target; via[v] != kNone;) {
      const uint32_t e = via[v];
      in_cut[e] = 1;
      ++degree[edges[e].a], ++degree[edges[e].b];
      v = edges[e].a == v ? edges[e].b : edges[e].a;
      ++cut.seam_edges;
    }
  };
  bool any_cut = std::any_of(degree.begin(), degree.end(), [](uint32_t d) { return d > 0; });
  if (!any_cut) {
    // Closed genus 0: the path between the ends of the approximate diameter.
    std::vector<char> source(n, 0);
    source[part.triangles[0].x] = 1;
    dijkstra(edges, ve, length, source, dist, via);
    const uint32_t a = farthest(dist, referenced);
    std::fill(source.begin(), source.end(), 0);
    source[a] = 1;
    dijkstra(edges, ve, length, source, dist, via);
    const uint32_t b = farthest(dist, referenced);
    dijkstra(edges, ve, cost, source, dist, via);
    add_path_to(b);
    // A path of one edge duplicates no vertex (the part stays closed): go on to a
    // neighbour of b off the path (a tetrahedron's diameter is one edge).
    if (cut.seam_edges == 1)
      for (uint32_t e : ve.of(b)) {
        const uint32_t w = edges[e].a == b ? edges[e].b : edges[e].a;
        if (w == a || in_cut[e]) continue;
        in_cut[e] = 1;
        ++degree[b], ++degree[w];
        break;
      }
  }
  // Branches towards far vertices: one search by length from the cut, lowered
  // from each new path; each path is the cheapest in seam cost from the far
  // vertex to the cut.
  const double reach = options.branch_reach * std::sqrt(area);
  if (options.branch_reach > 0 && options.max_branches > 0) {
    std::vector<char> source(n, 0);
    for (uint32_t v = 0; v < n; ++v) source[v] = degree[v] > 0;
    dijkstra(edges, ve, length, source, dist, via);
    std::vector<uint32_t> on_cut(n, 0);
    for (uint32_t v = 0; v < n; ++v) on_cut[v] = degree[v] > 0;
    for (int branch = 0; branch < options.max_branches; ++branch) {
      const uint32_t far = farthest(dist, referenced);
      if (!(dist[far] > reach)) break;
      const std::vector<uint32_t> path = path_to_set(edges, ve, cost, far, on_cut);
      if (path.empty()) break;
      std::vector<uint32_t> added;
      for (uint32_t e : path) {
        in_cut[e] = 1;
        ++degree[edges[e].a], ++degree[edges[e].b];
        for (uint32_t v : {edges[e].a, edges[e].b})
          if (!on_cut[v]) on_cut[v] = 1, added.push_back(v);
      }
      dijkstra_update(edges, ve, length, added, dist, via);
      ++cut.branches;
    }
  }
  cut.seam_edges = 0;
  for (uint32_t e = 0; e < edges.size(); ++e)
    if (in_cut[e])
      ++cut.seam_edges, cut.seam_length += length[e], cut.seam.push_back({edges[e].a, edges[e].b});

  // Wedges: corners joined across the interior edges off the cut.
  UnionFind corners = corner_wedges(part, table, [&](uint32_t e) { return !in_cut[e]; });
  std::vector<uint32_t> vertex_of_root(nf * 3, kNone);
  std::vector<uint32_t> copies(n, 0);
  cut.disc.triangles.resize(nf);
  for (uint32_t c = 0; c < nf * 3; ++c) {
    const uint32_t root = corners.find(c);
    const uint32_t v = part.triangles[c / 3][c % 3];
    if (vertex_of_root[root] == kNone) {
      vertex_of_root[root] = uint32_t(cut.disc.positions.size());
      cut.disc.positions.push_back(part.positions[v]);
      cut.original_of.push_back(v);
      ++copies[v];
    }
    cut.disc.triangles[c / 3][c % 3] = vertex_of_root[root];
  }
  cut.seam_vertices =
      std::size_t(std::count_if(copies.begin(), copies.end(), [](uint32_t k) { return k > 1; }));
  {
    std::vector<char> on_seam(n, 0);
    for (uint32_t e = 0; e < edges.size(); ++e)
      if (in_cut[e]) on_seam[edges[e].a] = on_seam[edges[e].b] = 1;
    for (uint32_t d = 0; d < cut.original_of.size(); ++d)
      if (on_seam[cut.original_of[d]]) cut.seam_copies.push_back(d);
  }
  {
    // The disc's boundary: every copy of a seam vertex and of a boundary vertex of the part.
    std::vector<char> disc_boundary(cut.disc.positions.size(), 0);
    for (uint32_t c : cut.seam_copies) disc_boundary[c] = 1;
    for (uint32_t d = 0; d < cut.original_of.size(); ++d)
      if (on_boundary[cut.original_of[d]]) disc_boundary[d] = 1;
    cut.chords_split = split_chords(cut.disc, cut.original_of, disc_boundary);
  }

  // A disc by construction, checked cheaply: a connected surface with a boundary is a disc
  // when V - E + F = 1. Each seam edge became two edges, each split chord added one vertex,
  // three edges and two faces (so chords leave V - E + F as it was).
  {
    const long long v = (long long)cut.original_of.size() - (long long)cut.chords_split;
    const long long e = (long long)edges.size() + (long long)cut.seam_edges;
    const bool has_boundary = cut.seam_edges > 0 || cut.boundary_loops > 0;
    if (!has_boundary || v - e + (long long)nf != 1)
      throw TopologyError("cut_to_disc: cutting along " + std::to_string(cut.seam_edges) +
                          " edges did not give a disc (V - E + F = " + std::to_string(v - e + (long long)nf) +
                          "; a part this small cannot be cut)");
  }
  assert(topology(cut.disc).is_disc);
  add_time(times, "cut",
           std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  return cut;
}

}  // namespace meshwave
