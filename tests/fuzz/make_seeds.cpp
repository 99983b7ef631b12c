// Writes the seed corpora of the fuzz harnesses into DIR/<harness>/ (run by
// tools/fuzz.sh before fuzzing; nothing here is checked in as data):
//   gltf            the test glTF grid as .gltf (data URI, external buffer.bin),
//                   .glb, strips, fans, sparse, quantized, node hierarchies,
//                   write_plain_mesh's output, and tests/io_test_gltf.h's
//                   bad-input corpus
//   off_obj_ply     small ASCII and binary OFF, OBJ and PLY files
//   edits, filter   the scripts and filters of docs/EDITS.md and docs/FILTERS.md
//   prepare_cache   a cache written by write_prepare_cache for the harness's
//                   key and mesh (tests/fuzz/fuzz_support.h)
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "gltf_io/asset.h"
#include "gltf_io/write.h"
#include "host/pipeline/edits.h"
#include "host/pipeline/filter_source.h"
#include "host/pipeline/prepare_cache.h"
#include "host/synth/filter.h"
#include "tests/fuzz/fuzz_support.h"
#include "tests/io_test_gltf.h"

namespace fs = std::filesystem;
using meshwave::test::TestGltf;
using meshwave::test::write_bytes;
using meshwave::test::write_text;
using json = nlohmann::ordered_json;

