#include "host/pipeline/mesh_session.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <future>
#include <glm/geometric.hpp>
#include <limits>
#include <mutex>
#include <numeric>
#include <optional>
#include <queue>
#include <unordered_map>

#include "host/common/enum_names.h"
#include "host/common/errors.h"
#include "host/common/memory.h"
#include "host/common/progress.h"
#include "host/common/timings.h"
#include "host/mesh/adjacency.h"

namespace meshwave::pipeline {
namespace {

double surface_area(const Mesh& mesh) {
  double area = 0;
  for (const glm::uvec3& t : mesh.triangles)
    area += 0.5 * glm::length(glm::cross(mesh.positions[t.y] - mesh.positions[t.x],
                                         mesh.positions[t.z] - mesh.positions[t.x]));
  return area;
}

uint32_t power_of_two_near(double n) {
  const double e = std::round(std::log2(std::max(n, 1.0)));
  return uint32_t(1) << int(std::clamp(e, 0.0, 30.0));
}

void add(EditTimings& sum, const EditTimings& t) {
  sum.gather += t.gather, sum.boundary += t.boundary, sum.analyse += t.analyse;
  sum.synthesize += t.synthesize, sum.inverse += t.inverse, sum.displace += t.displace;
  sum.repair += t.repair, sum.frames += t.frames, sum.host += t.host, sum.total += t.total;
}

// Appends part p's share of the welded proxy to `proxy`: an edited part's disc
// proxy with the seam copies merged, a part that follows its proxy as it is, a
// part not selected not at all. `to_welded` receives the welded proxy vertex of
// each of the part's proxy vertices (disc proxy vertices; a following part's own
// vertices), and `part_vertex` (one per new welded vertex) the part vertex it
// is, or kNoVertex for a vertex the cut inserted.
void append_part_proxy(const PreparedPart& p, Mesh& proxy, std::vector<uint32_t>& to_welded,
                       std::vector<uint32_t>& part_vertex) {
  const uint32_t offset = uint32_t(proxy.positions.size());
  to_welded.clear();
  if (p.action == PartAction::follows_proxy) {
    proxy.positions.insert(proxy.positions.end(), p.part.mesh.positions.begin(), p.part.mesh.positions.end());
    for (uint32_t v = 0; v < p.part.mesh.positions.size(); ++v)
      to_welded.push_back(offset + v), part_vertex.push_back(v);
    for (const glm::uvec3& t : p.part.mesh.triangles) proxy.triangles.push_back(t + glm::uvec3(offset));
    return;
  }
  if (p.action != PartAction::edited) return;
  std::unordered_map<uint32_t, uint32_t> welded_of_part_vertex;
  to_welded.resize(p.proxy.mesh.positions.size());
  for (uint32_t i = 0; i < p.proxy.mesh.positions.size(); ++i) {
    const uint32_t disc_vertex = p.proxy.original_vertex[i];
    const uint32_t v = p.cut.original_of[disc_vertex];
    if (v != kNoVertex) {
      auto [it, added] = welded_of_part_vertex.try_emplace(v, uint32_t(proxy.positions.size()));
      to_welded[i] = it->second;
      if (!added) continue;
    } else {
      to_welded[i] = uint32_t(proxy.positions.size());
    }
    proxy.positions.push_back(p.cut.disc.positions[disc_vertex]);
    part_vertex.push_back(v);
  }
  for (const glm::uvec3& t : p.proxy.mesh.triangles) {
    const glm::uvec3 w(to_welded[t.x], to_welded[t.y], to_welded[t.z]);
    if (w.x == w.y || w.y == w.z || w.x == w.z)
      throw Error("mesh session: internal: a proxy triangle joins two copies of one seam vertex");
    proxy.triangles.push_back(w);
  }
}

}  // namespace

const char* to_string(PartAction action) {
  static constexpr EnumName<PartAction> kNames[] = {{PartAction::edited, "edited"},
                                                    {PartAction::follows_proxy, "follows_proxy"},
                                                    {PartAction::not_selected, "not_selected"}};
  return name_of<PartAction>(kNames, action);
}

std::string part_stage(std::size_t part, std::string_view stage) {
  return indexed_stage("part", part) + "." + std::string(stage);
}

PreparedMesh cut_parts(const Mesh& mesh, uint32_t resolution, const MeshPartsOptions& options,
                       StageTimes* times) {
  PreparedMesh prepared;
  // The whole mesh's edge table, built for the manifold check and kept for the
  // cut when the mesh is its own only part.
  std::optional<MeshEdgeTable> edges;
  if (!options.manifold_known) {
    edges = mesh_edge_table(mesh);
    if (std::string problem = first_manifold_problem(mesh, *edges); !problem.empty())
      throw TopologyError(problem + " (the mesh must be manifold and consistently oriented to be cut)");
  }
  std::vector<MeshPart> parts;
  const bool whole_known = options.known_disc && options.known_disc(0, mesh);
  if (whole_known) {
    // Part 0 is the whole mesh (its triangles, in order), a disc: split_parts would return the
    // mesh itself (one part; a welded mesh references every vertex, numbered as split_parts does).
    parts.resize(1);
    parts[0].mesh = mesh;
    parts[0].vertex_of.resize(mesh.positions.size());
    std::iota(parts[0].vertex_of.begin(), parts[0].vertex_of.end(), 0u);
    parts[0].triangle_of.resize(mesh.triangles.size());
    std::iota(parts[0].triangle_of.begin(), parts[0].triangle_of.end(), 0u);
  } else {
    parts = split_parts(mesh);
  }
  // The kept table serves only a mesh that is its own only part (every vertex, index for index).
  const bool whole = parts.size() == 1 && parts[0].mesh.positions.size() == mesh.positions.size();
  if (!whole) edges.reset();
  if (parts.empty()) throw InputError("the mesh has no triangles");
  if (options.only_part >= int(parts.size()))
    throw InputError("--part " + std::to_string(options.only_part) + ": the mesh has " +
                     std::to_string(parts.size()) + " part(s), numbered from 0");
  double total_area = 0;
  std::vector<double> areas;
  for (const MeshPart& part : parts) areas.push_back(surface_area(part.mesh)), total_area += areas.back();
  Stopwatch watch;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    PreparedPart p;
    p.part = std::move(parts[k]);
    p.area = areas[k];
    if (options.only_part >= 0 && int(k) != options.only_part) {
      p.action = PartAction::not_selected;
      p.topology = topology(p.part.mesh);
      p.reason = "not selected (--part " + std::to_string(options.only_part) + ")";
    } else if (const std::size_t faces = p.part.mesh.triangles.size();
               faces < options.min_faces &&
               faces < ((p.topology = topology(p.part.mesh)).is_disc ? options.min_disc_faces
                                                                     : options.min_faces)) {
      p.action = PartAction::follows_proxy;
      p.reason = std::to_string(faces) + " triangles, fewer than " +
                 std::to_string(p.topology.is_disc ? options.min_disc_faces : options.min_faces) +
                 ": too small to filter, it is its own proxy (moves with its proxy vertices)";
    } else {
      CutOptions cut = options.cut;
      cut.manifold_checked = true;  // checked on the whole mesh above, naming its vertex indices
      StageTimes cut_times;
      if ((k == 0 && whole_known) || (options.known_disc && options.known_disc(k, p.part.mesh))) {
        Stopwatch disc_watch;
        p.cut.disc = p.part.mesh;
        p.cut.original_of.resize(p.part.mesh.positions.size());
        std::iota(p.cut.original_of.begin(), p.cut.original_of.end(), 0u);
        p.cut.genus = 0;
        p.cut.boundary_loops = 1;
        add_time(&cut_times, "cut", disc_watch.ms());
      } else {
        p.cut = edges ? cut_to_disc(p.part.mesh, *edges, cut, &cut_times)
                      : cut_to_disc(p.part.mesh, cut, &cut_times);
        edges.reset();
      }
      add_time(times, part_stage(k, "cut"), cut_times.ms("cut"));
      p.topology.genus = p.cut.genus;
      p.topology.boundary_loops = p.cut.boundary_loops;
      const double share = total_area > 0 ? p.area / total_area : 1.0;
      const uint32_t lowest = std::max<uint32_t>(64, options.min_resolution);
      p.resolution = std::clamp(power_of_two_near(resolution * std::sqrt(share)),
                                std::min(lowest, resolution), resolution);
    }
    const std::size_t faces = p.part.mesh.triangles.size();
    const bool editable =
        p.action == PartAction::edited ||
        (p.action == PartAction::not_selected &&
         (faces >= options.min_faces || (p.topology.is_disc && faces >= options.min_disc_faces)));
    if (editable) prepared.editable_vertices += p.part.mesh.positions.size();
    prepared.parts.push_back(std::move(p));
  }
  add_time(times, "cut", watch.ms());
  return prepared;
}

