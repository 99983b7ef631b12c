// The wavelet analysis and synthesis stages of the edit pipeline (paper §2,
// steps 5 and 7, Eq. 1's f = DWT(s); DESIGN.md §5–7), in the boundary-safe
// form every edit and filter uses.
//
// Positions are ramps across the uv square, so a periodic transform of the
// raw signal wraps one side onto the other and any change of the details
// moves the border (a prototype saw 0.57 of the square's width). Default
// here: the odd extension. The N x N signal is embedded in a 2N x 2N one,
// the real samples in the middle (rows and columns N/2 .. 3N/2 - 1), and
// the band of N/2 samples around it filled by point reflection about each
// border sample, x(-k) = 2 x(0) - x(k), separably in x then y. That keeps
// every linear ramp exact (zeroing details on a flat square moves nothing)
// and, unlike a boundary interpolant spanning the square, reaches only as
// far as the filter does: a bump on one border arc stays a bump. Halfway
// across the band the two reflections (of the right border and, through
// the periodic wrap, of the left one) are blended with a smootherstep, so
// the extended signal is smooth and periodic and every family can use
// periodization on it. The transform runs on the 2N grid (4x the samples)
// with the levels of the N grid, so level l means the same scale either way;
// synthesis keeps the middle N x N.
//
// The former default, the signal minus its discrete Coons patch (zero on the
// border, the patch kept with gain 1), stays as BoundaryHandling::coons for
// comparison: it is not local, since a border bump's patch is a ridge across
// the whole square (docs/WAVELETS.md has the measurements of both).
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
  odd_extension,   // transform the 2N x 2N odd extension of s - B(s), keep the middle, add B (default)
  coons_residual,  // transform s - Coons(s), keep Coons(s) with gain 1 (not local at the border)
  none,            // transform s as it is (periodization wraps the border: analysis only)
};
const char* to_string(BoundaryHandling boundary);
// "odd", "coons" or "none"; throws UsageError naming the choices.
BoundaryHandling parse_boundary_handling(const std::string& name);

struct SignalTransformOptions {
  DwtOptions dwt{};                                             // family (db3), mode, levels (0: to 8x8)
  BoundaryHandling boundary = BoundaryHandling::odd_extension;  // see the header comment
  Backend backend = Backend::gpu;                               // where the transform runs
};

// A geometry signal in the wavelet domain: 3 planar channels (x, y, z), each
// side x side in the Mallat layout of host/wavelet/dwt.h (side = 2N with the
// odd extension, N otherwise), plus the boundary interpolant kept in the
// signal domain (Coons residual only).
struct WaveletSignal {
  int resolution = 0;  // N of the sampling grid
  int side = 0;        // side of the transformed grid: extended_side(N) or N
  int levels = 0;      // resolved depth (the levels of an N grid)
  DwtOptions dwt{};    // the transform used (levels resolved)
  BoundaryHandling boundary = BoundaryHandling::odd_extension;
  std::vector<double> coefficients;          // 3 * side * side
  std::vector<double> boundary_interpolant;  // 3 * N * N samples: B(s), C(s), or zero (none)
};

// Side of the grid a boundary handling transforms for an N x N signal: 2N
// for the odd extension, N otherwise.
int transform_side(BoundaryHandling boundary, int resolution);
inline int extended_side(int resolution) {
  return 2 * resolution;
}
// Where the N x N signal sits inside its 2N x 2N extension: rows and columns
// from this index on.
inline int extension_origin(int resolution) {
  return resolution / 2;
}

// One axis of the odd extension: extended index m (0 .. 2N-1) is
// sum_k weight[k] * x[index[k]] over `terms` terms (1 inside, 2 or 4 in the
// band), the same formula the GPU kernel evaluates.
struct ExtensionTerms {
  int terms = 0;
  int index[4] = {0, 0, 0, 0};
  double weight[4] = {0, 0, 0, 0};
};
ExtensionTerms extension_terms(int extended_index, int resolution);
// The real sample an extended index mirrors (the nearer border's
// reflection), for values that extend evenly (region masks, uv).
int extension_source(int extended_index, int resolution);

// The bilinear interpolant of the four corners of each planar N x N channel
// (patch = B(s), 3 N^2) and the odd extension of s - B(s) into three planar
// 2N x 2N channels. CPU reference of shaders/wavelet_signal_extend.comp
// (float), and the same in double. Throws InputError on sizes that do not fit
// (N >= 8, a multiple of 8, at most 8192).
void odd_extension_cpu(std::span<float> extended, std::span<float> patch, std::span<const float> samples,
                       int resolution);
void odd_extension_cpu(std::span<double> extended, std::span<double> patch, std::span<const double> samples,
                       int resolution);
// GPU version of the float reference (uploads, one submission, downloads).
void odd_extension_gpu(gpu::Context& context, std::span<float> extended, std::span<float> patch,
                       std::span<const float> samples, int resolution);
// Records the kernel into a caller's command buffer (`extended` 3 (2N)^2
// floats, `patch` and `samples` 3 N^2 floats, the samples read through a
// texel view). No barrier is added after it.
void record_odd_extension(gpu::CommandRecorder& recorder, const gpu::Buffer& extended,
                          const gpu::Buffer& patch, const gpu::Buffer& samples, int resolution);
// The middle N x N of three planar side x side channels.
void restrict_to_grid(std::span<double> samples, std::span<const double> extended, int resolution, int side);
// Per-sample values over the extended grid, each taken from the real sample
// it mirrors (even extension: region masks and uv follow the surface).
template <class T>
std::vector<T> extend_evenly(std::span<const T> values, int resolution);

// Analysis: samples[y * N + x] is the grid point at row y, column x.
// Throws InputError on a wrong sample count or a bad resolution/levels/mode.
WaveletSignal analyse(std::span<const glm::dvec3> samples, int resolution,
                      const SignalTransformOptions& options = {});
// Synthesis: the inverse transform (the middle N x N of it with the odd
// extension) plus the boundary interpolant, into `samples` (N * N).
// `backend` picks where the inverse runs.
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
