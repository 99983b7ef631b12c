// Host mirror of the push constants of shaders/pipeline_gather.comp (deformation_gather.h).
// std430: only 4-byte scalars and explicit padding; the static_assert fails the build when one
// side changes and the other does not.
#pragma once

#include <cstdint>

namespace meshwave::pipeline {

struct PipelineGatherPush {
  uint32_t count;  // samples
};
static_assert(sizeof(PipelineGatherPush) == 4);

}  // namespace meshwave::pipeline
