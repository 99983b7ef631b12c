// Reading: every componentType (normalized or not, KHR_mesh_quantization),
// byteStride, sparse accessors, every index type and non-indexed
// primitives, skipped modes, per-mesh welding and the source map; and the
// shared data's awkward points (README "Known awkward points").
#include <gtest/gtest.h>

#include <algorithm>
#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <random>
#include <tuple>

#include "gltf_io/asset.h"
#include "host/common/errors.h"
#include "host/mesh/topology.h"
#include "tests/io_test_gltf.h"
#include "tests/support/test_support.h"

namespace meshwave::io {
namespace {

using json = nlohmann::ordered_json;

// Packs `values` (count x 3 components) as componentType `type` into g.bin
// with `stride` bytes per element; returns the new bufferView index.
int add_vec3_view(test::TestGltf& g, const std::vector<double>& raw, int type, std::size_t stride) {
  const std::size_t size = type == 5126 ? 4 : (type == 5122 || type == 5123) ? 2 : 1;
  const std::size_t count = raw.size() / 3;
  std::vector<std::uint8_t> bytes(stride * count, 0xEE);  // padding bytes are garbage on purpose
  for (std::size_t i = 0; i < count; ++i)
    for (int k = 0; k < 3; ++k) {
      std::uint8_t* p = bytes.data() + i * stride + k * size;
      const double v = raw[3 * i + k];
      if (type == 5126) {
        const float f = float(v);
        std::memcpy(p, &f, 4);
      } else if (type == 5122) {
        const std::int16_t s = std::int16_t(v);
        std::memcpy(p, &s, 2);
      } else if (type == 5123) {
        const std::uint16_t s = std::uint16_t(v);
        std::memcpy(p, &s, 2);
      } else if (type == 5120) {
        *p = std::uint8_t(std::int8_t(v));
      } else {
        *p = std::uint8_t(v);
      }
    }
  const std::size_t offset = g.bin.size();
  test::append_bytes(g.bin, bytes.data(), bytes.size());
  g.json["buffers"][0]["byteLength"] = g.bin.size();
  json view = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes.size()}};
  if (stride != 3 * size) view["byteStride"] = stride;
  g.json["bufferViews"].push_back(view);
  return int(g.json["bufferViews"].size() - 1);
}

TEST(IoAsset, DecodesEveryPositionComponentTypeWithStride) {
  const auto dir = test::temp_dir("component_types");
  // Raw integer values of the 9 grid vertices, scaled per type.
  struct Case {
    int type;
    bool normalized;
    double scale, divisor;
  };
  const Case cases[] = {{5126, false, 1.0, 1.0},    {5120, false, 40, 1},     {5120, true, 40, 127.0},
                        {5121, false, 100, 1},      {5121, true, 100, 255.0}, {5122, false, 10000, 1},
                        {5122, true, 10000, 32767}, {5123, false, 30000, 1},  {5123, true, 30000, 65535}};
  for (const Case& c : cases) {
    test::TestGltf g = test::grid_gltf();
    std::vector<double> raw;
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 3; ++x)
        raw.insert(raw.end(), {x * c.scale / 2, y * c.scale / 2, (x * y) * c.scale / 4});
    if (c.type == 5120)
      for (double& v : raw) v = -v;  // signed: use negative values
    const std::size_t size = c.type == 5126 ? 4 : (c.type == 5122 || c.type == 5123) ? 2 : 1;
    const std::size_t stride = (3 * size + 3) / 4 * 4 + 4;  // padded and then some
    const int view = add_vec3_view(g, raw, c.type, stride);
    g.json["accessors"][0] = {
        {"bufferView", view}, {"componentType", c.type}, {"count", 9}, {"type", "VEC3"}};
    if (c.normalized) g.json["accessors"][0]["normalized"] = true;
    g.json["extensionsUsed"] = {"KHR_mesh_quantization"};
    g.json["extensionsRequired"] = {"KHR_mesh_quantization"};
    const auto file = dir / ("type" + std::to_string(c.type) + (c.normalized ? "n" : "") + ".gltf");
    test::write_gltf(file, g);
    const Asset asset = load_asset(file);
    const PrimitiveInfo& p = asset.meshes[0].primitives[0];
    ASSERT_EQ(p.positions.size(), 9u);
    for (std::size_t v = 0; v < 9; ++v)
      for (int k = 0; k < 3; ++k) {
        double expected = raw[3 * v + k] / c.divisor;
        if (c.type == 5126) expected = float(raw[3 * v + k]);
        if (c.normalized && c.type == 5120) expected = std::max(expected, -1.0);
        ASSERT_EQ(p.positions[v][k], expected) << file << " vertex " << v << " component " << k;
      }
    EXPECT_TRUE(topology(asset.meshes[0].mesh).is_disc) << file;
  }
}

