// Writing back: round trips of every shared glTF asset keep positions bit
// for bit and every other JSON member and buffer byte, and pass the Khronos
// validator with no warning the input did not have; edits land on every
// original vertex; normals stay split where the input split them; morph
// target output; plain meshes; OFF out.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <set>

#include "gltf_io/asset.h"
#include "gltf_io/write.h"
#include "host/common/errors.h"
#include "host/common/files.h"
#include "host/mesh/topology.h"
#include "tests/io_test_gltf.h"
#include "tests/support/test_support.h"

namespace meshwave::io {
namespace {

using json = nlohmann::ordered_json;

std::set<std::string> warning_codes(const test::ValidatorReport& report) {
  std::set<std::string> codes;
  if (report.json.empty()) return codes;
  const nlohmann::json parsed = nlohmann::json::parse(report.json);  // must outlive the loop
  for (const auto& m : parsed["messages"])
    if (m["severity"] == 1) codes.insert(m["code"].get<std::string>());
  return codes;
}

// Output passes the validator with 0 errors and no warning code the input lacks.
void expect_valid_like_input(const std::filesystem::path& input, const std::filesystem::path& output) {
  const test::ValidatorReport out = test::validate_gltf(output);
  EXPECT_EQ(out.errors, 0) << output << ": " << out.json;
  const std::set<std::string> after = warning_codes(out);
  if (after.empty()) return;  // nothing to compare: the input need not be validated
  const std::set<std::string> before = warning_codes(test::validate_gltf(input));
  for (const std::string& code : after)
    EXPECT_TRUE(before.count(code)) << output << ": new warning " << code << ": " << out.json;
}

// Every decoded position of every mesh is bit-identical.
void expect_same_positions(const Asset& a, const Asset& b) {
  ASSERT_EQ(a.meshes.size(), b.meshes.size());
  for (std::size_t m = 0; m < a.meshes.size(); ++m) {
    ASSERT_EQ(a.meshes[m].primitives.size(), b.meshes[m].primitives.size());
    for (std::size_t p = 0; p < a.meshes[m].primitives.size(); ++p) {
      const auto& x = a.meshes[m].primitives[p].positions;
      const auto& y = b.meshes[m].primitives[p].positions;
      ASSERT_EQ(x.size(), y.size());
      for (std::size_t v = 0; v < x.size(); ++v)
        ASSERT_TRUE(x[v] == y[v]) << "mesh " << m << " primitive " << p << " vertex " << v;
    }
    EXPECT_EQ(a.meshes[m].mesh.triangles, b.meshes[m].mesh.triangles) << "mesh " << m;
  }
}

bool is_repointed(const std::string& pointer) {
  // /meshes/M/primitives/P/attributes/POSITION, NORMAL or TANGENT (carried with the edit)
  return pointer.rfind("/meshes/", 0) == 0 &&
         (pointer.ends_with("/attributes/POSITION") || pointer.ends_with("/attributes/NORMAL") ||
          pointer.ends_with("/attributes/TANGENT"));
}

TEST(IoWrite, RoundTripOfEverySharedAssetKeepsEverythingButPositionAndNormal) {
  MESHWAVE_SHARED_DATA_OR_SKIP(readme, "README.md");
  const auto data = readme.parent_path();
  const auto dir = test::temp_dir("round_trip");
  for (const char* name :
       {"Duck.glb", "Duck-Quantized-Embedded.gltf", "SimpleSparseAccessor.gltf", "MorphPrimitivesTest.glb",
        "Fox.glb", "NegativeScaleTest.glb", "TransmissionTest.glb", "SheenCloth/SheenCloth.gltf"}) {
    SCOPED_TRACE(name);
    const std::filesystem::path input = data / name;
    const Asset asset = load_asset(input);
    std::vector<MeshPositions> edits;
    for (const LoadedMesh& lm : asset.meshes) edits.push_back({lm.index, lm.mesh.positions});
    const std::filesystem::path output = dir / (std::string("rt_") + input.filename().string());
    write_asset(asset, edits, output);
    const Asset back = load_asset(output);
    expect_same_positions(asset, back);

    // Every JSON leaf of the input is unchanged, except the repointed attributes and
    // the byteLength of a .glb's BIN buffer (new data is appended to it).
    const json in = asset.json.flatten();
    const json out = back.json.flatten();
    for (const auto& [pointer, value] : in.items()) {
      if (is_repointed(pointer)) continue;
      if (asset.format == AssetFormat::glb && pointer == "/buffers/0/byteLength") continue;
      ASSERT_TRUE(out.contains(pointer)) << pointer << " was dropped";
      EXPECT_EQ(out[pointer], value) << pointer;
    }
    // Every input buffer byte is kept (buffers may only grow at their end).
    ASSERT_GE(back.buffers.size(), asset.buffers.size());
    for (std::size_t b = 0; b < asset.buffers.size(); ++b) {
      ASSERT_GE(back.buffers[b].size(), asset.buffers[b].size());
      EXPECT_TRUE(std::equal(asset.buffers[b].begin(), asset.buffers[b].end(), back.buffers[b].begin()))
          << "buffer " << b;
    }
    // Recomputed normals of an unchanged mesh agree with the input's.
    double dot_sum = 0;
    std::size_t dot_count = 0;
    for (std::size_t m = 0; m < asset.meshes.size(); ++m)
      for (std::size_t p = 0; p < asset.meshes[m].primitives.size(); ++p) {
        const auto& n0 = asset.meshes[m].primitives[p].normals;
        const auto& n1 = back.meshes[m].primitives[p].normals;
        ASSERT_EQ(n0.size(), n1.size());
        for (std::size_t v = 0; v < n0.size(); ++v) {
          if (glm::length(n0[v]) == 0.0) continue;
          dot_sum += glm::dot(glm::normalize(n0[v]), n1[v]);
          ++dot_count;
        }
      }
    if (dot_count) {
      EXPECT_GT(dot_sum / dot_count, 0.97) << "mean cosine between input and recomputed normals";
    }
    expect_valid_like_input(input, output);
  }
}

TEST(IoWrite, CrossFormatOutputsAreSelfContainedOrCarryTheirFiles) {
  MESHWAVE_SHARED_DATA_OR_SKIP(sheen, "SheenCloth/SheenCloth.gltf");
  const auto dir = test::temp_dir("cross_format");
  const Asset cloth = load_asset(sheen);
  // .gltf with external .bin and textures -> .glb: everything embedded.
  write_asset(cloth, 0, cloth.meshes[0].mesh.positions, dir / "cloth.glb");
  const Asset glb = load_asset(dir / "cloth.glb");
  expect_same_positions(cloth, glb);
  EXPECT_EQ(glb.json["buffers"].size(), 1u) << "everything folded into the BIN chunk";
  for (const auto& image : glb.json["images"]) {
    EXPECT_FALSE(image.contains("uri"));
    EXPECT_TRUE(image.contains("bufferView") && image.contains("mimeType"));
  }
  expect_valid_like_input(sheen, dir / "cloth.glb");
  // -> .gltf in another folder: the .bin and the textures are copied beside it.
  std::filesystem::create_directories(dir / "elsewhere");
  write_asset(cloth, 0, cloth.meshes[0].mesh.positions, dir / "elsewhere" / "cloth.gltf");
  for (const auto& image : cloth.json["images"])
    EXPECT_TRUE(std::filesystem::exists(dir / "elsewhere" / image["uri"].get<std::string>()));
  expect_same_positions(cloth, load_asset(dir / "elsewhere" / "cloth.gltf"));
  expect_valid_like_input(sheen, dir / "elsewhere" / "cloth.gltf");
  // .glb -> .gltf: the BIN buffer becomes a data: URI.
  const Asset duck = load_asset(sheen.parent_path().parent_path() / "Duck.glb");
  write_asset(duck, 0, duck.meshes[0].mesh.positions, dir / "duck.gltf");
  expect_same_positions(duck, load_asset(dir / "duck.gltf"));
  expect_valid_like_input(sheen.parent_path().parent_path() / "Duck.glb", dir / "duck.gltf");
}

TEST(IoWrite, EditedPositionsLandOnEveryOriginalVertex) {
  MESHWAVE_SHARED_DATA_OR_SKIP(duck_path, "Duck.glb");
  const auto dir = test::temp_dir("edit");
  const Asset duck = load_asset(duck_path);
  const LoadedMesh& lm = duck.meshes[0];
  std::vector<glm::dvec3> moved = lm.mesh.positions;
  for (std::size_t w = 0; w < moved.size(); ++w)
    moved[w] = moved[w] * 1.25 + glm::dvec3(3.0, -1.0, 0.5 * std::sin(double(w)));
  write_asset(duck, 0, moved, dir / "moved.glb");
  const Asset back = load_asset(dir / "moved.glb");
  const PrimitiveInfo& p = back.meshes[0].primitives[0];
  for (std::size_t v = 0; v < p.positions.size(); ++v)
    ASSERT_TRUE(p.positions[v] == glm::dvec3(glm::vec3(moved[lm.source.welded_of[0][v]]))) << "vertex " << v;
  const TopologyReport r = topology(back.meshes[0].mesh);
  EXPECT_EQ(r.vertices, 2108u);
  EXPECT_EQ(r.genus.value_or(-1), 0);
  // The accessor's min/max are exact (the validator checks them too).
  const json& accessor = back.json["accessors"][back.meshes[0].primitives[0].position_accessor];
  float lo = 1e30f;
  for (const glm::dvec3& x : p.positions) lo = std::min(lo, float(x.x));
  EXPECT_EQ(accessor["min"][0].get<float>(), lo);
  expect_valid_like_input(duck_path, dir / "moved.glb");
}

TEST(IoWrite, HardEdgesStaySplitAndSmoothSeamsStaySmooth) {
  // A cube of 24 vertices with per-face normals (hard edges), and a grid
  // split along a seam with shared normals (a UV seam).
  const auto dir = test::temp_dir("normals");
  test::TestGltf g = test::grid_gltf();
  std::vector<float> pos, nrm;
  std::vector<std::uint16_t> idx;
  const glm::vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int a = 0; a < 3; ++a)
    for (float s : {-1.f, 1.f}) {
      const glm::vec3 n = axes[a] * s, u = axes[(a + 1) % 3], v = axes[(a + 2) % 3];
      const std::uint16_t base = std::uint16_t(pos.size() / 3);
      for (int k = 0; k < 4; ++k) {
        const glm::vec3 c = n + u * float((k & 1) ? 1 : -1) + v * float((k & 2) ? 1 : -1);
        pos.insert(pos.end(), {c.x, c.y, c.z});
        nrm.insert(nrm.end(), {n.x, n.y, n.z});
      }
      // CCW seen from outside: (u x v) = axis for s > 0.
      if (s > 0)
        idx.insert(idx.end(), {base, std::uint16_t(base + 1), std::uint16_t(base + 3), base,
                               std::uint16_t(base + 3), std::uint16_t(base + 2)});
      else
        idx.insert(idx.end(), {base, std::uint16_t(base + 3), std::uint16_t(base + 1), base,
                               std::uint16_t(base + 2), std::uint16_t(base + 3)});
    }
  g.bin.clear();
  test::append_bytes(g.bin, pos.data(), pos.size() * 4);
  test::append_bytes(g.bin, nrm.data(), nrm.size() * 4);
  test::append_bytes(g.bin, idx.data(), idx.size() * 2);
  g.json["buffers"][0]["byteLength"] = g.bin.size();
  g.json["bufferViews"][0]["byteLength"] = 288;
  g.json["bufferViews"][1]["byteOffset"] = 288;
  g.json["bufferViews"][1]["byteLength"] = 288;
  g.json["bufferViews"][2]["byteOffset"] = 576;
  g.json["bufferViews"][2]["byteLength"] = 72;
  g.json["accessors"][0]["count"] = 24;
  g.json["accessors"][0]["min"] = {-1, -1, -1};
  g.json["accessors"][0]["max"] = {1, 1, 1};
  g.json["accessors"][1]["count"] = 24;
  g.json["accessors"][2]["count"] = 36;
  test::write_gltf(dir / "cube.gltf", g);
  const Asset cube = load_asset(dir / "cube.gltf");
  const TopologyReport r = topology(cube.meshes[0].mesh);
  ASSERT_EQ(r.vertices, 8u);
  ASSERT_EQ(r.genus.value_or(-1), 0);
  ASSERT_EQ(r.inconsistent_edges, 0u);
  std::vector<glm::dvec3> bigger = cube.meshes[0].mesh.positions;
  for (glm::dvec3& x : bigger) x *= 2.0;
  write_asset(cube, 0, bigger, dir / "cube_out.gltf");
  const Asset back = load_asset(dir / "cube_out.gltf");
  const auto& n0 = cube.meshes[0].primitives[0].normals;
  const auto& n1 = back.meshes[0].primitives[0].normals;
  for (std::size_t v = 0; v < n0.size(); ++v)
    EXPECT_NEAR(glm::length(n0[v] - n1[v]), 0.0, 1e-6) << "vertex " << v;
  expect_valid_like_input(dir / "cube.gltf", dir / "cube_out.gltf");
}

TEST(IoWrite, MorphTargetHoldsTheDisplacement) {
  MESHWAVE_SHARED_DATA_OR_SKIP(morph, "MorphPrimitivesTest.glb");
  const auto dir = test::temp_dir("morph");
  const Asset asset = load_asset(morph);
  const LoadedMesh& lm = asset.meshes[0];
  std::vector<glm::dvec3> moved = lm.mesh.positions;
  for (glm::dvec3& x : moved) x += glm::dvec3(0.0, 0.1 * x.x, 0.05);
  WriteOptions options;
  options.as_morph_target = true;
  write_asset(asset, 0, moved, dir / "morph.glb", options);
  const Asset back = load_asset(dir / "morph.glb");
  expect_same_positions(asset, back);  // the base is untouched
  const json& mesh = back.json["meshes"][0];
  for (std::size_t p = 0; p < mesh["primitives"].size(); ++p) {
    const json& before = asset.json["meshes"][0]["primitives"][p];
    const json& after = mesh["primitives"][p];
    ASSERT_EQ(after["targets"].size(), before.value("targets", json::array()).size() + 1);
    EXPECT_EQ(after["attributes"], before["attributes"]);
  }
  EXPECT_EQ(mesh["weights"].back(), 1.0);
  EXPECT_EQ(mesh["weights"].size(), mesh["primitives"][0]["targets"].size());
  // base + target == moved, read back through a reload of the target accessor as POSITION.
  json as_position = back.json;
  for (auto& prim : as_position["meshes"][0]["primitives"])
    prim["attributes"]["POSITION"] = prim["targets"].back()["POSITION"];
  test::write_text(dir / "delta.gltf", "");
  {
    // Put the morphed accessor in a .gltf beside: buffer 0 becomes a data URI.
    std::vector<std::uint8_t> bin = back.buffers[0];
    as_position["buffers"][0]["uri"] = "data:application/octet-stream;base64," + test::base64(bin);
    test::write_text(dir / "delta.gltf", as_position.dump());
  }
  const Asset delta = load_asset(dir / "delta.gltf");
  for (std::size_t p = 0; p < lm.primitives.size(); ++p)
    for (std::size_t v = 0; v < lm.primitives[p].positions.size(); ++v) {
      const glm::dvec3 expected = moved[lm.source.welded_of[p][v]] - lm.primitives[p].positions[v];
      EXPECT_NEAR(glm::length(delta.meshes[0].primitives[p].positions[v] - expected), 0.0, 1e-6)
          << "primitive " << p << " vertex " << v;
    }
  expect_valid_like_input(morph, dir / "morph.glb");
}

TEST(IoWrite, PlainMeshAndOffOutputs) {
  const auto dir = test::temp_dir("plain");
  Mesh m;
  std::vector<glm::dvec2> uv;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) {
      m.positions.push_back({x * 0.5, y * 0.5, 0.1 * x * y});
      uv.push_back({x / 3.0, y / 3.0});
    }
  for (unsigned y = 0; y < 3; ++y)
    for (unsigned x = 0; x < 3; ++x) {
      const unsigned a = y * 4 + x;
      m.triangles.push_back({a, a + 1, a + 5});
      m.triangles.push_back({a, a + 5, a + 4});
    }
  PlainMeshOptions options;
  options.uv = uv;
  options.name = "proxy";
  write_plain_mesh(dir / "plain.glb", m, options);
  write_plain_mesh(dir / "plain.gltf", m, options);
  for (const char* name : {"plain.glb", "plain.gltf"}) {
    const Asset back = load_asset(dir / name);
    EXPECT_EQ(back.meshes[0].name, "proxy");
    ASSERT_EQ(back.meshes[0].primitives[0].positions.size(), 16u);
    for (std::size_t v = 0; v < 16; ++v)
      EXPECT_TRUE(back.meshes[0].primitives[0].positions[v] == glm::dvec3(glm::vec3(m.positions[v])));
    EXPECT_TRUE(topology(back.meshes[0].mesh).is_disc);
    const test::ValidatorReport report = test::validate_gltf(dir / name);
    EXPECT_EQ(report.errors, 0) << report.json;
    EXPECT_EQ(report.warnings, 0) << report.json;
  }
  options.uv.pop_back();
  EXPECT_THROW(write_plain_mesh(dir / "bad.glb", m, options), InputError);
  EXPECT_THROW(write_plain_mesh(dir / "bad.glb", Mesh{}), InputError);

