#version 450
// One level of the inverse 2D DWT; the body is shaders/wavelet_level.glsl.
#extension GL_GOOGLE_include_directive : require
#define WAVELET_FORWARD 0
#include "wavelet_level.glsl"
