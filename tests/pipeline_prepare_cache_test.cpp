// The versioned prepare cache (host/pipeline/prepare_cache.h): a round trip gives the same
// parameterization and proxy; another input, other options, another version or a corrupt
// file are refused with a clear error.
#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "gltf_io/asset.h"
#include "gltf_io/write.h"
#include "host/common/errors.h"
#include "host/common/files.h"
#include "host/generate/generate.h"
#include "host/pipeline/prepare_cache.h"
#include "tests/support/test_support.h"

namespace meshwave {
namespace {

struct Prepared {
  Mesh mesh = generate::bumpy_disc(12, 80, 5, 3);
  param::ParameterizeOptions param_options;
  proxy::Options proxy_options;
  param::Parameterization param;
  proxy::Proxy proxy;
  PrepareCacheKey key;
  Prepared() {
    proxy_options.target_vertices = 64;
    param = param::parameterize(mesh, param_options);
    proxy = proxy::build_proxy(mesh, param, proxy_options);
    key = {0x1234abcdull, prepare_options_text(param_options, proxy_options)};
  }
};

std::string error_reading(const std::filesystem::path& f, const PrepareCacheKey& k, const Mesh& m) {
  try {
    read_prepare_cache(f, k, m);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(PrepareCache, RoundTrip) {
  const Prepared p;
  const auto file = test::temp_dir("prepare_cache") / "prepare.cache";
  write_prepare_cache(file, p.key, p.mesh, p.param, p.proxy);
  const PreparedData d = read_prepare_cache(file, p.key, p.mesh);
  EXPECT_EQ(d.param.uv, p.param.uv);
  EXPECT_EQ(d.param.corners, p.param.corners);
  EXPECT_EQ(d.param.boundary, p.param.boundary);
  EXPECT_EQ(d.param.flipped, p.param.flipped);
  EXPECT_EQ(d.param.stretch_l2, p.param.stretch_l2);
  EXPECT_EQ(d.proxy.mesh.positions, p.proxy.mesh.positions);
  EXPECT_EQ(d.proxy.mesh.triangles, p.proxy.mesh.triangles);
  EXPECT_EQ(d.proxy.uv, p.proxy.uv);
  EXPECT_EQ(d.proxy.original_vertex, p.proxy.original_vertex);
  EXPECT_EQ(d.proxy.corners, p.proxy.corners);
}

// prepared_for: an entry names the very mesh it was made for (counts and triangles), so an edit
// from the cache may take a part as its own disc without cutting it; one triangle's corners
// turned, or one triangle fewer, and it is not that mesh.
TEST(PrepareCache, AnEntryKnowsTheMeshItWasMadeFor) {
  const Prepared p;
  const auto file = test::temp_dir("prepare_cache_for") / "prepare.cache";
  write_prepare_cache(file, p.key, p.mesh, p.param, p.proxy);
  const std::vector<PreparedEntry> entries = read_prepare_cache_entries(file, p.key);
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_TRUE(prepared_for(entries[0], p.mesh));
  Mesh turned = p.mesh;
  const glm::uvec3 t = turned.triangles[17];
  turned.triangles[17] = {t.y, t.z, t.x};
  EXPECT_FALSE(prepared_for(entries[0], turned));
  Mesh fewer = p.mesh;
  fewer.triangles.pop_back();
  EXPECT_FALSE(prepared_for(entries[0], fewer));
  Mesh more = p.mesh;
  more.positions.push_back({9, 9, 9});
  EXPECT_FALSE(prepared_for(entries[0], more));
  PreparedEntry empty;
  EXPECT_FALSE(prepared_for(empty, p.mesh));
}

// The input's hash is the same whether load_asset computed the file's part (hash_file, as
// prepare and --prep ask) or hash_input reads the file itself; another file differs.
TEST(PrepareCache, InputHashFromTheLoadEqualsTheFilesOwn) {
  const auto dir = test::temp_dir("prepare_cache_hash");
  const auto glb = dir / "disc.glb";
  Mesh mesh = generate::bumpy_disc(12, 80, 5, 3);
  io::write_plain_mesh(glb, mesh);
  io::LoadOptions hashed;
  hashed.hash_file = true;
  const io::Asset with = io::load_asset(glb, hashed), without = io::load_asset(glb);
  ASSERT_TRUE(with.file_hash.has_value());
  EXPECT_FALSE(without.file_hash.has_value());
  EXPECT_EQ(hash_input(with, -1), hash_input(without, -1));
  mesh.positions[3].z += 0.25;
  io::write_plain_mesh(dir / "other.glb", mesh);
  EXPECT_NE(hash_input(io::load_asset(dir / "other.glb", hashed), -1), hash_input(with, -1));
}

// Kept grids round-trip with their sample and vertex locations, and with none (empty arrays:
// reading those once passed memcpy a null pointer, which UBSan reported in the fuzz seeds).
TEST(PrepareCache, GridsRoundTripWithAndWithoutLocations) {
  const Prepared p;
  sampling::GridSamples located;
  located.key = "mode=adaptive;n=2;test";
  located.resolution = 2;
  located.uv = {{0.25f, 0.25f}, {0.75f, 0.25f}, {0.25f, 0.75f}, {0.75f, 0.75f}};
  located.locations = {{0, 0.5f, 0.25f, 0.25f}, {1, 0.2f, 0.3f, 0.5f}, {2, 1, 0, 0}, {3, 0, 1, 0}};
  for (uint32_t v = 0; v < p.mesh.positions.size(); ++v)
    located.vertices.push_back({v % 2, 0.5f, 0.5f, 0.0f});
  sampling::GridSamples bare = located;
  bare.key += ";bare";
  bare.locations.clear();
  bare.vertices.clear();
  const std::vector<sampling::GridSamples> grids = {located, bare};
  const auto file = test::temp_dir("prepare_cache_grids") / "prepare.cache";
  write_prepare_cache(file, p.key, {PreparedEntryRef{0, 0, &p.mesh, &p.param, &p.proxy, &grids}});
  const std::vector<PreparedEntry> entries = read_prepare_cache_entries(file, p.key);
  ASSERT_EQ(entries.size(), 1u);
  ASSERT_EQ(entries[0].grids.size(), 2u);
  for (std::size_t g = 0; g < 2; ++g) {
    const sampling::GridSamples& read = entries[0].grids[g];
    EXPECT_EQ(read.key, grids[g].key);
    EXPECT_EQ(read.uv, grids[g].uv);
    ASSERT_EQ(read.locations.size(), grids[g].locations.size()) << g;
    ASSERT_EQ(read.vertices.size(), grids[g].vertices.size()) << g;
    for (std::size_t i = 0; i < read.locations.size(); ++i)
      EXPECT_TRUE(read.locations[i].triangle == grids[g].locations[i].triangle &&
                  read.locations[i].b1 == grids[g].locations[i].b1)
          << "sample " << i;
    for (std::size_t i = 0; i < read.vertices.size(); ++i)
      EXPECT_EQ(read.vertices[i].triangle, grids[g].vertices[i].triangle) << "vertex " << i;
  }
}

TEST(PrepareCache, RefusesOtherInputOptionsVersionAndCorruption) {
  const Prepared p;
  const auto dir = test::temp_dir("prepare_cache_bad");
  const auto file = dir / "prepare.cache";
  write_prepare_cache(file, p.key, p.mesh, p.param, p.proxy);
  PrepareCacheKey other_input = p.key;
  other_input.input_hash ^= 1;
  EXPECT_NE(error_reading(file, other_input, p.mesh).find("another input"), std::string::npos);
  proxy::Options more;
  more.target_vertices = 100;
  PrepareCacheKey other_options{p.key.input_hash, prepare_options_text(p.param_options, more)};
  EXPECT_NE(error_reading(file, other_options, p.mesh).find("other options"), std::string::npos);
  EXPECT_NE(error_reading(file, p.key, generate::square_grid(4)).find("vertices"), std::string::npos);

  std::vector<uint8_t> bytes = read_file_bytes(file);
  std::vector<uint8_t> versioned = bytes;
  versioned[8] = 99;  // version field
  write_file_atomic(dir / "v.cache", versioned);
  EXPECT_NE(error_reading(dir / "v.cache", p.key, p.mesh).find("version 99"), std::string::npos);
  // A cache of the version before (6: its grids kept no sample locations) is refused with the
  // version and what to do.
  static_assert(kPrepareCacheVersion == 7);
  versioned[8] = uint8_t(kPrepareCacheVersion - 1);
  write_file_atomic(dir / "v6.cache", versioned);
  const std::string old = error_reading(dir / "v6.cache", p.key, p.mesh);
  EXPECT_NE(old.find("prepare cache version " + std::to_string(kPrepareCacheVersion - 1) +
                     ", this build reads version " + std::to_string(kPrepareCacheVersion)),
            std::string::npos)
      << old;
  EXPECT_NE(old.find("re-run meshwave prepare"), std::string::npos) << old;
  std::vector<uint8_t> corrupt = bytes;
  corrupt[corrupt.size() / 2] ^= 0x40;
  write_file_atomic(dir / "c.cache", corrupt);
  EXPECT_NE(error_reading(dir / "c.cache", p.key, p.mesh).find("corrupt"), std::string::npos);
  std::vector<uint8_t> truncated(bytes.begin(), bytes.begin() + bytes.size() / 3);
  write_file_atomic(dir / "t.cache", truncated);
  EXPECT_NE(error_reading(dir / "t.cache", p.key, p.mesh).find("truncated"), std::string::npos);
  write_file_atomic(dir / "n.cache", std::string("not a cache at all"));
  EXPECT_NE(error_reading(dir / "n.cache", p.key, p.mesh).find("not a meshwave prepare cache"),
            std::string::npos);
}

TEST(PrepareCache, OptionsTextCoversEveryOption) {
  param::ParameterizeOptions a;
  proxy::Options b;
  // The ordering's default belongs to host/param; the text names whichever it is.
  const std::string ordering =
      a.ordering == param::Ordering::amd ? ";ordering=amd" : ";ordering=nested_dissection";
  // So does the default solver (host/param's too).
  const std::string solver = std::string(";solver=") + to_string(a.solver);
  EXPECT_EQ(prepare_options_text(a, b), "param=meanvalue;corners=auto;proxy_vertices=0" + solver + ordering);
  a.corners = std::array<uint32_t, 4>{1, 2, 3, 4};
  a.method = param::Method::cotangent;
  b.target_vertices = 70;
  EXPECT_EQ(prepare_options_text(a, b),
            "param=cotangent;corners=1,2,3,4;proxy_vertices=70" + solver + ordering);
  // Every option that changes the parameterization or the proxy changes the text.
  const std::string base = prepare_options_text(param::ParameterizeOptions{}, proxy::Options{});
  std::vector<std::pair<std::string, std::pair<param::ParameterizeOptions, proxy::Options>>> variants;
  auto variant = [&](const std::string& name, auto change) {
    param::ParameterizeOptions p;
    proxy::Options q;
    change(p, q);
    variants.push_back({name, {p, q}});
  };
  variant("method", [](auto& p, auto&) { p.method = param::Method::uniform; });
  variant("corners", [](auto& p, auto&) { p.corners = std::array<uint32_t, 4>{0, 1, 2, 3}; });
  variant("solver", [](auto& p, auto&) { p.solver = param::Solver::eigen_sparse_lu; });
  variant("ordering", [](auto& p, auto&) {
    p.ordering =
        p.ordering == param::Ordering::amd ? param::Ordering::nested_dissection : param::Ordering::amd;
  });
  variant("stretch iterations", [](auto& p, auto&) {
    p.method = param::Method::stretch;
    p.stretch_iterations = 3;
  });
  variant("proxy vertices", [](auto&, auto& q) { q.target_vertices = 12; });
  variant("min uv shape", [](auto&, auto& q) { q.min_uv_shape = 1e-6; });
  variant("driver", [](auto&, auto& q) { q.driver = proxy::Driver::openmesh; });
  variant("uv guard", [](auto&, auto& q) { q.guard_uv = false; });
  std::set<std::string> texts = {base};
  for (const auto& [name, options] : variants) {
    const std::string text = prepare_options_text(options.first, options.second);
    EXPECT_TRUE(texts.insert(text).second) << name << " does not change the key text: " << text;
  }
  param::ParameterizeOptions stretch;
  stretch.method = param::Method::stretch;
  param::ParameterizeOptions stretch3 = stretch;
  stretch3.stretch_iterations = 3;
  EXPECT_NE(prepare_options_text(stretch, {}), prepare_options_text(stretch3, {}));
}

}  // namespace
}  // namespace meshwave
