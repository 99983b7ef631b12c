#version 450
// Inverse DWT, one whole level in one pass, 64-bit stores; the body is
// shaders/wavelet_inverse_fused.glsl.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#define WIDE_STORES 1
#include "wavelet_inverse_fused.glsl"
