#version 450
#extension GL_GOOGLE_include_directive : require
// Fragment stage of the offscreen mesh renderer: shading (render_shading.glsl)
// and the optional wireframe overlay. Alpha = 1 marks covered pixels.
#include "render_shading.glsl"

layout(push_constant) uniform Push {
  vec4 center;
  vec4 right;
  vec4 up;
  vec4 forward;
  vec4 light;
  vec4 wire_color;
  uint flags;
  float wire_width;
  uint pad0, pad1;
} push;

layout(location = 0) noperspective in vec3 in_bary;
layout(location = 1) in vec3 in_color;
layout(location = 2) in vec3 in_normal;
layout(location = 3) flat in vec3 in_face_normal;

layout(location = 0) out vec4 out_color;

void main() {
  const vec3 view_dir = normalize(push.forward.xyz);
  vec3 color = render_shade(in_color, in_face_normal, in_normal, (push.flags & 1u) != 0u, view_dir,
                            push.light.xyz);
  if ((push.flags & 2u) != 0u) {
    const float alpha = render_wire_alpha(in_bary, fwidth(in_bary), push.wire_width);
    color = mix(color, push.wire_color.rgb, alpha);
  }
  out_color = vec4(color, 1.0);
}
