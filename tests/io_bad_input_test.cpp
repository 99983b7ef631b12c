// The generated bad-input corpus (tests/io_test_gltf.h), read in process:
// every file must raise InputError or IoError with one line that names the
// file and the fault, never crash (tools/test_sanitized.sh runs this under
// AddressSanitizer and UBSan). The control: the same builder's unmodified
// files load.
#include <gtest/gtest.h>

#include <fstream>

#include "gltf_io/asset.h"
#include "gltf_io/write.h"
#include "host/common/errors.h"
#include "host/mesh/topology.h"
#include "tests/io_test_gltf.h"
#include "tests/support/test_support.h"

namespace meshwave::io {
namespace {

TEST(IoBadInput, UnmodifiedCorpusBaseLoadsAsGltfAndGlb) {
  const auto dir = test::temp_dir("bad_input_base");
  test::write_gltf(dir / "grid.gltf", test::grid_gltf());
  test::write_bytes(dir / "grid.glb", test::glb_bytes(test::grid_gltf()));
  for (const char* name : {"grid.gltf", "grid.glb"}) {
    const Asset asset = load_asset(dir / name);
    ASSERT_EQ(asset.meshes.size(), 1u) << name;
    const TopologyReport r = topology(asset.meshes[0].mesh);
    EXPECT_EQ(r.vertices, 9u) << name;
    EXPECT_EQ(r.faces, 8u) << name;
    EXPECT_TRUE(r.is_disc) << name;
  }
}

TEST(IoBadInput, EveryCorpusFileFailsWithOneLineNamingFileAndFault) {
  const auto dir = test::temp_dir("bad_input_corpus");
  const std::vector<test::BadInput> cases = test::write_bad_input_corpus(dir);
  ASSERT_GE(cases.size(), 40u);
  for (const test::BadInput& c : cases) {
    const std::filesystem::path path = dir / c.name;
    std::string message;
    bool right_kind = false;
    try {
      load_asset(path);
    } catch (const InputError& e) {
      message = e.what();
      right_kind = true;
    } catch (const IoError& e) {
      message = e.what();
      right_kind = true;
    } catch (const std::exception& e) {
      message = std::string("wrong exception type: ") + e.what();
    }
    EXPECT_TRUE(right_kind) << c.name << ": " << (message.empty() ? "loaded without error" : message);
    EXPECT_NE(message.find(path.string()), std::string::npos)
        << c.name << ": message does not name the file: " << message;
    EXPECT_NE(test::without_file_name(message, path).find(c.expect), std::string::npos)
        << c.name << ": expected '" << c.expect << "' in (beside the file's name): " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << c.name << ": not one line: " << message;
  }
}

TEST(IoBadInput, AnAccessorWithoutABufferViewCannotAskForGigabytes) {
  // 2^27 zero positions from a 300-byte file: refused before any allocation, in one line.
  const auto dir = test::temp_dir("bad_input_viewless");
  const auto path = dir / "huge.gltf";
  test::write_viewless_gltf(path, 134217728);
  try {
    load_asset(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("accessor 0: count 134217728 without a bufferView"),
              std::string::npos)
        << e.what();
  }
  // A view-less accessor the limit allows still loads (all zeros: one welded point, no triangle).
  const auto small = dir / "small.gltf";
  test::write_viewless_gltf(small, 3000);
  LoadOptions options;
  options.require_triangles = false;
  EXPECT_NO_THROW(load_asset(small, options));
}

TEST(IoBadInput, WritingToAnUncreatableFileThrowsAndWritesNothing) {
  const auto dir = test::temp_dir("bad_output");
  test::write_gltf(dir / "grid.gltf", test::grid_gltf());
  const Asset asset = load_asset(dir / "grid.gltf");
  const auto& positions = asset.meshes[0].mesh.positions;
  EXPECT_THROW(write_asset(asset, 0, positions, dir / "no_such_folder" / "out.glb"), IoError);
  EXPECT_FALSE(std::filesystem::exists(dir / "no_such_folder"));
  EXPECT_THROW(write_asset(asset, 0, positions, dir), IoError);  // a directory
  EXPECT_THROW(write_plain_mesh(dir / "no_such_folder" / "plain.glb", asset.meshes[0].mesh), IoError);
  // The input is never overwritten without force.
  EXPECT_THROW(write_asset(asset, 0, positions, dir / "grid.gltf"), IoError);
  // Wrong position count, non-finite positions, bad mesh index.
  EXPECT_THROW(write_asset(asset, 0, std::vector<glm::dvec3>(3), dir / "out.glb"), InputError);
  std::vector<glm::dvec3> nan_positions = positions;
  nan_positions[2].y = std::nan("");
  EXPECT_THROW(write_asset(asset, 0, nan_positions, dir / "out.glb"), InputError);
  EXPECT_THROW(write_asset(asset, 3, positions, dir / "out.glb"), InputError);
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1) << "only the input may remain in " << dir;
}

}  // namespace
}  // namespace meshwave::io
