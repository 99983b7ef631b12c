// meshwave's public C++ API (installed as <meshwave/meshwave.h>, linked as
// meshwave::meshwave from libmeshwave.so): load an asset, prepare an edit
// session for one of its meshes, move its proxy or filter its wavelet
// spectrum, and write the asset back with the new positions. It wraps what
// the `meshwave edit` and `meshwave filter` commands do (README "Library";
// docs/FILTERS.md for filters, docs/EDITS.md for proxy edits,
// docs/CLOSED_MESHES.md for closed and multi-part meshes), with the same
// defaults and the same one-line error messages.
//
// Vertex order: positions() and the results of edit() and filter() hold one
// position per vertex of the mesh's own vertex arrays, in their order (for
// glTF: every triangle primitive's POSITION accessor, primitives in order;
// for OFF/OBJ/PLY and for arrays: the file's or the arrays' vertices). The
// pipeline itself works on the welded mesh (vertices at the same position
// merged, gltf_io/asset.h); copies of one welded vertex get the same
// displacement, and a vertex no triangle uses keeps its position.
//
// Errors are the exceptions of <meshwave/errors.h>: InputError (bad file,
// index, array or option value), TopologyError, IoError, SolverError,
// UsageError (an option out of range), VulkanError. A session is not safe to
// use from two threads at once; distinct sessions are.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "meshwave/errors.h"
#include "meshwave/export.h"

namespace meshwave::api {

using Vec3 = std::array<double, 3>;
using Triangle = std::array<std::uint32_t, 3>;

// The library's version ("0.1.0").
MESHWAVE_API const char* version();

// What load_asset found in one mesh of a file.
struct MeshSummary {
  int index = 0;                    // glTF mesh index (0 for OFF/OBJ/PLY)
  std::string name;                 // glTF mesh name (the file stem for OFF/OBJ/PLY)
  std::size_t vertices = 0;         // raw vertices: the length of positions() of its session
  std::size_t triangles = 0;        // triangles of its triangle primitives
  std::size_t welded_vertices = 0;  // vertices after welding (what the pipeline works on)
};

// A parsed glTF (.gltf, .glb) or OFF/OBJ/PLY file. Cheap to copy (shared, immutable).
class MESHWAVE_API Asset {
 public:
  const std::filesystem::path& path() const;
  std::vector<MeshSummary> meshes() const;
  // The raw vertex positions of mesh `index` (InputError naming the file when
  // there is no such mesh).
  std::vector<Vec3> positions(int index) const;

  struct Impl;  // the parsed file (opaque)
  explicit Asset(std::shared_ptr<const Impl> impl);

