// CPU reference of the offscreen rasterizer: the same camera mapping as
// shaders/render_mesh.vert, the same pixel-centre sampling as Vulkan, and the
// shading of shaders/render_shading.glsl written out in C++.
#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>
#include <string>

#include "host/common/errors.h"
#include "host/render/rasterize.h"

namespace meshwave::render {

void check_raster_inputs(std::span<const uint8_t> rgba, std::span<const RasterMesh> meshes,
                         const RasterParams& params) {
  if (params.width <= 0 || params.height <= 0)
    throw InputError("render target size " + std::to_string(params.width) + "x" +
                     std::to_string(params.height) + " must be positive");
  if (rgba.size() != std::size_t(params.width) * params.height * 4)
    throw InputError("render target buffer holds " + std::to_string(rgba.size()) + " bytes, expected " +
                     std::to_string(std::size_t(params.width) * params.height * 4));
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const RasterMesh& mesh = meshes[m];
    const Viewport& v = mesh.viewport;
    if (v.width <= 0 || v.height <= 0 || v.x < 0 || v.y < 0 || v.x + v.width > params.width ||
        v.y + v.height > params.height)
      throw InputError("render mesh " + std::to_string(m) + ": viewport " + std::to_string(v.width) + "x" +
                       std::to_string(v.height) + " at (" + std::to_string(v.x) + "," + std::to_string(v.y) +
                       ") is outside the " + std::to_string(params.width) + "x" +
                       std::to_string(params.height) + " target");
    if (mesh.normals.size() != mesh.positions.size() || mesh.colors.size() != mesh.positions.size())
      throw InputError("render mesh " + std::to_string(m) + ": " + std::to_string(mesh.positions.size()) +
                       " positions but " + std::to_string(mesh.normals.size()) + " normals and " +
                       std::to_string(mesh.colors.size()) + " colours");
    if (mesh.triangles.size() % 3 != 0)
      throw InputError("render mesh " + std::to_string(m) + ": triangle index count " +
                       std::to_string(mesh.triangles.size()) + " is not a multiple of 3");
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
      if (mesh.triangles[i] >= mesh.positions.size())
        throw InputError("render mesh " + std::to_string(m) + ": triangle " + std::to_string(i / 3) +
                         " uses vertex " + std::to_string(mesh.triangles[i]) + " of " +
                         std::to_string(mesh.positions.size()));
  }
}

namespace {

// C++ copy of render_shade() in shaders/render_shading.glsl.
glm::vec3 render_shade(glm::vec3 base, glm::vec3 face_normal, glm::vec3 vertex_normal, bool smooth_shading,
                       glm::vec3 view_dir, glm::vec3 light) {
  const bool front = glm::dot(face_normal, view_dir) <= 0.0f;
  glm::vec3 n = face_normal;
  if (smooth_shading) {
    const float len = glm::length(vertex_normal);
    if (len > 1e-20f) n = vertex_normal / len;
  }
  if (!front) {
    n = -n;
    base = base * glm::vec3(0.70f, 0.76f, 0.95f);
  }
  const glm::vec3 to_eye = -view_dir;
  const float key = std::max(glm::dot(n, light), 0.0f);
  const float fill = std::max(glm::dot(n, to_eye), 0.0f);
  const glm::vec3 h = glm::normalize(light + to_eye);
  const float specular = std::pow(std::max(glm::dot(n, h), 0.0f), 40.0f);
  return glm::clamp(base * (0.16f + 0.62f * key + 0.22f * fill) + glm::vec3(0.10f * specular), 0.0f, 1.0f);
}

// C++ copy of render_wire_alpha().
float render_wire_alpha(glm::vec3 bary, glm::vec3 bary_fwidth, float width) {
  const glm::vec3 pixels = bary / glm::max(bary_fwidth, glm::vec3(1e-12f));
  const float edge = std::min(std::min(pixels.x, pixels.y), pixels.z);
  const glm::vec3 altitude = 1.0f / glm::max(bary_fwidth, glm::vec3(1e-12f));
  const float density_fade =
      std::clamp(std::min(std::min(altitude.x, altitude.y), altitude.z) / (4.0f * width), 0.3f, 1.0f);
  return std::clamp(0.5f * width + 0.5f - edge, 0.0f, 1.0f) * density_fade;
}

uint8_t to_unorm8(float value) {
  return static_cast<uint8_t>(std::lround(std::clamp(value, 0.0f, 1.0f) * 255.0f));
}

glm::vec3 xyz(const float (&v)[4]) {
  return {v[0], v[1], v[2]};
}

}  // namespace