proxy::Options part_proxy_options(const PreparedMesh& prepared, std::size_t part,
                                  const proxy::Options& proxy) {
  const PreparedPart& p = prepared.parts.at(part);
  proxy::Options options = proxy;
  options.locked_vertices = p.cut.seam_copies;
  if (p.cut.was_cut) {
    const uint32_t part_vertices = uint32_t(p.part.mesh.positions.size());
    options.weld_of.resize(p.cut.original_of.size());
    for (uint32_t d = 0; d < p.cut.original_of.size(); ++d)
      options.weld_of[d] = p.cut.original_of[d] != kNoVertex ? p.cut.original_of[d] : part_vertices + d;
  }
  const uint32_t disc_vertices = uint32_t(p.cut.disc.positions.size());
  if (proxy.target_vertices == 0) {
    options.target_vertices = std::min<uint32_t>(
        disc_vertices, proxy::default_proxy_vertices(uint32_t(p.part.mesh.positions.size())) +
                           uint32_t(p.cut.seam_copies.size()));
  } else {
    // Shared out over every part large enough to edit, selected or not, so that a part's
    // proxy does not depend on --part (one prepare cache serves every --part).
    const double share =
        double(p.part.mesh.positions.size()) / double(std::max<std::size_t>(prepared.editable_vertices, 1));
    options.target_vertices = std::clamp<uint32_t>(uint32_t(std::llround(proxy.target_vertices * share)),
                                                   std::min(8u, disc_vertices), disc_vertices);
  }
  options.target_vertices = std::max<uint32_t>(options.target_vertices, 4);
  return options;
}

