// Test helpers (header-only) for the I/O tests: a tiny glTF builder and the
// generated bad-input corpus used by tests/io_bad_input_test.cpp (in
// process, also under ASan/UBSan) and tests/cli_info_test.cpp (through
// `meshwave info`).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace meshwave::test {

// A glTF in memory: JSON and its one binary buffer.
struct TestGltf {
  nlohmann::ordered_json json;
  std::vector<std::uint8_t> bin;
};

inline void append_bytes(std::vector<std::uint8_t>& out, const void* data, std::size_t size) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  out.insert(out.end(), p, p + size);
  while (out.size() % 4) out.push_back(0);
}

// A 3x3-vertex grid (a disc of 8 triangles) with float POSITION and NORMAL
// (bufferViews 0, 1) and uint16 indices (bufferView 2); the buffer has no uri
// yet (write_* below give it one).
inline TestGltf grid_gltf() {
  TestGltf g;
  std::vector<float> positions, normals;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) {
      positions.insert(positions.end(), {float(x), float(y), 0.25f * float(x * y)});
      normals.insert(normals.end(), {0.f, 0.f, 1.f});
    }
  std::vector<std::uint16_t> indices;
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 2; ++x) {
      const std::uint16_t a = std::uint16_t(y * 3 + x), b = a + 1, c = a + 3, d = a + 4;
      indices.insert(indices.end(), {a, b, d, a, d, c});
    }
  append_bytes(g.bin, positions.data(), positions.size() * 4);
  append_bytes(g.bin, normals.data(), normals.size() * 4);
  const std::size_t index_offset = g.bin.size();
  append_bytes(g.bin, indices.data(), indices.size() * 2);
  using json = nlohmann::ordered_json;
  g.json = {
      {"asset", {{"version", "2.0"}, {"generator", "meshwave test"}}},
      {"scene", 0},
      {"scenes", json::array({{{"nodes", {0}}}})},
      {"nodes", json::array({{{"mesh", 0}, {"name", "grid"}}})},
      {"meshes", json::array({{{"name", "grid"},
                               {"primitives", json::array({{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}}},
                                                            {"indices", 2},
                                                            {"mode", 4}}})}}})},
      {"accessors",
       json::array({{{"bufferView", 0},
                     {"componentType", 5126},
                     {"count", 9},
                     {"type", "VEC3"},
                     {"min", {0.0, 0.0, 0.0}},
                     {"max", {2.0, 2.0, 1.0}}},
                    {{"bufferView", 1}, {"componentType", 5126}, {"count", 9}, {"type", "VEC3"}},
                    {{"bufferView", 2}, {"componentType", 5123}, {"count", 24}, {"type", "SCALAR"}}})},
      {"bufferViews",
       json::array({{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 108}, {"target", 34962}},
                    {{"buffer", 0}, {"byteOffset", 108}, {"byteLength", 108}, {"target", 34962}},
                    {{"buffer", 0}, {"byteOffset", index_offset}, {"byteLength", 48}, {"target", 34963}}})},
      {"buffers", json::array({{{"byteLength", g.bin.size()}}})},
  };
  return g;
}

inline std::string base64(const std::vector<std::uint8_t>& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t v = bytes[i] << 16 | (i + 1 < bytes.size() ? bytes[i + 1] << 8 : 0) |
                            (i + 2 < bytes.size() ? bytes[i + 2] : 0);
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? k[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? k[v & 63] : '=';
  }
  return out;
}

inline void write_bytes(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}
inline void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// .gltf with the buffer as a base64 data URI.
inline void write_gltf(const std::filesystem::path& path, TestGltf g) {
  if (!g.json["buffers"].empty() && !g.json["buffers"][0].contains("uri"))
    g.json["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(g.bin);
  write_text(path, g.json.dump(1));
}

inline void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) out.push_back(std::uint8_t(v >> (8 * k)));
}

