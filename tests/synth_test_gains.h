// One gain of a resolved filter (host/synth/filter.h), by level, subband and channel:
// what the filter tests read.
#pragma once

#include <cstdint>

#include "host/synth/filter.h"

namespace meshwave::test {

inline float original_gain(const synth::BandGains& g, uint32_t level, synth::Subband band,
                           uint32_t channel = 0) {
  return g.original[synth::BandGains::index(level, band, channel)];
}
inline float deformation_gain(const synth::BandGains& g, uint32_t level, synth::Subband band,
                              uint32_t channel = 0) {
  return g.deformation[synth::BandGains::index(level, band, channel)];
}

}  // namespace meshwave::test
