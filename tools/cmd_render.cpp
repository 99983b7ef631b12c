// `meshwave render IN -o OUT.png`: a picture of a mesh through an offscreen
// Vulkan graphics pipeline (or the CPU reference rasterizer), optionally beside
// a second mesh and coloured by the distance between the two.
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gltf_io/asset.h"
#include "host/common/backend.h"
#include "host/common/errors.h"
#include "host/common/files.h"
#include "host/common/progress.h"
#include "host/gpu/context.h"
#include "host/pipeline/option_names.h"
#include "host/render/render.h"
#include "host/render/world_mesh.h"
#include "tools/cli.h"
#include "tools/render_input.h"

namespace meshwave::cli {
namespace {

// "800x600" -> {800, 600}; UsageError when malformed (range is checked by render).
std::pair<int, int> parse_size(const std::string& text) {
  const auto x = text.find_first_of("xX");
  try {
    if (x == std::string::npos) throw std::invalid_argument(text);
    std::size_t used_w = 0, used_h = 0;
    const long long w = std::stoll(text.substr(0, x), &used_w);
    const long long h = std::stoll(text.substr(x + 1), &used_h);
    if (used_w != x || used_h != text.size() - x - 1) throw std::invalid_argument(text);
    if (w < 0 || h < 0 || w > 1000000 || h > 1000000)
      throw InputError("--size " + text + ": out of range (1..16384 each)");
    return {static_cast<int>(w), static_cast<int>(h)};
  } catch (const std::logic_error&) {
    throw UsageError("--size must be WIDTHxHEIGHT, e.g. 800x600 (got '" + text + "')");
  }
}

// "30,20" -> azimuth 30, elevation 20 (degrees).
std::pair<double, double> parse_view(const std::string& text) {
  const auto comma = text.find(',');
  try {
    if (comma == std::string::npos) throw std::invalid_argument(text);
    std::size_t used_a = 0, used_e = 0;
    const double a = std::stod(text.substr(0, comma), &used_a);
    const double e = std::stod(text.substr(comma + 1), &used_e);
    if (used_a != comma || used_e != text.size() - comma - 1) throw std::invalid_argument(text);
    return {a, e};
  } catch (const std::logic_error&) {
    throw UsageError("--view must be AZIMUTH,ELEVATION in degrees, e.g. 30,20 (got '" + text + "')");
  }
}

int run_render(const Args& args) {
  set_progress_enabled(!args.flag("quiet"));
  const std::filesystem::path input = args.positional().at(0);
  const auto output_value = args.value("output");
  if (!output_value) throw UsageError("-o OUT.png is required");
  const std::filesystem::path output = *output_value;
  const std::filesystem::path output_dir = output.has_parent_path() ? output.parent_path() : ".";
  std::error_code ec;
  if (!std::filesystem::is_directory(output_dir, ec))
    throw IoError(output.string() + ": cannot write: directory " + output_dir.string() + " does not exist");
  if (same_file(output, input)) throw UsageError("-o " + output.string() + " would overwrite the input");

  render::RenderOptions options;
  if (const auto size = args.value("size")) std::tie(options.width, options.height) = parse_size(*size);
  if (const auto view = args.value("view"))
    std::tie(options.azimuth_deg, options.elevation_deg) = parse_view(*view);
  options.wireframe = args.flag("wireframe");
  const std::string up = args.value_or("up", "y");
  if (up != "y" && up != "z") throw UsageError("--up must be y or z (got '" + up + "')");
  options.up_axis = up[0];
  const std::string shading = args.value_or("shading", "smooth");
  if (shading == "flat")
    options.shading = render::Shading::flat;
  else if (shading != "smooth")
    throw UsageError("--shading must be flat or smooth (got '" + shading + "')");
  options.supersample = static_cast<int>(args.int_or("supersample", options.supersample));
  if (const auto backend = args.value("backend")) {
    options.backend = pipeline::parse_backend(*backend);
  } else if (!gpu::vulkan_available() || !gpu::Context::shared().graphics_available()) {
    options.backend = Backend::cpu;
    progress("render", "no Vulkan device with graphics: using the CPU rasterizer");
  }
  const std::string color = args.value_or("color", "");
  const std::vector<std::string> compares = args.values("compare");
  if (!color.empty() && color != "displacement")
    throw UsageError("--color must be 'displacement' (got '" + color + "')");
  if (color == "displacement" && compares.size() != 1)
    throw UsageError(
        "--color displacement needs exactly one --compare OTHER (the distance is to the other mesh)");
  for (const std::string& other : compares)
    if (same_file(output, other)) throw UsageError("-o " + output.string() + " would overwrite " + other);

  // Panel captions: --label per panel in order, else the file names.
  const std::vector<std::string> given_labels = args.values("label");
  if (given_labels.size() > 1 + compares.size())
    throw UsageError(std::to_string(given_labels.size()) + " --label for " +
                     std::to_string(1 + compares.size()) + " panel(s)");
  auto label_of = [&](std::size_t panel, const std::filesystem::path& file) {
    return panel < given_labels.size() ? given_labels[panel] : file.filename().string();
  };

  const int mesh_index = static_cast<int>(args.int_or("mesh", -1));
  const int compare_index = static_cast<int>(args.int_or("compare-mesh", mesh_index));
  Stopwatch clock;
  const io::LoadedMesh first = load_for_render(input, mesh_index);
  const Mesh first_mesh = render::world_space_mesh(first);
  nlohmann::json report;
  report["output"] = output.string();
  report["panels"] = nlohmann::json::array();
  report["panels"].push_back({{"file", input.string()},
                              {"mesh", first.index},
                              {"vertices", first_mesh.positions.size()},
                              {"triangles", first_mesh.triangles.size()}});
  render::RenderResult result;
  if (compares.size() > 1) {
    // Several meshes side by side under one camera: IN, then each OTHER.
    std::vector<Mesh> meshes{first_mesh};
    std::vector<std::string> labels{label_of(0, input)};
    for (const std::string& other : compares) {
      const io::LoadedMesh loaded = load_for_render(other, compare_index);
      meshes.push_back(render::world_space_mesh(loaded));
      labels.push_back(label_of(labels.size(), other));
      report["panels"].push_back({{"file", other},
                                  {"mesh", loaded.index},
                                  {"vertices", meshes.back().positions.size()},
                                  {"triangles", meshes.back().triangles.size()}});
    }
    std::vector<render::Panel> panels;
    for (std::size_t i = 0; i < meshes.size(); ++i) panels.push_back({&meshes[i], {}, labels[i]});
    progress("render", "drawing " + std::to_string(panels.size()) + " meshes side by side");
    result = render::render_panels(panels, options);
  } else if (compares.size() == 1) {
    const std::string* compare = &compares.front();
    const io::LoadedMesh second = load_for_render(*compare, compare_index);
    const Mesh second_mesh = render::world_space_mesh(second);
    report["panels"].push_back({{"file", *compare},
                                {"mesh", second.index},
                                {"vertices", second_mesh.positions.size()},
                                {"triangles", second_mesh.triangles.size()}});
    render::ComparisonOptions comparison;
    comparison.color_by_distance = color == "displacement";
    comparison.first_label = label_of(0, input);
    comparison.second_label = label_of(1, *compare);
    progress("render", "drawing " + input.string() + " beside " + *compare);
    render::ComparisonResult c = render::render_comparison(first_mesh, second_mesh, options, comparison);
    if (comparison.color_by_distance)
      report["displacement"] = {{"max", c.max_distance},
                                {"mean_first_to_second", c.mean_first_to_second},
                                {"mean_second_to_first", c.mean_second_to_first}};
    result = std::move(c.render);
  } else {
    progress("render", "drawing " + input.string() + " (" + std::to_string(first_mesh.triangles.size()) +
                           " triangles)");
    const render::Panel panel{&first_mesh, {}, given_labels.empty() ? std::string() : given_labels[0]};
    result = render::render_panels(std::span<const render::Panel>(&panel, 1), options);
  }
  result.image.write_png(output);
  const double ms = clock.ms();
  progress("render", "wrote " + output.string() + " (" + std::to_string(options.width) + "x" +
                         std::to_string(options.height) + ", " + std::to_string(static_cast<int>(ms)) +
                         " ms)");
  if (args.flag("json")) {
    report["width"] = options.width;
    report["height"] = options.height;
    report["backend"] = to_string(options.backend);
    report["supersample"] = result.supersample;
    report["view"] = {{"azimuth", options.azimuth_deg}, {"elevation", options.elevation_deg}};
    report["pixels_per_unit"] = result.camera.pixels_per_unit;
    report["ms"] = ms;
    print_json(report.dump());
  }
  return 0;
}

const CommandRegistrar registrar({
    "render",
    "draw a mesh (or two side by side) into a PNG, offscreen",
    "meshwave render IN -o OUT.png [--size WxH] [--view AZ,EL] [--up y|z] [--wireframe] [--shading "
    "flat|smooth]\n"
    "                [--compare OTHER [--color displacement]] [--mesh I] [--backend gpu|cpu] [--json]",
    "Renders with an offscreen Vulkan graphics pipeline (no window or display; lavapipe\n"
    "works), or the CPU reference rasterizer with --backend cpu. The orthographic camera\n"
    "frames the bounding box from azimuth AZ about the up axis (0 = looking from +z, or\n"
    "from -y with --up z) and elevation EL degrees; one directional light is fixed to the\n"
    "camera; back faces are tinted blue.\n"
    "A glTF mesh is drawn in its first instance's world space. --compare draws OTHER to\n"
    "the right under the same camera and light (before/after; repeat it for more panels);\n"
    "--color displacement colours each of two meshes by the distance of its vertices to\n"
    "the other's surface, with a legend.",
    {
        {"output", "OUT.png", "the picture to write (-o)"},
        {"size", "WxH", "picture size in pixels (default 800x600; both panels share it)"},
        {"view", "AZ,EL", "camera azimuth and elevation in degrees (default 30,20)"},
        {"up", "y|z", "the world's up axis (default y, as in glTF; z for many scans)"},
        {"wireframe", "", "overlay the triangle edges"},
        {"shading", "flat|smooth", "facet or vertex-normal shading (default smooth)"},
        {"supersample", "K", "samples per pixel side, 1..4 (default 2)"},
        {"compare", "OTHER", "a mesh drawn beside the first (repeat for more panels)", true},
        {"label", "TEXT", "caption of the next panel (repeat; default: the file names)", true},
        {"color", "displacement", "colour by the distance to the other mesh (needs --compare)"},
        {"mesh", "I", "glTF mesh index of IN (default: the only mesh, or the only disc)"},
        {"compare-mesh", "I", "glTF mesh index of OTHER (default: as --mesh)"},
        {"backend", "gpu|cpu", "Vulkan (default when a device has graphics) or the CPU reference"},
        {"json", "", "print one JSON object"},
        {"quiet", "", "no progress on stderr"},
    },
    1,
    1,
    run_render,
});

}  // namespace
}  // namespace meshwave::cli