TEST(IoAsset, EveryIndexTypeAndNonIndexedGiveTheSameTopology) {
  const auto dir = test::temp_dir("index_types");
  const test::TestGltf base = test::grid_gltf();
  // uint16 from the builder; rewrite as uint8 and uint32 and as non-indexed.
  const std::size_t index_offset = base.json["bufferViews"][2]["byteOffset"].get<std::size_t>();
  std::vector<std::uint32_t> indices(24);
  for (int i = 0; i < 24; ++i) {
    std::uint16_t s;
    std::memcpy(&s, base.bin.data() + index_offset + 2 * i, 2);
    indices[i] = s;
  }
  for (int type : {5121, 5125}) {
    test::TestGltf g = base;
    const std::size_t offset = g.bin.size();
    for (std::uint32_t i : indices) {
      if (type == 5121)
        g.bin.push_back(std::uint8_t(i));
      else
        test::put_u32(g.bin, i);
    }
    const std::size_t length = g.bin.size() - offset;
    while (g.bin.size() % 4) g.bin.push_back(0);
    g.json["buffers"][0]["byteLength"] = g.bin.size();
    g.json["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", length}});
    g.json["accessors"][2]["bufferView"] = 3;
    g.json["accessors"][2]["componentType"] = type;
    test::write_gltf(dir / ("indices" + std::to_string(type) + ".gltf"), g);
  }
  {
    // Non-indexed: expand positions per corner (what Fox.glb does).
    test::TestGltf g = base;
    std::vector<double> raw;
    for (std::uint32_t i : indices)
      raw.insert(raw.end(), {double(i % 3), double(i / 3), 0.25 * (i % 3) * (i / 3)});
    const int view = add_vec3_view(g, raw, 5126, 12);
    g.json["accessors"][0] = {{"bufferView", view}, {"componentType", 5126}, {"count", 24}, {"type", "VEC3"}};
    g.json["meshes"][0]["primitives"][0] = {{"attributes", {{"POSITION", 0}}}};
    test::write_gltf(dir / "non_indexed.gltf", g);
  }
  for (const char* name : {"indices5121.gltf", "indices5125.gltf", "non_indexed.gltf"}) {
    const Asset asset = load_asset(dir / name);
    const TopologyReport r = topology(asset.meshes[0].mesh);
    EXPECT_EQ(r.vertices, 9u) << name;
    EXPECT_EQ(r.faces, 8u) << name;
    EXPECT_TRUE(r.is_disc) << name;
  }
  EXPECT_EQ(load_asset(dir / "non_indexed.gltf").meshes[0].raw_vertices, 24u);
}

TEST(IoAsset, SparseAccessorWithoutBufferViewIsApplied) {
  const auto dir = test::temp_dir("sparse");
  test::TestGltf g = test::grid_gltf();
  // POSITION = zeros + sparse values for all 9 vertices.
  std::vector<std::uint8_t> idx;
  for (std::uint8_t i = 0; i < 9; ++i) idx.push_back(i);
  const std::size_t idx_offset = g.bin.size();
  test::append_bytes(g.bin, idx.data(), idx.size());
  g.json["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", idx_offset}, {"byteLength", 9}});
  g.json["buffers"][0]["byteLength"] = g.bin.size();
  g.json["accessors"][0] = {{"componentType", 5126},
                            {"count", 9},
                            {"type", "VEC3"},
                            {"sparse",
                             {{"count", 9},
                              {"indices", {{"bufferView", 3}, {"componentType", 5121}}},
                              {"values", {{"bufferView", 0}}}}}};
  test::write_gltf(dir / "sparse.gltf", g);
  const Asset asset = load_asset(dir / "sparse.gltf");
  EXPECT_EQ(asset.meshes[0].primitives[0].positions[8], glm::dvec3(2, 2, 1));
  EXPECT_TRUE(topology(asset.meshes[0].mesh).is_disc);
}

