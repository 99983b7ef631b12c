#include "host/mesh/io.h"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
#include <unordered_map>

#include "gltf_io/read_gltf.h"
#include "host/common/errors.h"
#include "host/common/files.h"
#include "host/mesh/topology.h"

namespace meshwave {
namespace {

struct DoubleTraits : OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;
};
using OmMesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// Silences OpenMesh's own stream output while reading (its messages are not
// one-line errors naming the file; we report failures ourselves).
struct QuietOpenMesh {
  QuietOpenMesh() {
    omerr().disable();
    omlog().disable();
    omout().disable();
  }
  ~QuietOpenMesh() {
    omerr().enable();
    omlog().enable();
    omout().enable();
  }
};

// The vertex and face counts an ASCII OFF header declares (false when the
// file is not ASCII OFF or the header cannot be read).
bool off_header_counts(const std::filesystem::path& path, std::size_t& vertices, std::size_t& faces) {
  std::ifstream in(path);
  std::string word;
  if (!(in >> word) || word.size() < 3 || word.compare(word.size() - 3, 3, "OFF") != 0) return false;
  std::string line;
  std::getline(in, line);
  if (line.find("BINARY") != std::string::npos) return false;
  while (in >> std::ws && in.peek() == '#') std::getline(in, line);
  long long v = -1, f = -1;
  if (!(in >> v >> f) || v < 0 || f < 0) return false;
  vertices = static_cast<std::size_t>(v);
  faces = static_cast<std::size_t>(f);
  return true;
}

// An ASCII OFF file with `#` comments, with every comment (from `#` to the
// end of its line) blanked out; false (and `text` untouched) for a binary OFF
// or one without comments, which OpenMesh reads from the file itself.
bool read_commented_ascii_off(const std::filesystem::path& path, std::string& text) {
  std::ifstream in(path, std::ios::binary);
  std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t header_end = content.find('\n');
  if (content.substr(0, header_end).find("BINARY") != std::string::npos) return false;
  if (content.find('#') == std::string::npos) return false;
  bool in_comment = false;
  for (char& c : content) {
    if (c == '#') in_comment = true;
    if (c == '\n' || c == '\r') in_comment = false;
    if (in_comment) c = ' ';
  }
  text = std::move(content);
  return true;
}

void read_openmesh(Asset& asset) {
  const std::string file = asset.path.string();
  {
    std::ifstream probe(asset.path, std::ios::binary);
    if (!probe) throw IoError(file + ": cannot open for reading");
  }
  OmMesh om;
  OpenMesh::IO::Options options;
  bool ok = false;
  std::string off_text;
  const bool commented_off = asset.format == AssetFormat::off && read_commented_ascii_off(asset.path, off_text);
  {
    QuietOpenMesh quiet;
    if (commented_off) {
      std::istringstream in(off_text);
      ok = OpenMesh::IO::read_mesh(om, in, ".off", options);
    } else {
      ok = OpenMesh::IO::read_mesh(om, file, options);
    }
  }
  if (!ok)
    throw InputError(file + ": OpenMesh cannot read it as " + lower_extension(asset.path).substr(1) +
                     " (malformed)");
  std::size_t declared_vertices = 0, declared_faces = 0;
  if (asset.format == AssetFormat::off && off_header_counts(asset.path, declared_vertices, declared_faces) &&
      (om.n_vertices() < declared_vertices || om.n_faces() < declared_faces))
    throw InputError(file + ": the OFF header declares " + std::to_string(declared_vertices) +
                     " vertices and " + std::to_string(declared_faces) + " faces, only " +
                     std::to_string(om.n_vertices()) + " and " + std::to_string(om.n_faces()) +
                     " could be read (truncated or malformed)");
  LoadedMesh lm;
  lm.index = 0;
  lm.name = asset.path.stem().string();
  lm.instances.push_back(glm::dmat4(1.0));
  PrimitiveInfo info;
  info.mode = 4;
  info.positions.resize(om.n_vertices());
  for (const auto v : om.vertices()) {
    const OmMesh::Point p = om.point(v);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw InputError(file + ": vertex " + std::to_string(v.idx()) + " is not finite (NaN or Inf)");
    info.positions[v.idx()] = {p[0], p[1], p[2]};
  }
  for (const auto f : om.faces()) {
    glm::uvec3 t;
    int k = 0;
    for (const auto v : om.fv_range(f)) {
      if (k < 3) t[k] = static_cast<std::uint32_t>(v.idx());
      ++k;
    }
    if (k == 3) info.triangles.push_back(t);
  }
  info.vertex_count = info.positions.size();
  info.triangle_count = info.triangles.size();
  info.used = true;
  lm.primitives.push_back(std::move(info));
  asset.meshes.push_back(std::move(lm));
}

struct CellHash {
  std::size_t operator()(const glm::i64vec3& c) const noexcept {
    // Unsigned arithmetic: wraps instead of overflowing.
    return static_cast<std::size_t>(static_cast<std::uint64_t>(c.x) * 73856093u ^
                                    static_cast<std::uint64_t>(c.y) * 19349663u ^
                                    static_cast<std::uint64_t>(c.z) * 83492791u);
  }
};
struct ExactHash {
  std::size_t operator()(const glm::dvec3& p) const noexcept {
    std::size_t h = 1469598103934665603ull;
    for (int k = 0; k < 3; ++k) h = (h ^ std::hash<double>()(p[k])) * 1099511628211ull;
    return h;
  }
};

}  // namespace

