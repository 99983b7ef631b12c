#include "host/wavelet/dwt.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "host/common/enum_names.h"
#include "host/common/errors.h"

namespace meshwave::wavelet {
namespace {

// PyWavelets 1.1.1 dec_lo (Wavelet(name).dec_lo); dec_hi[j] = (-1)^(j+1) dec_lo[F-1-j].
constexpr double kHaar[] = {0.7071067811865476, 0.7071067811865476};
constexpr double kDb2[] = {-0.12940952255126037, 0.2241438680420134, 0.8365163037378079, 0.48296291314453416};
constexpr double kDb3[] = {0.03522629188570953, -0.08544127388202666, -0.13501102001025458,
                           0.45987750211849154, 0.8068915093110925,   0.33267055295008263};
constexpr double kDb4[] = {-0.010597401785069032, 0.0328830116668852,    0.030841381835560764,
                           -0.18703481171909309,  -0.027983769416859854, 0.6308807679298589,
                           0.7148465705529157,    0.2303778133088965};

// CDF 9/7 lifting (Daubechies & Sweldens 1998; JPEG 2000 Part 1, Annex F).
constexpr double kAlpha = -1.586134342059924;
constexpr double kBeta = -0.052980118572961;
constexpr double kGamma = 0.882911075530934;
constexpr double kDelta = 0.443506852043971;
constexpr double kK = 1.230174104914001;
// Scaled so the lowpass has DC gain sqrt(2) like the orthogonal families
// (PyWavelets' bior4.4 up to the sign of the highpass).
const double kLowScale = std::sqrt(2.0) / kK;
const double kHighScale = kK / std::sqrt(2.0);

// Orthogonal periodized convolution, PyWavelets' indexing: low[k] =
// sum_j h[j] x[(2k + F/2 - j) mod n]; the inverse is the transpose.
void orthogonal_forward(std::span<double> low, std::span<double> high, std::span<const double> x,
                        std::span<const double> h) {
  const long n = static_cast<long>(x.size());
  const long f = static_cast<long>(h.size());
  for (long k = 0; k < n / 2; ++k) {
    double lo = 0.0, hi = 0.0;
    for (long j = 0; j < f; ++j) {
      long i = (2 * k + f / 2 - j) % n;
      if (i < 0) i += n;
      const double g = ((j & 1) ? 1.0 : -1.0) * h[f - 1 - j];
      lo += h[j] * x[i];
      hi += g * x[i];
    }
    low[k] = lo;
    high[k] = hi;
  }
}

void orthogonal_inverse(std::span<double> x, std::span<const double> low, std::span<const double> high,
                        std::span<const double> h) {
  const long n = static_cast<long>(x.size());
  const long f = static_cast<long>(h.size());
  std::fill(x.begin(), x.end(), 0.0);
  for (long k = 0; k < n / 2; ++k) {
    for (long j = 0; j < f; ++j) {
      long i = (2 * k + f / 2 - j) % n;
      if (i < 0) i += n;
      const double g = ((j & 1) ? 1.0 : -1.0) * h[f - 1 - j];
      x[i] += h[j] * low[k] + g * high[k];
    }
  }
}

// Neighbour index in the half-length bands: periodic wrap, or the clamp that
// whole-sample symmetric extension of the signal amounts to.
inline long next_index(long k, long half, Mode mode) {
  return k + 1 < half ? k + 1 : (mode == Mode::periodization ? 0 : half - 1);
}
inline long previous_index(long k, long half, Mode mode) {
  return k > 0 ? k - 1 : (mode == Mode::periodization ? half - 1 : 0);
}

void lift_predict(std::vector<double>& d, const std::vector<double>& s, double c, Mode mode) {
  const long half = static_cast<long>(s.size());
  for (long k = 0; k < half; ++k) d[k] += c * (s[k] + s[next_index(k, half, mode)]);
}
void lift_update(std::vector<double>& s, const std::vector<double>& d, double c, Mode mode) {
  const long half = static_cast<long>(s.size());
  for (long k = 0; k < half; ++k) s[k] += c * (d[previous_index(k, half, mode)] + d[k]);
}

void cdf97_forward(std::span<double> low, std::span<double> high, std::span<const double> x, Mode mode) {
  const std::size_t half = x.size() / 2;
  std::vector<double> s(half), d(half);
  for (std::size_t k = 0; k < half; ++k) {
    s[k] = x[2 * k];
    d[k] = x[2 * k + 1];
  }
  lift_predict(d, s, kAlpha, mode);
  lift_update(s, d, kBeta, mode);
  lift_predict(d, s, kGamma, mode);
  lift_update(s, d, kDelta, mode);
  for (std::size_t k = 0; k < half; ++k) {
    low[k] = s[k] * kLowScale;
    high[k] = d[k] * kHighScale;
  }
}

void cdf97_inverse(std::span<double> x, std::span<const double> low, std::span<const double> high,
                   Mode mode) {
  const std::size_t half = x.size() / 2;
  std::vector<double> s(half), d(half);
  for (std::size_t k = 0; k < half; ++k) {
    s[k] = low[k] / kLowScale;
    d[k] = high[k] / kHighScale;
  }
  lift_update(s, d, -kDelta, mode);
  lift_predict(d, s, -kGamma, mode);
  lift_update(s, d, -kBeta, mode);
  lift_predict(d, s, -kAlpha, mode);
  for (std::size_t k = 0; k < half; ++k) {
    x[2 * k] = s[k];
    x[2 * k + 1] = d[k];
  }
}

void check_sizes(std::size_t a, std::size_t b, int resolution, const char* what) {
  const std::size_t plane = std::size_t(resolution) * resolution;
  if (a != b || a == 0 || a % plane != 0)
    throw InputError(std::string(what) + ": buffers of " + std::to_string(a) + " and " + std::to_string(b) +
                     " values do not hold whole " + std::to_string(resolution) + "x" +
                     std::to_string(resolution) + " channels of equal count");
}

}  // namespace

const char* to_string(Family family) {
  return name_of<Family>(kFamilyNames, family);
}

const char* to_string(Mode mode) {
  return name_of<Mode>(kModeNames, mode);
}

bool supports(Family family, Mode mode) {
  return mode == Mode::periodization || family == Family::cdf97 || family == Family::haar;
}

Mode default_mode(Family family) {
  return family == Family::cdf97 ? Mode::symmetric : Mode::periodization;
}

const char* to_string(Band band) {
  static constexpr EnumName<Band> kNames[] = {
      {Band::LL, "LL"}, {Band::HL, "HL"}, {Band::LH, "LH"}, {Band::HH, "HH"}};
  return name_of<Band>(kNames, band);
}

int resolve_levels(int resolution, const DwtOptions& options) {
  if (resolution < 4 || resolution > 16384 || !std::has_single_bit(static_cast<unsigned>(resolution)))
    throw InputError("grid resolution " + std::to_string(resolution) +
                     " is not a power of two in [4, 16384] (e.g. 64, 256, 1024)");
  if (!supports(options.family, options.mode))
    throw InputError(std::string("wavelet ") + to_string(options.family) + " does not support mode '" +
                     to_string(options.mode) + "' (it supports: periodization" +
                     (supports(options.family, Mode::symmetric) ? ", symmetric" : "") +
                     "; symmetric is for cdf97 and haar)");
  const int depth = std::countr_zero(static_cast<unsigned>(resolution));
  const int max_levels = depth - 1;
  if (options.levels == 0) return std::max(1, depth - 3);
  if (options.levels < 1 || options.levels > max_levels)
    throw InputError("wavelet levels " + std::to_string(options.levels) +
                     " out of range for N = " + std::to_string(resolution) + " (choose 1.." +
                     std::to_string(max_levels) + ", or 0 for the default " +
                     std::to_string(std::max(1, depth - 3)) + "; the LL band must stay at least 2x2)");
  return options.levels;
}

BandRect band_rect(int resolution, int level, Band band) {
  const int h = resolution >> level;
  switch (band) {
    case Band::LL:
      return {0, 0, h};
    case Band::HL:
      return {h, 0, h};
    case Band::LH:
      return {0, h, h};
    case Band::HH:
      return {h, h, h};
  }
  return {};
}

std::span<const double> orthogonal_lowpass(Family family) {
  switch (family) {
    case Family::haar:
      return kHaar;
    case Family::db2:
      return kDb2;
    case Family::db3:
      return kDb3;
    case Family::db4:
      return kDb4;
    case Family::cdf97:
      return {};
  }
  return {};
}

void dwt1_forward(std::span<double> low, std::span<double> high, std::span<const double> samples,
                  Family family, Mode mode) {
  if (samples.size() < 2 || samples.size() % 2 || low.size() != samples.size() / 2 ||
      high.size() != samples.size() / 2)
    throw InputError("dwt1_forward: need an even number of samples (>= 2) and halves of half the size");
  if (family == Family::cdf97)
    cdf97_forward(low, high, samples, mode);
  else
    orthogonal_forward(low, high, samples, orthogonal_lowpass(family));
}

void dwt1_inverse(std::span<double> samples, std::span<const double> low, std::span<const double> high,
                  Family family, Mode mode) {
  if (samples.size() < 2 || samples.size() % 2 || low.size() != samples.size() / 2 ||
      high.size() != samples.size() / 2)
    throw InputError("dwt1_inverse: need an even number of samples (>= 2) and halves of half the size");
  if (family == Family::cdf97)
    cdf97_inverse(samples, low, high, mode);
  else
    orthogonal_inverse(samples, low, high, orthogonal_lowpass(family));
}

void dwt2_forward_cpu(std::span<double> coefficients, std::span<const double> signal, int resolution,
                      const DwtOptions& options) {
  const int levels = resolve_levels(resolution, options);
  check_sizes(coefficients.size(), signal.size(), resolution, "dwt2_forward_cpu");
  const std::size_t n_full = resolution;
  const std::size_t plane = n_full * n_full;
  const std::size_t channels = signal.size() / plane;
  std::copy(signal.begin(), signal.end(), coefficients.begin());
  std::vector<double> line(n_full), low(n_full / 2), high(n_full / 2);
  for (std::size_t c = 0; c < channels; ++c) {
    double* a = coefficients.data() + c * plane;
    for (int level = 1; level <= levels; ++level) {
      const std::size_t n = n_full >> (level - 1), h = n / 2;
      const std::span<double> ln(line.data(), n), lo(low.data(), h), hi(high.data(), h);
      for (std::size_t y = 0; y < n; ++y) {
        double* row = a + y * n_full;
        std::copy(row, row + n, ln.begin());
        dwt1_forward(lo, hi, ln, options.family, options.mode);
        std::copy(lo.begin(), lo.end(), row);
        std::copy(hi.begin(), hi.end(), row + h);
      }
      for (std::size_t x = 0; x < n; ++x) {
        for (std::size_t y = 0; y < n; ++y) ln[y] = a[y * n_full + x];
        dwt1_forward(lo, hi, ln, options.family, options.mode);
        for (std::size_t y = 0; y < h; ++y) {
          a[y * n_full + x] = lo[y];
          a[(y + h) * n_full + x] = hi[y];
        }
      }
    }
  }
}

void dwt2_inverse_cpu(std::span<double> signal, std::span<const double> coefficients, int resolution,
                      const DwtOptions& options) {
  const int levels = resolve_levels(resolution, options);
  check_sizes(signal.size(), coefficients.size(), resolution, "dwt2_inverse_cpu");
  const std::size_t n_full = resolution;
  const std::size_t plane = n_full * n_full;
  const std::size_t channels = signal.size() / plane;
  std::copy(coefficients.begin(), coefficients.end(), signal.begin());
  std::vector<double> line(n_full), low(n_full / 2), high(n_full / 2);
  for (std::size_t c = 0; c < channels; ++c) {
    double* a = signal.data() + c * plane;
    for (int level = levels; level >= 1; --level) {
      const std::size_t n = n_full >> (level - 1), h = n / 2;
      const std::span<double> ln(line.data(), n), lo(low.data(), h), hi(high.data(), h);
      for (std::size_t x = 0; x < n; ++x) {
        for (std::size_t y = 0; y < h; ++y) {
          lo[y] = a[y * n_full + x];
          hi[y] = a[(y + h) * n_full + x];
        }
        dwt1_inverse(ln, lo, hi, options.family, options.mode);
        for (std::size_t y = 0; y < n; ++y) a[y * n_full + x] = ln[y];
      }
      for (std::size_t y = 0; y < n; ++y) {
        double* row = a + y * n_full;
        std::copy(row, row + h, lo.begin());
        std::copy(row + h, row + n, hi.begin());
        dwt1_inverse(ln, lo, hi, options.family, options.mode);
        std::copy(ln.begin(), ln.end(), row);
      }
    }
  }
}

PolyphaseTaps polyphase_taps(Family family) {
  // Long enough that no tap wraps; impulses at an even and an odd position.
  constexpr long n = 32, half = n / 2;
  constexpr int r = PolyphaseTaps::kMaxRadius;
  PolyphaseTaps taps;
  std::vector<double> x(n), low(half), high(half), y(n);
  const auto store = [&](std::array<std::array<float, 2 * r + 1>, 2>& table, long out, long m, double v) {
    if (std::abs(v) < 1e-14) return;
    if (m < -r || m > r) throw std::logic_error("polyphase_taps: a tap lies beyond the maximum radius");
    table[out & 1][m + r] = static_cast<float>(v);
    taps.radius = std::max(taps.radius, static_cast<int>(std::abs(m)));
  };
  for (long impulse = half; impulse <= half + 1; ++impulse) {
    // Forward: y[p] = sum_m taps[p%2][m] x[p + m] -> column `impulse` of the operator.
    std::fill(x.begin(), x.end(), 0.0);
    x[impulse] = 1.0;
    dwt1_forward(low, high, x, family, Mode::periodization);
    for (long p = 0; p < n; ++p) store(taps.forward, p, impulse - p, (p & 1) ? high[p / 2] : low[p / 2]);
    // Inverse: x[q] = sum_m inverse[q%2][m] y[q + m] -> response to a unit coefficient.
    std::fill(low.begin(), low.end(), 0.0);
    std::fill(high.begin(), high.end(), 0.0);
    ((impulse & 1) ? high : low)[impulse / 2] = 1.0;
    dwt1_inverse(x, low, high, family, Mode::periodization);
    for (long q = 0; q < n; ++q) store(taps.inverse, q, impulse - q, x[q]);
  }
  return taps;
}

}  // namespace meshwave::wavelet
