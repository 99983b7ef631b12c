// Host mirrors of the push constants of shaders/wavelet_signal_coons.comp and
// shaders/wavelet_signal_extend.comp (signal.h). std430: only 4-byte scalars and explicit
// padding; the static_asserts fail the build when one side changes and the other does not.
#pragma once

#include <cstdint>

namespace meshwave::wavelet {

// shaders/wavelet_signal_coons.comp
struct WaveletCoonsPush {
  uint32_t resolution;  // N
};
static_assert(sizeof(WaveletCoonsPush) == 4);

// shaders/wavelet_signal_extend.comp
struct WaveletExtendPush {
  uint32_t resolution;  // N (the extended grid is 2N x 2N)
};
static_assert(sizeof(WaveletExtendPush) == 4);

}  // namespace meshwave::wavelet