void rasterize_cpu(std::span<uint8_t> rgba, std::span<const RasterMesh> meshes, const RasterParams& params) {
  check_raster_inputs(rgba, meshes, params);
  const int width = params.width, height = params.height;
  for (std::size_t i = 0; i < std::size_t(width) * height; ++i) {
    rgba[4 * i + 0] = to_unorm8(params.clear_color.r);
    rgba[4 * i + 1] = to_unorm8(params.clear_color.g);
    rgba[4 * i + 2] = to_unorm8(params.clear_color.b);
    rgba[4 * i + 3] = 0;
  }
  std::vector<float> depth(std::size_t(width) * height, 1.0f);
  const RenderPush& push = params.push;
  const glm::vec3 center = xyz(push.center), right = xyz(push.right), up = xyz(push.up),
                  forward = xyz(push.forward), light = xyz(push.light), wire_color = xyz(push.wire_color);
  const glm::vec3 view_dir = glm::normalize(forward);
  const bool smooth = (push.flags & kRenderSmooth) != 0;
  const bool wireframe = (push.flags & kRenderWireframe) != 0;

  for (const RasterMesh& mesh : meshes) {
    const Viewport& vp = mesh.viewport;
    const std::size_t triangle_count = mesh.triangles.size() / 3;
    for (std::size_t t = 0; t < triangle_count; ++t) {
      const uint32_t index[3] = {mesh.triangles[3 * t], mesh.triangles[3 * t + 1], mesh.triangles[3 * t + 2]};
      glm::vec3 p[3];
      double sx[3], sy[3];
      float sz[3];
      for (int k = 0; k < 3; ++k) {
        p[k] = glm::vec3(mesh.positions[index[k]]);
        const glm::vec3 rel = p[k] - center;
        const float x_ndc = glm::dot(rel, right), y_ndc = -glm::dot(rel, up);
        sz[k] = glm::dot(rel, forward) + push.forward[3];
        sx[k] = vp.x + (double(x_ndc) + 1.0) * 0.5 * vp.width;
        sy[k] = vp.y + (double(y_ndc) + 1.0) * 0.5 * vp.height;
      }
      const glm::vec3 n = glm::cross(p[1] - p[0], p[2] - p[0]);
      const float n_len = glm::length(n);
      const glm::vec3 face_normal = n_len > 0.0f ? n / n_len : glm::vec3(0.0f, 0.0f, 1.0f);

      // Edge k is opposite vertex k; e_k(x, y) = a_k x + b_k y + c_k.
      double area = (sx[1] - sx[0]) * (sy[2] - sy[0]) - (sx[2] - sx[0]) * (sy[1] - sy[0]);
      if (area == 0.0 || !std::isfinite(area)) continue;
      const double sign = area > 0 ? 1.0 : -1.0;
      area = std::abs(area);
      double a[3], b[3], c[3];
      bool include_zero[3];
      for (int k = 0; k < 3; ++k) {
        const int i = (k + 1) % 3, j = (k + 2) % 3;  // edge i -> j
        // e_k(q) = sign * ((x_j - x_i)(q_y - y_i) - (y_j - y_i)(q_x - x_i)), positive inside.
        const double dx = sign * (sx[j] - sx[i]), dy = sign * (sy[j] - sy[i]);
        a[k] = -dy;
        b[k] = dx;
        c[k] = dy * sx[i] - dx * sy[i];
        // A consistent tie rule (antisymmetric in the edge direction), so a
        // pixel centre on an edge shared by two triangles is drawn once.
        include_zero[k] = dy > 0 || (dy == 0 && dx < 0);
      }
      const glm::vec3 bary_fwidth(float((std::abs(a[0]) + std::abs(b[0])) / area),
                                  float((std::abs(a[1]) + std::abs(b[1])) / area),
                                  float((std::abs(a[2]) + std::abs(b[2])) / area));
      const double min_x = std::min({sx[0], sx[1], sx[2]}), max_x = std::max({sx[0], sx[1], sx[2]});
      const double min_y = std::min({sy[0], sy[1], sy[2]}), max_y = std::max({sy[0], sy[1], sy[2]});
      const int x_begin = std::max(vp.x, static_cast<int>(std::floor(min_x - 0.5)));
      const int x_end = std::min(vp.x + vp.width - 1, static_cast<int>(std::ceil(max_x - 0.5)));
      const int y_begin = std::max(vp.y, static_cast<int>(std::floor(min_y - 0.5)));
      const int y_end = std::min(vp.y + vp.height - 1, static_cast<int>(std::ceil(max_y - 0.5)));
      for (int y = y_begin; y <= y_end; ++y)
        for (int x = x_begin; x <= x_end; ++x) {
          const double qx = x + 0.5, qy = y + 0.5;
          double e[3];
          bool inside = true;
          for (int k = 0; k < 3 && inside; ++k) {
            e[k] = a[k] * qx + b[k] * qy + c[k];
            inside = e[k] > 0 || (e[k] == 0 && include_zero[k]);
          }
          if (!inside) continue;
          const glm::vec3 bary(float(e[0] / area), float(e[1] / area), float(e[2] / area));
          const float z = bary.x * sz[0] + bary.y * sz[1] + bary.z * sz[2];
          if (!(z >= 0.0f && z <= 1.0f)) continue;  // outside the depth range: clipped
          const std::size_t pixel = std::size_t(y) * width + x;
          if (!(z < depth[pixel])) continue;
          depth[pixel] = z;
          const glm::vec3 base = bary.x * glm::vec3(mesh.colors[index[0]]) +
                                 bary.y * glm::vec3(mesh.colors[index[1]]) +
                                 bary.z * glm::vec3(mesh.colors[index[2]]);
          const glm::vec3 vertex_normal = bary.x * glm::vec3(mesh.normals[index[0]]) +
                                          bary.y * glm::vec3(mesh.normals[index[1]]) +
                                          bary.z * glm::vec3(mesh.normals[index[2]]);
          glm::vec3 color = render_shade(base, face_normal, vertex_normal, smooth, view_dir, light);
          if (wireframe) {
            const float alpha = render_wire_alpha(bary, bary_fwidth, push.wire_width);
            color = color + (wire_color - color) * alpha;
          }
          rgba[4 * pixel + 0] = to_unorm8(color.r);
          rgba[4 * pixel + 1] = to_unorm8(color.g);
          rgba[4 * pixel + 2] = to_unorm8(color.b);
          rgba[4 * pixel + 3] = 255;
        }
    }
  }
}

}  // namespace meshwave::render