void parameterize_parts(PreparedMesh& prepared, const param::ParameterizeOptions& param,
                        const proxy::Options& proxy, StageTimes* times,
                        const std::function<void(std::size_t)>& parameterized) {
  if (proxy.target_vertices != 0 && prepared.editable_vertices > 0 &&
      (proxy.target_vertices < 4 || proxy.target_vertices > prepared.editable_vertices))
    throw InputError("--proxy-vertices " + std::to_string(proxy.target_vertices) +
                     " is out of range (a vertex count in [4, " + std::to_string(prepared.editable_vertices) +
                     "])");
  // --corners name welded mesh vertices: they belong to the part that holds all four.
  std::size_t corner_part = prepared.parts.size();
  std::array<uint32_t, 4> corners{};
  if (param.corners) {
    for (std::size_t k = 0; k < prepared.parts.size() && corner_part == prepared.parts.size(); ++k) {
      const std::vector<uint32_t>& of = prepared.parts[k].part.vertex_of;  // ascending
      bool all = true;
      for (int c = 0; c < 4 && all; ++c) {
        const auto it = std::lower_bound(of.begin(), of.end(), (*param.corners)[c]);
        all = it != of.end() && *it == (*param.corners)[c];
        if (all) corners[c] = uint32_t(it - of.begin());
      }
      if (all) corner_part = k;
    }
    if (corner_part == prepared.parts.size())
      throw InputError("--corners: the four vertices are not all in one part of the mesh");
    const PreparedPart& p = prepared.parts[corner_part];
    if (p.action != PartAction::edited)
      throw InputError("--corners: their part " + std::to_string(corner_part) + " is not edited (" +
                       p.reason + ")");
    if (p.cut.was_cut)
      throw InputError("--corners names boundary vertices of a disc; part " + std::to_string(corner_part) +
                       " is cut open automatically, so its corners are automatic");
  }
  for (std::size_t k = 0; k < prepared.parts.size(); ++k) {
    PreparedPart& p = prepared.parts[k];
    if (p.action != PartAction::edited) continue;
    progress("prepare", "parameterizing part " + std::to_string(k) + " (" +
                            std::to_string(p.cut.disc.positions.size()) + " V" +
                            (p.cut.was_cut ? ", cut open" : "") + ")");
    param::ParameterizeOptions part_param = param;
    part_param.corners.reset();
    if (k == corner_part) part_param.corners = corners;
    StageTimes part_times;
    Stopwatch watch;
    p.param = param::parameterize(p.cut.disc, part_param, &part_times);
    trace("prepare: parameterized");
    add_time(times, "parameterize", watch.ms());
    if (parameterized) parameterized(k);
    watch.reset();
    const proxy::Options options = part_proxy_options(prepared, k, proxy);
    p.proxy = proxy::build_proxy(p.cut.disc, p.param, options, &part_times);
    add_time(times, "proxy", watch.ms());
    add_time(times, part_stage(k, "parameterize"), part_times.ms("parameterize"));
    add_time(times, part_stage(k, "proxy"), part_times.ms("proxy"));
    progress("prepare",
             "part " + std::to_string(k) + ": " + std::to_string(p.part.mesh.positions.size()) +
                 " V, proxy of " + std::to_string(p.proxy.mesh.positions.size()) + " V" +
                 (p.cut.was_cut ? ", cut along " + std::to_string(p.cut.seam_edges) + " edges" : ""));
    if (p.proxy.mesh.positions.size() > std::size_t(options.target_vertices) + 4)
      progress("prepare", "warning: part " + std::to_string(k) + "'s proxy has " +
                              std::to_string(p.proxy.mesh.positions.size()) + " vertices, more than the " +
                              std::to_string(options.target_vertices) + " asked for: its " +
                              std::to_string(p.cut.seam_copies.size()) + " seam copies are all kept");
  }
}

