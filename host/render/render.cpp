#include "host/render/render.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <limits>
#include <string>

#include "host/common/errors.h"
#include "host/render/rasterize.h"
#include "host/render/surface_distance.h"

namespace meshwave::render {

namespace {

constexpr int kMaxPicture = 16384;  // plot::Image's limit
constexpr double kPi = 3.14159265358979323846;

void check_mesh(const Mesh& mesh, std::size_t panel) {
  const std::string name = "render panel " + std::to_string(panel);
  if (mesh.triangles.empty())
    throw InputError(name + ": the mesh is empty (" + std::to_string(mesh.positions.size()) +
                     " vertices, no triangles)");
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const glm::dvec3& p = mesh.positions[v];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw InputError(name + ": vertex " + std::to_string(v) + " is not finite");
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      if (mesh.triangles[t][k] >= mesh.positions.size())
        throw InputError(name + ": triangle " + std::to_string(t) + " uses vertex " +
                         std::to_string(mesh.triangles[t][k]) + " of " +
                         std::to_string(mesh.positions.size()));
}

void check_options(const RenderOptions& o) {
  if (o.width <= 0 || o.height <= 0 || o.width > kMaxPicture || o.height > kMaxPicture)
    throw InputError("render size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                     " is out of range (1..16384 each)");
  if (o.supersample < 1 || o.supersample > 4)
    throw InputError("render supersample " + std::to_string(o.supersample) + " is out of range (1..4)");
  if (!(o.margin >= 0.0 && o.margin < 0.45))
    throw InputError("render margin " + std::to_string(o.margin) + " is out of range [0, 0.45)");
  if (!std::isfinite(o.azimuth_deg) || !(o.elevation_deg >= -90.0 && o.elevation_deg <= 90.0))
    throw InputError("render view azimuth " + std::to_string(o.azimuth_deg) + ", elevation " +
                     std::to_string(o.elevation_deg) + ": the elevation must be in [-90, 90]");
  if (o.up_axis != 'y' && o.up_axis != 'z')
    throw InputError(std::string("render up axis '") + o.up_axis + "' must be 'y' or 'z'");
  if (!(o.wire_width_px > 0.0 && o.wire_width_px <= 16.0))
    throw InputError("render wireframe width " + std::to_string(o.wire_width_px) +
                     " is out of range (0, 16]");
}

glm::vec3 to_linear(plot::Color c) {
  return glm::vec3(c.r, c.g, c.b) / 255.0f;
}

std::string format_value(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", v);
  return buffer;
}

// Height of the legend band for a text scale.
int legend_height(int text_scale) {
  return 26 * text_scale;
}

void draw_legend(plot::Image& image, int top, int text_scale, const ColorScale& scale) {
  const int w = image.width();
  const int x0 = w / 10, x1 = w - w / 10;
  const int bar_top = top + 3 * text_scale, bar_height = 8 * text_scale;
  for (int x = x0; x < x1; ++x) {
    const plot::Color c = plot::colormap(double(x - x0) / std::max(1, x1 - x0 - 1));
    for (int y = bar_top; y < bar_top + bar_height; ++y) image.set(x, y, c);
  }
  const int text_top = bar_top + bar_height + 3 * text_scale;
  const std::string low = format_value(scale.min), high = format_value(scale.max);
  image.text(x0, text_top, low, plot::kBlack, text_scale);
  image.text(x1 - 6 * text_scale * static_cast<int>(high.size()), text_top, high, plot::kBlack, text_scale);
  const int title_width = 6 * text_scale * static_cast<int>(scale.title.size());
  image.text((w - title_width) / 2, text_top, scale.title, plot::kBlack, text_scale);
}

}  // namespace

std::vector<glm::dvec3> vertex_normals(const Mesh& mesh) {
  std::vector<glm::dvec3> normals(mesh.positions.size(), glm::dvec3(0.0));
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::dvec3 n = glm::cross(mesh.positions[t[1]] - mesh.positions[t[0]],
                                    mesh.positions[t[2]] - mesh.positions[t[0]]);  // 2 x area x unit normal
    for (int k = 0; k < 3; ++k) normals[t[k]] += n;
  }
  for (glm::dvec3& n : normals) {
    const double len = glm::length(n);
    n = len > 0.0 ? n / len : glm::dvec3(0.0);
  }
  return normals;
}

OrthoCamera frame_camera(std::span<const Mesh* const> meshes, const RenderOptions& options, int panel_width,
                         int panel_height) {
  const double azimuth = options.azimuth_deg * kPi / 180.0, elevation = options.elevation_deg * kPi / 180.0;
  OrthoCamera camera;
  const double ce = std::cos(elevation), se = std::sin(elevation), ca = std::cos(azimuth),
               sa = std::sin(azimuth);
  glm::dvec3 to_eye;
  if (options.up_axis == 'z') {
    to_eye = glm::dvec3(ce * sa, -ce * ca, se);  // azimuth 0 looks from -y along +y
    camera.right = glm::dvec3(ca, sa, 0.0);      // d(to_eye)/d(azimuth), unit
  } else {
    to_eye = glm::dvec3(ce * sa, se, ce * ca);  // azimuth 0 looks from +z along -z
    camera.right = glm::dvec3(ca, 0.0, -sa);
  }
  camera.forward = -to_eye;
  camera.up = glm::cross(camera.right, camera.forward);
  // The screen-space bounding box of all vertices (tighter than projecting
  // the corners of the 3D bounding box, e.g. for a disc seen obliquely).
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (const Mesh* mesh : meshes)
    for (const glm::dvec3& p : mesh->positions) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
  const glm::dvec3 box_center = (lo + hi) * 0.5;
  double min_x = std::numeric_limits<double>::infinity(), max_x = -min_x, min_y = min_x, max_y = -min_x;
  for (const Mesh* mesh : meshes)
    for (const glm::dvec3& p : mesh->positions) {
      const double x = glm::dot(p - box_center, camera.right), y = glm::dot(p - box_center, camera.up);
      min_x = std::min(min_x, x);
      max_x = std::max(max_x, x);
      min_y = std::min(min_y, y);
      max_y = std::max(max_y, y);
    }
  camera.center = box_center + camera.right * (0.5 * (min_x + max_x)) + camera.up * (0.5 * (min_y + max_y));
  const double usable_x = panel_width * (1.0 - 2.0 * options.margin);
  const double usable_y = panel_height * (1.0 - 2.0 * options.margin);
  const double extent_x = max_x - min_x, extent_y = max_y - min_y;
  double scale = std::numeric_limits<double>::infinity();
  if (extent_x > 0.0) scale = std::min(scale, usable_x / extent_x);
  if (extent_y > 0.0) scale = std::min(scale, usable_y / extent_y);
  camera.pixels_per_unit = std::isfinite(scale) ? scale : 1.0;  // all vertices at one point: any scale
  return camera;
}

RenderResult render_panels(std::span<const Panel> panels, const RenderOptions& options,
                           const std::optional<ColorScale>& scale) {
  check_options(options);
  if (panels.empty()) throw InputError("render: no mesh to draw");
  std::vector<const Mesh*> meshes;
  for (std::size_t i = 0; i < panels.size(); ++i) {
    if (!panels[i].mesh) throw InputError("render panel " + std::to_string(i) + ": no mesh");
    check_mesh(*panels[i].mesh, i);
    if (!panels[i].vertex_values.empty() &&
        panels[i].vertex_values.size() != panels[i].mesh->positions.size())
      throw InputError("render panel " + std::to_string(i) + ": " +
                       std::to_string(panels[i].vertex_values.size()) + " vertex values for " +
                       std::to_string(panels[i].mesh->positions.size()) + " vertices");
    if (!panels[i].vertex_values.empty() && !scale)
      throw InputError("render panel " + std::to_string(i) + ": vertex values need a colour scale");
    meshes.push_back(panels[i].mesh);
  }
  if (scale && !(std::isfinite(scale->min) && std::isfinite(scale->max) && scale->max > scale->min))
    throw InputError("render colour scale [" + std::to_string(scale->min) + ", " +
                     std::to_string(scale->max) + "] is empty or not finite");

  const int count = static_cast<int>(panels.size());
  const int text_scale = std::max(1, std::min(options.width / count, options.height) / 300);
  const int legend = scale ? legend_height(text_scale) : 0;
  const int panel_width = options.width / count, panel_height = options.height - legend;
  if (panel_width < 1 || panel_height < 1)
    throw InputError("render size " + std::to_string(options.width) + "x" + std::to_string(options.height) +
                     " leaves no room for " + std::to_string(count) + " panel(s)" +
                     (scale ? " and the legend" : ""));

  RenderResult result;
  result.camera = frame_camera(meshes, options, panel_width, panel_height);
  const OrthoCamera& camera = result.camera;

  // Supersampling, reduced where the target would exceed the device's limits
  // (the CPU reference keeps to the picture limit, 16384, as well).
  int ss = options.supersample;
  glm::ivec2 max_size(kMaxPicture, kMaxPicture);
  if (options.backend == Backend::gpu) {
    max_size = gpu_max_target_size();
    if (panel_width * count > max_size.x || panel_height > max_size.y)
      throw InputError("render size " + std::to_string(options.width) + "x" + std::to_string(options.height) +
                       " exceeds the device's limit of " + std::to_string(max_size.x) + "x" +
                       std::to_string(max_size.y) + " pixels");
  }
  while (ss > 1 && (panel_width * count * ss > max_size.x || panel_height * ss > max_size.y)) --ss;
  result.supersample = ss;

  // Camera and light, shared by all panels.
  RasterParams params;
  params.width = panel_width * count * ss;
  params.height = panel_height * ss;
  params.clear_color = to_linear(options.background);
  RenderPush& push = params.push;
  double depth_radius = 0.0;
  for (const Mesh* mesh : meshes)
    for (const glm::dvec3& p : mesh->positions)
      depth_radius = std::max(depth_radius, std::abs(glm::dot(p - camera.center, camera.forward)));
  depth_radius = depth_radius > 0.0 ? depth_radius * 1.01 : 1.0;
  const double kx = 2.0 * camera.pixels_per_unit / panel_width,
               ky = 2.0 * camera.pixels_per_unit / panel_height;
  const glm::dvec3 light = glm::normalize(-0.45 * camera.right + 0.6 * camera.up - 0.65 * camera.forward);
  for (int k = 0; k < 3; ++k) {
    push.center[k] = static_cast<float>(camera.center[k]);
    push.right[k] = static_cast<float>(camera.right[k] * kx);
    push.up[k] = static_cast<float>(camera.up[k] * ky);
    push.forward[k] = static_cast<float>(camera.forward[k] / (2.0 * depth_radius));
    push.light[k] = static_cast<float>(light[k]);
  }
  push.forward[3] = 0.5f;
  const glm::vec3 wire = to_linear(options.wire_color);
  push.wire_color[0] = wire.r;
  push.wire_color[1] = wire.g;
  push.wire_color[2] = wire.b;
  push.flags =
      (options.shading == Shading::smooth ? kRenderSmooth : 0u) | (options.wireframe ? kRenderWireframe : 0u);
  push.wire_width = static_cast<float>(options.wire_width_px * ss);

  // Float copies of the meshes.
  struct Arrays {
    std::vector<glm::vec4> positions, normals, colors;
    std::vector<uint32_t> triangles;
  };
  std::vector<Arrays> arrays(panels.size());
  std::vector<RasterMesh> raster(panels.size());
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const Mesh& mesh = *panels[i].mesh;
    Arrays& a = arrays[i];
    const std::vector<glm::dvec3> normals = vertex_normals(mesh);
    const glm::vec3 surface = to_linear(options.surface);
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      a.positions.emplace_back(glm::vec3(mesh.positions[v]), 1.0f);
      a.normals.emplace_back(glm::vec3(normals[v]), 0.0f);
      glm::vec3 color = surface;
      if (!panels[i].vertex_values.empty())
        color =
            to_linear(plot::colormap((panels[i].vertex_values[v] - scale->min) / (scale->max - scale->min)));
      a.colors.emplace_back(color, 1.0f);
    }
    a.triangles.reserve(mesh.triangles.size() * 3);
    for (const glm::uvec3& t : mesh.triangles) a.triangles.insert(a.triangles.end(), {t[0], t[1], t[2]});
    raster[i] = {a.positions, a.normals, a.colors, a.triangles,
                 Viewport{static_cast<int>(i) * panel_width * ss, 0, panel_width * ss, panel_height * ss}};
  }
  std::vector<uint8_t> rgba(std::size_t(params.width) * params.height * 4);
  if (options.backend == Backend::gpu)
    rasterize_gpu(rgba, raster, params);
  else
    rasterize_cpu(rgba, raster, params);

  // Box-filter down to the output size; coverage from alpha.
  result.image = plot::Image(options.width, options.height, options.background);
  result.coverage.assign(std::size_t(options.width) * options.height, 0.0f);
  const int samples = ss * ss;
  for (int y = 0; y < panel_height; ++y)
    for (int x = 0; x < panel_width * count; ++x) {
      unsigned sum[4] = {0, 0, 0, 0};
      for (int sy = 0; sy < ss; ++sy)
        for (int sx = 0; sx < ss; ++sx) {
          const std::size_t i = (std::size_t(y * ss + sy) * params.width + (x * ss + sx)) * 4;
          for (int c = 0; c < 4; ++c) sum[c] += rgba[i + c];
        }
      auto average = [&](int c) { return static_cast<uint8_t>((sum[c] + samples / 2) / samples); };
      result.image.set(x, y, {average(0), average(1), average(2)});
      result.coverage[std::size_t(y) * options.width + x] = static_cast<float>(sum[3]) / (255.0f * samples);
    }
  for (int i = 0; i < count; ++i)
    if (!panels[i].label.empty())
      result.image.text(i * panel_width + 6 * text_scale, 6 * text_scale, panels[i].label, {60, 60, 60},
                        text_scale);
  if (scale) draw_legend(result.image, panel_height, text_scale, *scale);
  return result;
}

