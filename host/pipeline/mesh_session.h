// Editing every mesh of a real asset, not only discs (docs/CLOSED_MESHES.md).
//
// A mesh is split into its connected parts (host/mesh/cut.h). Each part that
// is large enough is cut to a disc (a disc part is used as it is) and gets
// its own EditSession (paper §2 steps 1-7 on the disc) with a grid whose side
// follows its share of the surface area. A part with fewer than `min_faces`
// triangles (`min_disc_faces` for a disc: a quad, a 12-triangle box) is its
// own proxy: it follows its proxy vertices exactly and a filter leaves it as
// it is.
//
// The proxy a user edits is the welded one: the proxies of the cut discs with
// their seam copies merged back (the seam copies are locked in the
// decimation, so both sides of a seam keep the same vertices and the welded
// proxy closes up without a crack). An edit moves every copy of a welded
// proxy vertex alike.
//
// Back to the original topology: every copy of an input vertex gets the mean
// displacement of its copies, so copies end at one position, bit for bit, and
// the result is watertight. The two sides of a seam are filtered separately
// (each at a border of the square), so their displacements differ a little
// near it; the difference r_c = mean - d_c at each seam copy is blended into
// its side, r_c * phi(s / w) with s the distance along the surface to the
// nearest seam copy, phi the smooth step (1 - t)^2 (1 + 2t) and w a few grid
// cells, so the surface neither cracks nor steps along the seam. Since
// r_A = -r_B on the two sides, the blend adds no kink across the seam.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gltf_io/asset.h"
#include "host/common/timings.h"
#include "host/mesh/cut.h"
#include "host/mesh/mesh.h"
#include "host/pipeline/prepare_cache.h"
#include "host/pipeline/session.h"