// Per edited part: where the seam copies are and each disc vertex's blend.
struct MeshSession::SeamBlend {
  std::vector<uint32_t> copies;       // per part vertex: number of disc copies
  std::vector<uint32_t> nearest;      // per disc vertex: its nearest seam copy (kNoVertex: none within reach)
  std::vector<double> weight;         // per disc vertex: phi(s / w)
  std::vector<double> vertex_weight;  // per part vertex: the largest weight of its copies
  VertexAdjacency adjacency;          // of the welded part
};

MeshSession::MeshSession(const Mesh& mesh, PreparedMesh prepared, const SessionOptions& options,
                         const MeshPartsOptions& parts_options, StageTimes prepare_times)
    : mesh_(mesh),
      prepared_(std::move(prepared)),
      options_(options),
      parts_options_(parts_options),
      prepare_times_(std::move(prepare_times)) {
  options_.filter_transform = usable_filter_transform(options_);  // as each part's EditSession takes it
  const std::size_t parts = prepared_.parts.size();
  sessions_.resize(parts);
  part_proxy_to_welded_.resize(parts);
  blends_.resize(parts);
  for (std::size_t k = 0; k < parts; ++k) {
    const PreparedPart& p = prepared_.parts[k];
    std::vector<uint32_t> part_vertex;
    append_part_proxy(p, proxy_, part_proxy_to_welded_[k], part_vertex);
    for (uint32_t v : part_vertex) proxy_vertex_.push_back({uint32_t(k), v});
    if (p.action != PartAction::edited) continue;
    SessionOptions part_options = options_;
    part_options.sampling.resolution = p.resolution;
    // A part cut to a disc has the cut along the square's sides, inside the
    // surface, where the seam blend joins the two sides: the tangent guard
    // there raised the cut bunny's smooth-details=3 roughness x1.023 ->
    // x1.040 and the Duck's enhance-details=2 seam crease (docs/FILTERS.md
    // "The tangent guard"), so it acts on uncut parts only.
    if (p.cut.was_cut) part_options.tangent_guard.enabled = false;
    const std::string key = sampling::grid_key(part_options.sampling, part_options.backend);
    for (const sampling::GridSamples& kept : p.grids)
      if (kept.key == key) part_options.grid = std::make_shared<const sampling::GridSamples>(kept);
    if (parts > 1 || p.cut.was_cut)
      progress("prepare",
               "part " + std::to_string(k) + ": sampling at " + std::to_string(p.resolution) + "^2");
    trace("session: part options");
    sessions_[k] = std::make_unique<EditSession>(p.cut.disc, p.param, p.proxy, part_options);
    if (!sessions_[k]->grid_reused() && part_options.sampling.mode != sampling::SamplingMode::regular) {
      sampling::GridSamples kept =
          sampling::keep_grid(sessions_[k]->grid(), part_options.sampling, part_options.backend);
      kept.vertices = sessions_[k]->vertices_in_grid();
      prepared_.parts[k].grids.push_back(std::move(kept));
      grids_added_ = true;
    }
    if (!p.cut.was_cut) continue;
    // The seam blend: distances along the disc from the seam copies.
    auto blend = std::make_unique<SeamBlend>();
    blend->copies.assign(p.part.mesh.positions.size(), 0);
    for (uint32_t v : p.cut.original_of)
      if (v != kNoVertex) ++blend->copies[v];
    const Mesh& disc = p.cut.disc;
    const std::size_t n = disc.positions.size();
    const VertexAdjacency disc_adjacency = vertex_adjacency(disc);
    const double width = parts_options_.seam_blend_cells * std::sqrt(p.area) / double(p.resolution);
    std::vector<double> dist(n, std::numeric_limits<double>::infinity());
    blend->nearest.assign(n, kNoVertex);
    using Item = std::pair<double, uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    for (uint32_t c : p.cut.seam_copies) dist[c] = 0, blend->nearest[c] = c, queue.push({0.0, c});
    while (!queue.empty()) {
      auto [d, v] = queue.top();
      queue.pop();
      if (d > dist[v]) continue;
      for (uint32_t j = disc_adjacency.offsets[v]; j < disc_adjacency.offsets[v + 1]; ++j) {
        const uint32_t w = disc_adjacency.neighbours[j];
        const double e = d + glm::length(disc.positions[w] - disc.positions[v]);
        if (e < dist[w] && e < width) dist[w] = e, blend->nearest[w] = blend->nearest[v], queue.push({e, w});
      }
    }
    blend->weight.assign(n, 0.0);
    for (uint32_t v = 0; v < n; ++v)
      if (blend->nearest[v] != kNoVertex) {
        const double t = width > 0 ? std::min(dist[v] / width, 1.0) : (dist[v] > 0 ? 1.0 : 0.0);
        blend->weight[v] = (1 - t) * (1 - t) * (1 + 2 * t);
      }
    blend->vertex_weight.assign(p.part.mesh.positions.size(), 0.0);
    for (uint32_t v = 0; v < n; ++v)
      if (p.cut.original_of[v] != kNoVertex)
        blend->vertex_weight[p.cut.original_of[v]] =
            std::max(blend->vertex_weight[p.cut.original_of[v]], blend->weight[v]);
    blend->adjacency = vertex_adjacency(p.part.mesh);
    blends_[k] = std::move(blend);
  }
}

