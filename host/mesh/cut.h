// Every mesh of a real asset made editable (paper §2 step 1 needs "a manifold
// disc"; DESIGN.md "The pipeline", first arrow; docs/CLOSED_MESHES.md): a mesh
// is split into its connected parts, and each part that is not a disc is cut
// open along a cut graph.
//
// The cut graph follows Gu, Gortler & Hoppe 2002 ("Geometry images", §3.1):
// a spanning tree of the dual graph is grown (here a maximum spanning tree
// under the seam cost below, so the edges it crosses are the ones a seam
// should avoid), the primal edges it does not cross form a graph that holds
// every handle and boundary loop, and its dangling branches are pruned. What
// is left is 2g loops plus paths joining the boundary loops. A closed genus-0
// part prunes to nothing; it gets the path between the two ends of its
// (approximate) geodesic diameter. Then, as GGH's augmentation does for the
// worst-stretched point, paths are added from the vertex farthest from the
// cut while it is far (a protrusion such as an ear or a leg flattened without
// a cut is squeezed into a sliver of the square).
//
// Seam cost of an edge: length x (0.1 + (1 + cos theta) / 2), theta the angle
// between the normals of its two faces. Seams therefore prefer short edges and
// creases, where a seam hides. Paths (the diameter, the branches) are shortest
// in this cost; "far" is measured in length.
//
// Cutting duplicates every seam vertex once per wedge (the fan of triangles
// between two seam edges). The cut mesh is a disc; `original_of` maps each of
// its vertices back. Interior edges of the cut mesh whose two ends are both on
// its boundary (chords; a jagged seam makes many) would give zero-area uv
// triangles on one side of the square (an "ear", host/param/parameterize.h),
// so each is split at its midpoint by one vertex that belongs to no original
// vertex (original_of = kNoVertex).
#pragma once

#include <cstdint>
#include <glm/vec2.hpp>
#include <string>
#include <vector>

#include "host/common/timings.h"
#include "host/mesh/mesh.h"
#include "host/mesh/topology.h"

namespace meshwave {

// One connected part of a mesh (connected through shared vertices).
struct MeshPart {
  Mesh mesh;                          // the part's own vertices and triangles
  std::vector<uint32_t> vertex_of;    // per part vertex: its index in the whole mesh
  std::vector<uint32_t> triangle_of;  // per part triangle: its index in the whole mesh
};

// The connected parts of `mesh`, in the order of their first triangle, each
// part's vertices in ascending order of their mesh index and its triangles in
// mesh order (a mesh of one part whose every vertex is referenced is that part,
// index for index). Vertices no triangle references belong to no part.
std::vector<MeshPart> split_parts(const Mesh& mesh);

struct CutOptions {
  // Paths are added from the vertex farthest (along edges) from the cut while
  // that distance exceeds branch_reach x sqrt(surface area); 0 adds none.
  double branch_reach = 0.35;
  // At most this many such paths.
  int max_branches = 4;
  // The caller has checked that the part is manifold and consistently oriented
  // (first_manifold_problem), so cut_to_disc skips that check.
  bool manifold_checked = false;
};

struct DiscCut {
  Mesh disc;                          // the cut mesh: a topological disc (the input when it was one)
  std::vector<uint32_t> original_of;  // per disc vertex: the input vertex it copies, or kNoVertex
  // Disc vertices that copy a vertex on the seam (every copy, path ends included).
  std::vector<uint32_t> seam_copies;
  std::vector<glm::uvec2> seam;    // the input's edges the cut runs along (vertex pairs, lower first)
  bool was_cut = false;            // false: the input was a disc and is returned as it is
  int genus = 0;                   // of the input
  std::size_t boundary_loops = 0;  // of the input
  std::size_t seam_edges = 0;      // input edges the cut runs along (not counting the boundary)
  std::size_t seam_vertices = 0;   // input vertices with more than one copy
  std::size_t branches = 0;        // paths added towards far vertices
  std::size_t chords_split = 0;    // vertices inserted to split chords
  double seam_length = 0.0;        // total 3D length of the seam edges
};

// An undirected edge of a mesh with its (at most two, when manifold) faces.
struct MeshEdge {
  uint32_t a = 0, b = 0;                          // a < b
  uint32_t face[2] = {0xffffffffu, 0xffffffffu};  // faces in order of appearance
  uint32_t count = 0;                             // triangles using the edge
  bool forward[2] = {false, false};               // face k traverses a -> b
};

// The edges of a mesh in the order of (lower vertex, upper vertex), and the
// edge of each face corner k -> k + 1. The manifold check and the cut read it;
// a caller that checks the whole mesh keeps it for the cut of a mesh that is
// its own only part (split_parts: index for index).
struct MeshEdgeTable {
  std::vector<MeshEdge> edges;
  std::vector<uint32_t> face_edges;  // 3 per face
};

// The table of `mesh` (a counting sort of its half-edges by lower vertex).
// Throws InputError on a vertex index out of range or a triangle that repeats
// a vertex.
MeshEdgeTable mesh_edge_table(const Mesh& mesh);

// Cuts one connected, manifold, orientable part into a disc. Throws
// TopologyError when it is not one connected part, or names the first
// non-manifold edge or vertex, or the first edge whose two triangles disagree
// in orientation. With `times`, adds its wall time to stage "cut".
DiscCut cut_to_disc(const Mesh& part, const CutOptions& options = {}, StageTimes* times = nullptr);
// The same on the part's edge table built before (mesh_edge_table(part),
// checked by first_manifold_problem): the manifold check is not repeated. The
// table must be this part's own (a debug build asserts it corner by corner).
DiscCut cut_to_disc(const Mesh& part, const MeshEdgeTable& table, const CutOptions& options,
                    StageTimes* times = nullptr);

// The first problem that stops a mesh being cut (non-manifold edge or vertex,
// inconsistent orientation), as one line naming the vertex indices; empty when
// there is none.
std::string first_manifold_problem(const Mesh& mesh);
// The same on the mesh's edge table (mesh_edge_table).
std::string first_manifold_problem(const Mesh& mesh, const MeshEdgeTable& table);

}  // namespace meshwave
