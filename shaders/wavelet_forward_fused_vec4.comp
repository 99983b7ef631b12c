#version 450
// Forward DWT, one whole level in one pass, vec4 stores (devices without shaderInt64); the body is
// shaders/wavelet_forward_fused.glsl.
#extension GL_GOOGLE_include_directive : require
#define WIDE_STORES 0
#include "wavelet_forward_fused.glsl"