MeshSession::~MeshSession() = default;

void MeshSession::set_filter(const synth::Filter& filter) {
  for (auto& s : sessions_)
    if (s) s->set_filter(filter);
}

void MeshSession::set_edit_backend(Backend backend) {
  for (auto& s : sessions_)
    if (s) s->set_edit_backend(backend);
}

void MeshSession::set_frames(EditFrames frames) {
  options_.frames = frames;
  for (auto& s : sessions_)
    if (s) s->set_frames(frames);
}

uint32_t MeshSession::relaxation_iterations() const {
  uint32_t sum = 0;
  for (const auto& s : sessions_)
    if (s && !s->grid_reused()) sum += s->grid().iterations();
  return sum;
}

std::size_t MeshSession::grids_reused() const {
  std::size_t count = 0;
  for (const auto& s : sessions_) count += s && s->grid_reused();
  return count;
}

PrepareTimings MeshSession::prepare_timings() const {
  PrepareTimings sum;
  for (const auto& s : sessions_)
    if (s) {
      const PrepareTimings& t = s->prepare_timings();
      sum.parameterize += t.parameterize, sum.proxy += t.proxy, sum.sampling += t.sampling;
      sum.locate += t.locate, sum.analyse += t.analyse, sum.total += t.total;
    }
  return sum;
}

std::vector<glm::dvec3> MeshSession::edit(std::span<const glm::dvec3> proxy_positions,
                                          const synth::Filter& filter) {
  set_filter(filter);
  return edit(proxy_positions);
}

