// 2D dyadic discrete wavelet transform of an N x N grid of C channels (paper
// §2 steps 5 and 7: "f = DWT2(s)" and "s' = IDWT2(f')"; DESIGN.md §5–7).
//
// Separable: per level, every row of the current LL band is split into a low
// and a high half, then every column; the next level works on the new LL
// band. Families: haar, db2, db3 (the paper's "Daubechies 3"), db4 with
// PyWavelets' filters, and cdf97 (JPEG 2000's irreversible 9/7, by lifting).
// Modes: periodization (every family; PyWavelets'
// `wavedec2(..., mode='periodization')`) and whole-sample symmetric
// extension (cdf97, and haar whose taps never cross the border).
//
// Data layout (docs/WAVELETS.md): planar channels, channel c at offset
// c*N*N, row-major, element (row y, column x) at y*N + x. The coefficients
// are the Mallat layout in the same shape: after L levels the LL band of side
// N>>L is the top-left block; the details of level l (1 = finest) have side
// h = N>>l and sit at HL = rows [0,h) x cols [h,2h), LH = rows [h,2h) x cols
// [0,h), HH = rows [h,2h) x cols [h,2h). The first letter is the filter
// applied along x (along a row), the second along y. PyWavelets' names:
// LH = cH ('da'), HL = cV ('ad'), HH = cD ('dd').
//
// The CPU reference (this header) works in double; the GPU version
// (host/wavelet/dwt_gpu.h) in float with the same signature.
#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include "host/common/enum_names.h"

namespace meshwave::wavelet {

enum class Family { haar, db2, db3, db4, cdf97 };
enum class Mode { periodization, symmetric };

// The names a user types (host/pipeline/option_names.h parses them).
inline constexpr EnumName<Family> kFamilyNames[] = {{Family::haar, "haar"},
                                                    {Family::db2, "db2"},
                                                    {Family::db3, "db3"},
                                                    {Family::db4, "db4"},
                                                    {Family::cdf97, "cdf97"}};
inline constexpr EnumName<Mode> kModeNames[] = {{Mode::periodization, "periodization"},
                                                {Mode::symmetric, "symmetric"}};
const char* to_string(Family family);
const char* to_string(Mode mode);
// Modes a family supports: periodization always; symmetric for cdf97 and haar.
bool supports(Family family, Mode mode);
// The boundary mode a family uses unless told otherwise: symmetric for cdf97
// (the mode it is designed for), periodization for the orthogonal families.
Mode default_mode(Family family);

struct DwtOptions {
  Family family = Family::db3;      // the paper's "Daubechies 3"
  Mode mode = Mode::periodization;  // boundary extension (see supports())
  int levels = 0;                   // decomposition depth; 0 = down to an 8x8 LL band
};

// The depth `options.levels` means for an N x N grid (0 -> log2(N) - 3, at
// least 1). Throws InputError when N is not a power of two in [4, 16384], when
// levels is outside [1, log2(N) - 1] (the LL band must stay at least 2x2), or
// when the family does not support the mode; every message names the valid
// choices.
int resolve_levels(int resolution, const DwtOptions& options);

// Subband of the Mallat layout (see the header comment).
enum class Band { LL, HL, LH, HH };
const char* to_string(Band band);
struct BandRect {
  int x0 = 0, y0 = 0;  // top-left column and row in the N x N coefficient array
  int size = 0;        // side of the square block
};
// Where band `band` of level `level` (1 = finest; LL only for level == levels) lies.
BandRect band_rect(int resolution, int level, Band band);

// Forward transform. `signal` holds C planar N x N channels (C = size / N^2);
// `coefficients` the same size. Throws InputError on mismatched sizes.
void dwt2_forward_cpu(std::span<double> coefficients, std::span<const double> signal, int resolution,
                      const DwtOptions& options);
// Inverse of dwt2_forward_cpu (perfect reconstruction up to rounding).
void dwt2_inverse_cpu(std::span<double> signal, std::span<const double> coefficients, int resolution,
                      const DwtOptions& options);

// One level of the 1D transform on n samples (n even), the building block
// of the 2D one: `low` and `high` get n/2 values each.
void dwt1_forward(std::span<double> low, std::span<double> high, std::span<const double> samples,
                  Family family, Mode mode);
void dwt1_inverse(std::span<double> samples, std::span<const double> low, std::span<const double> high,
                  Family family, Mode mode);

// Analysis filters (PyWavelets' dec_lo/dec_hi) of an orthogonal family;
// empty for cdf97, which is defined by its lifting steps.
std::span<const double> orthogonal_lowpass(Family family);

// One level of the 1D transform written as a two-phase filter on the
// interleaved sequence y (y[2k] = low[k], y[2k+1] = high[k]), as the GPU runs
// it: forward y[p] = sum_m taps[p % 2][m + radius] * x[ext(p + m)], inverse
// x[n] = sum_m inverse[n % 2][m + radius] * y[ext(n + m)], with ext the
// mode's index extension (periodic, or whole-sample mirror, which the
// interleaved 9/7 coefficients obey too). Derived from the reference
// operators above by applying them to unit impulses.
struct PolyphaseTaps {
  static constexpr int kMaxRadius = 4;
  int radius = 0;                                                  // taps span m in [-radius, radius]
  std::array<std::array<float, 2 * kMaxRadius + 1>, 2> forward{};  // [parity][m + kMaxRadius]
  std::array<std::array<float, 2 * kMaxRadius + 1>, 2> inverse{};  // [parity][m + kMaxRadius]
};
PolyphaseTaps polyphase_taps(Family family);

}  // namespace meshwave::wavelet
