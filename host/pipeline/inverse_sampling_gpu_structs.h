// Host mirror of the push constants of shaders/pipeline_displace.comp (inverse_sampling.h).
// std430: only 4-byte scalars and explicit padding; the static_assert fails the build when one
// side changes and the other does not.
#pragma once

#include <cstdint>

namespace meshwave::pipeline {

struct PipelineDisplacePush {
  uint32_t count;         // vertices
  uint32_t resolution;    // N of the sampling grid
  uint32_t flags;         // bit 0: add the filter's offset signal; bit 1: add the patch signal
  uint32_t inverse_side;  // side of the inverse signal's grid (N, or 2N with the odd extension)
};
static_assert(sizeof(PipelineDisplacePush) == 16);

}  // namespace meshwave::pipeline