std::vector<glm::dvec3> MeshSession::edit(std::span<const glm::dvec3> proxy_positions) {
  if (proxy_positions.size() != proxy_.positions.size())
    throw InputError("edit: " + std::to_string(proxy_positions.size()) + " proxy positions for a proxy of " +
                     std::to_string(proxy_.positions.size()) + " vertices");
  for (std::size_t i = 0; i < proxy_positions.size(); ++i)
    if (!std::isfinite(proxy_positions[i].x) || !std::isfinite(proxy_positions[i].y) ||
        !std::isfinite(proxy_positions[i].z))
      throw InputError("edit: proxy vertex " + std::to_string(i) + " is not finite");
  report_ = {};
  std::vector<glm::dvec3> positions = mesh_.positions;
  for (std::size_t k = 0; k < prepared_.parts.size(); ++k) {
    const PreparedPart& p = prepared_.parts[k];
    if (p.action == PartAction::follows_proxy) {
      for (uint32_t v = 0; v < p.part.mesh.positions.size(); ++v)
        positions[p.part.vertex_of[v]] = proxy_positions[part_proxy_to_welded_[k][v]];
      continue;
    }
    if (p.action != PartAction::edited) continue;
    EditSession& session = *sessions_[k];
    const auto& to_welded = part_proxy_to_welded_[k];
    std::vector<glm::dvec3> disc_proxy(to_welded.size());
    for (std::size_t i = 0; i < to_welded.size(); ++i) disc_proxy[i] = proxy_positions[to_welded[i]];
    const std::vector<glm::dvec3> disc_out = session.edit(disc_proxy);
    add(report_.timings, session.last_timings());
    const FoldRepairReport& r = session.last_fold_repair();
    report_.fold_repair.turned_before += r.turned_before, report_.fold_repair.turned_after += r.turned_after;
    report_.fold_repair.vertices_moved += r.vertices_moved;
    report_.fold_repair.rounds = std::max(report_.fold_repair.rounds, r.rounds);

    Stopwatch watch;
    const Mesh& disc = p.cut.disc;
    std::vector<glm::dvec3> disp(disc.positions.size());
    for (std::size_t c = 0; c < disc.positions.size(); ++c) disp[c] = disc_out[c] - disc.positions[c];
    if (const SeamBlend* blend = blends_[k].get()) {
      // Mean over the copies, then the blend of each seam copy's gap into its side.
      std::vector<glm::dvec3> mean(p.part.mesh.positions.size(), glm::dvec3(0));
      for (std::size_t c = 0; c < disp.size(); ++c)
        if (p.cut.original_of[c] != kNoVertex) mean[p.cut.original_of[c]] += disp[c];
      for (std::size_t v = 0; v < mean.size(); ++v)
        if (blend->copies[v] > 0) mean[v] /= double(blend->copies[v]);
      std::vector<glm::dvec3> gap(disp.size(), glm::dvec3(0));
      for (uint32_t c : p.cut.seam_copies) {
        gap[c] = mean[p.cut.original_of[c]] - disp[c];
        report_.largest_seam_gap = std::max(report_.largest_seam_gap, glm::length(gap[c]));
      }
      for (std::size_t c = 0; c < disp.size(); ++c)
        if (blend->nearest[c] != kNoVertex) disp[c] += blend->weight[c] * gap[blend->nearest[c]];
      // Every copy of a seam vertex has weight 1 and now holds the mean; a
      // vertex's displacement is that of its copies (the first is taken, so
      // copies end bit for bit at one position).
    }
    std::vector<glm::dvec3> vertex_disp(p.part.mesh.positions.size(), glm::dvec3(0));
    std::vector<char> written(p.part.mesh.positions.size(), 0);
    for (std::size_t c = 0; c < disp.size(); ++c) {
      const uint32_t v = p.cut.original_of[c];
      if (v == kNoVertex || written[v]) continue;
      written[v] = 1;
      vertex_disp[v] = disp[c];
    }
    if (const SeamBlend* blend = blends_[k].get()) {
      const VertexAdjacency& adjacency = blend->adjacency;
      std::vector<uint32_t> band;
      for (uint32_t v = 0; v < vertex_disp.size(); ++v)
        if (blend->vertex_weight[v] > 0) band.push_back(v);
      std::vector<glm::dvec3> next(band.size());
      for (int round = 0; round < parts_options_.seam_smoothing; ++round) {
        for (std::size_t i = 0; i < band.size(); ++i) {
          const uint32_t v = band[i];
          glm::dvec3 mean(0);
          const uint32_t begin = adjacency.offsets[v], end = adjacency.offsets[v + 1];
          for (uint32_t j = begin; j < end; ++j) mean += vertex_disp[adjacency.neighbours[j]];
          mean /= double(std::max<uint32_t>(end - begin, 1));
          next[i] = vertex_disp[v] + blend->vertex_weight[v] * (mean - vertex_disp[v]);
        }
        for (std::size_t i = 0; i < band.size(); ++i) vertex_disp[band[i]] = next[i];
      }
    }
    for (uint32_t v = 0; v < vertex_disp.size(); ++v)
      if (written[v]) positions[p.part.vertex_of[v]] = p.part.mesh.positions[v] + vertex_disp[v];
    report_.seam_blend_ms += watch.ms();
  }
  return positions;
}

std::string parts_options_text(const MeshPartsOptions& options) {
  char text[160];
  std::snprintf(text, sizeof text, ";parts=min_faces:%u,%u,branch_reach:%.17g,max_branches:%d",
                options.min_faces, options.min_disc_faces, options.cut.branch_reach,
                options.cut.max_branches);
  return text;
}

