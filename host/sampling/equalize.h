// Density-equalizing flow of the sampling grid: adaptive sampling's default (DESIGN.md §4,
// the paper's §3 aim — samples uniform on the surface; docs/SAMPLING.md "The flow").
//
// The relaxation (relax.h) moves each sample towards a weighted mean of its four
// neighbours. It removes a density error a few cells wide in a few steps, one that spans the
// square in O(N^2) steps: at working resolutions it ends on its cap on a scan with ears
// (docs/SAMPLING.md "The flow"). The flow corrects the whole error at once.
//
// The grid is a map Phi from the index square (node i at xi_i = i / (N-1)) to uv, piecewise
// linear over the grid's triangles (diagonal (x,y)-(x+1,y+1)). Let a(xi) be the surface area
// per unit xi-area, piecewise constant over the N x N lattice's chord quads, g = a / mean(a).
// The map Psi that pushes the uniform density onto g (Moser's deformation method; Liao and
// Anderson 1992, "A new approach to grid generation") is the time-1 flow of
//     dx/dt = -grad psi(x) / ((1 - t) + t g(x)),   Laplace(psi) = g - 1,   d psi/dn = 0,
// and a(Psi(xi)) det DPsi(xi) = mean(a): the grid Phi(Psi(xi_i)) cuts every cell to the same
// area, up to how the surface curves inside a cell. A round solves psi on an R x R raster by
// cosine transforms, integrates every node with RK4 (steps sized per node), composes, and
// re-measures. The map runs coarse to fine (32, 64, ..., N nodes, each level measured on the
// N x N lattice, so a coarse map already equalizes what the finest grid will measure); the
// finest level's later rounds take a damped step (the surface answers a move more strongly
// than the piecewise-linear map predicts: undamped rounds stall, docs/SAMPLING.md "The flow").
// Fold-free by construction: the flow of a Lipschitz field is a bijection that keeps the
// square's sides (zero normal velocity), and a round whose discrete grid folds anyway is
// retried with g moved halfway towards 1 (never kept folded). Where g spans decades (a cut
// closed scan) a level turns "hard" (EqualizeOptions::hard_g): its rounds move a clipped g, as
// far as a fold guard lets each node go (docs/SAMPLING.md "Hard surfaces").
#pragma once

#include <cstdint>
#include <glm/vec2.hpp>
#include <span>
#include <vector>

#include "host/common/timings.h"
#include "host/sampling/locate.h"
#include "host/sampling/relax.h"

