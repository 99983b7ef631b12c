// The filter's change of the mesh's own spectrum, (g_M - 1) f_M of paper §2
// Eq. 1 (DESIGN.md step 6), on the stationary (undecimated, translation
// invariant) Haar wavelet transform instead of the decimated DWT.
//
// Why: zeroing the details of the K finest levels of a decimated transform
// is a projection whose kernel has negative lobes (cdf97) or depends on
// where a feature falls in the 2^K blocks (Haar). At a crease it rings: on
// mushroom.off's rim (smooth-details=3, N = 256) the flanks of the rounded
// rim moved outward by 4e-4 while its crest moved in by 2.3e-3, and the
// roughness rose x1.05 (docs/FILTERS.md "A lowpass that does not ring").
// The stationary Haar transform is the Haar DWT averaged over every circular
// shift (Coifman and Donoho 1995); its lowpass of level l is the kernel
// [1, 2, 1] / 4 with holes (a trous) of 2^(l-1) samples, a positive kernel:
// a smoothing keeps a convex surface convex and cannot ring.
//
// The transform of a periodic side x side signal, per channel, level l = 1..L:
//   c_0 = s,  h_x = k_l *x c_{l-1},  h_y = k_l *y c_{l-1},  c_l = k_l *y h_x
//   HL_l = h_y - c_l   (high-pass along x = along a row)
//   LH_l = h_x - c_l   (high-pass along y = down a column)
//   HH_l = c_{l-1} - h_x - h_y + c_l
// with k_l the [1, 2, 1] / 4 kernel whose taps are 2^(l-1) apart, so that
// s = c_L + sum_l (HL_l + LH_l + HH_l) exactly. Every band has the side of
// the signal: coefficient (row, column) of level l sits at that sample. It
// is PyWavelets' pywt.swt2(s, "haar") up to the bands' scale (its cV is HL,
// its cH is LH), and pywt.iswt2 of scaled bands gives s + the change below
// (tests/synth_stationary_test.cpp).
#pragma once

#include <span>

#include "host/synth/synthesize.h"

namespace meshwave::synth {

// out = sum over levels l = 1..L, detail bands b and channels of
// (g_M(l, b) - 1) b_l, plus (g_M(L, LL) - 1) c_L: the change the plan's
// original gains make to `signal`, in the signal domain. `signal` and `out`
// are planar side x side x 3 (the plan's layout must be planar, side =
// layout.resolution, L = layout.levels, 2^(L-1) < side). A coefficient-domain
// region blends its gains with the weight of its mask pyramid at the block of
// level l that holds the sample (row >> l, column >> l), as the decimated
// synthesis does (host/synth/region_mask.h); the plan's deformation gains
// and separate syntheses are not used. Runs on the host threads; the result
// does not depend on their number. `out` may alias `signal`. Throws
// InputError on an invalid or non-planar layout, wrong sizes, or gain tables
// and masks that do not cover the layout's levels.
void stationary_change_cpu(std::span<double> out, std::span<const double> signal, const SynthesisPlan& plan);

}  // namespace meshwave::synth