PrepareCacheKey prepare_cache_key(const io::Asset& asset, const param::ParameterizeOptions& param,
                                  const proxy::Options& proxy, const MeshPartsOptions& parts) {
  return {hash_input(asset, -1), prepare_options_text(param, proxy) + parts_options_text(parts)};
}

namespace {

std::string mesh_name(const io::Asset& asset, const io::LoadedMesh& loaded) {
  return asset.path.string() + " mesh " + std::to_string(loaded.index);
}

PreparedMesh cut_mesh(const io::Asset& asset, const io::LoadedMesh& loaded, uint32_t resolution,
                      const MeshPartsOptions& parts, StageTimes* times) {
  try {
    return cut_parts(loaded.mesh, resolution, parts, times);
  } catch (const TopologyError& e) {
    throw TopologyError(mesh_name(asset, loaded) + ": " + e.what());
  } catch (const InputError& e) {
    throw InputError(mesh_name(asset, loaded) + ": " + e.what());
  }
}

}  // namespace

PreparedMesh prepare_mesh(const io::Asset& asset, const io::LoadedMesh& loaded,
                          const param::ParameterizeOptions& param, const proxy::Options& proxy,
                          const sampling::SamplingOptions& sampling, Backend backend,
                          const MeshPartsOptions& parts, StageTimes* times) {
  PreparedMesh prepared = cut_mesh(asset, loaded, sampling.resolution, parts, times);
  trace("prepare: cut");
  // Step 4 at prepare time, for each edited part: the relaxed grid, kept in the cache. It needs
  // the part's uv and disc only, so it runs on a thread of its own while the part's proxy is
  // built (issue 22: the proxy's last phase and its bookkeeping leave a core idle). The grid is
  // the same whichever finishes first: neither reads what the other writes.
  // The parts' grids share the GPU context (its command pool): one at a time.
  std::mutex device;
  const auto sample_part = [&prepared, &sampling, backend, &device](std::size_t k) {
    const std::lock_guard<std::mutex> lock(device);
    const PreparedPart& p = prepared.parts[k];
    sampling::SamplingOptions part_sampling = sampling;
    part_sampling.resolution = p.resolution;
    progress("prepare",
             "part " + std::to_string(k) + ": relaxing the " + std::to_string(p.resolution) + "^2 grid");
    const sampling::SampledSurface surface{p.param.uv, p.cut.disc.positions, p.cut.disc.triangles};
    const sampling::SamplingGrid grid = sampling::sample(surface, part_sampling, backend);
    trace("prepare: relaxed the grid");
    for (const auto& w : grid.warnings) progress("prepare", "sampling: " + w);
    sampling::GridSamples kept = sampling::keep_grid(grid, part_sampling, backend);
    trace("prepare: kept the grid");
    // The vertices' places in the grid as an edit from the cache would find them: in the grid
    // rebuilt from the kept (float) samples, on the same backend.
    const sampling::SamplingGrid rebuilt = sampling::grid_from_samples(surface, kept, part_sampling, backend);
    trace("prepare: rebuilt the grid from the kept samples");
    kept.vertices = sampling::locate(p.param.uv, rebuilt.uv, rebuilt.triangles(), backend);
    trace("prepare: located the vertices in the grid");
    return kept;
  };
  const bool keeps_grid = sampling.mode != sampling::SamplingMode::regular;
  // Declared after `prepared` and `device`: a future still running when an exception leaves is waited for
  // (std::async's future joins in its destructor) before `prepared` goes.
  std::vector<std::pair<std::size_t, std::future<sampling::GridSamples>>> grids;
  try {
    parameterize_parts(prepared, param, proxy, times, [&](std::size_t k) {
      if (keeps_grid) grids.emplace_back(k, std::async(std::launch::async, sample_part, k));
    });
    trace("prepare: parameterized and decimated");
  } catch (const TopologyError& e) {
    throw TopologyError(mesh_name(asset, loaded) + ": " + e.what());
  } catch (const InputError& e) {
    throw InputError(mesh_name(asset, loaded) + ": " + e.what());
  }
  for (auto& [k, grid] : grids) prepared.parts[k].grids.push_back(grid.get());
  trace("prepare: kept the grids");
  return prepared;
}

