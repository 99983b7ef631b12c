// The rasterizer behind `meshwave render`: draws triangle meshes into an RGBA8
// target through an orthographic camera, depth-tested, shaded, with an
// optional wireframe overlay. Two implementations with the same signature:
//   rasterize_gpu: an offscreen Vulkan graphics pipeline (no window, surface or
//                  display; renders into an image and reads it back), and
//   rasterize_cpu: the reference, a scanline-free edge-function rasterizer that
//                  samples pixel centres with the top-left rule, as Vulkan does,
//                  and shades with the same formula (shaders/render_shading.glsl).
// Not a stage of the paper's pipeline: it draws its inputs and outputs.
#pragma once

#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <span>
#include <vector>

#include "host/render/rasterize_gpu_structs.h"

namespace meshwave::render {

// Where one mesh goes in the target, in (supersampled) pixels.
struct Viewport {
  int x = 0, y = 0;           // top-left corner
  int width = 0, height = 0;  // size; the camera's NDC [-1,1]^2 maps onto it
};

// One mesh to draw, as flat float arrays (what the GPU reads).
struct RasterMesh {
  std::span<const glm::vec4> positions;  // xyz world position per vertex, w unused
  std::span<const glm::vec4> normals;    // smooth normal per vertex (any length), w unused
  std::span<const glm::vec4> colors;     // rgb in [0,1] per vertex, a unused
  std::span<const uint32_t> triangles;   // 3 vertex indices per triangle
  Viewport viewport;
};

// Camera and shading shared by every mesh of one target. A world point p maps
// to x_ndc = dot(p - center, right), y_ndc = -dot(p - center, up) (up is up on
// screen), depth = dot(p - center, forward) + forward.w in [0, 1] (smaller is
// nearer); see RenderPush for the field layout.
struct RasterParams {
  int width = 0, height = 0;                // target size in pixels
  glm::vec3 clear_color{1.0f, 1.0f, 1.0f};  // background rgb; its alpha is 0
  RenderPush push{};                        // camera, light, flags (pushed as is)
};

inline constexpr uint32_t kRenderSmooth = 1u;     // RenderPush::flags: smooth shading
inline constexpr uint32_t kRenderWireframe = 2u;  // RenderPush::flags: wireframe overlay

// Output first: `rgba` has width*height*4 bytes, row-major, top row first.
// Covered pixels get alpha 255, background alpha 0. Throws InputError on an
// index out of range or a viewport outside the target, VulkanError when the
// device cannot render (no graphics queue, size over its limits, formats).
void rasterize_gpu(std::span<uint8_t> rgba, std::span<const RasterMesh> meshes, const RasterParams& params);
void rasterize_cpu(std::span<uint8_t> rgba, std::span<const RasterMesh> meshes, const RasterParams& params);

// Largest width and height rasterize_gpu accepts on the shared device
// (min of maxImageDimension2D and maxFramebufferWidth/Height).
glm::ivec2 gpu_max_target_size();

// Checks sizes, viewports and indices; throws InputError naming the problem.
void check_raster_inputs(std::span<const uint8_t> rgba, std::span<const RasterMesh> meshes,
                         const RasterParams& params);

}  // namespace meshwave::render
