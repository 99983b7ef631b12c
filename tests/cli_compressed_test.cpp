// Compressed glTF in (gltf_io/decompress.h) and tangents out (gltf_io/write.h,
// WriteOptions::update_tangents), through the tool.
//
// The compressed assets are made here by glTF-Transform (npm
// @gltf-transform/cli, pinned in package.json): `draco` and `meshopt` of a
// generated disc with texture coordinates, and of the Duck and SheenCloth
// (../shared/data). Each must read as the same topology as the uncompressed
// asset, its vertices within the codec's quantization of the originals; a
// filter must round-trip and pass the Khronos validator; and broken streams
// must be refused with one line naming the mesh and primitive or the view.
// The tangents of an edited SheenCloth must stay unit and orthogonal to the
// written normals, and agree with Blender's MikkTSpace tangents of the same
// edited mesh.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <glm/geometric.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "gltf_io/asset.h"
#include "gltf_io/gltf_common.h"
#include "gltf_io/write.h"
#include "host/common/files.h"
#include "host/generate/generate.h"
#include "tests/support/test_support.h"

namespace meshwave {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

const std::vector<std::string> kFast = {"--resolution", "64", "--sampling", "regular", "--quiet"};

// The welded mesh of mesh 0 in world space (its first instance).
struct World {
  std::vector<glm::dvec3> x;
  std::vector<glm::uvec3> triangles;
  double diagonal = 0;
};
World world(const io::Asset& asset) {
  const io::LoadedMesh& lm = asset.meshes.at(0);
  const glm::dmat4 m = lm.instances.empty() ? glm::dmat4(1.0) : lm.instances[0];
  World w;
  glm::dvec3 lo(1e300), hi(-1e300);
  for (const glm::dvec3& p : lm.mesh.positions) {
    w.x.push_back(glm::dvec3(m * glm::dvec4(p, 1.0)));
    lo = glm::min(lo, w.x.back());
    hi = glm::max(hi, w.x.back());
  }
  w.triangles = lm.mesh.triangles;
  w.diagonal = glm::length(hi - lo);
  return w;
}

// For every vertex of b, the nearest vertex of a (a bucket grid of cell `h`,
// searched one cell around); `farthest` receives the largest distance.
std::vector<std::uint32_t> nearest(const World& a, const World& b, double h, double& farthest) {
  auto key = [h](const glm::dvec3& p) {
    return std::array<long long, 3>{static_cast<long long>(std::floor(p.x / h)),
                                    static_cast<long long>(std::floor(p.y / h)),
                                    static_cast<long long>(std::floor(p.z / h))};
  };
  std::map<std::array<long long, 3>, std::vector<std::uint32_t>> grid;
  for (std::uint32_t i = 0; i < a.x.size(); ++i) grid[key(a.x[i])].push_back(i);
  std::vector<std::uint32_t> match(b.x.size(), 0);
  farthest = 0;
  for (std::size_t j = 0; j < b.x.size(); ++j) {
    const auto k = key(b.x[j]);
    double best = 1e300;
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy)
        for (long long dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find({k[0] + dx, k[1] + dy, k[2] + dz});
          if (it == grid.end()) continue;
          for (std::uint32_t i : it->second) {
            const double d = glm::length(a.x[i] - b.x[j]);
            if (d < best) best = d, match[j] = i;
          }
        }
    farthest = std::max(farthest, best);
  }
  return match;
}

// A triangle as a key that keeps its orientation: rotated to start at its smallest index.
std::array<std::uint32_t, 3> canonical(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  if (b < a && b < c) return {b, c, a};
  if (c < a && c < b) return {c, a, b};
  return {a, b, c};
}

