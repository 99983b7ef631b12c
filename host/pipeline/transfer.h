// Detail transfer between two meshes (paper §4, "Extensions"; DESIGN.md
// "Extensions"): the synthesizer f_M' = g_M f_M + g_D (f_M'i - f_Mi) with
// M <- the base mesh B, M'_i <- the detail mesh A and M_i <- lowpass(A), so
// f_M'i - f_Mi is A's high bands: B keeps its shape and gains A's fine detail.
//
// Both meshes are discs mapped onto the unit square (host/param); the
// transfer is meaningful when the two maps are *consistent*: matched corners
// (TransferOptions::base.corners / detail.corners) put corresponding parts
// of the two surfaces at the same uv. Steps:
//   1. parameterize B and A; sample B on the grid R (host/sampling, any mode);
//   2. s_B = B at R, s_A = A at R's uv (located in A's uv triangulation);
//   3. the boundary-safe wavelet analysis of both (host/wavelet/signal.h) and
//      their high parts h = IDWT(the `detail_levels` finest levels only);
//      the low parts L = s - h are smooth surfaces;
//   4. with `frames` = normal (the default), A's detail at each sample is its
//      component along the normal of L_A there, added along L_B's normal:
//      the tangential part of A's high band is the sampling grid's own
//      irregularity (A is sampled at B's adaptive uv), not A's surface, and
//      carrying it slid B along itself (a flat DETAIL moved B by 0.63 % of
//      its diagonal); with local, the whole vector is expressed in the frame
//      of L_A (tangents along the grid's u and v, normal) and rebuilt in
//      L_B's frame; with world, the xyz vectors are added as is;
//   5. s' = s_B - replace * h_B + gain * scale * h_A' + IDWT((g_M - 1) f_B),
//      h_A' the detail with the filter's g_D per coefficient (and region), and every vertex of B
//      moves by d = s' - s_B interpolated at its uv in R (inverse sampling,
//      as in the edit: B's own finer-than-grid detail is kept exactly).
// Everything outside the chosen levels is B's: its boundary and coarse shape
// do not move (up to the detail's own border values).
#pragma once

#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "host/common/backend.h"
#include "host/common/enum_names.h"
#include "host/common/timings.h"
#include "host/mesh/mesh.h"
#include "host/param/parameterize.h"
#include "host/pipeline/fold_repair.h"
#include "host/pipeline/landmarks.h"
#include "host/sampling/sample.h"
#include "host/synth/filter.h"

namespace meshwave::pipeline {

enum class DetailFrames {
  normal,  // only the detail's component along the lowpass normal, rebuilt along B's normal (default)
  local,   // detail vectors in the tangent frame of each lowpass surface, tangential part included
  world,   // detail vectors added in xyz as they are
};
inline constexpr EnumName<DetailFrames> kDetailFramesNames[] = {
    {DetailFrames::normal, "normal"}, {DetailFrames::local, "local"}, {DetailFrames::world, "world"}};
const char* to_string(DetailFrames frames);  // its name in kDetailFramesNames

// Where the detail is separated from the shape.
enum class DetailTransform {
  wavelet,  // the K finest wavelet levels (default; paper §4)
  fourier,  // the K finest dyadic frequency levels of a 2D DFT (the paper's Fig. 6d comparison)
};
inline constexpr EnumName<DetailTransform> kDetailTransformNames[] = {{DetailTransform::wavelet, "wavelet"},
                                                                      {DetailTransform::fourier, "fourier"}};
const char* to_string(DetailTransform transform);  // its name in kDetailTransformNames

struct TransferOptions {
  param::ParameterizeOptions base{};           // parameterization of the base B (set corners to match A's)
  param::ParameterizeOptions detail{};         // parameterization of the detail source A
  sampling::SamplingOptions sampling{};        // the grid R over B (mode, resolution N)
  std::string wavelet = "cdf97";               // wavelet family of the analysis
  int levels = 0;                              // DWT depth, 0 = down to an 8x8 LL band
  int detail_levels = 2;                       // how many of the finest levels are A's detail (1..levels)
  double gain = 1.0;                           // g_D on A's detail
  bool replace = false;                        // also remove B's own detail in those levels (g_M = 0 there)
  bool match_scale = true;                     // scale A's detail by diag(B) / diag(A) (bounding boxes)
  DetailFrames frames = DetailFrames::normal;  // how detail vectors move from A to B
  Backend backend = Backend::gpu;              // where sampling, location and transforms run
  // The fold guard on B's moved vertices: folds only (90 degrees), since
  // transferred detail may tilt faces steeply by design.
  FoldRepairOptions fold_repair{true, 90.0};
  // The synthesizer's gains (docs/FILTERS.md), as the paper's §4 uses them:
  // g_D ("deformation") on DETAIL's transferred detail, g_M ("original") on
  // BASE's own spectrum; per band and per region (regions in another wavelet
  // are refused). Default: the identity.
  synth::Filter filter = synth::preset_filter("identity");
  // The wavelet levels, or (for the comparison) the same dyadic bands of a
  // DFT; the filter's per-band g_D applies to both, its regions and g_M to
  // the wavelet transform only.
  DetailTransform transform = DetailTransform::wavelet;
  // Landmark vertex pairs: BASE's map is warped so each base vertex lands on
  // its detail partner's uv (host/pipeline/landmarks.h).
  std::vector<LandmarkPair> landmarks;
  LandmarkWarpOptions landmark_warp{};
};

struct TransferResult {
  std::vector<glm::dvec3> positions;  // B's vertices, moved
  double max_displacement = 0;        // largest vertex move
  FoldRepairReport fold_repair;       // what the fold guard did
  LandmarkWarpReport landmarks;       // the warp of BASE's map onto the landmarks
  double scale = 1;                   // the factor applied to A's detail (match_scale)
  param::Parameterization base_param, detail_param;
  uint32_t resolution = 0;  // N
  int levels = 0;           // resolved DWT depth
  sampling::SamplingMode sampling_mode = sampling::SamplingMode::adaptive;
};

// Moves B's vertices by A's fine detail. Throws TopologyError when a mesh is
// not a disc, InputError on bad options (detail_levels outside 1..levels, a
// non-finite gain) or when the two maps do not both cover the square. With `times`, adds the
// wall times of its stages: "parameterize", "sample", "locate", "analyse", "combine",
// "displace" and "total".
TransferResult transfer_details(const Mesh& base, const Mesh& detail, const TransferOptions& options = {},
                                StageTimes* times = nullptr);

}  // namespace meshwave::pipeline
