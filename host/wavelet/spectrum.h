// What a signal holds per wavelet level and subband: energies (for
// `meshwave spectrum --json` and tests) and the log-magnitude coefficient
// picture (spectrum.png), both over the Mallat layout of host/wavelet/dwt.h.
#pragma once

#include <span>
#include <vector>

#include "host/plot/image.h"
#include "host/wavelet/dwt.h"

namespace meshwave::wavelet {

struct BandEnergy {
  int channel = 0;        // 0 x, 1 y, 2 z
  int level = 0;          // 1 = finest; the LL band has level == levels
  Band band = Band::LL;   // LL, HL, LH or HH
  double energy = 0.0;    // sum of squared coefficients
  double fraction = 0.0;  // energy / the channel's total energy (0 when that is 0)
};

// Energy of every band, ordered by channel, then level from coarse (the LL
// band first) to fine, then HL, LH, HH. Throws InputError on sizes or levels
// that do not fit `resolution`.
std::vector<BandEnergy> band_energies(std::span<const double> coefficients, int resolution, int levels);

struct CoefficientPictureOptions {
  int panel_size = 512;    // pixels per channel panel (max-pooled when N is larger; at most N)
  double decades = 6.0;    // log10 range shown below each channel's largest magnitude
  bool band_lines = true;  // outline the subbands
};

// log10 |c| per channel, side by side (x, y, z), viridis, subbands outlined
// and the channels labelled.
plot::Image coefficient_picture(std::span<const double> coefficients, int resolution, int levels,
                                const CoefficientPictureOptions& options = {});

}  // namespace meshwave::wavelet