// .glb bytes; `bin_length_override` (when set) is written as the BIN chunk's
// length field instead of the real one.
inline std::vector<std::uint8_t> glb_bytes(const TestGltf& g, long long bin_length_override = -1) {
  std::string text = g.json.dump();
  while (text.size() % 4) text += ' ';
  std::vector<std::uint8_t> bin = g.bin;
  while (bin.size() % 4) bin.push_back(0);
  std::vector<std::uint8_t> out;
  const std::size_t total = 12 + 8 + text.size() + 8 + bin.size();
  put_u32(out, 0x46546C67u);  // "glTF"
  put_u32(out, 2);
  put_u32(out, std::uint32_t(total));
  put_u32(out, std::uint32_t(text.size()));
  put_u32(out, 0x4E4F534Au);
  out.insert(out.end(), text.begin(), text.end());
  put_u32(out, bin_length_override >= 0 ? std::uint32_t(bin_length_override) : std::uint32_t(bin.size()));
  put_u32(out, 0x004E4942u);
  out.insert(out.end(), bin.begin(), bin.end());
  return out;
}

inline void set_float(TestGltf& g, std::size_t byte_offset, float value) {
  std::memcpy(g.bin.data() + byte_offset, &value, 4);
}

struct BadInput {
  std::string name;    // file name inside the corpus folder
  std::string expect;  // a substring the one-line error must contain, beside the file's name
};

// `message` with every occurrence of `path` and of its file name taken out:
// what a corpus case's expected words are looked for in, so that a message
// that only repeats the file's name (which often says the fault) cannot pass.
inline std::string without_file_name(std::string message, const std::filesystem::path& path) {
  for (const std::string& name : {path.string(), path.filename().string()})
    for (std::size_t at; !name.empty() && (at = message.find(name)) != std::string::npos;)
      message.erase(at, name.size());
  return message;
}

