// Step 2 of the pipeline (paper §2, step 2: "M is simplified to M_i ... synchronously so
// does P"; DESIGN.md §2): the editable proxy M_i, a decimation of M whose surviving
// vertices keep their uv, so P_i is P restricted to the survivors.
//
// Decimation: halfedge collapses ordered by Garland & Heckbert 1997 quadric error (OpenMesh's
// ModQuadricT cost; survivors keep their 3D position), either by OpenMesh's DecimaterT or by
// our faster lazy-queue loop over the same OpenMesh mesh, plus our uv guard, which
// rejects any collapse that would flip or degenerate a triangle in uv, never removes one of
// the four corners, and lets a boundary vertex collapse only along a boundary edge onto a
// vertex on the same side of the square. The proxy's uv triangulation therefore tiles the
// square.
#pragma once

#include <array>
#include <cstdint>
#include <glm/vec2.hpp>
#include <vector>

#include "host/common/timings.h"
#include "host/mesh/mesh.h"
#include "host/param/parameterize.h"

namespace meshwave::proxy {

// Which collapse loop drives the decimation.
enum class Driver {
  lazy_queue,  // our loop over the OpenMesh mesh: the same quadric cost and uv guard, a lazy
               // 4-ary priority queue whose entries are lower bounds, legality tested only when
               // an entry reaches the top (docs/BENCHMARKS.md "Proxy" counts the tests), each
               // vertex's cheapest collapse kept up to date incrementally (after v0 -> v1 a
               // neighbour compares its cheapest with its new collapse into v1), OpenMesh's
               // collapse steps on the kernel's arrays, no garbage collection of the whole mesh
               // (default)
  openmesh,    // OpenMesh DecimaterT + ModQuadricT + ModUvGuard (the reference)
};

struct Options {
  // Proxy vertex count to reach. 0: 1% of the mesh's vertices, at least 64 (and at most all).
  // Must be in [4, vertices] otherwise.
  uint32_t target_vertices = 0;
  // A collapse is rejected when a resulting uv triangle has 2*area <= min_uv_shape * (longest
  // uv edge)^2, i.e. a smallest angle below about min_uv_shape radians (degenerate in uv).
  double min_uv_shape = 1e-9;
  // Collapse driver.
  Driver driver = Driver::lazy_queue;
  // Reject collapses that flip/degenerate a uv triangle or leave the square (our module).
  // false gives OpenMesh's plain quadric decimation, for benchmarks only: it may flip.
  bool guard_uv = true;
  // Vertices no collapse may remove (indices into the mesh), besides the corners: the seam
  // copies of a cut closed mesh (host/mesh/cut.h), so that both sides of a seam keep the same
  // vertices and the welded proxy is watertight.
  std::vector<uint32_t> locked_vertices;
  // Per vertex (empty: none): its vertex in a welded proxy, equal for the copies of one seam
  // vertex. No collapse may then give the welded proxy an edge twice or an edge between two
  // copies (lazy_queue driver only).
  std::vector<uint32_t> weld_of;
  // Large discs are decimated in two phases (issue 22): first each tile of a tiles x tiles grid
  // over the square, independently and on the host threads, down to about tile_keep x the
  // target; then the whole mesh from the tiles' survivors, with their merged quadrics. A vertex
  // on a seam between tiles, or beside one, stays put in the first phase, so every collapse a
  // tile takes is tested and costed as on the whole mesh. The result does not depend on the
  // thread count. 0: automatic, about tile_vertices vertices per tile (at least 2 x 2 tiles);
  // 1: one phase. Meshes under tile_min_vertices, cut closed meshes (weld_of), the openmesh
  // driver and unguarded decimation take one phase.
  uint32_t tiles = 0;
  uint32_t tile_vertices = 65536;
  uint32_t tile_keep = 8;
  // A second tiled round after the first (tiles of about tile_vertices of the first round's
  // survivors, at least 2 x 2) down to tile_keep_second x the target, when the survivors are at
  // least twice that and at least tile_vertices: the whole-mesh phase then starts from fewer
  // vertices. 0: none.
  uint32_t tile_keep_second = 2;
  uint32_t tile_min_vertices = 200000;
};

struct Proxy {
  Mesh mesh;                              // the proxy M_i (survivors' original positions)
  std::vector<glm::dvec2> uv;             // P_i: one uv per proxy vertex (the survivor's uv)
  std::vector<uint32_t> original_vertex;  // per proxy vertex: its index in the original mesh
  std::array<uint32_t, 4> corners{};      // proxy vertices at (0,0), (1,0), (1,1), (0,1)
  // Checks of the result:
  int flipped = 0;               // proxy triangles with signed uv area <= 0
  double uv_area_sum = 0.0;      // sum of signed proxy uv areas (1 when it tiles the square)
  uint32_t target_vertices = 0;  // the target the decimation aimed at
  // Tiles of the first phase (Options::tiles squared), 1 when the mesh was decimated in one
  // phase. Not kept in the prepare cache (a proxy read from it says 1).
  uint32_t first_phase_tiles = 1;
};

// Builds the proxy of `mesh` with parameterization `param` (from parameterize(mesh)).
// Throws InputError when the target count is out of range or param does not belong to mesh.
// With `times`, adds the decimation's wall time to stage "proxy".
Proxy build_proxy(const Mesh& mesh, const param::Parameterization& param, const Options& options = {},
                  StageTimes* times = nullptr);

// The target an Options::target_vertices of 0 means for a mesh of `vertices` vertices.
uint32_t default_proxy_vertices(uint32_t vertices);

}  // namespace meshwave::proxy
