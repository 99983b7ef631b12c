#version 450
// Forward DWT, one whole level in one pass, 64-bit stores; the body is
// shaders/wavelet_forward_fused.glsl.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#define WIDE_STORES 1
#include "wavelet_forward_fused.glsl"
