// OBJ and PLY inputs through the tool (files written here from a generated
// disc: ASCII and binary PLY, OBJ with texture and normal references), read
// as the same mesh as its .glb and filtered into .obj, .ply and .glb; and the
// `bench` and `devices` commands with small arguments.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "gltf_io/asset.h"
#include "gltf_io/write.h"
#include "host/generate/generate.h"
#include "host/mesh/topology.h"
#include "host/pipeline/session.h"
#include "tests/support/test_support.h"

namespace meshwave {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::vector<std::string> kFast = {"--resolution", "64", "--sampling", "regular", "--quiet"};

Mesh disc() {
  return generate::bumpy_disc(14, 40, 5, 3);
}

// `p` rounded to single precision, one component at a time through memory:
// GCC 12.2's SLP vectorizer (-O2) compiles glm::dvec3(glm::vec3(p)) as a plain
// copy of x and y (the round trip double -> float -> double dropped).
glm::dvec3 single_precision(const glm::dvec3& p) {
  glm::dvec3 rounded;
  for (int k = 0; k < 3; ++k) {
    const volatile float f = static_cast<float>(p[k]);
    rounded[k] = f;
  }
  return rounded;
}

void write_obj(const fs::path& path, const Mesh& m) {
  std::ofstream out(path);
  out.precision(17);
  out << "# a generated disc\no disc\n";
  for (const auto& p : m.positions) out << "v " << p.x << " " << p.y << " " << p.z << "\n";
  out << "vt 0 0\nvn 0 0 1\ns off\n";
  for (const auto& t : m.triangles)
    out << "f " << t.x + 1 << "/1/1 " << t.y + 1 << "/1/1 " << t.z + 1 << "/1/1\n";
}

void write_ply(const fs::path& path, const Mesh& m, bool binary) {
  std::ofstream out(path, std::ios::binary);
  out << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\ncomment a generated disc\n"
      << "element vertex " << m.positions.size()
      << "\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\n"
      << "element face " << m.triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  out.precision(17);
  for (const auto& p : m.positions) {
    if (binary) {
      out.write(reinterpret_cast<const char*>(&p), sizeof p);  // x, y, z doubles (little-endian machine)
      out.put(char(200));
    } else {
      out << p.x << " " << p.y << " " << p.z << " 200\n";
    }
  }
  for (const auto& t : m.triangles) {
    if (binary) {
      out.put(char(3));
      for (int k = 0; k < 3; ++k) {
        const std::int32_t i = std::int32_t(t[k]);
        out.write(reinterpret_cast<const char*>(&i), 4);
      }
    } else {
      out << "3 " << t.x << " " << t.y << " " << t.z << "\n";
    }
  }
}

json info(const fs::path& path) {
  const auto r = test::run_tool({"info", path.string(), "--json"});
  EXPECT_EQ(r.exit_code, 0) << path << ": " << r.err;
  return r.exit_code == 0 ? json::parse(r.out) : json();
}

TEST(CliFormats, ObjAndPlyReadAsTheSameMeshAsItsGlb) {
  const fs::path dir = test::temp_dir("cli_formats_info");
  const Mesh mesh = disc();
  io::write_plain_mesh(dir / "disc.glb", mesh);
  write_obj(dir / "disc.obj", mesh);
  write_ply(dir / "ascii.ply", mesh, false);
  write_ply(dir / "binary.ply", mesh, true);
  const json reference = info(dir / "disc.glb");
  ASSERT_FALSE(reference.is_null());
  const json& welded = reference["meshes"][0]["welded"];
  EXPECT_EQ(welded["vertices"], mesh.positions.size());
  EXPECT_EQ(welded["faces"], mesh.triangles.size());
  EXPECT_EQ(welded["is_disc"], true);
  for (const auto& [name, format] :
       {std::pair{"disc.obj", "obj"}, std::pair{"ascii.ply", "ply"}, std::pair{"binary.ply", "ply"}}) {
    SCOPED_TRACE(name);
    const json j = info(dir / name);
    ASSERT_FALSE(j.is_null());
    EXPECT_EQ(j["format"], format);
    ASSERT_EQ(j["meshes"].size(), 1u);
    EXPECT_EQ(j["meshes"][0]["welded"], welded) << "the topology of the .glb";
    EXPECT_EQ(j["meshes"][0]["plan"]["summary"], reference["meshes"][0]["plan"]["summary"]);
  }
  // Single precision, as the readers keep OFF, OBJ and PLY positions.
  const io::LoadedMesh read = io::load_mesh(dir / "binary.ply");
  ASSERT_EQ(read.mesh.positions.size(), mesh.positions.size());
  for (std::size_t i = 0; i < mesh.positions.size(); ++i)
    ASSERT_EQ(read.mesh.positions[i], single_precision(mesh.positions[i])) << "vertex " << i;
}

TEST(CliFormats, FilterReadsObjAndPlyAndWritesEveryFormat) {
  const fs::path dir = test::temp_dir("cli_formats_filter");
  const Mesh mesh = disc();
  write_obj(dir / "disc.obj", mesh);
  write_ply(dir / "disc.ply", mesh, true);
  for (const auto& [in, out] : {std::pair{"disc.obj", "smooth.obj"}, std::pair{"disc.ply", "smooth.ply"},
                                std::pair{"disc.obj", "smooth.glb"}}) {
    SCOPED_TRACE(std::string(in) + " -> " + out);
    std::vector<std::string> args = {"filter", (dir / in).string(), "--filter", "smooth-details=2",
                                     "-o",     (dir / out).string()};
    args.insert(args.end(), kFast.begin(), kFast.end());
    const auto r = test::run_tool(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const io::LoadedMesh before = io::load_mesh(dir / in), after = io::load_mesh(dir / out);
    const TopologyReport t = topology(after.mesh);
    EXPECT_EQ(t.vertices, mesh.positions.size());
    EXPECT_EQ(t.faces, mesh.triangles.size());
    EXPECT_TRUE(t.is_disc);
    ASSERT_EQ(after.mesh.positions.size(), before.mesh.positions.size());
    EXPECT_GT(pipeline::max_displacement(before.mesh.positions, after.mesh.positions), 1e-3)
        << "smooth-details moved nothing";
  }
  const test::ValidatorReport v = test::validate_gltf(dir / "smooth.glb");
  EXPECT_EQ(v.errors, 0) << v.json;
  // An output type the writer does not know is a usage error, and writes nothing.
  const auto r = test::run_tool({"filter", (dir / "disc.obj").string(), "--filter", "smooth-details=2", "-o",
                                 (dir / "smooth.stl").string(), "--quiet"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_FALSE(fs::exists(dir / "smooth.stl"));
}

// An OFF file whose vertex order welding would change: an unreferenced
// vertex first, and a vertex split into two coincident copies (the faces on
// one side of it use the copy, listed last).
void write_off_with_copies(const fs::path& path, const Mesh& m, std::size_t& vertices) {
  const std::uint32_t split = 7;  // an interior vertex of the disc
  std::vector<glm::dvec3> x = {glm::dvec3(5, 5, 5)};
  for (const glm::dvec3& p : m.positions) x.push_back(p);
  x.push_back(m.positions[split]);
  const std::uint32_t copy = static_cast<std::uint32_t>(x.size() - 1);
  std::ofstream out(path);
  out.precision(9);
  out << "OFF\n" << x.size() << " " << m.triangles.size() << " 0\n";
  for (const glm::dvec3& p : x) out << float(p.x) << " " << float(p.y) << " " << float(p.z) << "\n";
  bool use_copy = false;
  for (const glm::uvec3& t : m.triangles) {
    glm::uvec3 f = t + 1u;
    for (int k = 0; k < 3; ++k)
      if (t[k] == split) {
        if (use_copy) f[k] = copy;
        use_copy = !use_copy;
      }
    out << "3 " << f.x << " " << f.y << " " << f.z << "\n";
  }
  vertices = x.size();
}

std::vector<glm::vec3> off_vertices(const fs::path& path) {
  std::ifstream in(path);
  std::string magic;
  std::size_t v = 0, f = 0, e = 0;
  in >> magic >> v >> f >> e;
  std::vector<glm::vec3> x(v);
  for (glm::vec3& p : x) in >> p.x >> p.y >> p.z;
  return x;
}

TEST(CliFormats, OffIsWrittenBackInItsOwnVertexOrder) {
  const fs::path dir = test::temp_dir("cli_formats_order");
  std::size_t count = 0;
  write_off_with_copies(dir / "scan.off", disc(), count);
  const std::vector<glm::vec3> input = off_vertices(dir / "scan.off");
  ASSERT_EQ(input.size(), count);
  const io::LoadedMesh read = io::load_mesh(dir / "scan.off");
  ASSERT_LT(read.mesh.positions.size(), count) << "welding should merge the copy and drop the unused vertex";
  for (const char* out : {"identity.off", "identity.obj", "identity.ply", "identity.glb"}) {
    SCOPED_TRACE(out);
    std::vector<std::string> args = {"filter", (dir / "scan.off").string(), "--filter", "identity",
                                     "-o",     (dir / out).string()};
    args.insert(args.end(), kFast.begin(), kFast.end());
    const auto r = test::run_tool(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // The same vertices in the same order, bit for bit (float, as the input holds them).
    const io::Asset back = io::load_asset(dir / out);
    const std::vector<glm::dvec3>& x = back.meshes[0].primitives[0].positions;
    ASSERT_EQ(x.size(), count);
    for (std::size_t v = 0; v < count; ++v) ASSERT_TRUE(glm::vec3(x[v]) == input[v]) << "vertex " << v;
    if (std::string(out).ends_with(".glb")) {
      const test::ValidatorReport report = test::validate_gltf(dir / out);
      EXPECT_EQ(report.errors, 0) << report.json;
    }
  }
  // A real filter keeps the count and order too: the unreferenced vertex stays put.
  std::vector<std::string> args = {"filter", (dir / "scan.off").string(),  "--filter", "smooth-details=2",
                                   "-o",     (dir / "smooth.off").string()};
  args.insert(args.end(), kFast.begin(), kFast.end());
  ASSERT_EQ(test::run_tool(args).exit_code, 0);
  const std::vector<glm::vec3> smooth = off_vertices(dir / "smooth.off");
  ASSERT_EQ(smooth.size(), count);
  EXPECT_TRUE(smooth[0] == input[0]) << "the unreferenced vertex moved";
  EXPECT_TRUE(smooth[8] == smooth[count - 1]) << "the two copies of a vertex came apart";
}

TEST(CliBench, StagesPrintTheirMedians) {
  // The wavelet transform on both backends.
  for (const char* backend : {"gpu", "cpu"}) {
    SCOPED_TRACE(backend);
    const auto r = test::run_tool({"bench", "--stage", "wavelet", "--resolution", "64", "--runs", "3",
                                   "--backend", backend, "--json", "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json j = json::parse(r.out)["wavelet"];
    EXPECT_EQ(j["backend"], backend);
    EXPECT_EQ(j["resolution"], 64);
    EXPECT_EQ(j["runs"], 3);
    EXPECT_EQ(j["channels"], 3);
    EXPECT_GT(j["levels"].get<int>(), 0);
    EXPECT_GT(j["forward_ms"].get<double>(), 0.0);
    EXPECT_GT(j["inverse_ms"].get<double>(), 0.0);
    EXPECT_FALSE(j["device"].get<std::string>().empty());
  }
  {
    const auto r = test::run_tool(
        {"bench", "--stage", "render", "--resolution", "64", "--runs", "2", "--json", "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json j = json::parse(r.out);
    EXPECT_EQ(j["stage"], "render");
    EXPECT_EQ(j["runs"], 2);
    EXPECT_GT(j["triangles"].get<int>(), 0);
    const double lo = j["min_ms"], median = j["median_ms"], hi = j["max_ms"];
    EXPECT_GT(lo, 0.0);
    EXPECT_LE(lo, median);
    EXPECT_LE(median, hi);
  }
  {
    const auto r =
        test::run_tool({"bench", "--stage", "cut", "--vertices", "2000", "--runs", "2", "--json", "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json j = json::parse(r.out);
    ASSERT_FALSE(j["results"].empty()) << r.out;
    for (const json& m : j["results"]) {
      EXPECT_GT(m["vertices"].get<int>(), 0) << m;
      EXPECT_GT(m["cut_median_ms"].get<double>(), 0.0) << m;
      EXPECT_EQ(m["runs"], 2) << m;
    }
  }
  // Without --json: one line with the median.
  const auto text = test::run_tool(
      {"bench", "--stage", "wavelet", "--resolution", "32", "--runs", "3", "--backend", "cpu", "--quiet"});
  EXPECT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("(median of 3)"), std::string::npos) << text.out;
  // Usage errors: no stage, an unknown one (listing the stages), a stage that needs an input.
  EXPECT_EQ(test::run_tool({"bench", "--quiet"}).exit_code, 2);
  const auto unknown = test::run_tool({"bench", "--stage", "nosuch", "--quiet"});
  EXPECT_EQ(unknown.exit_code, 2) << unknown.err;
  EXPECT_NE(unknown.err.find("one of: cut, edit"), std::string::npos) << unknown.err;
  EXPECT_EQ(test::run_tool({"bench", "--stage", "edit", "--quiet"}).exit_code, 2);
}

TEST(CliDevices, PrintsTheDeviceInUse) {
  const auto text = test::run_tool({"devices"});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_TRUE(std::regex_search(text.out, std::regex("^device: .+ \\(Vulkan 1\\.[0-9]+\\.[0-9]+\\)")))
      << text.out;
  const auto r = test::run_tool({"devices", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out)["device"];
  const std::string name = j["name"];
  EXPECT_FALSE(name.empty());
  EXPECT_NE(text.out.find(name), std::string::npos) << "the same device in both forms";
  EXPECT_TRUE(std::regex_match(j["api_version"].get<std::string>(), std::regex("1\\.[0-9]+\\.[0-9]+"))) << j;
  EXPECT_GT(j["timestamp_period_ns"].get<double>(), 0.0);
  EXPECT_TRUE(j["unified_memory"].is_boolean());
  const char* validation = std::getenv("MESHWAVE_VALIDATION");
  EXPECT_EQ(j["validation"], validation && *validation && std::string(validation) != "0")
      << "ctest runs every test with it on";
  // MESHWAVE_DEVICE picks by index: 0 is a device, and the one listed for it.
  const auto first = test::run_shell(std::string("MESHWAVE_DEVICE=0 '") + MESHWAVE_TOOL + "' devices --json");
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_FALSE(json::parse(first.out)["device"]["name"].get<std::string>().empty());
}

}  // namespace
}  // namespace meshwave