RenderResult render_mesh(const Mesh& mesh, const RenderOptions& options) {
  const Panel panel{&mesh, {}, {}};
  return render_panels(std::span<const Panel>(&panel, 1), options);
}

ComparisonResult render_comparison(const Mesh& first, const Mesh& second, const RenderOptions& options,
                                   const ComparisonOptions& comparison) {
  check_mesh(first, 0);
  check_mesh(second, 1);
  ComparisonResult result;
  Panel panels[2] = {{&first, {}, comparison.first_label}, {&second, {}, comparison.second_label}};
  std::optional<ColorScale> scale;
  if (comparison.color_by_distance) {
    panels[0].vertex_values.resize(first.positions.size());
    panels[1].vertex_values.resize(second.positions.size());
    distances_to_surface(panels[0].vertex_values, first.positions, second);
    distances_to_surface(panels[1].vertex_values, second.positions, first);
    double sum0 = 0.0, sum1 = 0.0;
    for (double d : panels[0].vertex_values) {
      sum0 += d;
      result.max_distance = std::max(result.max_distance, d);
    }
    for (double d : panels[1].vertex_values) {
      sum1 += d;
      result.max_distance = std::max(result.max_distance, d);
    }
    result.mean_first_to_second = sum0 / first.positions.size();
    result.mean_second_to_first = sum1 / second.positions.size();
    // Identical meshes: every vertex at the low end of a nominal scale.
    scale = ColorScale{0.0, result.max_distance > 0.0 ? result.max_distance : 1.0,
                       result.max_distance > 0.0 ? "distance to the other mesh" : "distance: identical"};
  }
  result.render = render_panels(panels, options, scale);
  return result;
}

}  // namespace meshwave::render
