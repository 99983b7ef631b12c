// out[i] = values[indices[i]] for vec4 values (4 floats each): the reference
// kernel of the texel-buffer path (BindingKind::uniform_texel_buffer). On
// llvmpipe a texelFetch whose address varies per invocation is a vector
// gather while a storage-buffer load is a per-lane scalar loop, so stages
// with data-dependent reads (DWT windows, point location, gathers) read
// through texel views; this kernel and its test pin the path down.
#pragma once

#include <cstdint>
#include <span>

#include "host/gpu/context.h"
#include "host/gpu/resources.h"

namespace meshwave::gpu {

// CPU reference. `out` holds 4 * indices.size() floats, `values` 4 per value.
// Throws InputError on mismatched sizes or an index out of range (naming it).
void texel_gather_cpu(std::span<float> out, std::span<const float> values, std::span<const uint32_t> indices);

// GPU: uploads `values` at a byte offset of `value_offset_texels` * 16 inside
// a larger buffer (the view starts there), gathers, downloads. Same checks.
void texel_gather_gpu(Context& context, std::span<float> out, std::span<const float> values,
                      std::span<const uint32_t> indices, std::size_t value_offset_texels = 0);

}  // namespace meshwave::gpu