namespace meshwave::pipeline {

struct MeshPartsOptions {
  CutOptions cut{};              // where non-disc parts are cut
  uint32_t min_faces = 16;       // parts to cut with fewer triangles follow their proxy (themselves)
  uint32_t min_disc_faces = 8;   // the same for discs (a quad follows; a 12-triangle disc is edited)
  uint32_t min_resolution = 64;  // the smallest grid side a part gets (a power of two >= 64)
  // Width of the seam blend, in grid cells of the part's grid (its sample
  // spacing on the surface, sqrt(area) / N).
  double seam_blend_cells = 6.0;
  // Rounds of Laplacian smoothing of the displacement across the seam, on the
  // welded part, each vertex weighted by its blend weight (0: none). The two
  // sides' displacements differ in slope at the seam (each side sees the
  // square's border), which creases the surface there; this removes it.
  int seam_smoothing = 8;
  // Only this part is edited (-1: every part); the others stay as they are
  // and have no proxy vertices.
  int only_part = -1;
  // The mesh is known to be manifold and consistently oriented: a prepare cache made from this
  // very input (its content hash matched) says so, since prepare checked it. cut_parts then
  // skips that check (an edge table and a fan count over the whole mesh). Changes no result.
  bool manifold_known = false;
  // Says whether part k (its mesh as split_parts made it) is known to be a disc as it is: a
  // prepare cache made from this very input holds its preparation for its own triangles
  // (prepared_for), so prepare found it a disc and did not cut it. cut_parts then takes such
  // a part as its disc without the edge table and the loop count. cut_parts first asks about
  // part 0 with the whole mesh: true means the whole mesh is that part (every vertex and
  // triangle, in order; prepared_for's counts and triangle hash say so), and the mesh is not
  // split. The hook must answer from the mesh it is given, not from k alone. Unset: nothing
  // is known. Changes no result.
  std::function<bool(std::size_t part, const Mesh& part_mesh)> known_disc;
};

enum class PartAction {
  edited,         // cut if needed, parameterized, sampled, filtered and edited
  follows_proxy,  // too small to filter: the part is its own proxy
  not_selected,   // left as it is (MeshPartsOptions::only_part)
};
const char* to_string(PartAction action);

struct PreparedPart {
  MeshPart part;  // the part's vertices and triangles, and where they are in the mesh
  PartAction action = PartAction::edited;
  std::string reason;                        // why it is not edited (empty when edited)
  double area = 0;                           // surface area
  uint32_t resolution = 0;                   // grid side N of its session (edited parts)
  DiscCut cut;                               // edited parts: the disc (the part itself when it was one)
  param::Parameterization param;             // edited parts: of cut.disc
  proxy::Proxy proxy;                        // edited parts: of cut.disc, seam copies locked
  std::vector<sampling::GridSamples> grids;  // edited parts: relaxed grids kept (the prepare cache)
  TopologyReport topology;  // of the part (edited parts: genus and boundary_loops only, from the cut)
};

struct PreparedMesh {
  std::vector<PreparedPart> parts;
  // Vertices of the parts large enough to edit (MeshPartsOptions::min_faces),
  // selected or not: a requested proxy size is shared out over these.
  std::size_t editable_vertices = 0;
};

// The StageTimes name of part k's `stage`: part_stage(2, "cut") = "part[2].cut".
std::string part_stage(std::size_t part, std::string_view stage);

// Splits `mesh` into parts, picks each part's action and grid side (from the
// requested `resolution`), and cuts the edited ones to discs. Throws
// TopologyError naming the first non-manifold edge or vertex, or the first
// inconsistently oriented edge (with the mesh's vertex indices). With `times`,
// adds the wall time of all of it to stage "cut" and that of cutting part k to
// part_stage(k, "cut").
PreparedMesh cut_parts(const Mesh& mesh, uint32_t resolution, const MeshPartsOptions& options = {},
                       StageTimes* times = nullptr);

// The proxy options of one edited part: the seam copies locked, and a
// requested proxy size shared out by the parts' vertex counts.
proxy::Options part_proxy_options(const PreparedMesh& prepared, std::size_t part,
                                  const proxy::Options& proxy);

// Steps 1-2 of every edited part (parameterization and proxy of its disc). With `times`,
// adds their wall times to stages "parameterize" and "proxy" (all parts) and
// part_stage(k, "parameterize"), part_stage(k, "proxy") (part k). `parameterized`, when set,
// is called with k once part k's parameterization is in place and before its proxy is built
// (prepare_mesh starts the part's grid there, on another thread: the grid needs the uv only).
void parameterize_parts(PreparedMesh& prepared, const param::ParameterizeOptions& param,
                        const proxy::Options& proxy, StageTimes* times = nullptr,
                        const std::function<void(std::size_t)>& parameterized = {});

// Milliseconds of the last edit summed over the parts' sessions.
struct MeshEditReport {
  EditTimings timings;           // summed over parts
  FoldRepairReport fold_repair;  // summed over parts
  double seam_blend_ms = 0;      // folding copies back and blending
  double largest_seam_gap = 0;   // largest |d_c - d_mean| over seam copies before the blend
};

class MeshSession {
 public:
  // Builds one EditSession per edited part (sampling and f_M, step 4-5).
  // `prepare_times`: the times of making `prepared` (cut_parts, parameterize_parts), for the
  // report.
  MeshSession(const Mesh& mesh, PreparedMesh prepared, const SessionOptions& options,
              const MeshPartsOptions& parts_options = {}, StageTimes prepare_times = {});
  ~MeshSession();
  MeshSession(const MeshSession&) = delete;
  MeshSession& operator=(const MeshSession&) = delete;

  // The welded proxy of every part, parts in order; its vertex i is proxy_vertex(i).
  const Mesh& proxy() const { return proxy_; }
  // Per welded proxy vertex: the part and, within it, the part vertex it is
  // (or kNoVertex for a vertex the cut inserted).
  struct ProxyVertex {
    uint32_t part = 0;
    uint32_t part_vertex = kNoVertex;
  };
  const std::vector<ProxyVertex>& proxy_vertices() const { return proxy_vertex_; }

  void set_filter(const synth::Filter& filter);
  // New positions of every vertex of the mesh for welded proxy positions
  // (one per proxy().positions). Throws InputError on a wrong count.
  std::vector<glm::dvec3> edit(std::span<const glm::dvec3> proxy_positions);
  std::vector<glm::dvec3> edit(std::span<const glm::dvec3> proxy_positions, const synth::Filter& filter);