// Writes the bad-input corpus into `dir`; returns every case. Each file must
// make load_asset throw InputError/IoError and `meshwave info` exit 1 with
// one line on stderr.
inline std::vector<BadInput> write_bad_input_corpus(const std::filesystem::path& dir) {
  using json = nlohmann::ordered_json;
  std::vector<BadInput> cases;
  auto gltf_case = [&](const std::string& name, const std::string& expect,
                       const std::function<void(TestGltf&)>& edit) {
    TestGltf g = grid_gltf();
    edit(g);
    write_gltf(dir / name, g);
    cases.push_back({name, expect});
  };
  auto glb_case = [&](const std::string& name, const std::string& expect,
                      const std::vector<std::uint8_t>& bytes) {
    write_bytes(dir / name, bytes);
    cases.push_back({name, expect});
  };
  const std::vector<std::uint8_t> good_glb = glb_bytes(grid_gltf());

  // Containers and JSON.
  glb_case("truncated.glb", "truncated",
           std::vector<std::uint8_t>(good_glb.begin(), good_glb.begin() + good_glb.size() / 2));
  glb_case("header_only.glb", "truncated", std::vector<std::uint8_t>(good_glb.begin(), good_glb.begin() + 8));
  glb_case("empty.glb", "not a .glb", {});
  {
    std::vector<std::uint8_t> bad = good_glb;
    bad[4] = 1;  // container version 1
    glb_case("version1.glb", "version", bad);
  }
  {
    // BIN chunk shorter than buffer 0's byteLength (tinygltf 2.7 reads past it).
    TestGltf g = grid_gltf();
    g.json["buffers"][0]["byteLength"] = g.bin.size() + 64;
    glb_case("short_bin.glb", "short BIN chunk", glb_bytes(g));
  }
  glb_case("bin_length_overrun.glb", "truncated", glb_bytes(grid_gltf(), 1 << 20));
  {
    TestGltf g = grid_gltf();
    g.bin.clear();
    std::vector<std::uint8_t> bytes = glb_bytes(g);
    bytes.erase(bytes.end() - 8, bytes.end());  // drop the (empty) BIN chunk header
    bytes[8] = std::uint8_t(bytes.size());
    bytes[9] = std::uint8_t(bytes.size() >> 8);
    glb_case("no_bin.glb", "no BIN chunk", bytes);
  }
  write_text(dir / "bad_json.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [");
  cases.push_back({"bad_json.gltf", "bad JSON"});
  write_text(dir / "empty.gltf", "");
  cases.push_back({"empty.gltf", "bad JSON"});
  write_text(dir / "array.gltf", "[1, 2, 3]");
  cases.push_back({"array.gltf", "not an object"});
  gltf_case("no_asset.gltf", "asset", [](TestGltf& g) { g.json.erase("asset"); });
  gltf_case("version1.gltf", "asset.version", [](TestGltf& g) { g.json["asset"]["version"] = "1.0"; });
  gltf_case("unknown_required_extension.gltf", "EXT_unknown_thing", [](TestGltf& g) {
    g.json["extensionsUsed"] = {"EXT_unknown_thing"};
    g.json["extensionsRequired"] = {"EXT_unknown_thing"};
  });
  // Compressed glTF (gltf_io/decompress.h): streams that cannot be read.
  gltf_case("draco_stream_view_missing.gltf", "(KHR_draco_mesh_compression): bufferView 99 does not resolve",
            [](TestGltf& g) {
              g.json["extensionsUsed"] = {"KHR_draco_mesh_compression"};
              g.json["extensionsRequired"] = {"KHR_draco_mesh_compression"};
              g.json["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"] = {
                  {"bufferView", 99}, {"attributes", {{"POSITION", 0}}}};
            });
  gltf_case("draco_stream_garbage.gltf", "the Draco stream does not decode", [](TestGltf& g) {
    g.json["extensionsUsed"] = {"KHR_draco_mesh_compression"};
    g.json["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"] = {
        {"bufferView", 1}, {"attributes", {{"POSITION", 0}}}};
  });
  gltf_case("meshopt_source_missing.gltf", "(EXT_meshopt_compression): buffer 5 does not resolve",
            [](TestGltf& g) {
              g.json["extensionsUsed"] = {"EXT_meshopt_compression"};
              g.json["bufferViews"][0]["extensions"]["EXT_meshopt_compression"] = {
                  {"buffer", 5}, {"byteLength", 8}, {"byteStride", 12}, {"count", 9}, {"mode", "ATTRIBUTES"}};
            });
  gltf_case("meshopt_stride_odd.gltf", "byteStride 6 is not a multiple of 4", [](TestGltf& g) {
    g.json["extensionsUsed"] = {"EXT_meshopt_compression"};
    g.json["bufferViews"][0]["extensions"]["EXT_meshopt_compression"] = {
        {"buffer", 0}, {"byteLength", 8}, {"byteStride", 6}, {"count", 9}, {"mode", "ATTRIBUTES"}};
  });

  // Buffers and views.
  gltf_case("missing_buffer_file.gltf", "missing.bin",
            [](TestGltf& g) { g.json["buffers"][0]["uri"] = "missing.bin"; });
  gltf_case("bad_base64.gltf", "base64", [](TestGltf& g) {
    g.json["buffers"][0]["uri"] = "data:application/octet-stream;base64,AAA*AAAA";
  });
  gltf_case("buffer_too_short.gltf", "byteLength",
            [](TestGltf& g) { g.json["buffers"][0]["byteLength"] = 100000; });
  gltf_case("view_overruns_buffer.gltf", "overruns buffer",
            [](TestGltf& g) { g.json["bufferViews"][2]["byteLength"] = 4000; });
  gltf_case("view_unresolved_buffer.gltf", "does not resolve",
            [](TestGltf& g) { g.json["bufferViews"][0]["buffer"] = 7; });
  gltf_case("bad_stride.gltf", "byteStride", [](TestGltf& g) { g.json["bufferViews"][0]["byteStride"] = 6; });
  gltf_case("stride_too_small.gltf", "smaller than the element size",
            [](TestGltf& g) { g.json["bufferViews"][0]["byteStride"] = 8; });

  // Accessors.
  gltf_case("huge_count_no_view.gltf", "too large", [](TestGltf& g) {
    g.json["accessors"][0].erase("bufferView");
    g.json["accessors"][0]["count"] = 1ll << 40;
  });
  gltf_case("accessor_overruns_view.gltf", "overruns bufferView",
            [](TestGltf& g) { g.json["accessors"][0]["count"] = 10; });
  gltf_case("accessor_offset_overrun.gltf", "overruns bufferView",
            [](TestGltf& g) { g.json["accessors"][2]["byteOffset"] = 4; });
  gltf_case("bad_component_type.gltf", "componentType 1234",
            [](TestGltf& g) { g.json["accessors"][0]["componentType"] = 1234; });
  gltf_case("bad_type.gltf", "VEC7", [](TestGltf& g) { g.json["accessors"][0]["type"] = "VEC7"; });
  // Codes past 2^31 used to wrap into valid ones (2^32 + 5126 into FLOAT, 2^32 + 4 into TRIANGLES).
  gltf_case("component_type_wraps.gltf", "componentType = 4294972422 is out of range",
            [](TestGltf& g) { g.json["accessors"][0]["componentType"] = 4294972422ll; });
  gltf_case("mode_wraps.gltf", "mode = 4294967300 is out of range",
            [](TestGltf& g) { g.json["meshes"][0]["primitives"][0]["mode"] = 4294967300ll; });
  gltf_case("position_ushort_without_quantization.gltf", "KHR_mesh_quantization",
            [](TestGltf& g) { g.json["accessors"][0]["componentType"] = 5123; });
  gltf_case("position_vec2.gltf", "need VEC3", [](TestGltf& g) { g.json["accessors"][0]["type"] = "VEC2"; });
  gltf_case("indices_float.gltf", "not an index type", [](TestGltf& g) {
    g.json["accessors"][2]["componentType"] = 5126;
    g.json["accessors"][2]["count"] = 12;
  });
  gltf_case("normalized_float.gltf", "normalized",
            [](TestGltf& g) { g.json["accessors"][0]["normalized"] = true; });
  gltf_case("index_out_of_range.gltf", "out of range", [](TestGltf& g) {
    const std::uint16_t bad = 99;
    std::memcpy(g.bin.data() + g.json["bufferViews"][2]["byteOffset"].get<std::size_t>() + 10, &bad, 2);
  });
  // The same with 32-bit indices (read as they are stored, not through doubles).
  gltf_case("index_out_of_range_uint32.gltf", "index 5 = 99 is out of range (POSITION count 9)",
            [](TestGltf& g) {
              const std::size_t from = g.json["bufferViews"][2]["byteOffset"].get<std::size_t>();
              while (g.bin.size() % 4) g.bin.push_back(0);
              const std::size_t offset = g.bin.size();
              for (int k = 0; k < 24; ++k) {
                std::uint16_t i16;
                std::memcpy(&i16, g.bin.data() + from + 2 * k, 2);
                const std::uint32_t i32 = k == 5 ? 99u : i16;
                append_bytes(g.bin, &i32, 4);
              }
              g.json["buffers"][0]["byteLength"] = g.bin.size();
              g.json["bufferViews"][2]["byteOffset"] = offset;
              g.json["bufferViews"][2]["byteLength"] = 96;
              g.json["accessors"][2]["componentType"] = 5125;
            });
  gltf_case("indices_not_multiple_of_3.gltf", "multiple of 3",
            [](TestGltf& g) { g.json["accessors"][2]["count"] = 22; });
  gltf_case("attribute_count_mismatch.gltf", "count",
            [](TestGltf& g) { g.json["accessors"][1]["count"] = 8; });
  gltf_case("sparse_index_out_of_range.gltf", "sparse index", [](TestGltf& g) {
    // Sparse indices/values appended to the buffer: index 42 of a 9-element accessor.
    const std::size_t offset = g.bin.size();
    const std::uint16_t index = 42;
    append_bytes(g.bin, &index, 2);
    const float value[3] = {1, 2, 3};
    const std::size_t value_offset = g.bin.size();
    append_bytes(g.bin, value, 12);
    g.json["buffers"][0]["byteLength"] = g.bin.size();
    g.json["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", 2}});
    g.json["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", value_offset}, {"byteLength", 12}});
    g.json["accessors"][0]["sparse"] = {{"count", 1},
                                        {"indices", {{"bufferView", 3}, {"componentType", 5123}}},
                                        {"values", {{"bufferView", 4}}}};
  });

  // Positions.
  gltf_case("nan_position.gltf", "not finite",
            [](TestGltf& g) { set_float(g, 4 * 3 * 4 + 4, std::nanf("")); });
  gltf_case("inf_position.gltf", "not finite",
            [](TestGltf& g) { set_float(g, 7 * 3 * 4, std::numeric_limits<float>::infinity()); });

  // References.
  gltf_case("unresolved_position.gltf", "does not resolve",
            [](TestGltf& g) { g.json["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 42; });
  gltf_case("unresolved_indices.gltf", "does not resolve",
            [](TestGltf& g) { g.json["meshes"][0]["primitives"][0]["indices"] = 3; });
  gltf_case("unresolved_material.gltf", "materials",
            [](TestGltf& g) { g.json["meshes"][0]["primitives"][0]["material"] = 0; });
  gltf_case("unresolved_node_mesh.gltf", "does not resolve",
            [](TestGltf& g) { g.json["nodes"][0]["mesh"] = 5; });
  gltf_case("unresolved_scene_node.gltf", "does not resolve",
            [](TestGltf& g) { g.json["scenes"][0]["nodes"] = {3}; });
  gltf_case("unresolved_scene.gltf", "does not resolve", [](TestGltf& g) { g.json["scene"] = 2; });
  gltf_case("unresolved_texture.gltf", "does not resolve", [](TestGltf& g) {
    g.json["materials"] = json::array({{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}});
  });
  gltf_case("node_cycle.gltf", "cycle", [](TestGltf& g) {
    g.json["nodes"].push_back({{"children", {2}}});
    g.json["nodes"].push_back({{"children", {1}}});
  });
  gltf_case("negative_index.gltf", "negative",
            [](TestGltf& g) { g.json["meshes"][0]["primitives"][0]["indices"] = -1; });
  gltf_case("string_index.gltf", "not an integer",
            [](TestGltf& g) { g.json["meshes"][0]["primitives"][0]["indices"] = "2"; });

  // No triangles.
  gltf_case("lines_only.gltf", "LINES",
            [](TestGltf& g) { g.json["meshes"][0]["primitives"][0]["mode"] = 1; });
  gltf_case("no_meshes.gltf", "no triangles", [](TestGltf& g) {
    g.json.erase("meshes");
    g.json["nodes"][0].erase("mesh");
  });
  gltf_case("bad_mode.gltf", "mode 9", [](TestGltf& g) { g.json["meshes"][0]["primitives"][0]["mode"] = 9; });

  // OFF inputs and paths.
  write_text(dir / "garbage.off", "this is not an OFF file\n");
  cases.push_back({"garbage.off", "not an OFF file"});
  write_text(dir / "truncated.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n");
  cases.push_back({"truncated.off", "truncated or malformed"});
  write_text(dir / "nan.off", "OFF\n3 1 0\n0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n");
  cases.push_back({"nan.off", "vertex 1 of 3 is not 3 numbers"});
  write_text(dir / "no_faces.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n");
  cases.push_back({"no_faces.off", "no triangles"});
  // Headers and faces that claim more than the file holds (found by tests/fuzz): OpenMesh's
  // readers, used before, reserved or pushed what they claimed (gigabytes from a few bytes),
  // looped forever or aborted.
  {
    std::string be = "OFF BINARY\n";  // binary OFF is little-endian here: 3 read as 50331648
    for (std::uint32_t v : {3u, 1u, 0u})
      for (int k = 3; k >= 0; --k) be.push_back(char(v >> (8 * k)));
    be.append(48, '\0');
    write_text(dir / "binary_off_huge_counts.off", be);
    cases.push_back({"binary_off_huge_counts.off", "declares 50331648 vertices of 12 bytes"});
    std::string valence = "OFF BINARY\n";
    auto u32 = [&](std::uint32_t v) {
      for (int k = 0; k < 4; ++k) valence.push_back(char(v >> (8 * k)));
    };
    u32(3), u32(1), u32(0);
    valence.append(36, '\0');
    u32(0x47474747u), u32(0), u32(1), u32(2);
    write_text(dir / "binary_off_huge_face.off", valence);
    cases.push_back({"binary_off_huge_face.off", "face 0 has 1195853639 vertices, the file ends first"});
  }
  write_text(dir / "off_negative_count.off", "OFF\n4-1 2 0\n0 0 0\n1 0 0\n");
  cases.push_back({"off_negative_count.off", "truncated or malformed OFF"});
  const std::string ply_vertex =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  write_text(dir / "ply_no_end_header.ply",
             ply_vertex + "element face 1\nproperty list uchar int vertex_indices\n");
  cases.push_back({"ply_no_end_header.ply", "no end_header"});
  write_text(dir / "ply_property_first.ply", "ply\nformat ascii 1.0\nproperty float x\nend_header\n");
  cases.push_back({"ply_property_first.ply", "a property before any element"});
  write_text(
      dir / "ply_huge_count.ply",
      "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n" +
          std::string(24, '\0'));
  cases.push_back({"ply_huge_count.ply", "the file ends before vertex 2 of 1000000000"});
  write_text(dir / "ply_huge_list.ply",
             ply_vertex +
                 "element face 1\nproperty list uint int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
                 "4000000000 0 1 2\n");
  cases.push_back({"ply_huge_list.ply", "has 4000000000 items, the file ends first"});
  write_text(dir / "obj_bad_reference.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf /1/ 2/5/1 /5/1\n");
  cases.push_back(
      {"obj_bad_reference.obj", "line 4: face reference '/1/' does not start with a vertex index"});
  write_text(dir / "mesh.stl", "solid x\n");
  cases.push_back({"mesh.stl", "unknown file type"});
  cases.push_back({"does_not_exist.glb", "no such file"});
  std::filesystem::create_directories(dir / "a_folder.gltf");
  cases.push_back({"a_folder.gltf", "directory"});
  std::filesystem::create_directories(dir / "a_folder.off");
  cases.push_back({"a_folder.off", "directory"});
  {
    // A .glb whose JSON chunk is not JSON.
    std::vector<std::uint8_t> bytes = good_glb;
    bytes[20] = '#';
    glb_case("glb_bad_json.glb", "bad JSON", bytes);
  }
  return cases;
}

// A glTF whose only POSITION accessor has `count` elements and no bufferView
// (all zeros): a small file asking for as much memory as it likes.
inline void write_viewless_gltf(const std::filesystem::path& path, std::size_t count) {
  write_text(path,
             R"({"asset": {"version": "2.0"}, "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "accessors": [{"componentType": 5126, "count": )" +
                 std::to_string(count) + R"(, "type": "VEC3", "min": [0, 0, 0], "max": [0, 0, 0]}]})");
}

}  // namespace meshwave::test