// The 3x3 grid as one TRIANGLE_STRIP (two rows joined by degenerate restart
// triangles) and as one TRIANGLE_FAN around the centre: both give the grid's 8
// counter-clockwise triangles (the spec's winding), the restarts dropped.
TEST(IoAsset, TriangleStripsAndFansBecomeTriangles) {
  const auto dir = test::temp_dir("strips");
  const std::vector<std::vector<std::uint16_t>> index_lists = {
      {3, 0, 4, 1, 5, 2, 2, 6, 6, 3, 7, 4, 8, 5},  // mode 5
      {4, 0, 1, 2, 5, 8, 7, 6, 3, 0},              // mode 6
  };
  for (int k = 0; k < 2; ++k) {
    const int mode = 5 + k;
    test::TestGltf g = test::grid_gltf();
    const std::size_t offset = g.bin.size();
    test::append_bytes(g.bin, index_lists[k].data(), index_lists[k].size() * 2);
    g.json["buffers"][0]["byteLength"] = g.bin.size();
    g.json["bufferViews"].push_back(
        {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", index_lists[k].size() * 2}});
    g.json["accessors"][2]["bufferView"] = 3;
    g.json["accessors"][2]["count"] = index_lists[k].size();
    g.json["meshes"][0]["primitives"][0]["mode"] = mode;
    const auto file = dir / ("mode" + std::to_string(mode) + ".gltf");
    test::write_gltf(file, g);
    const Asset asset = load_asset(file);
    const LoadedMesh& lm = asset.meshes[0];
    ASSERT_TRUE(lm.primitives[0].used) << "mode " << mode << ": " << lm.primitives[0].skipped_reason;
    const TopologyReport r = topology(lm.mesh);
    EXPECT_EQ(r.vertices, 9u) << "mode " << mode;
    EXPECT_EQ(r.faces, 8u) << "mode " << mode;
    EXPECT_TRUE(r.is_disc) << "mode " << mode;
    for (std::size_t t = 0; t < lm.mesh.triangles.size(); ++t) {
      const glm::uvec3 tri = lm.mesh.triangles[t];
      const glm::dvec3 a = lm.mesh.positions[tri.x], b = lm.mesh.positions[tri.y],
                       c = lm.mesh.positions[tri.z];
      const double twice_area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
      EXPECT_GT(twice_area, 0.5) << "mode " << mode << " triangle " << t << " is not counter-clockwise";
    }
  }
  // Fewer than three indices make no triangle: a clear error.
  test::TestGltf g = test::grid_gltf();
  g.json["accessors"][2]["count"] = 2;
  g.json["meshes"][0]["primitives"][0]["mode"] = 5;
  test::write_gltf(dir / "short_strip.gltf", g);
  try {
    load_asset(dir / "short_strip.gltf");
    FAIL() << "a strip of 2 indices must fail";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("at least 3"), std::string::npos) << e.what();
  }
}

// OFF comments (`#` to the end of a line) are allowed anywhere.
TEST(IoAsset, OffCommentsAreAllowed) {
  const auto dir = test::temp_dir("off_comments");
  test::write_text(dir / "commented.off",
                   "OFF # a square\n# vertices and faces\n4 2 0\n0 0 0 # corner\n1 0 0\n1 1 0\n"
                   "# the last corner\n0 1 0\n3 0 1 2\n3 0 2 3 # second triangle\n");
  const Asset asset = load_asset(dir / "commented.off");
  const TopologyReport r = topology(asset.meshes[0].mesh);
  EXPECT_EQ(r.vertices, 4u);
  EXPECT_EQ(r.faces, 2u);
  EXPECT_TRUE(r.is_disc);
  EXPECT_EQ(asset.meshes[0].mesh.positions[3], glm::dvec3(0, 1, 0));
}

// The same square (4 corners and a raised centre, 4 triangles) in every form
// the OFF, OBJ and PLY readers take: ASCII and binary, both PLY byte orders,
// extra properties, elements and list properties read past, CRLF line ends,
// OBJ references with texture and normal indices, negative and forward ones.
TEST(IoAsset, OffObjPlyReadTheSameSquare) {
  const auto dir = test::temp_dir("off_obj_ply");
  const std::vector<glm::dvec3> corners = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 0.25}};
  const std::string vertices = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 0.25\n";
  test::write_text(dir / "ascii.off", "OFF\n5 4 0\n" + vertices + "3 0 1 4\n3 1 2 4\n3 2 3 4\n3 3 0 4\n");
  test::write_text(dir / "normals.off",
                   "NOFF\n5 4 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n1 1 0 0 0 1\n0 1 0 0 0 1\n"
                   "0.5 0.5 0.25 0 0 1\n3 0 1 4\n3 1 2 4\n3 2 3 4\n3 3 0 4\n");
  {
    std::string bin = "OFF BINARY\n";
    auto u32 = [&](std::uint32_t v) { bin.append(reinterpret_cast<const char*>(&v), 4); };
    u32(5), u32(4), u32(0);
    for (const auto& c : corners)
      for (int k = 0; k < 3; ++k) {
        const float f = float(c[k]);
        bin.append(reinterpret_cast<const char*>(&f), 4);
      }
    for (std::uint32_t f : {0u, 1u, 2u, 3u}) u32(3), u32(f), u32((f + 1) % 4), u32(4);
    test::write_text(dir / "binary.off", bin);
  }
  test::write_text(
      dir / "square.obj",
      "# square\r\no square\r\nvt 0 0\r\nvn 0 0 1\r\nf 1/1/1 2/1/1 5/1/1\r\n"  // a forward reference
      "v 0 0 0\r\nv 1 0 0\r\nv 1 1 0\r\nv 0 1 0\r\nv 0.5 0.5 0.25 1\r\n"
      "g quads\r\nusemtl none\r\nf 2//1 3//1 5//1\r\nf -3 -2 -1\r\nf 4/1 1/1 5/1\r\n");
  const std::string header =
      "comment a square\nelement vertex 5\nproperty double x\nproperty double y\nproperty double z\n"
      "property uchar red\nelement edge 1\nproperty int a\nproperty int b\n"
      "element face 4\nproperty list uchar float texcoord\nproperty list uchar uint "
      "vertex_indices\nend_header\n";
  test::write_text(dir / "ascii.ply", "ply\r\nformat ascii 1.0\r\n" + header +
                                          "0 0 0 1\n1 0 0 2\n1 1 0 3\n0 1 0 4\n0.5 0.5 0.25 5\n0 1\n"
                                          "0 3 0 1 4\n2 0.5 0.5 3 1 2 4\n0 3 2 3 4\n0 3 3 0 4\n");
  for (const bool big : {false, true}) {
    std::string ply =
        std::string("ply\nformat binary_") + (big ? "big" : "little") + "_endian 1.0\n" + header;
    auto put = [&](const void* p, std::size_t n) {
      const char* c = static_cast<const char*>(p);
      for (std::size_t k = 0; k < n; ++k) ply.push_back(c[big ? n - 1 - k : k]);
    };
    for (const auto& c : corners) {
      for (int k = 0; k < 3; ++k) put(&c[k], 8);
      ply.push_back(char(7));
    }
    const std::int32_t edge[2] = {0, 1};
    put(&edge[0], 4), put(&edge[1], 4);
    for (std::uint32_t f : {0u, 1u, 2u, 3u}) {
      ply.push_back(char(1));
      const float t = 0.5f;
      put(&t, 4);
      ply.push_back(char(3));
      const std::uint32_t face[3] = {f, (f + 1) % 4, 4};
      for (std::uint32_t i : face) put(&i, 4);
    }
    test::write_text(dir / (big ? "big.ply" : "little.ply"), ply);
  }
  for (const char* name :
       {"ascii.off", "normals.off", "binary.off", "square.obj", "ascii.ply", "little.ply", "big.ply"}) {
    SCOPED_TRACE(name);
    const Asset asset = load_asset(dir / name);
    ASSERT_EQ(asset.meshes.size(), 1u);
    const Mesh& mesh = asset.meshes[0].mesh;
    const TopologyReport r = topology(mesh);
    EXPECT_EQ(r.vertices, 5u);
    EXPECT_EQ(r.faces, 4u);
    EXPECT_TRUE(r.is_disc);
    std::vector<glm::dvec3> sorted = mesh.positions, expected = corners;
    const auto less = [](const glm::dvec3& a, const glm::dvec3& b) {
      return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z);
    };
    std::sort(sorted.begin(), sorted.end(), less);
    std::sort(expected.begin(), expected.end(), less);
    EXPECT_EQ(sorted, expected);
    // Every triangle keeps the centre (the square is a fan around it).
    for (const glm::uvec3& t : mesh.triangles)
      EXPECT_TRUE(mesh.positions[t.x].z > 0 || mesh.positions[t.y].z > 0 || mesh.positions[t.z].z > 0);
  }
}