std::vector<std::uint32_t> weld_positions(const std::vector<glm::dvec3>& positions, double tolerance,
                                          std::vector<glm::dvec3>& welded_positions) {
  welded_positions.clear();
  std::vector<std::uint32_t> map(positions.size());
  if (!(tolerance >= 0.0) || !std::isfinite(tolerance))
    throw InputError("weld tolerance must be a finite number >= 0 (got " + std::to_string(tolerance) + ")");
  if (tolerance == 0.0) {
    std::unordered_map<glm::dvec3, std::uint32_t, ExactHash> index;
    index.reserve(positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i) {
      glm::dvec3 key = positions[i];
      for (int k = 0; k < 3; ++k)
        if (key[k] == 0.0) key[k] = 0.0;  // -0.0 and +0.0 are one value
      auto [it, inserted] = index.emplace(key, static_cast<std::uint32_t>(welded_positions.size()));
      if (inserted) welded_positions.push_back(positions[i]);
      map[i] = it->second;
    }
    return map;
  }
  // Grid of cell size `tolerance`: every pair within `tolerance` lies in
  // neighbouring cells; union-find joins them (transitively), so the clusters
  // do not depend on the order of the vertices.
  std::unordered_map<glm::i64vec3, std::vector<std::uint32_t>, CellHash> grid;
  std::vector<std::uint32_t> parent(positions.size());
  auto find = [&](std::uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  const double tolerance2 = tolerance * tolerance;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const glm::dvec3 p = positions[i];
    for (int k = 0; k < 3; ++k)
      if (!(std::abs(p[k] / tolerance) < 1e15))
        throw InputError("weld tolerance " + std::to_string(tolerance) + " is too small for coordinate " +
                         std::to_string(p[k]) + " of vertex " + std::to_string(i) + " (or it is not finite)");
    parent[i] = static_cast<std::uint32_t>(i);
    const glm::i64vec3 cell(static_cast<long long>(std::floor(p.x / tolerance)),
                            static_cast<long long>(std::floor(p.y / tolerance)),
                            static_cast<long long>(std::floor(p.z / tolerance)));
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find(cell + glm::i64vec3(dx, dy, dz));
          if (it == grid.end()) continue;
          for (std::uint32_t w : it->second) {
            const glm::dvec3 d = positions[w] - p;
            if (d.x * d.x + d.y * d.y + d.z * d.z > tolerance2) continue;
            const std::uint32_t a = find(w), b = find(static_cast<std::uint32_t>(i));
            if (a != b) parent[std::max(a, b)] = std::min(a, b);  // the root is the cluster's first vertex
          }
        }
    grid[cell].push_back(static_cast<std::uint32_t>(i));
  }
  std::vector<std::uint32_t> cluster_of_root(positions.size(), kUnreferencedVertex);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const std::uint32_t root = find(static_cast<std::uint32_t>(i));
    if (cluster_of_root[root] == kUnreferencedVertex) {
      cluster_of_root[root] = static_cast<std::uint32_t>(welded_positions.size());
      welded_positions.push_back(positions[root]);
    }
    map[i] = cluster_of_root[root];
  }
  return map;
}

void weld_loaded_mesh(LoadedMesh& lm, double tolerance) {
  std::vector<glm::dvec3> all;
  std::vector<std::size_t> first(lm.primitives.size(), 0);
  lm.raw_vertices = lm.raw_triangles = lm.dropped_triangles = 0;
  for (std::size_t p = 0; p < lm.primitives.size(); ++p) {
    first[p] = all.size();
    const PrimitiveInfo& info = lm.primitives[p];
    if (!info.used) continue;
    all.insert(all.end(), info.positions.begin(), info.positions.end());
    lm.raw_vertices += info.positions.size();
    lm.raw_triangles += info.triangles.size();
  }
  std::vector<glm::dvec3> welded;
  const std::vector<std::uint32_t> cluster = weld_positions(all, tolerance, welded);

  // Keep triangles with three distinct welded vertices; number the welded
  // vertices in order of first reference.
  std::vector<std::uint32_t> compact(welded.size(), kUnreferencedVertex);
  lm.mesh = Mesh{};
  lm.source = SourceMap{};
  lm.source.welded_of.resize(lm.primitives.size());
  for (std::size_t p = 0; p < lm.primitives.size(); ++p) {
    const PrimitiveInfo& info = lm.primitives[p];
    if (!info.used) continue;
    for (const glm::uvec3& t : info.triangles) {
      glm::uvec3 w;
      for (int k = 0; k < 3; ++k) w[k] = cluster[first[p] + t[k]];
      if (w.x == w.y || w.y == w.z || w.x == w.z) {
        ++lm.dropped_triangles;
        continue;
      }
      for (int k = 0; k < 3; ++k) {
        if (compact[w[k]] == kUnreferencedVertex) {
          compact[w[k]] = static_cast<std::uint32_t>(lm.mesh.positions.size());
          lm.mesh.positions.push_back(welded[w[k]]);
        }
        w[k] = compact[w[k]];
      }
      lm.mesh.triangles.push_back(w);
    }
  }
  lm.source.first_origin.assign(lm.mesh.positions.size(), SourceMap::Origin{});
  std::vector<char> seen(lm.mesh.positions.size(), 0);
  for (std::size_t p = 0; p < lm.primitives.size(); ++p) {
    const PrimitiveInfo& info = lm.primitives[p];
    if (!info.used) continue;
    std::vector<std::uint32_t>& map = lm.source.welded_of[p];
    map.resize(info.positions.size());
    // A vertex counts as referenced when its cluster is referenced by a kept
    // triangle (its own triangles may all have collapsed).
    for (std::size_t v = 0; v < info.positions.size(); ++v) {
      const std::uint32_t w = compact[cluster[first[p] + v]];
      map[v] = w;
      if (w != kUnreferencedVertex && !seen[w]) {
        seen[w] = 1;
        lm.source.first_origin[w] = {static_cast<std::uint32_t>(p), static_cast<std::uint32_t>(v)};
      }
    }
  }
}

