// Fourier editing, for the comparison with wavelets (DESIGN.md "Extensions";
// paper §4 and Fig. 5j): the frequency synthesizer of paper Eq. 1,
//   f_M' = g_M (.) F(s_M) + g_D (.) (F(s_M'i) - F(s_Mi)),
// with F the 2D DFT of the grid signals (host/fourier/fft.h) instead of the
// wavelet transform. The gains are the filter's own (synth::BandGains, per
// level, subband and channel), mapped onto dyadic frequency bands so the same
// filter means the same scales in both: with f = min(k, N - k) the frequency
// of index k along an axis, level l (1 = finest) holds the bins whose larger
// frequency max(fx, fy) lies in (N / 2^(l+1), N / 2^l]; in it HL is "fx above
// the band's lower edge N / 2^(l+1), fy not", LH the reverse, HH both; the
// coarsest level's LL is every bin with max(fx, fy) <= N / 2^(L+1).
// Coefficient-domain regions of a filter have no Fourier counterpart (a DFT
// coefficient has no position) and are not applied.
//
// Boundary handling is the wavelet path's (host/wavelet/signal.h): by default
// the DFT sees the 2N x 2N odd extension of the signal minus its corners'
// bilinear B, which is periodic and smooth, keeps the middle N x N and adds B
// with gain 1 (or, with BoundaryHandling::coons_residual, the N x N signal
// minus its Coons patch C). Everything is linear, so the displacement on the
// grid is
//   d = R IDFT((g_M - 1) F(E r_M) + g_D F(E (r_M'i - r_Mi))) + (B_M'i - B_Mi),
// r = s - B(s); the identity filter gives d = s_M'i - s_Mi. On the 2N grid
// level l holds the same scales (frequencies 2N / 2^(l+1) .. 2N / 2^l).
#pragma once

#include <glm/vec3.hpp>
#include <span>
#include <vector>

#include "host/common/backend.h"
#include "host/synth/filter.h"
#include "host/synth/spectrum_layout.h"
#include "host/wavelet/signal.h"

namespace meshwave::fourier {

struct FourierBand {
  uint32_t level = 1;                        // 1 = finest
  synth::Subband band = synth::Subband::LL;  // LL only on the coarsest level
};
// The band of DFT bin (kx, ky), 0 <= kx, ky < N, for `levels` dyadic levels.
FourierBand fourier_band(int resolution, int levels, int kx, int ky);

struct FourierEditOptions {
  Backend backend = Backend::gpu;  // where the two forward DFTs and the inverse run (the per-bin gains: CPU)
  // As the wavelet path's (odd extension or Coons residual; none: the raw signal).
  wavelet::BoundaryHandling boundary = wavelet::BoundaryHandling::odd_extension;
};

// The displacement d on the N x N grid (sample y * N + x) for the grid
// signals of M, M_i and M'_i, with `gains` for gains.levels dyadic levels.
// Throws InputError on mismatched sizes, a bad resolution or gains for more
// levels than N allows.
std::vector<glm::dvec3> fourier_displacement(std::span<const glm::dvec3> original,
                                             std::span<const glm::dvec3> proxy,
                                             std::span<const glm::dvec3> edited, int resolution,
                                             const synth::BandGains& gains,
                                             const FourierEditOptions& options = {});

// The detail transfer's high part over the DFT (paper §4, Fig. 6d: "detail
// transfer ... in the Fourier domain" for comparison): the part of the grid
// signal `samples` in the `detail_levels` finest dyadic frequency levels of
// `gains.levels` (the bands of fourier_band), each bin scaled by its g_D
// ("deformation") gain, through the same boundary handling as
// fourier_displacement (its bilinear or patch is not part of the detail).
// Throws InputError as fourier_displacement does, or on detail_levels
// outside 1..gains.levels.
std::vector<glm::dvec3> fourier_detail(std::span<const glm::dvec3> samples, int resolution,
                                       const synth::BandGains& gains, int detail_levels,
                                       const FourierEditOptions& options = {});

}  // namespace meshwave::fourier
