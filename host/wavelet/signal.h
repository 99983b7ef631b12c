// The wavelet analysis and synthesis stages of the edit pipeline (paper §2,
// steps 5 and 7, Eq. 1's f = DWT(s); DESIGN.md §5–7), in the boundary-safe
// form every edit and filter uses.
//
// Positions are ramps across the uv square, so a periodic transform of the
// raw signal wraps one side onto the other and any change of the details
// moves the border (a prototype saw 0.57 of the square's width). Default
// here: the signal minus its boundary interpolant — the discrete Coons patch
// of the grid's four border curves, bilinearly blended in index space — is
// transformed. That residual is zero on the whole border, so its periodic
// extension is continuous for every family and mode. The patch stays in the
// signal domain: synthesise() adds it back with gain 1. It is linear in the
// signal, so a synthesizer combining signals (f_M' = g_M f_M + g_D (f_M'i -
// f_Mi)) combines the patches the same way: C_M + (C_M'i - C_Mi).
// docs/WAVELETS.md has the layout and the measurements behind the choice.
#pragma once

#include <glm/vec3.hpp>
#include <span>
#include <vector>

#include "host/common/backend.h"
#include "host/wavelet/dwt.h"

namespace meshwave::wavelet {

enum class BoundaryHandling {
  coons_residual,  // transform s - Coons(s), keep Coons(s) with gain 1 (default, every family)
  none,            // transform s as it is (periodization wraps the border: analysis only)
};
const char* to_string(BoundaryHandling boundary);
// "coons" or "none"; throws UsageError naming the choices.
BoundaryHandling parse_boundary_handling(const std::string& name);

struct SignalTransformOptions {
  DwtOptions dwt{};                                              // family (db3), mode, levels (0: to 8x8)
  BoundaryHandling boundary = BoundaryHandling::coons_residual;  // see the header comment
  Backend backend = Backend::gpu;                                // where the transform runs
};

// A geometry signal in the wavelet domain: 3 planar channels (x, y, z), each
// N x N in the Mallat layout of host/wavelet/dwt.h, plus the boundary
// interpolant kept in the signal domain.
struct WaveletSignal {
  int resolution = 0;  // N
  int levels = 0;      // resolved depth
  DwtOptions dwt{};    // the transform used (levels resolved)
  BoundaryHandling boundary = BoundaryHandling::coons_residual;
  std::vector<double> coefficients;          // 3 * N * N
  std::vector<double> boundary_interpolant;  // 3 * N * N samples (all zero with BoundaryHandling::none)
};

// Analysis: samples[y * N + x] is the grid point at row y, column x.
// Throws InputError on a wrong sample count or a bad resolution/levels/mode.
WaveletSignal analyse(std::span<const glm::dvec3> samples, int resolution,
                      const SignalTransformOptions& options = {});
// Synthesis: the inverse transform plus the boundary interpolant, into
// `samples` (N * N). `backend` picks where the inverse runs.
void synthesise(std::span<glm::dvec3> samples, const WaveletSignal& signal, Backend backend = Backend::gpu);

// The discrete Coons patch of each N x N planar channel of `signal`: the
// boundary curves blended linearly in s = x/(N-1), t = y/(N-1); equal to
// `signal` on the border.
void coons_patch(std::span<double> patch, std::span<const double> signal, int resolution);

// Planar <-> interleaved helpers (channel c of sample i at c * N * N + i).
std::vector<double> to_planar(std::span<const glm::dvec3> samples);
void from_planar(std::span<glm::dvec3> samples, std::span<const double> planar);

}  // namespace meshwave::wavelet
