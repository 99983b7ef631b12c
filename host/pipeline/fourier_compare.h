// Wavelets against Fourier on one edit (DESIGN.md "Extensions": the paper's
// Fig. 5j "shows why wavelets win; the tool reproduces that comparison";
// paper §4). The same proxy edit and the same filter go through the cached
// session's wavelet synthesizer and through the Fourier synthesizer of
// host/fourier/fourier_edit.h (same dyadic bands, same boundary handling),
// and each result is measured where the edit should not reach: the vertices
// farther than `far_distance` from every vertex the raw proxy deformation
// moves, in uv or in the sampling grid's index space. Wavelets are local, so a band-limited synthesis stays
// near the handle; a DFT coefficient is a sinusoid over the whole square, so
// the same gains ring everywhere.
#pragma once

#include <glm/vec3.hpp>
#include <span>
#include <string>
#include <vector>

#include "host/common/timings.h"
#include "host/pipeline/session.h"
#include "host/synth/filter.h"

namespace meshwave::pipeline {

// Where "far" is measured.
enum class FarDistances {
  uv,    // in the parameterization's uv
  grid,  // in the sampling grid's index space (EditSession::vertex_grid_coordinates), where a
         // filter's reach is a number of samples: uv under regular sampling, the surface's own
         // distances under adaptive sampling
};
const char* to_string(FarDistances distances);
// "uv" or "grid"; throws UsageError naming the choices.
FarDistances parse_far_distances(const std::string& name);

struct FourierCompareOptions {
  double far_distance = 0.15;  // distance from the raw deformation's support that counts as "far"
  FarDistances far_in = FarDistances::grid;  // in which space (docs/FOURIER.md)
};

struct FourierComparison {
  struct Measures {
    double max_displacement = 0;  // largest vertex move
    double far_max = 0;           // largest move of a far vertex
    double far_rms = 0;           // RMS move over the far vertices
  };
  std::vector<glm::dvec3> wavelet_positions, fourier_positions;
  Measures raw;                  // the proxy's own deformation interpolated (the identity filter)
  Measures wavelet;              // the session's synthesis with the filter
  Measures fourier;              // the Fourier synthesis with the same gains
  std::size_t far_vertices = 0;  // vertices counted as far
};

// Runs both on `proxy_positions` with `filter` (the session's current filter
// is replaced by it). Throws InputError as EditSession::edit does. With `times`, adds the
// wall times of the two syntheses to stages "wavelet" and "fourier".
FourierComparison compare_with_fourier(EditSession& session, std::span<const glm::dvec3> proxy_positions,
                                       const synth::Filter& filter, const FourierCompareOptions& options = {},
                                       StageTimes* times = nullptr);

}  // namespace meshwave::pipeline
