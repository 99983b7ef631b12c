#include "host/mesh/topology.h"

#include <algorithm>
#include <glm/geometric.hpp>
#include <numeric>
#include <unordered_map>

#include "host/common/errors.h"

namespace meshwave {
namespace {

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<std::uint32_t> parent_;
};

struct HalfEdge {
  std::uint32_t lo, hi;  // undirected key
  std::uint32_t face;
  bool forward;  // true when the face traverses lo -> hi
};

}  // namespace

TopologyReport topology(const Mesh& mesh) {
  TopologyReport r;
  const std::size_t n = mesh.positions.size();
  std::vector<std::uint32_t> faces;  // indices of the non-repeated triangles
  faces.reserve(mesh.triangles.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const glm::uvec3 t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k)
      if (t[k] >= n)
        throw InputError("triangle " + std::to_string(f) + " references vertex " + std::to_string(t[k]) +
                         " of " + std::to_string(n));
    if (t.x == t.y || t.y == t.z || t.x == t.z) {
      ++r.degenerate_faces;
      continue;
    }
    const glm::dvec3 c =
        glm::cross(mesh.positions[t.y] - mesh.positions[t.x], mesh.positions[t.z] - mesh.positions[t.x]);
    if (c.x == 0.0 && c.y == 0.0 && c.z == 0.0) ++r.degenerate_faces;
    faces.push_back(static_cast<std::uint32_t>(f));
  }
  r.faces = faces.size();

  std::vector<char> referenced(n, 0);
  UnionFind vertex_sets(n);
  for (std::uint32_t f : faces) {
    const glm::uvec3 t = mesh.triangles[f];
    referenced[t.x] = referenced[t.y] = referenced[t.z] = 1;
    vertex_sets.unite(t.x, t.y);
    vertex_sets.unite(t.x, t.z);
  }
  r.vertices = static_cast<std::size_t>(std::count(referenced.begin(), referenced.end(), 1));
  r.isolated_vertices = n - r.vertices;

  // Undirected edges from sorted half-edges.
  std::vector<HalfEdge> half;
  half.reserve(faces.size() * 3);
  for (std::uint32_t local = 0; local < faces.size(); ++local) {
    const glm::uvec3 t = mesh.triangles[faces[local]];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      half.push_back({std::min(a, b), std::max(a, b), local, a < b});
    }
  }
  std::sort(half.begin(), half.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return x.lo != y.lo ? x.lo < y.lo : x.hi != y.hi ? x.hi < y.hi : x.face < y.face;
  });

  // Orientation propagation: parity[f] = whether face f must be flipped.
  std::vector<std::vector<std::pair<std::uint32_t, bool>>> adjacency(
      faces.size());                                              // (neighbour, must_differ)
  std::vector<std::pair<std::uint32_t, std::uint32_t>> boundary;  // directed as in the face
  std::size_t i = 0;
  while (i < half.size()) {
    std::size_t j = i;
    while (j < half.size() && half[j].lo == half[i].lo && half[j].hi == half[i].hi) ++j;
    const std::size_t count = j - i;
    ++r.edges;
    if (count == 1) {
      const HalfEdge& h = half[i];
      boundary.push_back(h.forward ? std::make_pair(h.lo, h.hi) : std::make_pair(h.hi, h.lo));
    } else if (count == 2) {
      const bool same_direction = half[i].forward == half[i + 1].forward;
      if (same_direction) ++r.inconsistent_edges;
      adjacency[half[i].face].push_back({half[i + 1].face, same_direction});
      adjacency[half[i + 1].face].push_back({half[i].face, same_direction});
    } else {
      ++r.non_manifold_edges;
    }
    i = j;
  }
  r.boundary_edges = boundary.size();

  std::vector<int> parity(faces.size(), -1);
  std::vector<std::uint32_t> stack;
  for (std::uint32_t s = 0; s < faces.size() && r.orientable; ++s) {
    if (parity[s] >= 0) continue;
    parity[s] = 0;
    stack.assign(1, s);
    while (!stack.empty() && r.orientable) {
      const std::uint32_t f = stack.back();
      stack.pop_back();
      for (auto [g, differ] : adjacency[f]) {
        const int want = parity[f] ^ (differ ? 1 : 0);
        if (parity[g] < 0) {
          parity[g] = want;
          stack.push_back(g);
        } else if (parity[g] != want) {
          r.orientable = false;
          break;
        }
      }
    }
  }

  // Non-manifold vertices: the triangles around a vertex must form one fan
  // (connected through edges incident to the vertex).
  std::vector<std::uint32_t> offsets(n + 1, 0);
  for (std::uint32_t f : faces)
    for (int k = 0; k < 3; ++k) ++offsets[mesh.triangles[f][k] + 1];
  for (std::size_t v = 0; v < n; ++v) offsets[v + 1] += offsets[v];
  std::vector<std::uint32_t> corner_face(offsets.back());
  {
    std::vector<std::uint32_t> fill(offsets.begin(), offsets.end() - 1);
    for (std::uint32_t local = 0; local < faces.size(); ++local)
      for (int k = 0; k < 3; ++k) corner_face[fill[mesh.triangles[faces[local]][k]]++] = local;
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> around;  // (other vertex, slot)
  for (std::size_t v = 0; v < n; ++v) {
    const std::uint32_t begin = offsets[v], end = offsets[v + 1];
    if (end - begin <= 1) continue;
    around.clear();
    for (std::uint32_t s = begin; s < end; ++s) {
      const glm::uvec3 t = mesh.triangles[faces[corner_face[s]]];
      for (int k = 0; k < 3; ++k)
        if (t[k] != v) around.push_back({t[k], s - begin});
    }
    std::sort(around.begin(), around.end());
    UnionFind fans(end - begin);
    for (std::size_t a = 1; a < around.size(); ++a)
      if (around[a].first == around[a - 1].first) fans.unite(around[a].second, around[a - 1].second);
    std::size_t roots = 0;
    for (std::uint32_t s = 0; s < end - begin; ++s) roots += fans.find(s) == s;
    if (roots > 1) ++r.non_manifold_vertices;
  }

  // Components and boundary loops.
  std::unordered_map<std::uint32_t, std::size_t> component_of_root;
  for (std::size_t v = 0; v < n; ++v)
    if (referenced[v])
      component_of_root.emplace(vertex_sets.find(static_cast<std::uint32_t>(v)), component_of_root.size());
  r.components = component_of_root.size();
  UnionFind loop_sets(n);
  for (auto [a, b] : boundary) loop_sets.unite(a, b);
  std::vector<char> is_boundary(n, 0);
  for (auto [a, b] : boundary) is_boundary[a] = is_boundary[b] = 1;
  std::vector<std::size_t> loops_per_component(r.components, 0);
  for (std::size_t v = 0; v < n; ++v)
    if (is_boundary[v] && loop_sets.find(static_cast<std::uint32_t>(v)) == v) {
      ++r.boundary_loops;
      ++loops_per_component[component_of_root.at(vertex_sets.find(static_cast<std::uint32_t>(v)))];
    }

  r.euler =
      static_cast<long long>(r.vertices) - static_cast<long long>(r.edges) + static_cast<long long>(r.faces);
  if (r.non_manifold_edges == 0 && r.non_manifold_vertices == 0 && r.orientable) {
    std::vector<long long> chi(r.components, 0);
    for (std::size_t v = 0; v < n; ++v)
      if (referenced[v]) ++chi[component_of_root.at(vertex_sets.find(static_cast<std::uint32_t>(v)))];
    for (std::uint32_t f : faces) ++chi[component_of_root.at(vertex_sets.find(mesh.triangles[f].x))];
    for (std::size_t e = 0; e < half.size();) {
      std::size_t j = e;
      while (j < half.size() && half[j].lo == half[e].lo && half[j].hi == half[e].hi) ++j;
      --chi[component_of_root.at(vertex_sets.find(half[e].lo))];
      e = j;
    }
    long long genus = 0;
    for (std::size_t c = 0; c < r.components; ++c)
      genus += (2 - static_cast<long long>(loops_per_component[c]) - chi[c]) / 2;
    r.genus = static_cast<int>(genus);
  }
  r.is_disc = r.components == 1 && r.non_manifold_edges == 0 && r.non_manifold_vertices == 0 &&
              r.orientable && r.boundary_loops == 1 && r.genus && *r.genus == 0;

  // Ordered loops when every boundary vertex has exactly one boundary edge out and in.
  std::vector<std::uint32_t> next(n, kNoVertex), in_count(n, 0);
  bool simple = true;
  for (auto [a, b] : boundary) {
    if (next[a] != kNoVertex) simple = false;
    next[a] = b;
    if (++in_count[b] > 1) simple = false;
  }
  if (simple) {
    std::vector<char> visited(n, 0);
    for (auto [start, unused] : boundary) {
      if (visited[start]) continue;
      std::vector<std::uint32_t> loop;
      std::uint32_t v = start;
      while (!visited[v] && v != kNoVertex) {
        visited[v] = 1;
        loop.push_back(v);
        v = next[v];
      }
      r.boundary_loop_vertices.push_back(std::move(loop));
    }
    std::stable_sort(r.boundary_loop_vertices.begin(), r.boundary_loop_vertices.end(),
                     [](const auto& a, const auto& b) { return a.size() > b.size(); });
  }
  return r;
}

