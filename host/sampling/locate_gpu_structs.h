// Host mirrors of the structs and push constants of the point location and gather kernels
// (shaders/sampling_common.glsl Location, shaders/sampling_locate.comp, sampling_gather.comp;
// locate.h). std430: only 4-byte scalars and explicit padding; the static_asserts fail the
// build when one side changes and the other does not.
#pragma once

#include <cstdint>

namespace meshwave::sampling {

// A located point: triangle index (kNoTriangle, locate.h: none) and its barycentric
// coordinates with respect to the triangle's vertices 0, 1, 2.
struct Location {
  uint32_t triangle;
  float b0, b1, b2;
};
static_assert(sizeof(Location) == 16);

// Push constants of sampling_locate.comp.
struct SamplingLocatePush {
  uint32_t count;            // number of points
  uint32_t grid_size;        // bucket grid is grid_size x grid_size cells
  float origin_x, origin_y;  // lower-left corner of the bucket grid in uv
  float cell_w, cell_h;      // size of one bucket cell in uv
  uint32_t use_hint;         // 1: walk from the triangle already in the location
  uint32_t max_walk;         // walk steps before falling back to the buckets
  uint32_t check_state;      // 1: do nothing when the relaxation state says stopped
  uint32_t pad0, pad1, pad2;
};
static_assert(sizeof(SamplingLocatePush) == 48);

// Push constants of sampling_gather.comp.
struct SamplingGatherPush {
  uint32_t count;        // number of located points
  uint32_t check_state;  // 1: do nothing when the relaxation state says stopped
};
static_assert(sizeof(SamplingGatherPush) == 8);

}  // namespace meshwave::sampling