// OpenMesh's OFF reader, used before, kept the header options of the last
// file it read: after a binary OFF it read a commented ASCII OFF (handed to it
// as text) as binary, and reserved what its bytes said (found by tests/fuzz:
// the harness reads one file after another, as `meshwave transfer` does).
TEST(IoAsset, ACommentedOffAfterABinaryOffIsReadAsText) {
  const auto dir = test::temp_dir("off_after_binary");
  std::string bin = "OFF BINARY\n";
  auto u32 = [&](std::uint32_t v) { bin.append(reinterpret_cast<const char*>(&v), 4); };
  u32(3), u32(1), u32(0);
  for (float f : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f})
    bin.append(reinterpret_cast<const char*>(&f), 4);
  u32(3), u32(0), u32(1), u32(2);
  test::write_text(dir / "binary.off", bin);
  test::write_text(dir / "commented.off",
                   "OFF\n# a comment\n6 2 0\n0 0 0\n1 0 0\n2 0 0\n0 1 0\n1 1 0\n2 1 0\n"
                   "4 0 1 4 3 # quad\n4 1 2 5 4\n");
  EXPECT_EQ(topology(load_asset(dir / "binary.off").meshes[0].mesh).faces, 1u);
  const TopologyReport r = topology(load_asset(dir / "commented.off").meshes[0].mesh);
  EXPECT_EQ(r.vertices, 6u);
  EXPECT_EQ(r.faces, 4u);
}

