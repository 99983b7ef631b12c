// Topology of a triangle mesh: the report `meshwave info` prints and the disc
// check every parameterizing stage needs (paper §2 step 1 assumes M is a
// manifold disc; DESIGN.md "The pipeline", first arrow: "checked: manifold
// disc").
//
// Definitions (match ../shared/data/README.md):
// - vertices: vertices referenced by at least one non-degenerate triangle
//   (isolated ones are counted in isolated_vertices only);
// - edges: distinct undirected vertex pairs of the non-degenerate triangles;
// - a triangle is degenerate when two of its indices are equal (it is left
//   out of every other count) or its 3D area is exactly zero (it is counted);
// - boundary loops: connected components of the graph of boundary edges
//   (edges with one incident triangle);
// - euler = V - E + F; genus = sum over components of (2 - b_c - chi_c) / 2,
//   defined only when the mesh is edge- and vertex-manifold and orientable.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "host/mesh/mesh.h"

namespace meshwave {

inline constexpr std::uint32_t kNoVertex = 0xffffffffu;

struct TopologyReport {
  std::size_t vertices = 0;           // referenced vertices
  std::size_t isolated_vertices = 0;  // positions no triangle references
  std::size_t faces = 0;              // triangles with three distinct indices
  std::size_t edges = 0;
  std::size_t components = 0;  // connected via shared vertices
  std::size_t boundary_edges = 0;
  std::size_t boundary_loops = 0;
  long long euler = 0;                    // V - E + F
  std::optional<int> genus;               // empty when not manifold or not orientable
  std::size_t non_manifold_edges = 0;     // edges with more than two triangles
  std::size_t non_manifold_vertices = 0;  // vertices whose triangles form more than one fan
  std::size_t degenerate_faces = 0;       // repeated index or zero area
  std::size_t inconsistent_edges = 0;     // manifold edges whose two triangles disagree in orientation
  bool orientable = true;                 // false when orientation cannot be made consistent
  bool is_disc = false;                   // 1 component, manifold, orientable, 1 loop, genus 0
  // Boundary loops as vertex indices in order; each loop follows the
  // direction of its triangles' edges, so a disc with CCW triangles has a CCW
  // boundary. Filled only when every boundary vertex is manifold (otherwise
  // a loop's order is ambiguous); the longest loop first.
  std::vector<std::vector<std::uint32_t>> boundary_loop_vertices;
};

// Computes the report. Throws InputError when a triangle index is out of range.
TopologyReport topology(const Mesh& mesh);

// One line describing the report ("22199 V, 43779 F, 1 component, 1 boundary
// loop, genus 0, disc").
std::string describe(const TopologyReport& report);

// Throws TopologyError naming `what` (file/mesh) and why the mesh is not a
// manifold disc (components, boundary loops, genus, non-manifold edges or
// vertices, orientation).
void require_disc(const TopologyReport& report, const std::string& what);

}  // namespace meshwave