Asset load_asset(const std::filesystem::path& path, const LoadOptions& options) {
  Asset asset;
  asset.path = path;
  const std::string ext = lower_extension(path);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError(path.string() + ": no such file");
  if (std::filesystem::is_directory(path, ec)) throw IoError(path.string() + ": is a directory");
  if (ext == ".gltf" || ext == ".glb") {
    const std::vector<std::uint8_t> bytes = read_file_bytes(path);
    // The content decides: a .gltf that is really a .glb (or the reverse) is read as what it is.
    const bool glb =
        bytes.size() >= 4 && bytes[0] == 'g' && bytes[1] == 'l' && bytes[2] == 'T' && bytes[3] == 'F';
    if (ext == ".glb" && !glb)
      throw InputError(path.string() + ": not a .glb (the file does not start with 'glTF')");
    asset.format = glb ? AssetFormat::glb : AssetFormat::gltf;
    try {
      gltf::read_gltf(asset, bytes);
    } catch (const nlohmann::json::exception& e) {
      // Defensive: every member the reader uses is type-checked first.
      throw InputError(path.string() + ": malformed glTF JSON: " + e.what());
    }
  } else if (ext == ".off" || ext == ".obj" || ext == ".ply") {
    asset.format = ext == ".off" ? AssetFormat::off : ext == ".obj" ? AssetFormat::obj : AssetFormat::ply;
    read_openmesh(asset);
  } else {
    throw InputError(path.string() + ": unknown file type '" + ext +
                     "' (need .gltf, .glb, .off, .obj or .ply)");
  }
  std::size_t triangles = 0;
  for (LoadedMesh& lm : asset.meshes) {
    weld_loaded_mesh(lm, options.weld_tolerance);
    triangles += lm.mesh.triangles.size();
  }
  if (options.require_triangles && triangles == 0) {
    std::string why;
    for (const LoadedMesh& lm : asset.meshes)
      for (std::size_t p = 0; p < lm.primitives.size(); ++p)
        if (!lm.primitives[p].used && why.empty())
          why = " (mesh " + std::to_string(lm.index) + " primitive " + std::to_string(p) + ": " +
                lm.primitives[p].skipped_reason + ")";
    if (asset.meshes.empty()) why = " (it has no meshes)";
    throw InputError(path.string() + ": no triangles to process" + why);
  }
  return asset;
}

const LoadedMesh& select_mesh(const Asset& asset, int mesh_index) {
  const std::string file = asset.path.string();
  if (mesh_index >= 0) {
    if (static_cast<std::size_t>(mesh_index) >= asset.meshes.size())
      throw InputError(file + ": mesh " + std::to_string(mesh_index) + " does not exist (the file has " +
                       std::to_string(asset.meshes.size()) + " meshes)");
    const LoadedMesh& lm = asset.meshes[mesh_index];
    if (lm.mesh.triangles.empty())
      throw InputError(file + ": mesh " + std::to_string(mesh_index) + " has no triangles");
    return lm;
  }
  std::vector<const LoadedMesh*> discs;
  std::string listing;
  for (const LoadedMesh& lm : asset.meshes) {
    const TopologyReport r = topology(lm.mesh);
    if (r.is_disc) discs.push_back(&lm);
    listing += "; mesh " + std::to_string(lm.index) + (lm.name.empty() ? "" : " \"" + lm.name + "\"") + ": " +
               describe(r);
  }
  if (discs.size() == 1) return *discs.front();
  throw TopologyError(
      file + ": " +
      (discs.empty() ? "no mesh is a disc" : std::to_string(discs.size()) + " meshes are discs") +
      ", pick one with a mesh index" + listing);
}

LoadedMesh load_mesh(const std::filesystem::path& path, int mesh_index, const LoadOptions& options) {
  const Asset asset = load_asset(path, options);
  return select_mesh(asset, mesh_index);
}

}  // namespace meshwave