TEST(IoAsset, NonTriangleModesAreSkippedAndMeshesWeldSeparately) {
  const auto dir = test::temp_dir("modes");
  test::TestGltf g = test::grid_gltf();
  json prim = g.json["meshes"][0]["primitives"][0];
  json lines = prim;
  lines["mode"] = 1;
  g.json["meshes"][0]["primitives"].push_back(lines);
  g.json["meshes"].push_back(g.json["meshes"][0]);  // a second mesh at the same positions
  g.json["nodes"].push_back({{"mesh", 1}, {"translation", {5, 0, 0}}});
  g.json["nodes"].push_back({{"mesh", 1}, {"scale", {2, 2, 2}}});
  g.json["scenes"][0]["nodes"] = {0, 1, 2};
  test::write_gltf(dir / "modes.gltf", g);
  const Asset asset = load_asset(dir / "modes.gltf");
  ASSERT_EQ(asset.meshes.size(), 2u);
  for (const LoadedMesh& lm : asset.meshes) {
    ASSERT_EQ(lm.primitives.size(), 2u);
    EXPECT_TRUE(lm.primitives[0].used);
    EXPECT_FALSE(lm.primitives[1].used);
    EXPECT_NE(lm.primitives[1].skipped_reason.find("LINES"), std::string::npos);
    EXPECT_EQ(lm.mesh.positions.size(), 9u) << "meshes never weld together";
  }
  ASSERT_EQ(asset.meshes[1].instances.size(), 2u);
  const glm::dvec4 moved = asset.meshes[1].instances[0] * glm::dvec4(1, 1, 0, 1);
  EXPECT_TRUE(moved == glm::dvec4(6, 1, 0, 1) || moved == glm::dvec4(2, 2, 0, 1));
  try {
    select_mesh(asset, -1);
    FAIL() << "two discs: ambiguous";
  } catch (const TopologyError& e) {
    EXPECT_NE(std::string(e.what()).find("mesh 1"), std::string::npos) << e.what();
  }
  EXPECT_EQ(&select_mesh(asset, 1), &asset.meshes[1]);
  EXPECT_THROW(select_mesh(asset, 2), InputError);
}