// `decoded` is `original` within `tolerance` (a fraction of the diagonal):
// the same vertex and triangle counts, every vertex within the tolerance of
// its nearest original, distinct ones matched to distinct ones, and the
// matched triangles the original triangles, orientation included.
void expect_same_topology(const io::Asset& original, const io::Asset& decoded, double tolerance) {
  const World a = world(original), b = world(decoded);
  ASSERT_EQ(b.x.size(), a.x.size()) << "welded vertices";
  ASSERT_EQ(b.triangles.size(), a.triangles.size()) << "triangles";
  double farthest = 0;
  const std::vector<std::uint32_t> match = nearest(a, b, tolerance * a.diagonal, farthest);
  EXPECT_LE(farthest, tolerance * a.diagonal)
      << "a decoded vertex is farther than the quantization from any original";
  EXPECT_EQ(std::set<std::uint32_t>(match.begin(), match.end()).size(), a.x.size())
      << "two decoded vertices match one original";
  std::set<std::array<std::uint32_t, 3>> want, got;
  for (const glm::uvec3& t : a.triangles) want.insert(canonical(t.x, t.y, t.z));
  for (const glm::uvec3& t : b.triangles) got.insert(canonical(match[t.x], match[t.y], match[t.z]));
  EXPECT_TRUE(want == got) << "the decoded triangles are not the original ones";
}

bool names_extension(const json& j, const std::string& name) {
  for (const char* key : {"extensionsUsed", "extensionsRequired"})
    if (j.contains(key))
      for (const json& n : j[key])
        if (n == name) return true;
  return false;
}

// The compressed streams are not carried into an output (nothing refers to
// them once decoded): every bufferView is used, and the buffers hold the
// views' bytes and their alignment only (16 bytes per view at most).
void expect_no_unused_bytes(const fs::path& file) {
  const io::Asset out = io::load_asset(file);
  if (!out.json.contains("bufferViews")) return;
  std::vector<char> referenced(out.json["bufferViews"].size(), 0);
  std::function<void(const json&)> mark = [&](const json& node) {
    if (node.is_object()) {
      for (auto it = node.begin(); it != node.end(); ++it)
        if (it.key() == "bufferView" && it.value().is_number_integer())
          referenced.at(it.value().get<std::size_t>()) = 1;
        else
          mark(it.value());
    } else if (node.is_array()) {
      for (const json& element : node) mark(element);
    }
  };
  mark(out.json);
  std::size_t view_bytes = 0, buffer_bytes = 0;
  for (std::size_t v = 0; v < referenced.size(); ++v) {
    EXPECT_TRUE(referenced[v]) << "bufferView " << v << " of " << file << " is not used";
    view_bytes += out.json["bufferViews"][v]["byteLength"].get<std::size_t>();
  }
  for (const json& buffer : out.json["buffers"]) buffer_bytes += buffer["byteLength"].get<std::size_t>();
  std::printf("%s: %zu bytes (buffers %zu, views %zu)\n", file.filename().c_str(),
              std::size_t(fs::file_size(file)), buffer_bytes, view_bytes);
  EXPECT_LE(buffer_bytes, view_bytes + 16 * (referenced.size() + 1)) << file;
}