std::string describe(const TopologyReport& r) {
  std::string s = std::to_string(r.vertices) + " V, " + std::to_string(r.faces) + " F, " +
                  std::to_string(r.components) + (r.components == 1 ? " component, " : " components, ") +
                  std::to_string(r.boundary_loops) +
                  (r.boundary_loops == 1 ? " boundary loop, " : " boundary loops, ");
  s += r.genus ? "genus " + std::to_string(*r.genus) : std::string("genus undefined");
  if (r.non_manifold_edges) s += ", " + std::to_string(r.non_manifold_edges) + " non-manifold edges";
  if (r.non_manifold_vertices) s += ", " + std::to_string(r.non_manifold_vertices) + " non-manifold vertices";
  if (!r.orientable) s += ", not orientable";
  if (r.degenerate_faces) s += ", " + std::to_string(r.degenerate_faces) + " degenerate faces";
  if (r.is_disc)
    s += ", disc";
  else if (r.boundary_loops == 0 && r.components == 1 && r.genus)
    s += ", closed";
  return s;
}

void require_disc(const TopologyReport& r, const std::string& what) {
  if (r.is_disc) return;
  std::string why;
  if (r.faces == 0)
    why = "it has no triangles";
  else if (r.non_manifold_edges)
    why = std::to_string(r.non_manifold_edges) + " non-manifold edges";
  else if (r.non_manifold_vertices)
    why = std::to_string(r.non_manifold_vertices) + " non-manifold vertices";
  else if (!r.orientable)
    why = "it is not orientable";
  else if (r.components != 1)
    why = std::to_string(r.components) + " connected components (need 1)";
  else if (r.boundary_loops == 0)
    why = "it is closed (no boundary loop; cut it open first)";
  else if (r.boundary_loops != 1)
    why = std::to_string(r.boundary_loops) + " boundary loops (need 1)";
  else
    why = "genus " + std::to_string(r.genus.value_or(-1)) + " (need 0)";
  throw TopologyError(what + ": not a manifold disc: " + why + " [" + describe(r) + "]");
}

}  // namespace meshwave