namespace meshwave::sampling {

struct EqualizeOptions {
  // Stop once the criterion |R|^-1 sum |D - mean D| / mean D (paper Eq. 3 on the quad
  // density, DESIGN.md §4) is below this.
  double epsilon = 0.005;
  // The map's first level has first_nodes^2 nodes (doubled up to N).
  uint32_t first_nodes = 32;
  // Rounds at most on each coarse level, and in each cycle of the finest.
  uint32_t coarse_rounds = 3;
  uint32_t max_rounds = 8;
  // A round whose full field folds at every step or does not lower the criterion is retried
  // with g clipped (flow_field) to [1/(2 clip), 2 clip], then to [1/clip, clip]: where
  // the surface is stretched thousands of times (a cut closed surface) the whole map in one
  // round folds, and its halvings made it worse. 0: never clipped (the default: with clipping
  // on, other discs lost rounds and missed the criterion; docs/SAMPLING.md "Hard surfaces").
  double round_clip = 0.0;
  // Where the flow does not reach epsilon, a second pass runs whose levels may turn "hard": a
  // level where a round's full field folds at its first step while g = a / mean(a) exceeds
  // hard_g on the N x N lattice (a surface stretched thousands of times, a cut closed scan,
  // whose damped rounds, g -> 1 + alpha (g - 1), still span decades and fold or gain little;
  // docs/SAMPLING.md "Hard surfaces"), and the levels after it. (The first pass is cut short
  // at a coarse level that keeps no round where a level would turn hard.) A hard level's
  // rounds first try g clipped to [1/c, c] (flow_field: every cell moves towards 1, none past
  // it), c = fold_clip at first, doubled after each round it helped (at most max_fold_clip);
  // then the full field; then square roots of c down to min_fold_clip; each step halved while
  // it does not help. A hard coarse level keeps a round that lowers the log-spread of g (the
  // criterion, on the density, is ruled there by the few smallest cells), and runs up to
  // max_hard_rounds rounds (instead of coarse_rounds, max_rounds) while each one gains
  // min_gain. fold_clip 0: no second pass (the relaxation then runs, and on the cut bunny ends
  // on its cap, at many times the cost). 8 (the default since 2026-12-25) converges the
  // cut bunny at N = 128, 256 and 512 with untangle_from_map; a surface the first pass
  // equalizes (every disc of ../shared/data, the Duck, the Fox) gets the same grid either way
  // (docs/SAMPLING.md "Hard surfaces").
  double hard_g = 16.0;
  double fold_clip = 8.0;
  double max_fold_clip = 64.0;
  double min_fold_clip = 1.25;
  uint32_t max_hard_rounds = 24;
  // A hard level's round whose grid folds is taken as far as a fold guard lets every node go:
  // no triangle keeps less than guard_keep of its area before the round (at most guard_rounds
  // passes); guard_rounds 0: retried with alpha halved, as on other levels.
  uint32_t guard_rounds = 8;
  double guard_keep = 0.25;
  // Step of the finest level's rounds after its first: g moved to 1 + damping (g - 1).
  double damping = 0.5;
  // A level ends when a round lowers the criterion by less than this fraction.
  double min_gain = 0.02;
  // Poisson raster side: 2 x the map's nodes per side (a power of two), at most max_raster.
  uint32_t max_raster = 2048;
  // RK4: a node moves at most this many node spacings per step, in at most max_steps steps.
  double max_cells_per_step = 0.5;
  uint32_t max_steps = 512;
  // Retries of a round whose grid folds, each with g moved halfway towards 1; also the
  // halvings of a smoothing step that would fold.
  uint32_t max_halvings = 4;
  // Then, on the finest level, Gauss-Newton sweeps on the cells' areas (smooth_areas), at
  // most smoothing_sweeps, checked every sweeps_per_check, with this step factor.
  uint32_t smoothing_sweeps = 64;
  uint32_t sweeps_per_check = 2;
  double smoothing_step = 1.3;
  // The sweeps of a cycle end when a check gains less than this fraction.
  double smoothing_min_gain = 0.01;
  // Cycles (flow rounds, then sweeps) at most on the finest level; they end when a cycle gains
  // less than min_gain.
  uint32_t max_cycles = 8;
};

// What one level of the map did.
struct EqualizeLevel {
  uint32_t nodes = 0;      // the map's nodes per side
  uint32_t raster = 0;     // Poisson raster side
  uint32_t rounds = 0;     // rounds kept
  uint32_t halvings = 0;   // rounds retried because their grid folded
  uint32_t clipped = 0;    // rounds kept with g clipped (EqualizeOptions::fold_clip)
  uint32_t guarded = 0;    // rounds whose folding grid the fold guard held back
  uint32_t sweeps = 0;     // smoothing sweeps (finest level)
  double first_error = 0;  // criterion before the level's first round
  double error = 0;        // criterion after its last kept round
};

struct EqualizeResult {
  std::vector<EqualizeLevel> levels;
  double first_error = 0;  // criterion of the regular grid
  double error = 0;        // criterion of the final grid
  bool converged = false;  // error <= epsilon
  uint32_t rounds() const;
};

// The flow's field on an r x r raster of the index square: psi's gradient at the (r+1)^2
// nodes and g at the r^2 cell centres, both interpolated bilinearly.
struct FlowField {
  uint32_t r = 0;
  std::vector<glm::dvec2> gradient;  // node (k, l) at l*(r+1) + k, position (k/r, l/r)
  std::vector<double> g;             // cell (k, l) at l*r + k, centre ((k+1/2)/r, (l+1/2)/r)
  double min_g = 1, max_g = 1;
  glm::dvec2 gradient_at(glm::dvec2 p) const;
  double g_at(glm::dvec2 p) const;
};

// Neumann Poisson solve on an r x r cell-centred raster of [0,1]^2 (r a power of two >= 2):
// out = psi with Laplace(psi) = rhs - mean(rhs) (5-point, spacing 1/r), mean(psi) = 0.
// Exact to rounding (cosine transforms, double).
void solve_neumann_poisson(std::span<double> out, std::span<const double> rhs, uint32_t r);

// The field of a lattice whose (m-1)^2 cells have areas `area` (row-major), on an r x r raster;
// with clip > 1, g clipped to [1/clip, clip] and the side of 1 with the larger excess scaled
// down to the other's, so that g keeps mean 1 and lies between 1 and the unclipped g.
FlowField flow_field(std::span<const double> area, uint32_t m, uint32_t r, double clip = 0);

// One round's nodes: every node xi_i of the n x n map `nodes` flowed to eta_i through `field`
// with g moved to 1 + alpha (g - 1) (RK4, each node's steps sized by its own speed), mapped
// through `nodes` (piecewise linear). Border nodes stay on their side, corners stay.
void flow_nodes(std::span<glm::vec2> out, std::span<const glm::vec2> nodes, uint32_t n,
                const FlowField& field, double alpha, const EqualizeOptions& options);

// Gauss-Seidel sweeps over the n x n grid `u` (with its `locations` and 3D `points`, all
// in/out): each sample takes a Gauss-Newton step (times lambda) on the squared deviation of its
// four quads' chord areas from their mean, through the surface's Jacobian at the sample, within
// a third of its nearest neighbour's distance and halved against folds; border samples move
// along their side, corners stay. Returns the criterion after the sweeps.
double smooth_areas(std::span<glm::vec2> u, std::span<Location> locations, std::span<glm::vec4> points,
                    const SurfaceData& surface, uint32_t n, uint32_t sweeps, double lambda,
                    uint32_t max_halvings);

// The criterion of an n x n grid of 3D points (xyz of each vec4): the relaxation's with T = mean D.
double density_criterion(std::span<const glm::vec4> points, uint32_t n);

// Untangles a map upsampled to the n x n lattice where it folds (a triangle of uv area <= 0),
// starting from the map itself, where untangle_grid (fold_guard.h) starts from the regular grid
// and loses the packed parts of the map (the cut bunny at N = 512; docs/SAMPLING.md "Hard
// surfaces"). Each node on a folded triangle goes into the kernel of its star
// (the convex region where all of its up to 6 triangles are positive), at the point of the way
// from the kernel's centroid to its mapped place nearest that place (the whole way, else
// halves of it). A node so moved has only positive triangles and no other triangle changes, so
// the folded triangles only decrease. A node whose kernel is empty (its neighbours' ring is
// tangled) waits; when a round moves none of the folded nodes, their unfolded neighbours, then
// theirs (up to `max_rings` rings), go to their kernel's centroid, which keeps their own
// triangles positive and makes room. Corners stay; a side node moves along its side. Nodes
// farther than the rings used from a folded one keep their place bit for bit. Returns true when
// `u` is fold-free; false leaves it partly untangled (the flow then calls untangle_grid).
bool untangle_from_map(std::vector<glm::vec2>& u, uint32_t n, uint32_t max_rings = 4,
                       uint32_t max_rounds = 64);

// Equalizes the n x n grid: `u` (out, index y*n + x) and `locations` (out: the samples in
// `surface`). Starts from the regular grid. Host code, the same for both backends;
// deterministic whatever the thread count. With `times`, adds the wall time of level k
// (EqualizeResult::levels[k]) to stage indexed_stage("level", k).
EqualizeResult equalize_density(std::span<glm::vec2> u, std::span<Location> locations,
                                const SurfaceData& surface, uint32_t n, const EqualizeOptions& options,
                                StageTimes* times = nullptr);

}  // namespace meshwave::sampling