// Filters `input` and checks the output: exit 0, valid, uncompressed, every
// vertex kept, and moved.
void expect_filter_round_trips(const fs::path& input, const fs::path& output) {
  std::vector<std::string> args = {"filter",           input.string(), "--filter",
                                   "smooth-details=2", "-o",           output.string()};
  args.insert(args.end(), kFast.begin(), kFast.end());
  const test::ToolResult r = test::run_tool(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const test::ValidatorReport v = test::validate_gltf(output);
  EXPECT_EQ(v.errors, 0) << v.json;
  const io::Asset before = io::load_asset(input), after = io::load_asset(output);
  EXPECT_TRUE(after.decoded_extensions.empty()) << "the output is still compressed";
  EXPECT_FALSE(names_extension(after.json, "KHR_draco_mesh_compression"));
  EXPECT_FALSE(names_extension(after.json, "EXT_meshopt_compression"));
  ASSERT_EQ(after.meshes[0].mesh.positions.size(), before.meshes[0].mesh.positions.size());
  ASSERT_EQ(after.meshes[0].raw_vertices, before.meshes[0].raw_vertices);
  double moved = 0;
  for (std::size_t i = 0; i < before.meshes[0].mesh.positions.size(); ++i)
    moved =
        std::max(moved, glm::length(after.meshes[0].mesh.positions[i] - before.meshes[0].mesh.positions[i]));
  EXPECT_GT(moved, 0.0) << "the filter moved nothing";
  expect_no_unused_bytes(output);
}

// A bumpy disc with texture coordinates, as a .glb.
fs::path generated_disc(const fs::path& dir) {
  const Mesh mesh = generate::bumpy_disc(14, 40, 5, 3);
  io::PlainMeshOptions options;
  for (const glm::dvec3& p : mesh.positions) options.uv.push_back({0.5 + 0.5 * p.x, 0.5 + 0.5 * p.y});
  io::write_plain_mesh(dir / "disc.glb", mesh, options);
  return dir / "disc.glb";
}

// glTF-Transform's Draco and meshopt quantize positions to 14 bits of the
// bounding box by default: a decoded vertex is within 2^-14 of the box's
// largest side of the original, so 2^-12 of the diagonal leaves a margin.
constexpr double kQuantization = 1.0 / 4096;

TEST(CliCompressed, DracoAndMeshoptOfAGeneratedDiscReadAndFilter) {
  const fs::path dir = test::temp_dir("cli_compressed_disc");
  const fs::path disc = generated_disc(dir);
  const io::Asset original = io::load_asset(disc);
  for (const std::string codec : {"draco", "meshopt"}) {
    SCOPED_TRACE(codec);
    const fs::path compressed = dir / ("disc_" + codec + ".glb");
    ASSERT_TRUE(test::gltf_transform({codec, disc.string(), compressed.string()}));
    const io::Asset decoded = io::load_asset(compressed);
    ASSERT_EQ(decoded.decoded_extensions.size(), 1u);
    EXPECT_EQ(decoded.decoded_extensions[0],
              codec == "draco" ? "KHR_draco_mesh_compression" : "EXT_meshopt_compression");
    expect_same_topology(original, decoded, kQuantization);
    expect_filter_round_trips(compressed, dir / ("filtered_" + codec + ".glb"));
    // .gltf output: the decoded data is embedded as a data: URI.
    std::vector<std::string> args = {"filter",   compressed.string(),
                                     "--filter", "smooth-details=2",
                                     "-o",       (dir / ("filtered_" + codec + ".gltf")).string()};
    args.insert(args.end(), kFast.begin(), kFast.end());
    ASSERT_EQ(test::run_tool(args).exit_code, 0);
    EXPECT_EQ(test::validate_gltf(dir / ("filtered_" + codec + ".gltf")).errors, 0);
  }
}

TEST(CliCompressed, DracoAndMeshoptOfTheDuckAndSheenCloth) {
  MESHWAVE_SHARED_DATA_OR_SKIP(duck, "Duck.glb");
  MESHWAVE_SHARED_DATA_OR_SKIP(cloth, "SheenCloth/SheenCloth.gltf");
  const fs::path dir = test::temp_dir("cli_compressed_shared");
  for (const fs::path& input : {duck, cloth}) {
    const io::Asset original = io::load_asset(input);
    for (const std::string codec : {"draco", "meshopt"}) {
      SCOPED_TRACE(input.filename().string() + " " + codec);
      const fs::path compressed = dir / (input.stem().string() + "_" + codec + ".glb");
      ASSERT_TRUE(test::gltf_transform({codec, input.string(), compressed.string()}));
      const io::Asset decoded = io::load_asset(compressed);
      expect_same_topology(original, decoded, kQuantization);
      expect_filter_round_trips(compressed, dir / ("filtered_" + compressed.filename().string()));
    }
  }
}

// The JSON and BIN chunk of a .glb, to break and write back.
struct Glb {
  json j;
  std::vector<std::uint8_t> bin;
};
Glb read_glb(const fs::path& path) {
  const std::vector<std::uint8_t> bytes = read_file_bytes(path);
  io::gltf::GlbParts parts = io::gltf::parse_glb(bytes);
  return {json::parse(parts.json), parts.bin.value_or(std::vector<std::uint8_t>{})};
}
void write_glb(const fs::path& path, const Glb& glb) {
  write_file_atomic(path, io::gltf::build_glb(glb.j.dump(), &glb.bin));
}

// `meshwave info` refuses the file with exit 1 and one line holding every word of `words`.
void expect_refused(const fs::path& path, const std::vector<std::string>& words) {
  const test::ToolResult r = test::run_tool({"info", path.string()});
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  for (const std::string& w : words)
    EXPECT_NE(r.err.find(w), std::string::npos) << "'" << w << "' in: " << r.err;
}

TEST(CliCompressed, BrokenStreamsAreRefusedWithOneLine) {
  const fs::path dir = test::temp_dir("cli_compressed_bad");
  const fs::path disc = generated_disc(dir);
  ASSERT_TRUE(test::gltf_transform({"draco", disc.string(), (dir / "draco.glb").string()}));
  ASSERT_TRUE(test::gltf_transform({"meshopt", disc.string(), (dir / "meshopt.glb").string()}));

  const Glb draco = read_glb(dir / "draco.glb");
  const json& ext = draco.j["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"];
  const std::size_t stream_view = ext["bufferView"].get<std::size_t>();
  {
    // The stream cut to its first 16 bytes.
    Glb cut = draco;
    cut.j["bufferViews"][stream_view]["byteLength"] = 16;
    write_glb(dir / "draco_cut.glb", cut);
    expect_refused(dir / "draco_cut.glb",
                   {"mesh 0 primitive 0", "KHR_draco_mesh_compression", "does not decode"});
  }
  {
    // The stream's bytes after its header overwritten.
    Glb scrambled = draco;
    const json& view = scrambled.j["bufferViews"][stream_view];
    const std::size_t begin = view.value("byteOffset", std::size_t{0}) + 16;
    const std::size_t end = view.value("byteOffset", std::size_t{0}) + view["byteLength"].get<std::size_t>();
    for (std::size_t i = begin; i < end; ++i) scrambled.bin[i] = static_cast<std::uint8_t>(0xA5 ^ (i * 131));
    write_glb(dir / "draco_scrambled.glb", scrambled);
    const test::ToolResult r = test::run_tool({"info", (dir / "draco_scrambled.glb").string()});
    // Scrambled data may still decode into some mesh; it must then disagree with the accessors.
    EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
    EXPECT_NE(r.err.find("mesh 0 primitive 0"), std::string::npos) << r.err;
  }
  {
    // POSITION's accessor claims one vertex more than the stream decodes.
    Glb miscounted = draco;
    json& prim = miscounted.j["meshes"][0]["primitives"][0];
    json& accessor = miscounted.j["accessors"][prim["attributes"]["POSITION"].get<std::size_t>()];
    const std::size_t count = accessor["count"].get<std::size_t>();
    accessor["count"] = count + 1;
    write_glb(dir / "draco_count.glb", miscounted);
    expect_refused(dir / "draco_count.glb",
                   {"mesh 0 primitive 0", "POSITION", "count is " + std::to_string(count + 1),
                    "decodes " + std::to_string(count) + " vertices"});
  }

  const Glb meshopt = read_glb(dir / "meshopt.glb");
  std::size_t compressed_view = 0;
  for (std::size_t v = 0; v < meshopt.j["bufferViews"].size(); ++v)
    if (meshopt.j["bufferViews"][v].contains("extensions")) {
      compressed_view = v;
      break;
    }
  {
    Glb cut = meshopt;
    cut.j["bufferViews"][compressed_view]["extensions"]["EXT_meshopt_compression"]["byteLength"] = 4;
    write_glb(dir / "meshopt_cut.glb", cut);
    expect_refused(dir / "meshopt_cut.glb",
                   {"mesh 0 primitive 0", "bufferView " + std::to_string(compressed_view),
                    "EXT_meshopt_compression", "does not decode"});
  }
  {
    Glb miscounted = meshopt;
    json& e = miscounted.j["bufferViews"][compressed_view]["extensions"]["EXT_meshopt_compression"];
    e["count"] = e["count"].get<std::size_t>() * 4 + 3;
    write_glb(dir / "meshopt_count.glb", miscounted);
    expect_refused(dir / "meshopt_count.glb",
                   {"mesh 0 primitive 0", "bufferView " + std::to_string(compressed_view), "byteLength"});
  }
}

// Blender's report line of tests/support/blender_tangents.py.
nlohmann::json blender_tangents(const fs::path& glb) {
  const fs::path script = fs::path(MESHWAVE_SOURCE_DIR) / "tests" / "support" / "blender_tangents.py";
  const auto r = test::run_shell("blender -b --factory-startup --python '" + script.string() + "' -- '" +
                                 glb.string() + "' 2>&1");
  const auto at = r.out.find("MESHWAVE_JSON ");
  if (r.exit_code != 0 || at == std::string::npos) {
    ADD_FAILURE() << "blender (installed by tools/setup.sh) failed: " << r.out << r.err;
    return nullptr;
  }
  return nlohmann::json::parse(r.out.substr(at + 14, r.out.find('\n', at) - at - 14));
}

TEST(CliCompressed, TangentsFollowAnEditOfSheenCloth) {
  MESHWAVE_SHARED_DATA_OR_SKIP(cloth, "SheenCloth/SheenCloth.gltf");
  const fs::path dir = test::temp_dir("cli_tangents");
  // A local lift of the middle, and a quarter turn of the whole cloth.
  std::ofstream(dir / "lift.json")
      << R"({"operations": [{"select": {"sphere": {"center": [0.01, 0.02, -0.01], "radius": 0.02}}, "translate": [0, 0.005, 0]}]})";
  std::ofstream(dir / "turn.json")
      << R"({"operations": [{"select": "all", "rotate": {"axis": [1, 0, 0], "degrees": 90}}]})";
  const io::Asset input = io::load_asset(cloth);
  for (const char* edit : {"lift", "turn"}) {
    SCOPED_TRACE(edit);
    const fs::path out = dir / (std::string(edit) + ".glb");
    const test::ToolResult r =
        test::run_tool({"edit", cloth.string(), "--edits", (dir / (std::string(edit) + ".json")).string(),
                        "-o", out.string(), "--resolution", "64", "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const io::Asset back = io::load_asset(out);
    const io::PrimitiveInfo& p = back.meshes[0].primitives[0];
    ASSERT_EQ(p.tangents.size(), p.positions.size());
    double worst_dot = 0, worst_length = 0, moved = 0;
    for (std::size_t v = 0; v < p.tangents.size(); ++v) {
      const glm::dvec3 t(p.tangents[v]);
      worst_dot = std::max(worst_dot, std::abs(glm::dot(t, p.normals[v])));
      worst_length = std::max(worst_length, std::abs(glm::length(t) - 1.0));
      moved = std::max(moved, glm::length(t - glm::dvec3(input.meshes[0].primitives[0].tangents[v])));
      ASSERT_EQ(p.tangents[v].w, input.meshes[0].primitives[0].tangents[v].w) << "handedness of vertex " << v;
    }
    EXPECT_LE(worst_dot, 1e-3) << "|T.N|";
    EXPECT_LE(worst_length, 1e-3) << "| |T| - 1 |";
    EXPECT_GT(moved, 1e-3) << "the tangents did not follow the edit";
    EXPECT_EQ(test::validate_gltf(out).errors, 0);
    // Blender's MikkTSpace tangents of the same edited mesh. The input's own
    // tangents differ from them by 0.07 degrees (median) and 1.0 (99th
    // percentile); after these edits ours did by 0.02 / 0.23 (lift) and
    // 0.05 / 2.6 (turn) at N = 128 (docs/FORMATS.md).
    const nlohmann::json b = blender_tangents(out);
    ASSERT_FALSE(b.is_null());
    EXPECT_GT(b["loops"].get<int>(), 300000);
    EXPECT_LE(b["median_degrees"].get<double>(), 0.25) << b.dump();
    EXPECT_LE(b["p99_degrees"].get<double>(), 5.0) << b.dump();
    EXPECT_EQ(b["handedness_flips"].get<int>(), 0) << b.dump();
  }
}

}  // namespace
}  // namespace meshwave