 private:
  friend class EditSession;
  std::shared_ptr<const Impl> impl_;
};

// Reads and checks every mesh of `path` (gltf_io/asset.h: every reference,
// range and type is checked). Throws IoError / InputError naming the file,
// mesh, primitive and accessor.
MESHWAVE_API Asset load_asset(const std::filesystem::path& path);

// Writes a plain triangle mesh (the vertices in their order) as .glb, .gltf,
// .off, .obj or .ply. Throws InputError / UsageError / IoError.
MESHWAVE_API void write_mesh(const std::filesystem::path& path, const std::vector<Vec3>& vertices,
                             const std::vector<Triangle>& triangles);

// How a session is prepared (the options of `meshwave edit` and `filter` of the same names).
struct EditSessionOptions {
  // The asset's mesh to edit; -1: its only mesh with triangles (UsageError
  // listing them when there are several).
  int mesh = -1;
  // Sampling grid side N (N x N samples): a power of two in 64..4096.
  std::int64_t resolution = 256;
  // Sampling of the parameterization: regular, zhou, adaptive, adaptive-literal (docs/SAMPLING.md).
  std::string sampling = "adaptive";
  // Where sampling, transforms and synthesis run: gpu (Vulkan compute) or cpu (the double reference).
  std::string backend = "gpu";
  // Wavelet family of the session's synthesis: haar, db2, db3, db4, cdf97;
  // empty: cdf97 (docs/WAVELETS.md). A filter file's own "wavelet" is not
  // used (the CLI's session is built for one filter, a library session for any).
  std::string wavelet;
  // Proxy size; 0: 1% of the vertices (as `meshwave prepare`).
  std::int64_t proxy_vertices = 0;
  // How details move with the proxy: "world" (the paper's synthesis, in xyz)
  // or "local" (turned with the proxy's local frames: a rigid motion of the
  // proxy moves the mesh rigidly; docs/FILTERS.md "Frames").
  std::string frames = "world";
  // The transform a filter's gains on the mesh's own details act on:
  // "stationary" (the stationary Haar transform, which does not ring at
  // creases) or "decimated" (the wavelet family's DWT with cycle spinning;
  // docs/FILTERS.md "A lowpass that does not ring").
  std::string filter_transform = "stationary";
  // The tangent guard: a filter's change of a vertex keeps only its part
  // along the normal near the square's corners and sides (on parts not cut
  // to a disc, with the stationary filter transform); false keeps the whole
  // change everywhere (docs/FILTERS.md "The tangent guard").
  bool tangent_guard = true;
};

// The prepared pipeline of one mesh (host/pipeline/mesh_session.h: closed and
// multi-part meshes are cut to discs part by part): parameterization, proxy,
// sampling grid and the mesh's spectrum, computed once; each edit() or
// filter() then costs one synthesis.
class MESHWAVE_API EditSession {
 public:
  // A session for a mesh of `asset`. Throws InputError / TopologyError naming
  // the file and mesh.
  explicit EditSession(const Asset& asset, const EditSessionOptions& options = {});
  // A session for a mesh given as arrays (no file): `vertices` in any order,
  // `triangles` counter-clockwise indices into them. Errors name the array
  // and the index at fault; options.mesh must be -1 or 0.
  EditSession(const std::vector<Vec3>& vertices, const std::vector<Triangle>& triangles,
              const EditSessionOptions& options = {});
  ~EditSession();
  EditSession(EditSession&&) noexcept;
  EditSession& operator=(EditSession&&) noexcept;

  // The mesh's index in its asset (0 for arrays).
  int mesh_index() const;
  // How later edits move the details: "world" or "local"
  // (EditSessionOptions::frames). Throws UsageError naming the choices.
  void set_frames(const std::string& frames);
  std::string frames() const;
  // The mesh's own vertices, in their raw order.
  std::vector<Vec3> positions() const;
  // The (welded) proxy: its vertices, which edit() moves, and its triangles.
  std::vector<Vec3> proxy_positions() const;
  std::vector<Triangle> proxy_triangles() const;

  // New positions (raw order) for moved proxy positions (one per
  // proxy_positions()), through the filter: a preset (identity,
  // smooth-deformation[=K], enhance-details[=K], smooth-details[=K]) or the
  // path of a filter JSON file (docs/FILTERS.md). The filter's per-filter
  // work is kept for the next call with the same preset.
  std::vector<Vec3> edit(const std::vector<Vec3>& proxy_positions,
                         const std::string& filter = "smooth-deformation");
  // The filter applied to the mesh's own spectrum, with the proxy unmoved
  // (`meshwave filter`).
  std::vector<Vec3> filter(const std::string& filter);

  // Writes the asset with this mesh's positions replaced (one per raw
  // vertex; every other mesh and attribute kept, normals recomputed) to
  // `path`: .glb or .gltf for a glTF input, also .off/.obj/.ply for an
  // OFF/OBJ/PLY input or arrays. Copies of one welded vertex are written
  // with their mean displacement. A session from arrays writes `positions`
  // and its triangles as given, in their order.
  void save(const std::filesystem::path& path, const std::vector<Vec3>& positions) const;

  struct Impl;  // the session and its mesh (opaque)

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace meshwave::api
