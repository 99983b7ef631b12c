// `meshwave edit`, `filter` and `demo` end to end: the JSON contract, valid
// glTF out with every attribute but POSITION and NORMAL byte-identical, an
// edited proxy.glb made by an independent tool (a Python script editing the
// accessor's bytes), morph targets, and bad input (exit 1, nothing written).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gltf_io/asset.h"
#include "gltf_io/write.h"
#include "host/common/files.h"
#include "host/generate/generate.h"
#include "host/pipeline/session.h"
#include "tests/support/test_support.h"

namespace meshwave {
namespace {

namespace fs = std::filesystem;

// A bumpy disc with a TEXCOORD_0 (uv = xy) that an edit must keep byte for byte.
fs::path write_input(const fs::path& dir) {
  const Mesh mesh = generate::bumpy_disc(14, 40, 5, 3);
  io::PlainMeshOptions options;
  options.name = "cli edit input";
  for (const auto& p : mesh.positions) options.uv.push_back({0.5 + 0.5 * p.x, 0.5 + 0.5 * p.y});
  const fs::path path = dir / "input.glb";
  io::write_plain_mesh(path, mesh, options);
  return path;
}

// The bytes of accessor `index` of a loaded asset (tightly packed elements).
std::vector<uint8_t> accessor_bytes(const io::Asset& asset, int index) {
  const auto& accessor = asset.json["accessors"][index];
  const auto& view = asset.json["bufferViews"][accessor["bufferView"].get<int>()];
  const std::size_t offset = view.value("byteOffset", 0) + accessor.value("byteOffset", 0);
  const auto& buffer = asset.buffers.at(view["buffer"].get<int>());
  const std::size_t length = view["byteLength"].get<std::size_t>() - accessor.value("byteOffset", 0);
  return std::vector<uint8_t>(buffer.begin() + offset, buffer.begin() + offset + length);
}

int attribute(const io::Asset& asset, const char* name) {
  return asset.json["meshes"][0]["primitives"][0]["attributes"][name].get<int>();
}

std::string write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path.string();
}

const std::vector<std::string> kFast = {"--resolution", "64", "--sampling", "regular", "--quiet"};

std::vector<std::string> with_fast(std::vector<std::string> args) {
  args.insert(args.end(), kFast.begin(), kFast.end());
  return args;
}

TEST(CliEdit, TranslationKeepsEveryOtherAttributeAndPrintsTheContract) {
  const fs::path dir = test::temp_dir("cli_edit_translate");
  const fs::path input = write_input(dir);
  const auto edits =
      write_text(dir / "up.json", R"({"operations": [{"select": "all", "translate": [0, 0, 0.25]}]})");
  const fs::path output = dir / "out.glb";
  for (const char* backend : {"cpu", "gpu"}) {
    const auto r = test::run_tool(with_fast(
        {"edit", input.string(), "--edits", edits, "-o", output.string(), "--backend", backend, "--json"}));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_TRUE(j.contains("edit")) << r.out;
    for (const char* key : {"vertices", "max_displacement", "backend", "ms"})
      EXPECT_TRUE(j["edit"].contains(key)) << key;
    EXPECT_EQ(j["edit"]["backend"], backend);
    EXPECT_NEAR(j["edit"]["max_displacement"].get<double>(), 0.25, 1e-4);
    const auto report = test::validate_gltf(output);
    EXPECT_EQ(report.errors, 0) << report.json;
    EXPECT_EQ(report.warnings, 0) << report.json;
    const io::Asset in = io::load_asset(input), out = io::load_asset(output);
    EXPECT_EQ(accessor_bytes(in, attribute(in, "TEXCOORD_0")),
              accessor_bytes(out, attribute(out, "TEXCOORD_0")));
    EXPECT_EQ(accessor_bytes(in, in.json["meshes"][0]["primitives"][0]["indices"].get<int>()),
              accessor_bytes(out, out.json["meshes"][0]["primitives"][0]["indices"].get<int>()));
    const auto& a = in.meshes[0].mesh.positions;
    const auto& b = out.meshes[0].mesh.positions;
    ASSERT_EQ(a.size(), b.size());
    const double diagonal = pipeline::bounding_box_diagonal(a);
    for (std::size_t i = 0; i < a.size(); ++i)
      ASSERT_LE(glm::length(b[i] - a[i] - glm::dvec3(0, 0, 0.25)), 1e-4 * diagonal)
          << backend << " vertex " << i;
  }
}

TEST(CliEdit, ReadsAProxyEditedByAnIndependentTool) {
  const fs::path dir = test::temp_dir("cli_edit_proxy");
  const fs::path input = write_input(dir);
  const fs::path prep = dir / "prep";
  auto r = test::run_tool({"prepare", input.string(), "-o", prep.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // A Python script (no meshwave code) lifts proxy vertex 5 by 0.3 in z by
  // rewriting the POSITION floats inside proxy.glb's BIN chunk.
  const fs::path edited = dir / "proxy_edited.glb";
  const std::string script = R"(
import json, struct, sys
data = bytearray(open(sys.argv[1], 'rb').read())
json_len = struct.unpack_from('<I', data, 12)[0]
doc = json.loads(data[20:20 + json_len].decode())
bin_start = 20 + json_len + 8
acc = doc['accessors'][doc['meshes'][0]['primitives'][0]['attributes']['POSITION']]
view = doc['bufferViews'][acc['bufferView']]
stride = view.get('byteStride', 12)
at = bin_start + view.get('byteOffset', 0) + acc.get('byteOffset', 0) + 5 * stride + 8
z = struct.unpack_from('<f', data, at)[0] + 0.3
struct.pack_into('<f', data, at, z)
acc['max'][2] = max(acc['max'][2], z)
text = json.dumps(doc, separators=(',', ':')).encode()
text += b' ' * (-len(text) % 4)
rest = data[20 + json_len:]
out = struct.pack('<III', 0x46546C67, 2, 12 + 8 + len(text) + len(rest)) + struct.pack('<II', len(text), 0x4E4F534A)
open(sys.argv[2], 'wb').write(out + text + rest)
)";
  const auto script_path = write_text(dir / "lift.py", script);
  r = test::run_shell(test::python() + " " + script_path + " " + (prep / "proxy.glb").string() + " " +
                      edited.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path output = dir / "out.glb";
  r = test::run_tool(with_fast({"edit", input.string(), "--prep", prep.string(), "--proxy", edited.string(),
                                "-o", output.string(), "--filter", "identity", "--json"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(test::validate_gltf(output).errors, 0);
  const auto j = nlohmann::json::parse(r.out);
  // The proxy vertex is an original vertex; with the identity filter it moves by the full 0.3.
  EXPECT_NEAR(j["edit"]["max_displacement"].get<double>(), 0.3, 0.01);
  const auto order = nlohmann::json::parse(std::ifstream(prep / "proxy_vertices.json"));
  const uint32_t original = order["original_vertex"][5].get<uint32_t>();
  const io::Asset in = io::load_asset(input), out = io::load_asset(output);
  const glm::dvec3 moved = out.meshes[0].mesh.positions[original] - in.meshes[0].mesh.positions[original];
  // The proxy's deformation is a hat peaking at that vertex; sampled on the
  // 64 x 64 grid and interpolated back at the vertex, the peak loses up to
  // a grid cell's share (measured 1.1 %): 3 % tolerance.
  EXPECT_NEAR(moved.z, 0.3, 0.3 * 0.03);
  EXPECT_NEAR(moved.x, 0.0, 0.3 * 0.03);

  // MESHWAVE_TRACE: the steps' wall times on stderr (also with --quiet, which with_fast gives), the
  // same output.
  r = test::run_tool(with_fast({"edit", input.string(), "--prep", prep.string(), "--proxy", edited.string(),
                                "-o", (dir / "traced.glb").string(), "--filter", "identity"}),
                     {"MESHWAVE_TRACE=1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* step : {"load: parsed", "session: read the cache", "session: cut the mesh", "edit: edited",
                           "edit: wrote the output"})
    EXPECT_NE(r.err.find(std::string(" ms ") + step), std::string::npos) << step << " missing in\n" << r.err;
  EXPECT_EQ(r.err.find("meshwave: edit:"), std::string::npos) << "--quiet still silences progress";
  EXPECT_EQ(read_file_bytes(dir / "traced.glb"), read_file_bytes(output));
}

// --threads (every command): checked before any work, and the host stages
// give the same bytes for any count (issue 22); --json reports the peak
// resident memory.
TEST(CliEdit, ThreadsAreCheckedAndDoNotChangeTheResult) {
  const fs::path dir = test::temp_dir("cli_edit_threads");
  const fs::path input = write_input(dir);
  std::vector<std::string> outputs;
  for (const char* threads : {"1", "3"}) {
    const fs::path output = dir / (std::string("t") + threads + ".glb");
    const auto r = test::run_tool({"filter", input.string(), "--filter", "smooth-details=2", "--resolution",
                                   "64", "--threads", threads, "-o", output.string(), "--json", "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["threads"].get<int>(), std::stoi(threads));
    EXPECT_GT(j["peak_memory_bytes"].get<double>(), 1e6) << threads;
    EXPECT_LT(j["peak_memory_bytes"].get<double>(), 64e9) << threads;
    std::ifstream in(output, std::ios::binary);
    outputs.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  ASSERT_FALSE(outputs[0].empty());
  EXPECT_TRUE(outputs[0] == outputs[1]) << "--threads 1 and 3 wrote different bytes";
  for (const char* bad : {"0", "65", "two", "-1"}) {
    const fs::path output = dir / "bad.glb";
    const auto r =
        test::run_tool({"filter", input.string(), "--threads", bad, "-o", output.string(), "--quiet"});
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_NE(r.err.find("--threads"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(output)) << bad;
  }
}

// --filter-transform: the stationary transform by default, the decimated one
// on request; both reported in --json, they give different surfaces, and an
// unknown name exits 2 naming the choices, writing nothing.
TEST(CliEdit, TheFilterTransformIsChosenReportedAndChecked) {
  const fs::path dir = test::temp_dir("cli_edit_filter_transform");
  const fs::path input = write_input(dir);
  std::vector<std::string> outputs;
  for (const char* transform : {"", "stationary", "decimated"}) {
    const fs::path output = dir / (std::string("t_") + transform + ".glb");
    std::vector<std::string> args = {"filter",       input.string(), "--filter", "smooth-details=2",
                                     "--resolution", "64",           "-o",       output.string(),
                                     "--json",       "--quiet"};
    if (*transform) args.insert(args.end(), {"--filter-transform", transform});
    const auto r = test::run_tool(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["edit"]["filter_transform"], *transform ? transform : "stationary");
    std::ifstream in(output, std::ios::binary);
    outputs.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  EXPECT_TRUE(outputs[0] == outputs[1]) << "the default is not the stationary transform";
  EXPECT_FALSE(outputs[1] == outputs[2]) << "stationary and decimated wrote the same bytes";
  const fs::path output = dir / "bad.glb";
  const auto r = test::run_tool({"filter", input.string(), "--filter", "smooth-details=2",
                                 "--filter-transform", "fourier", "-o", output.string(), "--quiet"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("stationary, decimated"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(output));
  // The Coons residual has no odd extension: its filters are decimated, and say so.
  const fs::path coons = dir / "coons.glb";
  const auto c = test::run_tool({"filter", input.string(), "--filter", "smooth-details=2", "--resolution",
                                 "64", "--boundary", "coons", "-o", coons.string(), "--json", "--quiet"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(nlohmann::json::parse(c.out)["edit"]["filter_transform"], "decimated");
  const auto refused =
      test::run_tool({"filter", input.string(), "--filter", "smooth-details=2", "--boundary", "coons",
                      "--filter-transform", "stationary", "-o", output.string(), "--quiet"});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("--boundary odd"), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(output));
}

// --no-tangent-guard: reported, and changes the output.
TEST(CliEdit, TheTangentGuardIsReportedAndCanBeTurnedOff) {
  const fs::path dir = test::temp_dir("cli_edit_tangent_guard");
  const fs::path input = write_input(dir);
  std::vector<std::string> outputs;
  for (const bool off : {false, true}) {
    const fs::path output = dir / (off ? "off.glb" : "on.glb");
    std::vector<std::string> args = {"filter",       input.string(), "--filter", "smooth-details=3",
                                     "--resolution", "64",           "-o",       output.string(),
                                     "--json",       "--quiet"};
    if (off) args.push_back("--no-tangent-guard");
    const auto r = test::run_tool(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto guard = nlohmann::json::parse(r.out)["edit"]["tangent_guard"];
    EXPECT_EQ(guard["enabled"].get<bool>(), !off);
    if (off)
      EXPECT_EQ(guard["vertices"].get<std::size_t>(), 0u);
    else
      EXPECT_GT(guard["vertices"].get<std::size_t>(), 0u);
    std::ifstream in(output, std::ios::binary);
    outputs.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  EXPECT_FALSE(outputs[0] == outputs[1]) << "--no-tangent-guard wrote the default's bytes";
}

// A mesh that does not fit the memory available is refused before any work,
// with both figures (MESHWAVE_AVAILABLE_MEMORY stands for the machine's).
TEST(CliEdit, AMeshTooLargeForTheMemoryIsRefusedFirst) {
  const fs::path dir = test::temp_dir("cli_edit_memory");
  const Mesh mesh = generate::bumpy_disc(60, 200, 5, 3);  // 6,101 vertices: about 5.2 MB at 850 bytes each
  const fs::path input = dir / "large.glb";
  io::write_plain_mesh(input, mesh, {});
  const fs::path output = dir / "out.glb", prep = dir / "prep";
  // 8 MB: the 64 x 64 grid alone (4.1 MB) fits, the mesh with it does not.
  setenv("MESHWAVE_AVAILABLE_MEMORY", "8000000", 1);
  const auto filter = test::run_tool({"filter", input.string(), "--filter", "smooth-details=2",
                                      "--resolution", "64", "-o", output.string(), "--quiet"});
  const auto prepare =
      test::run_tool({"prepare", input.string(), "--resolution", "64", "-o", prep.string(), "--quiet"});
  setenv("MESHWAVE_AVAILABLE_MEMORY", "60000000", 1);
  const auto fits = test::run_tool({"filter", input.string(), "--filter", "smooth-details=2", "--resolution",
                                    "64", "-o", output.string(), "--quiet"});
  unsetenv("MESHWAVE_AVAILABLE_MEMORY");
  for (const auto* r : {&filter, &prepare}) {
    EXPECT_EQ(r->exit_code, 1) << r->err;
    EXPECT_NE(r->err.find("mesh 0: " + std::to_string(mesh.positions.size()) + " vertices need about 9.3 MB"),
              std::string::npos)
        << r->err;
    EXPECT_NE(r->err.find("this machine has 8.0 MB available"), std::string::npos) << r->err;
  }
  EXPECT_FALSE(fs::exists(prep / "prepare.cache"));
  EXPECT_EQ(fits.exit_code, 0) << fits.err;
  EXPECT_TRUE(fs::exists(output));
}

TEST(CliEdit, FilterAndMorphTarget) {
  const fs::path dir = test::temp_dir("cli_edit_filter");
  const fs::path input = write_input(dir);
  const fs::path output = dir / "smooth.glb";
  auto r = test::run_tool(
      with_fast({"filter", input.string(), "--filter", "smooth-details=2", "-o", output.string(), "--json"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["edit"]["max_displacement"].get<double>(), 1e-4);
  EXPECT_EQ(test::validate_gltf(output).errors, 0);
  // The damage report (issue 14): a smooth bumpy disc smoothed folds nothing
  // and loses roughness; the guard's report is there.
  const auto& surface = j["edit"]["surface"];
  EXPECT_EQ(surface["folded"].get<int>(), 0);
  EXPECT_EQ(surface["folded_share"].get<double>(), 0.0);
  EXPECT_GT(surface["faces"].get<int>(), 500);
  EXPECT_LT(surface["roughness_ratio"].get<double>(), 1.0);
  EXPECT_GT(surface["roughness_before"].get<double>(), 0.0);
  EXPECT_EQ(j["edit"]["fold_repair"]["threshold_degrees"].get<double>(), 45.0);
  EXPECT_GT(j["edit"]["diagonal"].get<double>(), 0.0);
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  const fs::path morph = dir / "morph.glb";
  r = test::run_tool(with_fast({"filter", input.string(), "--filter", "enhance-details=2", "-o",
                                morph.string(), "--as-morph-target"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto report = test::validate_gltf(morph);
  EXPECT_EQ(report.errors, 0) << report.json;
  const io::Asset in = io::load_asset(input), out = io::load_asset(morph);
  EXPECT_EQ(accessor_bytes(in, attribute(in, "POSITION")), accessor_bytes(out, attribute(out, "POSITION")));
  ASSERT_EQ(out.json["meshes"][0]["primitives"][0]["targets"].size(), 1u);
  // The target's content: the displacement the same filter writes into POSITION.
  const fs::path moved_file = dir / "moved.glb";
  r = test::run_tool(
      with_fast({"filter", input.string(), "--filter", "enhance-details=2", "-o", moved_file.string()}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::Asset moved = io::load_asset(moved_file);
  auto floats = [](const io::Asset& asset, int accessor) {
    const std::vector<uint8_t> bytes = accessor_bytes(asset, accessor);
    const std::size_t count = 3 * asset.json["accessors"][accessor]["count"].get<std::size_t>();
    EXPECT_GE(bytes.size(), 4 * count);
    std::vector<float> values(count);
    std::memcpy(values.data(), bytes.data(), std::min(bytes.size(), 4 * count));
    return values;
  };
  const std::vector<float> target =
      floats(out, out.json["meshes"][0]["primitives"][0]["targets"][0]["POSITION"].get<int>());
  const std::vector<float> before = floats(in, attribute(in, "POSITION"));
  const std::vector<float> after = floats(moved, attribute(moved, "POSITION"));
  ASSERT_EQ(target.size(), before.size());
  ASSERT_EQ(after.size(), before.size());
  double worst = 0, largest = 0;
  std::size_t at = 0;
  for (std::size_t i = 0; i < target.size(); ++i) {
    const double expected = double(after[i]) - double(before[i]);
    const double e = std::abs(double(target[i]) - expected);
    largest = std::max(largest, std::abs(expected));
    if (!(e <= worst)) worst = e, at = i;
  }
  // POSITION is float: the difference of two floats near 1 is exact to 2^-23.
  EXPECT_LE(worst, 1e-6) << "first worst component " << at;
  EXPECT_GT(largest, 1e-3);  // the filter moved something
}

// The largest distance of the output's welded vertices from the input's turned
// by 90 degrees about the x axis (through the origin), relative to the diagonal.
double distance_from_the_quarter_turn(const fs::path& input, const fs::path& output) {
  const io::LoadedMesh in = io::load_mesh(input), out = io::load_mesh(output);
  EXPECT_EQ(in.mesh.positions.size(), out.mesh.positions.size());
  double worst = 0;
  for (std::size_t v = 0; v < std::min(in.mesh.positions.size(), out.mesh.positions.size()); ++v) {
    const glm::dvec3& p = in.mesh.positions[v];
    const double e = glm::length(out.mesh.positions[v] - glm::dvec3(p.x, -p.z, p.y));
    if (!(e <= worst)) worst = e;
  }
  return worst / pipeline::bounding_box_diagonal(in.mesh.positions);
}

// --frames local: the whole proxy turned a quarter about x moves the mesh as
// the rigid turn, to 1e-3 x diagonal (issue 19 "Rotations"), where the
// paper's world-frame synthesis moves the details without turning them
// (SheenCloth: 3.6 % of the diagonal away).
void expect_local_frames_turn_rigidly(const fs::path& dir, const fs::path& input, double world_at_least,
                                      const std::vector<std::string>& extra) {
  const auto edits = write_text(
      dir / "turn.json",
      R"({"operations": [{"select": "all", "rotate": {"axis": [1, 0, 0], "degrees": 90, "pivot": [0, 0, 0]}}]})");
  std::map<std::string, double> error;
  for (const char* frames : {"local", "world"}) {
    const fs::path output = dir / (std::string(frames) + ".glb");
    std::vector<std::string> args = {"edit",          input.string(), "--edits", edits,    "-o",
                                     output.string(), "--frames",     frames,    "--json", "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = test::run_tool(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["edit"]["frames"], frames);
    error[frames] = distance_from_the_quarter_turn(input, output);
    std::printf("%s, frames %s: %.3g x diagonal from the rigid quarter turn\n", input.filename().c_str(),
                frames, error[frames]);
  }
  EXPECT_LE(error["local"], 1e-3);
  EXPECT_GE(error["world"], world_at_least);
}

TEST(CliEdit, LocalFramesTurnTheDetailsWithTheProxy) {
  const fs::path dir = test::temp_dir("cli_edit_frames");
  const fs::path input = write_input(dir);
  expect_local_frames_turn_rigidly(dir, input, 1e-3, {"--resolution", "64", "--sampling", "regular"});
  const auto r = test::run_tool(with_fast({"edit", input.string(), "--edits", (dir / "turn.json").string(),
                                           "-o", (dir / "never.glb").string(), "--frames", "tangent"}));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("world, local"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "never.glb"));
}

TEST(CliEdit, LocalFramesTurnSheenClothRigidly) {
  MESHWAVE_SHARED_DATA_OR_SKIP(cloth, "SheenCloth/SheenCloth.gltf");
  expect_local_frames_turn_rigidly(test::temp_dir("cli_edit_frames_cloth"), cloth, 1e-2,
                                   {"--resolution", "128"});
}

TEST(CliEdit, BadInputExitsOneAndWritesNothing) {
  const fs::path dir = test::temp_dir("cli_edit_bad");
  const fs::path input = write_input(dir);
  const fs::path output = dir / "never.glb";
  auto expect_bad = [&](std::vector<std::string> args, int code, const std::string& needle) {
    const auto r = test::run_tool(with_fast(std::move(args)));
    EXPECT_EQ(r.exit_code, code) << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << "stderr '" << r.err << "' lacks '" << needle << "'";
    EXPECT_FALSE(fs::exists(output));
  };
  const auto malformed =
      write_text(dir / "bad.json", R"({"operations": [{"select": "all", "rotate": {"axis": [0, 0, 1]}}]})");
  expect_bad({"edit", input.string(), "--edits", malformed, "-o", output.string()}, 1,
             "operations[0].rotate.degrees");
  const auto bad_filter = write_text(dir / "f.json", R"({"original": [{"gain": 2, "bands": "high"}]})");
  const auto fine_edits = write_text(dir / "ok.json", R"([{"select": "all", "translate": [0, 0, 1]}])");
  expect_bad({"edit", input.string(), "--edits", fine_edits, "--filter", bad_filter, "-o", output.string()},
             1, "original[0].bands");
  expect_bad({"edit", input.string(), "--edits", fine_edits, "--filter", "sharpen", "-o", output.string()}, 1,
             "sharpen");
  // A number too large for a double (found by tests/fuzz): exit 1 with the file's name, not 3.
  const auto overflow = write_text(dir / "huge.json", R"([{"select": "all", "translate": [1e999, 0, 1]}])");
  expect_bad({"edit", input.string(), "--edits", overflow, "-o", output.string()}, 1,
             "huge.json: not valid JSON (number overflow");
  const auto overflow_filter = write_text(dir / "huge_filter.json", R"({"original": 1e400})");
  expect_bad(
      {"edit", input.string(), "--edits", fine_edits, "--filter", overflow_filter, "-o", output.string()}, 1,
      "huge_filter.json: not valid JSON (number overflow");
  const auto out_of_range =
      write_text(dir / "range.json", R"([{"select": {"indices": [99999]}, "translate": [0, 0, 1]}])");
  expect_bad({"edit", input.string(), "--edits", out_of_range, "-o", output.string()}, 1, "index 99999");
  expect_bad({"edit", input.string(), "--edits", fine_edits, "--proxy", "x.glb", "-o", output.string()}, 2,
             "exactly one of");
  // An edited proxy with another vertex count: the input itself.
  expect_bad({"edit", input.string(), "--proxy", input.string(), "-o", output.string()}, 1, "vertices");
  // A cache made from another input.
  const fs::path other_dir = dir / "other";
  fs::create_directories(other_dir);
  io::PlainMeshOptions plain;
  io::write_plain_mesh(other_dir / "other.glb", generate::bumpy_disc(14, 40, 5, 4), plain);
  auto r =
      test::run_tool({"prepare", (other_dir / "other.glb").string(), "-o", (other_dir / "prep").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_bad({"edit", input.string(), "--prep", (other_dir / "prep").string(), "--edits", fine_edits, "-o",
              output.string()},
             1, "another input");
  // A selection matching nothing is a warning, not an error.
  const auto empty =
      write_text(dir / "empty.json",
                 R"([{"select": {"sphere": {"center": [9, 9, 9], "radius": 0.1}}, "translate": [0, 0, 1]}])");
  const fs::path written = dir / "written.glb";
  r = test::run_tool(with_fast({"edit", input.string(), "--edits", empty, "-o", written.string()}));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("matches no proxy vertex"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(written));
}

TEST(CliEdit, PrepCacheMustMatchEveryPrepareOptionOfTheEdit) {
  // The cache key covers every option that changes the cached parameterization
  // or proxy: an edit with other options is refused (exit 1, nothing written),
  // the same options are accepted, including --corners and --solver.
  const fs::path dir = test::temp_dir("cli_edit_prep_options");
  const fs::path input = write_input(dir);
  const auto edits = write_text(dir / "up.json", R"([{"select": "all", "translate": [0, 0, 0.1]}])");
  const fs::path output = dir / "out.glb";
  auto prepare = [&](const fs::path& prep, std::vector<std::string> extra) {
    std::vector<std::string> args = {"prepare", input.string(), "-o", prep.string(), "--json"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = test::run_tool(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(r.out);
  };
  auto edit = [&](const fs::path& prep, std::vector<std::string> extra) {
    std::vector<std::string> args = {"edit",    input.string(), "--prep", prep.string(),
                                     "--edits", edits,          "-o",     output.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    fs::remove(output);
    return test::run_tool(with_fast(args));
  };
  const fs::path small = dir / "small";
  prepare(small, {"--proxy-vertices", "40"});
  auto r = edit(small, {});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("other options"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(output));
  r = edit(small, {"--proxy-vertices", "40"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(output));
  r = edit(small, {"--proxy-vertices", "40", "--param", "uniform"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("param=uniform"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(output));

  // Corners rotated by one from the automatic ones, and the other solver.
  const auto automatic = prepare(dir / "auto", {})["parameterization"]["corners"];
  ASSERT_EQ(automatic.size(), 4u);
  const std::string corners =
      std::to_string(automatic[1].get<uint32_t>()) + "," + std::to_string(automatic[2].get<uint32_t>()) +
      "," + std::to_string(automatic[3].get<uint32_t>()) + "," + std::to_string(automatic[0].get<uint32_t>());
  const fs::path rotated = dir / "rotated";
  prepare(rotated, {"--corners", corners, "--solver", "sparselu"});
  for (const auto& wrong :
       std::vector<std::vector<std::string>>{{}, {"--corners", corners}, {"--solver", "sparselu"}}) {
    r = edit(rotated, wrong);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find("other options"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(output));
  }
  r = edit(rotated, {"--corners", corners, "--solver", "sparselu"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(output));
}

TEST(CliEdit, DemoWritesEveryResult) {
  const fs::path dir = test::temp_dir("cli_demo");
  const auto r = test::run_tool({"demo", "-o", dir.string(), "--resolution", "64", "--json", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["demo"]["results"].size(), 4u);
  for (const auto& result : j["demo"]["results"]) {
    const fs::path file = result["file"].get<std::string>();
    ASSERT_TRUE(fs::exists(file)) << file;
    EXPECT_EQ(test::validate_gltf(file).errors, 0) << file;
    EXPECT_GT(result["max_displacement"].get<double>(), 1e-3) << file;
  }
}

}  // namespace
}  // namespace meshwave
