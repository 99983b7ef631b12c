#include "host/mesh/topology.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <glm/geometric.hpp>
#include <numeric>

#include "host/common/errors.h"
#include "host/mesh/union_find.h"

namespace meshwave {
namespace {

// A half-edge in the bucket of its lower vertex lo.
struct HalfEdge {
  std::uint32_t hi;            // the higher vertex
  std::uint32_t face_forward;  // face << 1 | (1 when the face traverses lo -> hi)
  std::uint32_t face() const { return face_forward >> 1; }
  bool forward() const { return face_forward & 1u; }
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

  // Undirected edges: half-edges bucketed by their lower vertex lo (a counting sort; faces
  // ascending within a bucket), each bucket then stably sorted by hi. O(F) and 8 bytes per
  // half-edge (fresh memory costs page faults: a comparison sort of 16-byte records was most
  // of this function at 1M vertices).
  std::vector<std::uint32_t> lo_start(n + 1, 0);
  for (std::uint32_t f : faces) {
    const glm::uvec3 t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) ++lo_start[std::min(t[k], t[(k + 1) % 3]) + 1];
  }
  for (std::size_t v = 0; v < n; ++v) lo_start[v + 1] += lo_start[v];
  std::vector<HalfEdge> half(faces.size() * 3);
  {
    std::vector<std::uint32_t> fill(lo_start.begin(), lo_start.end() - 1);
    for (std::uint32_t local = 0; local < faces.size(); ++local) {
      const glm::uvec3 t = mesh.triangles[faces[local]];
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a = t[k], b = t[(k + 1) % 3];
        half[fill[std::min(a, b)]++] = {std::max(a, b), local << 1 | (a < b ? 1u : 0u)};
      }
    }
  }
  // Orientation: a union-find over faces that keeps each face's parity (flip or not) relative
  // to its root; a manifold edge whose faces disagree (or agree) demands differing (equal)
  // parities, and a contradiction means not orientable.
  std::vector<std::uint32_t> face_parent(faces.size());
  std::vector<std::uint8_t> face_parity(faces.size(), 0);  // relative to face_parent
  std::iota(face_parent.begin(), face_parent.end(), 0u);
  auto face_root = [&](std::uint32_t f, std::uint8_t& parity) {
    std::uint32_t root = f;
    parity = 0;
    while (face_parent[root] != root) parity ^= face_parity[root], root = face_parent[root];
    // Path compression: point every face on the way at the root with its total parity.
    std::uint8_t rest = parity;
    while (face_parent[f] != root && f != root) {
      const std::uint32_t up = face_parent[f];
      const std::uint8_t own = face_parity[f];
      face_parent[f] = root;
      face_parity[f] = rest;
      rest ^= own;
      f = up;
    }
    return root;
  };
  std::vector<std::uint32_t> edges_from(n, 0);                    // distinct edges whose lower vertex is v
  std::vector<std::pair<std::uint32_t, std::uint32_t>> boundary;  // directed as in the face
  for (std::size_t v = 0; v < n; ++v) {
    HalfEdge* first = half.data() + lo_start[v];
    HalfEdge* last = half.data() + lo_start[v + 1];
    for (HalfEdge* it = first + (first != last); it < last; ++it)
      for (HalfEdge* back = it; back != first && (back - 1)->hi > back->hi; --back)
        std::swap(*back, *(back - 1));
    for (HalfEdge* i = first; i < last;) {
      HalfEdge* j = i;
      while (j < last && j->hi == i->hi) ++j;
      const std::size_t count = std::size_t(j - i);
      ++r.edges;
      ++edges_from[v];
      const std::uint32_t lo = std::uint32_t(v);
      if (count == 1) {
        boundary.push_back(i->forward() ? std::make_pair(lo, i->hi) : std::make_pair(i->hi, lo));
      } else if (count == 2) {
        const bool same_direction = i[0].forward() == i[1].forward();
        if (same_direction) ++r.inconsistent_edges;
        std::uint8_t pf, pg;
        const std::uint32_t rf = face_root(i[0].face(), pf), rg = face_root(i[1].face(), pg);
        const std::uint8_t need = same_direction ? 1 : 0;
        if (rf != rg) {
          face_parent[rg] = rf;
          face_parity[rg] = std::uint8_t(pf ^ pg ^ need);
        } else if ((pf ^ pg) != need) {
          r.orientable = false;
        }
      } else {
        ++r.non_manifold_edges;
      }
      i = j;
    }
  }
  r.boundary_edges = boundary.size();
  std::vector<HalfEdge>().swap(half);
  std::vector<std::uint32_t>().swap(face_parent);
  std::vector<std::uint8_t>().swap(face_parity);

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
  std::vector<std::uint32_t> fan_parent;                        // union-find over the slots
  auto fan_root = [&](std::uint32_t x) {
    while (fan_parent[x] != x) x = fan_parent[x] = fan_parent[fan_parent[x]];
    return x;
  };
  for (std::size_t v = 0; v < n; ++v) {
    const std::uint32_t begin = offsets[v], end = offsets[v + 1];
    if (end - begin <= 1) continue;
    around.clear();
    for (std::uint32_t s = begin; s < end; ++s) {
      const glm::uvec3 t = mesh.triangles[faces[corner_face[s]]];
      for (int k = 0; k < 3; ++k)
        if (t[k] != v) around.push_back({t[k], s - begin});
    }
    if (around.size() <= 32) {  // insertion sort for the usual small fans
      for (std::size_t a = 1; a < around.size(); ++a)
        for (std::size_t b = a; b > 0 && around[b] < around[b - 1]; --b) std::swap(around[b], around[b - 1]);
    } else {
      std::sort(around.begin(), around.end());
    }
    fan_parent.resize(end - begin);
    std::iota(fan_parent.begin(), fan_parent.end(), 0u);
    std::size_t roots = end - begin;
    for (std::size_t a = 1; a < around.size(); ++a)
      if (around[a].first == around[a - 1].first) {
        const std::uint32_t x = fan_root(around[a].second), y = fan_root(around[a - 1].second);
        if (x != y) fan_parent[std::max(x, y)] = std::min(x, y), --roots;
      }
    if (roots > 1) ++r.non_manifold_vertices;
  }

