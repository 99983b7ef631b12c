// Parameterization + proxy on every disc mesh of ../shared/data: 0 flipped uv triangles
// with mean-value weights, corners/boundary on the square, a proxy tiling the square, every
// vertex located once. mannequin-devil.off has an ear (DESIGN.md §1).
#include <gtest/gtest.h>

#include "gltf_io/asset.h"
#include "host/param/parameterize.h"
#include "host/proxy/proxy.h"
#include "tests/param_test_checks.h"
#include "tests/support/test_support.h"

namespace meshwave::proxy {
namespace {

void check_file(const std::filesystem::path& path, int mesh_index, size_t expect_vertices) {
  const io::LoadedMesh loaded = io::load_mesh(path, mesh_index);
  const Mesh& mesh = loaded.mesh;
  ASSERT_EQ(mesh.positions.size(), expect_vertices) << path;
  StageTimes times;
  const param::Parameterization param = param::parameterize(mesh, {}, &times);
  test::expect_valid_square_map(mesh, param, path.filename().string());
  const Proxy proxy = build_proxy(mesh, param, {}, &times);
  test::expect_valid_proxy(mesh, param, proxy, path.filename().string() + " proxy");
  EXPECT_LE(proxy.mesh.positions.size(), proxy.target_vertices + proxy.target_vertices / 10) << path;
  std::cout << path.filename().string() << ": " << mesh.positions.size() << " V, param "
            << times.ms("parameterize") << " ms (corners moved for ears: " << param.corners_moved
            << ", L2 stretch " << param.stretch_l2 << "), proxy " << proxy.mesh.positions.size() << " V in "
            << times.ms("proxy") << " ms\n";
}

TEST(SharedData, Nefertiti) {
  MESHWAVE_SHARED_DATA_OR_SKIP(path, "nefertiti.off");
  check_file(path, -1, 299);
}

TEST(SharedData, Mushroom) {
  MESHWAVE_SHARED_DATA_OR_SKIP(path, "mushroom.off");
  check_file(path, -1, 2337);
}

TEST(SharedData, MannequinDevilWithAnEar) {
  MESHWAVE_SHARED_DATA_OR_SKIP(path, "mannequin-devil.off");
  check_file(path, -1, 12977);
}

TEST(SharedData, TransmissionTestBackdrop) {
  MESHWAVE_SHARED_DATA_OR_SKIP(path, "TransmissionTest.glb");
  check_file(path, 0, 22199);
}

TEST(SharedData, SheenCloth) {
  MESHWAVE_SHARED_DATA_OR_SKIP(path, "SheenCloth/SheenCloth.gltf");
  check_file(path, -1, 58081);
}

TEST(SharedData, MorphPrimitivesWeldedDisc) {
  MESHWAVE_SHARED_DATA_OR_SKIP(path, "MorphPrimitivesTest.glb");
  check_file(path, -1, 25);
}

TEST(SharedData, ClosedMeshIsRejectedWithTheReason) {
  MESHWAVE_SHARED_DATA_OR_SKIP(path, "bunny00.off");
  const io::LoadedMesh loaded = io::load_mesh(path, 0);
  try {
    param::parameterize(loaded.mesh);
    FAIL() << "expected TopologyError";
  } catch (const TopologyError& e) {
    EXPECT_NE(std::string(e.what()).find("boundary"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace meshwave::proxy