TEST(IoAsset, SourceMapReachesEveryOriginalVertex) {
  MESHWAVE_SHARED_DATA_OR_SKIP(duck, "Duck.glb");
  const Asset asset = load_asset(duck);
  const LoadedMesh& lm = asset.meshes[0];
  std::size_t mapped = 0;
  for (std::size_t p = 0; p < lm.primitives.size(); ++p)
    for (std::size_t v = 0; v < lm.primitives[p].positions.size(); ++v) {
      const std::uint32_t w = lm.source.welded_of[p][v];
      ASSERT_NE(w, kUnreferencedVertex);
      ASSERT_EQ(lm.mesh.positions[w], lm.primitives[p].positions[v]) << "vertex " << v;
      ++mapped;
    }
  EXPECT_EQ(mapped, 2399u);
  for (std::size_t w = 0; w < lm.mesh.positions.size(); ++w) {
    const auto o = lm.source.first_origin[w];
    ASSERT_EQ(lm.source.welded_of[o.primitive][o.vertex], w);
  }
}

TEST(IoAsset, SharedDataSparseQuantizedAndSelection) {
  MESHWAVE_SHARED_DATA_OR_SKIP(sparse, "SimpleSparseAccessor.gltf");
  const Asset s = load_asset(sparse);
  const auto& positions = s.meshes[0].primitives[0].positions;
  EXPECT_EQ(positions[8].y, 2.0);
  EXPECT_EQ(positions[10].y, 3.0);
  EXPECT_EQ(positions[12].y, 4.0);

  // Duck-Quantized welds to the same vertices as Duck.glb, within 8.6e-5 in world space.
  const Asset duck = load_asset(sparse.parent_path() / "Duck.glb");
  const Asset quantized = load_asset(sparse.parent_path() / "Duck-Quantized-Embedded.gltf");
  const LoadedMesh& a = duck.meshes[0];
  const LoadedMesh& b = quantized.meshes[0];
  ASSERT_EQ(a.mesh.positions.size(), b.mesh.positions.size());
  ASSERT_EQ(a.instances.size(), 1u);
  ASSERT_EQ(b.instances.size(), 1u);
  double worst = 0;
  for (const glm::dvec3& q : b.mesh.positions) {
    const glm::dvec3 qw = glm::dvec3(b.instances[0] * glm::dvec4(q, 1));
    double best = 1e30;
    for (const glm::dvec3& p : a.mesh.positions)
      best = std::min(best, glm::length(glm::dvec3(a.instances[0] * glm::dvec4(p, 1)) - qw));
    worst = std::max(worst, best);
  }
  EXPECT_LT(worst, 1e-4);

  // The one disc of TransmissionTest is picked automatically; the Duck has none.
  const Asset t = load_asset(sparse.parent_path() / "TransmissionTest.glb");
  EXPECT_EQ(select_mesh(t, -1).index, 0);
  EXPECT_THROW(select_mesh(duck, -1), TopologyError);
  EXPECT_EQ(load_mesh(sparse.parent_path() / "nefertiti.off").mesh.positions.size(), 299u);
}

TEST(IoAsset, WeldToleranceJoinsNearbyVertices) {
  const auto dir = test::temp_dir("tolerance");
  test::TestGltf g = test::grid_gltf();
  // Split the grid into two primitives whose shared column differs by 1e-6.
  json prim = g.json["meshes"][0]["primitives"][0];
  std::vector<double> shifted;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x)
      shifted.insert(shifted.end(),
                     {x + 2 + (x == 0 ? 1e-6 : 0.0), double(y), 0.25 * (x + 2) * y - (x == 0 ? 0 : 0)});
  const int view = add_vec3_view(g, shifted, 5126, 12);
  g.json["accessors"].push_back(
      {{"bufferView", view}, {"componentType", 5126}, {"count", 9}, {"type", "VEC3"}});
  prim["attributes"] = {{"POSITION", 3}};
  g.json["meshes"][0]["primitives"][0]["attributes"].erase("NORMAL");
  g.json["meshes"][0]["primitives"].push_back(prim);
  test::write_gltf(dir / "split.gltf", g);
  const TopologyReport exact = topology(load_asset(dir / "split.gltf").meshes[0].mesh);
  EXPECT_EQ(exact.components, 2u);
  LoadOptions loose;
  loose.weld_tolerance = 1e-5;
  const TopologyReport welded = topology(load_asset(dir / "split.gltf", loose).meshes[0].mesh);
  EXPECT_EQ(welded.components, 1u);
  EXPECT_EQ(welded.vertices, 15u);
  EXPECT_TRUE(welded.is_disc);
}

}  // namespace
}  // namespace meshwave::io