  // Components and boundary loops.
  // component_of_root[root]: components numbered in order of their lowest vertex.
  std::vector<std::size_t> component_index(n, SIZE_MAX);
  std::size_t component_count = 0;
  for (std::size_t v = 0; v < n; ++v)
    if (referenced[v]) {
      std::size_t& c = component_index[vertex_sets.find(static_cast<std::uint32_t>(v))];
      if (c == SIZE_MAX) c = component_count++;
    }
  auto component_of_root = [&](std::uint32_t root) { return component_index[root]; };
  r.components = component_count;
  UnionFind loop_sets(n);
  for (auto [a, b] : boundary) loop_sets.unite(a, b);
  std::vector<char> is_boundary(n, 0);
  for (auto [a, b] : boundary) is_boundary[a] = is_boundary[b] = 1;
  std::vector<std::size_t> loops_per_component(r.components, 0);
  for (std::size_t v = 0; v < n; ++v)
    if (is_boundary[v] && loop_sets.find(static_cast<std::uint32_t>(v)) == v) {
      ++r.boundary_loops;
      ++loops_per_component[component_of_root(vertex_sets.find(static_cast<std::uint32_t>(v)))];
    }

  r.euler =
      static_cast<long long>(r.vertices) - static_cast<long long>(r.edges) + static_cast<long long>(r.faces);
  if (r.non_manifold_edges == 0 && r.non_manifold_vertices == 0 && r.orientable) {
    std::vector<long long> chi(r.components, 0);
    for (std::size_t v = 0; v < n; ++v)
      if (referenced[v]) ++chi[component_of_root(vertex_sets.find(static_cast<std::uint32_t>(v)))];
    for (std::uint32_t f : faces) ++chi[component_of_root(vertex_sets.find(mesh.triangles[f].x))];
    for (std::size_t v = 0; v < n; ++v)
      if (edges_from[v])
        chi[component_of_root(vertex_sets.find(static_cast<std::uint32_t>(v)))] -= edges_from[v];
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
      while (v != kNoVertex && !visited[v]) {  // an open chain ends at kNoVertex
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