  void set_edit_backend(Backend backend);
  // How later edits move the details, in every part (SessionOptions::frames).
  void set_frames(EditFrames frames);
  const Mesh& mesh() const { return mesh_; }
  const PreparedMesh& prepared() const { return prepared_; }
  // The session of part k (null when the part is not edited).
  const EditSession* part_session(std::size_t k) const { return sessions_[k].get(); }
  // Vertices the tangent guard turned for the current filter, over every part
  // (0 on parts cut to a disc, where it is off).
  std::size_t tangent_guarded_vertices() const;
  const MeshEditReport& last_report() const { return report_; }
  const SessionOptions& options() const { return options_; }
  // Sum of the parts' prepare timings.
  PrepareTimings prepare_timings() const;
  // The times of making prepared() (stages of cut_parts and parameterize_parts; those not
  // run here, such as the parameterization read from a prepare cache, are 0).
  const StageTimes& prepare_times() const { return prepare_times_; }
  // Relaxation steps run to build the sessions (0 when every grid came from
  // PreparedPart::grids), and how many parts' grids were reused.
  uint32_t relaxation_iterations() const;
  std::size_t grids_reused() const;
  // True when some part relaxed a grid that PreparedPart::grids did not have
  // (it is added there, for the cache).
  bool grids_added() const { return grids_added_; }

 private:
  struct SeamBlend;  // per edited part: the seam copies and each disc vertex's nearest one
  Mesh mesh_;
  PreparedMesh prepared_;
  SessionOptions options_;
  MeshPartsOptions parts_options_;
  std::vector<std::unique_ptr<EditSession>> sessions_;  // per part
  // Per part: the welded proxy vertex of each of its proxy vertices (an edited
  // part's disc proxy vertices, a following part's own vertices).
  std::vector<std::vector<uint32_t>> part_proxy_to_welded_;
  std::vector<std::unique_ptr<SeamBlend>> blends_;
  Mesh proxy_;
  std::vector<ProxyVertex> proxy_vertex_;
  MeshEditReport report_;
  StageTimes prepare_times_;
  bool grids_added_ = false;
};

// The canonical text of the part options that change a preparation (for the cache key).
std::string parts_options_text(const MeshPartsOptions& options);

// The key of a prepare cache for `asset` (every mesh; entries carry their mesh index).
PrepareCacheKey prepare_cache_key(const io::Asset& asset, const param::ParameterizeOptions& param,
                                  const proxy::Options& proxy, const MeshPartsOptions& parts);

// Steps 1-2 of mesh `loaded` (its parts cut; parameterization and proxy
// computed, or read from prep_dir/prepare.cache when prep_dir is given) and
// the session over them. Errors name the file and mesh.
std::unique_ptr<MeshSession> open_mesh_session(const io::Asset& asset, const io::LoadedMesh& loaded,
                                               const std::filesystem::path* prep_dir,
                                               const SessionOptions& options,
                                               const MeshPartsOptions& parts = {});

// Cuts and prepares mesh `loaded`, and relaxes each edited part's grid with
// `sampling` on `backend` (its resolution each part's share; none for regular
// sampling): what `meshwave prepare` writes. With `times`, the stages of cut_parts and
// parameterize_parts.
PreparedMesh prepare_mesh(const io::Asset& asset, const io::LoadedMesh& loaded,
                          const param::ParameterizeOptions& param, const proxy::Options& proxy,
                          const sampling::SamplingOptions& sampling, Backend backend,
                          const MeshPartsOptions& parts = {}, StageTimes* times = nullptr);

// Writes the prepare cache of several meshes' preparations (mesh index, preparation).
void write_mesh_preparations(const std::filesystem::path& file, const PrepareCacheKey& key,
                             const std::vector<std::pair<int, const PreparedMesh*>>& meshes);

// The welded proxy of a preparation, without building sessions (for proxy.glb):
// positions, triangles and per proxy vertex the mesh vertex it is (kNoVertex
// for a vertex the cut inserted).
Mesh welded_proxy(const PreparedMesh& prepared, std::vector<uint32_t>* mesh_vertex = nullptr);

}  // namespace meshwave::pipeline
