#include "gltf_io/asset.h"

#include <algorithm>
#include <cctype>
#include <span>

#include "gltf_io/read_gltf.h"
#include "gltf_io/read_off_obj_ply.h"
#include "host/common/errors.h"
#include "host/common/files.h"
#include "host/common/hash.h"
#include "host/common/progress.h"
#include "host/mesh/topology.h"
#include "host/mesh/weld.h"

namespace meshwave::io {
namespace {

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

}  // namespace

void weld_loaded_mesh(LoadedMesh& lm, double tolerance) {
  std::vector<glm::dvec3> all;
  std::vector<std::size_t> first(lm.primitives.size(), 0);
  lm.raw_vertices = lm.raw_triangles = lm.dropped_triangles = 0;
  std::size_t used = 0;
  const PrimitiveInfo* only = nullptr;
  for (const PrimitiveInfo& info : lm.primitives)
    if (info.used)
      ++used, only = &info, lm.raw_vertices += info.positions.size(),
              lm.raw_triangles += info.triangles.size();
  // One primitive (the common case) is welded in place; several are put end to end.
  if (used > 1) all.reserve(lm.raw_vertices);
  for (std::size_t p = 0; p < lm.primitives.size(); ++p) {
    first[p] = used > 1 ? all.size() : 0;
    const PrimitiveInfo& info = lm.primitives[p];
    if (info.used && used > 1) all.insert(all.end(), info.positions.begin(), info.positions.end());
  }
  std::vector<glm::dvec3> welded;
  const std::vector<std::uint32_t> cluster =
      weld_positions(used == 1 ? only->positions : all, tolerance, welded);

  // Keep triangles with three distinct welded vertices; number the welded
  // vertices in order of first reference.
  std::vector<std::uint32_t> compact(welded.size(), kUnreferencedVertex);
  lm.mesh = Mesh{};
  lm.mesh.positions.reserve(welded.size());
  lm.mesh.triangles.reserve(lm.raw_triangles);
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

namespace {

// Parses a .gltf or .glb held in memory into `asset` (path set).
void read_gltf_bytes(Asset& asset, std::span<const std::uint8_t> bytes) {
  const std::filesystem::path& path = asset.path;
  // The content decides: a .gltf that is really a .glb (or the reverse) is read as what it is.
  const bool glb =
      bytes.size() >= 4 && bytes[0] == 'g' && bytes[1] == 'l' && bytes[2] == 'T' && bytes[3] == 'F';
  if (lower_extension(path) == ".glb" && !glb)
    throw InputError(path.string() + ": not a .glb (the file does not start with 'glTF')");
  asset.format = glb ? AssetFormat::glb : AssetFormat::gltf;
  try {
    gltf::read_gltf(asset, bytes);
  } catch (const nlohmann::json::exception& e) {
    // Defensive: every member the reader uses is type-checked first.
    throw InputError(path.string() + ": malformed glTF JSON: " + e.what());
  }
}

// Welds every mesh and checks that the asset has triangles (when required).
void finish_asset(Asset& asset, const LoadOptions& options) {
  const std::filesystem::path& path = asset.path;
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
}

}  // namespace

Asset load_asset(const std::filesystem::path& path, const LoadOptions& options) {
  Asset asset;
  asset.path = path;
  const std::string ext = lower_extension(path);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError(path.string() + ": no such file");
  if (std::filesystem::is_directory(path, ec)) throw IoError(path.string() + ": is a directory");
  if (ext == ".gltf" || ext == ".glb") {
    trace("load: start");
    const std::vector<std::uint8_t> bytes = read_file_bytes(path);
    trace("load: read the file");
    if (options.hash_file) asset.file_hash = hash64(bytes);
    read_gltf_bytes(asset, bytes);
    trace("load: parsed");
  } else if (ext == ".off" || ext == ".obj" || ext == ".ply") {
    asset.format = ext == ".off" ? AssetFormat::off : ext == ".obj" ? AssetFormat::obj : AssetFormat::ply;
    read_off_obj_ply(asset);
  } else {
    throw InputError(path.string() + ": unknown file type '" + ext +
                     "' (need .gltf, .glb, .off, .obj or .ply)");
  }
  finish_asset(asset, options);
  trace("load: welded");
  return asset;
}

Asset load_gltf_bytes(std::span<const std::uint8_t> bytes, const std::filesystem::path& path,
                      const LoadOptions& options) {
  Asset asset;
  asset.path = path;
  const std::string ext = lower_extension(path);
  if (ext != ".gltf" && ext != ".glb")
    throw InputError(path.string() + ": load_gltf_bytes reads .gltf or .glb only (got '" + ext + "')");
  read_gltf_bytes(asset, bytes);
  finish_asset(asset, options);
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

}  // namespace meshwave::io
