// Host mirror of the push constants of shaders/render_mesh.vert and render_mesh.frag
// (rasterize.h): an orthographic camera and the shading switches. std430: vec4 members and
// 4-byte scalars with explicit padding only; the static_asserts fail the build when one side
// changes and the other does not.
#pragma once

#include <cstddef>
#include <cstdint>

namespace meshwave::render {

// The camera's mapping: RasterParams in rasterize.h.
struct RenderPush {
  float center[4];      // world point at the viewport centre (xyz), w unused
  float right[4];       // camera right axis scaled to NDC: x_ndc = dot(p - center, right)
  float up[4];          // camera up axis scaled to NDC: y_ndc = -dot(p - center, up)
  float forward[4];     // view direction scaled to depth (xyz); w: depth offset
  float light[4];       // unit direction towards the light (world), w unused
  float wire_color[4];  // rgb of the wireframe overlay, a unused
  uint32_t flags;       // bit 0: smooth shading, bit 1: wireframe overlay
  float wire_width;     // wireframe line width in (supersampled) pixels
  uint32_t pad0, pad1;
};
static_assert(sizeof(RenderPush) == 112);
static_assert(offsetof(RenderPush, flags) == 96);

}  // namespace meshwave::render