namespace {

void gltf_seeds(const fs::path& dir) {
  using namespace meshwave::test;
  const TestGltf grid = grid_gltf();
  write_gltf(dir / "grid.gltf", grid);
  write_bytes(dir / "grid.glb", glb_bytes(grid));
  {
    TestGltf g = grid;  // the buffer in the external file the harness provides
    g.json["buffers"][0]["uri"] = "buffer.bin";
    write_text(dir / "external.gltf", g.json.dump());
  }
  {
    TestGltf g = grid;  // no indices: TRIANGLE_STRIP over the 9 vertices
    g.json["meshes"][0]["primitives"][0].erase("indices");
    g.json["meshes"][0]["primitives"][0]["mode"] = 5;
    write_gltf(dir / "strip.gltf", g);
    g.json["meshes"][0]["primitives"][0]["mode"] = 6;
    write_gltf(dir / "fan.gltf", g);
  }
  {
    TestGltf g = grid;  // sparse: vertex 4 lifted
    const std::size_t offset = g.bin.size();
    const std::uint8_t index = 4;
    append_bytes(g.bin, &index, 1);
    const float value[3] = {1, 1, 2};
    const std::size_t value_offset = g.bin.size();
    append_bytes(g.bin, value, 12);
    g.json["buffers"][0]["byteLength"] = g.bin.size();
    g.json["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", 1}});
    g.json["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", value_offset}, {"byteLength", 12}});
    g.json["accessors"][0]["sparse"] = {{"count", 1},
                                        {"indices", {{"bufferView", 3}, {"componentType", 5121}}},
                                        {"values", {{"bufferView", 4}}}};
    write_gltf(dir / "sparse.gltf", g);
    g.json["accessors"][0].erase("bufferView");  // sparse over zeros
    write_gltf(dir / "sparse_viewless.gltf", g);
  }
  {
    // KHR_mesh_quantization: uint16 positions, normalized int8 normals, strided.
    TestGltf g;
    std::vector<std::uint8_t> bin;
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 3; ++x) {
        const std::uint16_t p[4] = {std::uint16_t(x * 100), std::uint16_t(y * 100), std::uint16_t(x * y * 10),
                                    0};
        const std::int8_t n[4] = {0, 0, 127, 0};
        append_bytes(bin, p, 8);
        append_bytes(bin, n, 4);
      }
    const std::size_t index_offset = bin.size();
    const std::uint8_t indices[] = {0, 1, 4, 0, 4, 3, 1, 2, 5, 1, 5, 4, 3, 4, 7, 3, 7, 6, 4, 5, 8, 4, 8, 7};
    append_bytes(bin, indices, sizeof indices);
    g.bin = bin;
    g.json = grid.json;
    g.json["extensionsUsed"] = {"KHR_mesh_quantization"};
    g.json["extensionsRequired"] = {"KHR_mesh_quantization"};
    g.json["accessors"] =
        json::array({{{"bufferView", 0}, {"componentType", 5123}, {"count", 9}, {"type", "VEC3"}},
                     {{"bufferView", 0},
                      {"byteOffset", 8},
                      {"componentType", 5120},
                      {"normalized", true},
                      {"count", 9},
                      {"type", "VEC3"}},
                     {{"bufferView", 1}, {"componentType", 5121}, {"count", 24}, {"type", "SCALAR"}}});
    g.json["bufferViews"] =
        json::array({{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", index_offset}, {"byteStride", 12}},
                     {{"buffer", 0}, {"byteOffset", index_offset}, {"byteLength", sizeof indices}}});
    g.json["buffers"] = json::array({{{"byteLength", bin.size()}}});
    g.json["nodes"][0]["scale"] = {0.01, 0.01, 0.01};
    write_gltf(dir / "quantized.gltf", g);
  }
  {
    // Two meshes, a node hierarchy with a matrix and TRS, two instances.
    TestGltf g = grid;
    g.json["meshes"].push_back(g.json["meshes"][0]);
    g.json["meshes"][1]["name"] = "second";
    g.json["nodes"] =
        json::array({{{"children", {1, 2}}, {"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 5, 0, 0, 1}}},
                     {{"mesh", 0},
                      {"translation", {1, 2, 3}},
                      {"rotation", {0, 0, 0.7071068, 0.7071068}},
                      {"scale", {2, 2, 2}}},
                     {{"mesh", 1}, {"children", {3}}},
                     {{"mesh", 0}}});
    g.json["scenes"] = json::array({{{"nodes", {0}}}});
    g.json["materials"] = json::array({{{"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 1, 1}}}}}});
    g.json["meshes"][0]["primitives"][0]["material"] = 0;
    write_bytes(dir / "hierarchy.glb", glb_bytes(g));
  }
  {
    meshwave::io::PlainMeshOptions options;
    for (int i = 0; i < 9; ++i) options.uv.push_back({0.5 * (i % 3), 0.5 * (i / 3)});
    meshwave::io::write_plain_mesh(dir / "plain.glb", meshwave::fuzz::prepare_cache_mesh(), options);
    meshwave::io::write_plain_mesh(dir / "plain.gltf", meshwave::fuzz::prepare_cache_mesh());
  }
  write_viewless_gltf(dir / "viewless.gltf", 9);
  // The good seeds must load (buffer.bin beside external.gltf is the harness's).
  write_bytes(dir / "buffer.bin", grid.bin);
  for (const char* name : {"grid.gltf", "grid.glb", "external.gltf", "strip.gltf", "fan.gltf", "sparse.gltf",
                           "quantized.gltf", "hierarchy.glb", "plain.glb", "plain.gltf"})
    (void)meshwave::io::load_asset(dir / name);
  fs::remove(dir / "buffer.bin");
  // The bad-input corpus of the mesh tests (only its glTF files).
  const fs::path bad = dir / "bad-input";
  fs::create_directories(bad);
  for (const auto& c : write_bad_input_corpus(bad)) {
    const fs::path file = bad / c.name;
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) continue;
    const std::string ext = file.extension().string();
    if (ext == ".gltf" || ext == ".glb") fs::copy_file(file, dir / ("bad-" + c.name), ec);
  }
  fs::remove_all(bad);
}

void off_obj_ply_seeds(const fs::path& dir) {
  const std::string square_vertices = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 0.25\n";
  write_text(dir / "square.off", "OFF\n5 4 0\n" + square_vertices + "3 0 1 4\n3 1 2 4\n3 2 3 4\n3 3 0 4\n");
  write_text(
      dir / "quads.off",
      "OFF\n# a comment\n6 2 0\n0 0 0\n1 0 0\n2 0 0\n0 1 0\n1 1 0\n2 1 0\n4 0 1 4 3 # quad\n4 1 2 5 4\n");
  write_text(dir / "colored.off",
             "COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n3 0 1 2\n");
  write_text(dir / "normals.off", "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n");
  for (const bool big_endian : {false, true}) {
    // OpenMesh reads binary OFF little-endian (the format's own definition is big-endian).
    std::string bin = "OFF BINARY\n";
    auto u32 = [&](std::uint32_t v) {
      for (int k = 0; k < 4; ++k) bin.push_back(char(v >> (8 * (big_endian ? 3 - k : k))));
    };
    auto f32 = [&](float f) {
      std::uint32_t v;
      std::memcpy(&v, &f, 4);
      u32(v);
    };
    u32(3), u32(1), u32(0);
    for (float f : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) f32(f);
    u32(3), u32(0), u32(1), u32(2), u32(0);
    write_text(dir / (big_endian ? "binary_be.off" : "binary_le.off"), bin);
  }
  write_text(dir / "square.obj",
             "# square\no square\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 0.25\n"
             "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\nvn 0 0 1\n"
             "f 1/1/1 2/2/1 5/5/1\nf 2/2/1 3/3/1 5/5/1\nf 3//1 4//1 5//1\nf -2 -5 -1\n");
  write_text(dir / "quads.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\ng quad\nusemtl none\nf 1 2 3 4\n");
  write_text(dir / "ascii.ply",
             "ply\nformat ascii 1.0\ncomment square\nelement vertex 5\nproperty float x\nproperty float y\n"
             "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n" +
                 square_vertices + "3 0 1 4\n3 1 2 4\n3 2 3 4\n3 3 0 4\n");
  write_text(
      dir / "colored.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty float nx\nproperty float ny\n"
      "property float nz\nelement face 1\nproperty list uchar uint vertex_indices\nend_header\n"
      "0 0 0 255 0 0 0 0 1\n1 0 0 0 255 0 0 0 1\n0 1 0 0 0 255 0 0 1\n3 0 1 2\n");
  {
    std::string ply =
        "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    for (float f : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f})
      ply.append(reinterpret_cast<const char*>(&f), 4);
    ply.push_back(char(3));
    for (std::int32_t i : {0, 1, 2}) ply.append(reinterpret_cast<const char*>(&i), 4);
    write_text(dir / "binary_le.ply", ply);
  }
  {
    std::string ply =
        "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    auto be = [&](const void* p) {
      const char* c = static_cast<const char*>(p);
      for (int k = 3; k >= 0; --k) ply.push_back(c[k]);
    };
    for (float f : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) be(&f);
    ply.push_back(char(3));
    for (std::int32_t i : {0, 1, 2}) be(&i);
    write_text(dir / "binary_be.ply", ply);
  }
  for (const char* name :
       {"square.off", "quads.off", "colored.off", "normals.off", "binary_le.off", "square.obj", "quads.obj",
        "ascii.ply", "colored.ply", "binary_le.ply", "binary_be.ply"})
    (void)meshwave::io::load_asset(dir / name);  // the good seeds must load
  write_text(dir / "truncated.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n");
  write_text(dir / "nan.off", "OFF\n3 1 0\n0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n");
}

void edits_seeds(const fs::path& dir) {
  write_text(dir / "readme.json", R"({
  "operations": [
    {"select": {"sphere": {"center": [0, 0, 0], "radius": 0.35}}, "translate": [0, 0, 0.35]},
    {"select": {"box": {"min": [0.5, -1, -1], "max": [1, 1, 1]}},
     "rotate": {"axis": [0, 1, 0], "degrees": -15, "pivot": [0.5, 0, 0]}}
  ]
})");
  write_text(dir / "indices.json",
             R"({"operations": [{"select": {"indices": [0, 4, 8, 4]}, "scale": {"factor": [1, 2, 0.5]}}]})");
  write_text(dir / "list.json", R"([{"select": "all", "scale": {"factor": 1.5, "pivot": [0.5, 0.5, 0]}},
 {"select": "all", "rotate": {"axis": [0, 0, 1], "degrees": 90}}])");
  write_text(dir / "empty.json", R"({"operations": []})");
  for (const char* name : {"readme.json", "indices.json", "list.json", "empty.json"})
    (void)meshwave::pipeline::load_edit_script(dir / name);  // every seed must parse
}

void filter_seeds(const fs::path& dir) {
  write_text(dir / "smooth.json",
             R"({ "deformation": [{"gain": 0, "levels": [1, 2, 3, 4], "bands": "details"}] })");
  write_text(dir / "relief.json", R"({ "original": [
    {"gain": 3.0, "levels": 1, "bands": "details", "channels": "z"},
    {"gain": 1.5, "levels": 2, "bands": "details", "channels": "z"} ] })");
  write_text(dir / "regions.json", R"({
  "preset": "smooth-deformation",
  "regions": [
    { "disc": {"center": [0.35, 0.6], "radius": 0.12}, "soft_edge": 0.08,
      "original": [{"gain": 0, "levels": [1, 2, 3], "bands": "details"}] },
    { "proxy_vertices": [12, 40], "soft_edge": 0.03,
      "deformation": 1, "wavelet": "haar" }
  ]
})");
  write_text(dir / "polygon.json", R"({"preset": "enhance-details=2.5", "wavelet": "cdf97",
  "original": [{"scale": 0.5, "levels": [-1, -2], "bands": ["ll", "hh"], "channels": "xy"}],
  "regions": [{"polygon": [[0.1, 0.1], [0.9, 0.1], [0.5, 0.9]], "soft_edge": 0, "deformation": 0.5}]})");
  write_text(dir / "preset.json", R"({"preset": "smooth-details=3", "deformation": 2})");
  for (const char* name : {"smooth.json", "relief.json", "regions.json", "polygon.json", "preset.json"})
    (void)meshwave::pipeline::load_filter((dir / name).string());  // every seed must parse
}

