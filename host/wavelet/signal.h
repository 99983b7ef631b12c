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
#include <glm/vec4.hpp>
#include <span>
#include <vector>

#include "host/common/backend.h"
#include "host/gpu/context.h"
#include "host/gpu/resources.h"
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

// The boundary residual as the edit pipeline runs it on the samples of a
// deformation (host/pipeline/session.h): residual = s - Coons(s) and patch =
// Coons(s), both three planar N x N channels. The patch is the one of
// coons_patch() (up to rounding) and is set to the sample itself on the
// border, so the residual is exactly 0 there. CPU reference of
// shaders/wavelet_signal_coons.comp: float, the samples planar too (3 N^2).
// Throws InputError on sizes that do not fit `resolution` (N >= 4 and a
// multiple of 4, 3 N^2 values each).
void coons_residual_cpu(std::span<float> residual, std::span<float> patch, std::span<const float> samples,
                        int resolution);
// The same in double from N^2 dvec3 samples (the CPU edit backend).
void coons_residual_cpu(std::span<double> residual, std::span<double> patch,
                        std::span<const glm::dvec3> samples, int resolution);
// GPU version of the float reference (uploads, one submission, downloads).
void coons_residual_gpu(gpu::Context& context, std::span<float> residual, std::span<float> patch,
                        std::span<const float> samples, int resolution);
// Records the kernel into a caller's command buffer: every buffer holds
// 3 N^2 floats (`samples` is read through a texel view). No barrier is added
// after it.
void record_coons_residual(gpu::CommandRecorder& recorder, const gpu::Buffer& residual,
                           const gpu::Buffer& patch, const gpu::Buffer& samples, int resolution);

// Planar <-> interleaved helpers (channel c of sample i at c * N * N + i).
std::vector<double> to_planar(std::span<const glm::dvec3> samples);
void from_planar(std::span<glm::dvec3> samples, std::span<const double> planar);

}  // namespace meshwave::wavelet
