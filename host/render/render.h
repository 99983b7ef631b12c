// Pictures of meshes: `meshwave render`, the before/after pictures of `demo`
// and the README gallery. One or more meshes (panels side by side) are drawn
// under one orthographic camera that frames all their vertices (their common
// bounding box on screen), with one directional light fixed to the camera, depth-tested, flat or smooth
// shaded, optionally with a wireframe overlay and per-vertex colours from a scalar (e.g. the distance to
// another mesh, with a legend). The rasterizer is host/render/rasterize.h (Vulkan, or the CPU reference).
//
// Not a stage of the paper; it shows the inputs and results of its §2 steps
// 3 (the edited proxy) and 7 (the reconstructed mesh M').
#pragma once

#include <glm/vec3.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "host/common/backend.h"
#include "host/mesh/mesh.h"
#include "host/plot/image.h"

namespace meshwave::render {

enum class Shading {
  flat,    // one normal per triangle: facets visible
  smooth,  // area-weighted vertex normals, interpolated
};

struct RenderOptions {
  int width = 800;              // output picture width in pixels (all panels and the legend)
  int height = 600;             // output picture height in pixels
  double azimuth_deg = 30.0;    // camera azimuth about the world up axis; 0 looks from +z (y up) or -y (z up)
  double elevation_deg = 20.0;  // camera elevation above the ground plane, in [-90, 90]
  char up_axis = 'y';           // world up: 'y' (glTF) or 'z' (many OFF/OBJ scans, Blender)
  Shading shading = Shading::smooth;  // flat or smooth normals
  bool wireframe = false;             // overlay the triangle edges
  double wire_width_px = 1.0;         // wireframe line width in output pixels
  int supersample = 2;                // render at this many samples per pixel side, then box-filter (1..4)
  double margin = 0.05;               // blank border around the framed bounding box, fraction of the panel
  plot::Color background = plot::kWhite;  // where no mesh is
  plot::Color surface = {200, 196, 186};  // surface colour when a panel has no values
  plot::Color wire_color = {56, 56, 66};  // wireframe colour
  Backend backend = Backend::gpu;         // Vulkan graphics pipeline, or the CPU reference rasterizer
};

// One mesh of a picture, drawn in its own panel.
struct Panel {
  const Mesh* mesh = nullptr;         // required, with at least one triangle
  std::vector<double> vertex_values;  // empty, or one scalar per vertex coloured by `ColorScale`
  std::string label;                  // drawn at the panel's top-left corner; may be empty
};

// How panel vertex values map to colours (viridis), shown as a legend bar.
struct ColorScale {
  double min = 0.0;                // value at the low end of the colour map
  double max = 1.0;                // value at the high end (> min)
  std::string title = "distance";  // legend caption
};

// The orthographic camera a picture was drawn with, in output pixels.
struct OrthoCamera {
  glm::dvec3 center{0.0};                                     // world point at every panel's centre
  glm::dvec3 right{1, 0, 0}, up{0, 1, 0}, forward{0, 0, -1};  // unit axes; forward = view direction
  double pixels_per_unit = 1.0;                               // output pixels per world unit
};

struct RenderResult {
  plot::Image image{1, 1};  // the picture
  // Fraction in [0, 1] of each output pixel's samples covered by a mesh
  // (row-major, top row first); legend and labels are not counted.
  std::vector<float> coverage;
  OrthoCamera camera;
  int supersample = 1;  // the supersampling actually used
};

// Draws the panels side by side (equal widths), all under one camera and
// light. Throws InputError on an empty mesh, a vertex that is not finite, an
// index out of range, values of the wrong count, or a size out of range (0,
// over 16384, or over the device's limits: the message says which).
RenderResult render_panels(std::span<const Panel> panels, const RenderOptions& options,
                           const std::optional<ColorScale>& scale = std::nullopt);

// One mesh, one panel.
RenderResult render_mesh(const Mesh& mesh, const RenderOptions& options);

struct ComparisonOptions {
  // Colour each mesh by the distance of its vertices to the other mesh's
  // surface (one scale for both, legend below); otherwise plain surfaces.
  bool color_by_distance = false;
  std::string first_label = "before";  // caption of the left panel
  std::string second_label = "after";  // caption of the right panel
};

struct ComparisonResult {
  RenderResult render;
  // Distances of the vertices of `second` to the surface of `first` (and of
  // `first` to `second`), filled when color_by_distance is set.
  double max_distance = 0.0;          // over both directions
  double mean_second_to_first = 0.0;  // mean over the vertices of `second`
  double mean_first_to_second = 0.0;  // mean over the vertices of `first`
};

// Before/after: `first` left, `second` right, under one camera and light.
ComparisonResult render_comparison(const Mesh& first, const Mesh& second, const RenderOptions& options,
                                   const ComparisonOptions& comparison = {});

// The camera render_panels frames `meshes` with (every vertex inside the
// margin), for panels of `panel_width` x `panel_height` output pixels.
OrthoCamera frame_camera(std::span<const Mesh* const> meshes, const RenderOptions& options, int panel_width,
                         int panel_height);

// Area-weighted vertex normals (zero for a vertex of only degenerate triangles).
std::vector<glm::dvec3> vertex_normals(const Mesh& mesh);

}  // namespace meshwave::render