void prepare_cache_seeds(const fs::path& dir) {
  const meshwave::Mesh mesh = meshwave::fuzz::prepare_cache_mesh();
  meshwave::param::Parameterization param;
  for (const auto& p : mesh.positions) param.uv.push_back({p.x, p.y});
  param.corners = {0, 2, 8, 6};
  param.boundary = {0, 1, 2, 5, 8, 7, 6, 3};
  param.uv_area_sum = 1.0;
  // The proxy: the four corners, two triangles.
  meshwave::proxy::Proxy proxy;
  proxy.original_vertex = {0, 2, 8, 6};
  for (std::uint32_t v : proxy.original_vertex) {
    proxy.mesh.positions.push_back(mesh.positions[v]);
    proxy.uv.push_back(param.uv[v]);
  }
  proxy.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  proxy.corners = {0, 1, 2, 3};
  proxy.uv_area_sum = 1.0;
  proxy.target_vertices = 4;
  meshwave::sampling::GridSamples grid;
  grid.key = "mode=adaptive;N=2;fuzz";
  grid.resolution = 2;
  grid.uv = {{0.25f, 0.25f}, {0.75f, 0.25f}, {0.25f, 0.75f}, {0.75f, 0.75f}};
  grid.locations = {
      {0, 0.5f, 0.25f, 0.25f}, {0, 0.25f, 0.5f, 0.25f}, {1, 0.25f, 0.25f, 0.5f}, {1, 0.5f, 0.25f, 0.25f}};
  for (std::uint32_t v = 0; v < mesh.positions.size(); ++v)  // the 9 vertices in the grid's 2 triangles
    grid.vertices.push_back({v % 2, 0.25f, 0.25f, 0.5f});
  meshwave::sampling::LevelReport level;
  level.resolution = 2;
  level.iterations = 3;
  level.error = 1e-3;
  grid.levels.push_back(level);
  const std::vector<meshwave::sampling::GridSamples> grids = {grid};
  meshwave::PrepareCacheKey key;
  key.input_hash = meshwave::fuzz::kPrepareCacheInputHash;
  key.options = meshwave::fuzz::kPrepareCacheOptions;
  meshwave::write_prepare_cache(dir / "one_entry.cache", key, {{0, 0, &mesh, &param, &proxy, &grids}});
  meshwave::write_prepare_cache(
      dir / "two_entries.cache", key,
      {{0, 0, &mesh, &param, &proxy, nullptr}, {1, 2, &mesh, &param, &proxy, &grids}});
  // The seeds must get past the key and checksums, or the fuzzer starts outside the decoder.
  for (const char* name : {"one_entry.cache", "two_entries.cache"})
    for (const auto& entry : meshwave::read_prepare_cache_entries(dir / name, key))
      (void)meshwave::decode_prepared(entry, mesh, name);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds DIR\n");
    return 2;
  }
  const fs::path root = argv[1];
  const std::pair<const char*, void (*)(const fs::path&)> corpora[] = {
      {"gltf", gltf_seeds},
      {"off_obj_ply", off_obj_ply_seeds},
      {"edits", edits_seeds},
      {"filter", filter_seeds},
      {"prepare_cache", prepare_cache_seeds}};
  try {
    for (const auto& [name, write] : corpora) {
      fs::create_directories(root / name);
      write(root / name);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
