// Procedural test meshes (discs unless said otherwise). Every engineer's tests
// use these, so they are deterministic: the same arguments (and seed) give the
// same Mesh, bit for bit, on every machine. Triangles are counter-clockwise seen
// from +z (the side the surfaces bulge towards), so each result is an oriented
// manifold disc with one boundary loop.
#pragma once

#include <cstdint>
#include <vector>

#include "host/mesh/mesh.h"

namespace meshwave::generate {

// Flat n x n vertex grid over [0,1]^2 at z = 0, vertex (i, j) at index j*n + i
// with position (i/(n-1), j/(n-1), 0); each quad split along the same diagonal
// (from (i,j) to (i+1,j+1)). n >= 2. Its mean-value map onto the square is the
// identity (the corners are vertices 0, n-1, n*n-1, n*(n-1)).
Mesh square_grid(uint32_t n);

// Spherical cap: the part of the unit sphere within `angle` radians of the +z
// pole (angle in (0, pi); pi*0.75 is a deep cap), meshed as `rings` rings of
// vertices around the pole with `segments` vertices each (plus the pole).
Mesh spherical_cap(uint32_t rings, uint32_t segments, double angle = 0.75 * 3.14159265358979323846);

// Flat disc of radius 1 (`rings` x `segments` polar mesh plus a centre vertex)
// with a tall narrow Gaussian bump at the centre: z = height * exp(-r^2 / (2 width^2)).
Mesh bump_disc(uint32_t rings, uint32_t segments, double height = 1.0, double width = 0.1);

// Long thin flat strip [0, length] x [0, 1], nx x ny vertices (nx along the
// length), quads split along one diagonal.
Mesh thin_strip(uint32_t nx, uint32_t ny, double length = 20.0);

// Flat unit disc (polar mesh) whose interior vertices are jittered by a seeded
// random amount, and where `slivers` randomly chosen interior vertices are moved
// almost onto an edge of their one ring, leaving triangles with angles near 0
// (still valid: positive area, same connectivity).
Mesh sliver_disc(uint32_t rings, uint32_t segments, uint32_t slivers, uint64_t seed);

// Flat n x n grid over [0,1]^2 graded toward the corner (0,0): vertex (i, j) at
// ((i/(n-1))^p, (j/(n-1))^p, 0) with p = `grading` > 1 (cells near (0,0) are
// much smaller than near (1,1)).
Mesh corner_refined_square(uint32_t n, double grading = 3.0);

// Unit polar disc with seeded random smooth bumps: z = sum of `bumps` Gaussians
// of random centre, width and signed height (amplitude scales the heights).
Mesh bumpy_disc(uint32_t rings, uint32_t segments, uint32_t bumps, uint64_t seed, double amplitude = 0.2);

}  // namespace meshwave::generate

// ---- closed, higher-genus and multi-part meshes (not discs) -----------------
namespace meshwave::generate {

// Unit sphere, `rings` latitude rings of `segments` vertices plus two poles,
// radially displaced by `bumps` seeded Gaussian bumps (relative height
// `amplitude`; 0 bumps: the plain sphere). Closed, genus 0.
Mesh uv_sphere(uint32_t rings, uint32_t segments, uint32_t bumps = 0, uint64_t seed = 1,
               double amplitude = 0.1);

// Torus of major radius `major` and tube radius `minor`, `segments` x `tube`
// vertices, the tube rippled by `ripple` x minor along both angles. Genus 1.
Mesh torus(uint32_t segments, uint32_t tube, double major = 1.0, double minor = 0.4, double ripple = 0.0);

// Flat annulus (radii `inner` and 1) with a smooth ripple of height `ripple`:
// `rings` x `segments` vertices, two boundary loops.
Mesh annulus(uint32_t rings, uint32_t segments, double inner = 0.4, double ripple = 0.05);

// A pair of pants: uv_sphere with three caps of `hole_angle` radians removed
// (around +z and two equator directions 120 degrees apart). Genus 0, three
// boundary loops.
Mesh pants(uint32_t rings, uint32_t segments, double hole_angle = 0.45);

// The surface of a set of unit voxels (filled[x + nx*(y + ny*z)]), each voxel
// face split into `subdivisions`^2 quads (two triangles each), centred at the
// origin and scaled by 1 / max(nx, ny, nz); then `smoothing` rounds of
// uniform Laplacian smoothing (0: sharp edges). The voxel set must be
// face-connected and have no two voxels meeting only at an edge or a corner.
Mesh voxel_surface(uint32_t nx, uint32_t ny, uint32_t nz, const std::vector<char>& filled,
                   uint32_t subdivisions, uint32_t smoothing = 0);

// A cube with sharp edges: voxel_surface of one voxel.
Mesh sharp_cube(uint32_t subdivisions);

// A double torus (genus 2): a 5 x 3 x 1 voxel slab with two holes, smoothed.
Mesh double_torus(uint32_t subdivisions, uint32_t smoothing = 20);

// Concatenates meshes (vertices renumbered; no welding): a multi-part mesh.
Mesh concatenate(const std::vector<Mesh>& meshes);

}  // namespace meshwave::generate