std::unique_ptr<MeshSession> open_mesh_session(const io::Asset& asset, const io::LoadedMesh& loaded,
                                               const std::filesystem::path* prep_dir,
                                               const SessionOptions& options, const MeshPartsOptions& parts) {
  StageTimes times;
  if (!prep_dir) {
    PreparedMesh prepared = cut_mesh(asset, loaded, options.sampling.resolution, parts, &times);
    try {
      parameterize_parts(prepared, options.param, options.proxy, &times);
    } catch (const TopologyError& e) {
      throw TopologyError(mesh_name(asset, loaded) + ": " + e.what());
    } catch (const InputError& e) {
      throw InputError(mesh_name(asset, loaded) + ": " + e.what());
    }
    return std::make_unique<MeshSession>(loaded.mesh, std::move(prepared), options, parts, std::move(times));
  } else {
    const std::filesystem::path file = *prep_dir / kPrepareCacheFile;
    const PrepareCacheKey key = prepare_cache_key(asset, options.param, options.proxy, parts);
    trace("session: hashed the input");
    const std::vector<PreparedEntry> entries = read_prepare_cache_entries(file, key);
    trace("session: read the cache");
    // The cache was made from this very input (its hash matched), which prepare checked.
    MeshPartsOptions known = parts;
    known.manifold_known = true;
    known.known_disc = [&](std::size_t part, const Mesh& part_mesh) {
      for (const PreparedEntry& e : entries)
        if (e.mesh_index == loaded.index && e.part == part) return prepared_for(e, part_mesh);
      return false;
    };
    PreparedMesh prepared = cut_mesh(asset, loaded, options.sampling.resolution, known, &times);
    trace("session: cut the mesh");
    for (std::size_t k = 0; k < prepared.parts.size(); ++k) {
      PreparedPart& p = prepared.parts[k];
      if (p.action != PartAction::edited) continue;
      const auto it = std::find_if(entries.begin(), entries.end(), [&](const PreparedEntry& e) {
        return e.mesh_index == loaded.index && e.part == k;
      });
      if (it == entries.end())
        throw InputError(
            file.string() + " has no preparation of mesh " + std::to_string(loaded.index) + " part " +
            std::to_string(k) +
            " (it was prepared with another --mesh or --part: re-run meshwave prepare without them, or "
            "with these)");
      PreparedData data = decode_prepared(*it, p.cut.disc, file.string());
      p.param = std::move(data.param);
      p.proxy = std::move(data.proxy);
      p.grids = it->grids;
    }
    progress("prepare", "read " + file.string());
    trace("session: decoded the cache");
    auto session = std::make_unique<MeshSession>(loaded.mesh, std::move(prepared), options, parts, times);
    trace("session: opened");
    if (session->grids_added()) {
      // Keep the new grids: the next edit at this resolution and sampling does not relax.
      std::vector<PreparedEntry> updated = entries;
      for (PreparedEntry& e : updated)
        if (e.mesh_index == loaded.index && e.part < session->prepared().parts.size())
          e.grids = session->prepared().parts[e.part].grids;
      write_prepare_cache_entries(file, key, updated);
      progress("prepare", "kept the relaxed grid in " + file.string());
    }
    return session;
  }
}

void write_mesh_preparations(const std::filesystem::path& file, const PrepareCacheKey& key,
                             const std::vector<std::pair<int, const PreparedMesh*>>& meshes) {
  std::vector<PreparedEntryRef> entries;
  for (const auto& [index, prepared] : meshes)
    for (std::size_t k = 0; k < prepared->parts.size(); ++k) {
      const PreparedPart& p = prepared->parts[k];
      if (p.action == PartAction::edited)
        entries.push_back({index, uint32_t(k), &p.cut.disc, &p.param, &p.proxy, &p.grids});
    }
  write_prepare_cache(file, key, entries);
}

Mesh welded_proxy(const PreparedMesh& prepared, std::vector<uint32_t>* mesh_vertex) {
  Mesh proxy;
  std::vector<uint32_t> vertex, to_welded, part_vertex;
  for (const PreparedPart& p : prepared.parts) {
    part_vertex.clear();
    append_part_proxy(p, proxy, to_welded, part_vertex);
    for (uint32_t v : part_vertex) vertex.push_back(v == kNoVertex ? kNoVertex : p.part.vertex_of[v]);
  }
  if (mesh_vertex) *mesh_vertex = std::move(vertex);
  return proxy;
}

std::size_t MeshSession::tangent_guarded_vertices() const {
  std::size_t total = 0;
  for (const auto& session : sessions_)
    if (session) total += session->tangent_guarded_vertices();
  return total;
}

}  // namespace meshwave::pipeline