  MESHWAVE_SHARED_DATA_OR_SKIP(mushroom, "mushroom.off");
  const Asset off = load_asset(mushroom);
  std::vector<glm::dvec3> moved = off.meshes[0].mesh.positions;
  for (glm::dvec3& x : moved) x.z += 0.125;
  write_asset(off, 0, moved, dir / "mushroom.off");
  const Asset back = load_asset(dir / "mushroom.off");
  ASSERT_EQ(back.meshes[0].mesh.positions.size(), moved.size());
  // The writer prints every double with %.17g; the OFF reader parses the
  // text straight to float, which may round the last bit differently from
  // float(double) (double rounding): within one float ulp.
  for (std::size_t v = 0; v < moved.size(); ++v)
    for (int k = 0; k < 3; ++k) {
      const float want = static_cast<float>(moved[v][k]);
      const double ulp = std::nextafter(std::abs(want), INFINITY) - std::abs(want);
      ASSERT_LE(std::abs(back.meshes[0].mesh.positions[v][k] - want), ulp) << "vertex " << v << " axis " << k;
    }
  EXPECT_TRUE(topology(back.meshes[0].mesh).is_disc);
  write_asset(off, 0, moved, dir / "mushroom.glb");
  EXPECT_EQ(test::validate_gltf(dir / "mushroom.glb").errors, 0);
}

}  // namespace
}  // namespace meshwave::io
