// The public API (include/meshwave/meshwave.h) over the pipeline: the same
// calls `meshwave edit` and `meshwave filter` make (tools/edit_common.h,
// tools/cmd_edit.cpp, tools/cmd_filter.cpp), with the same defaults, plus the
// mapping between the welded mesh the pipeline works on and the mesh's raw
// vertex order (the one gltf_io/write.h writes back).
#include "meshwave/meshwave.h"

#include <cmath>
#include <glm/vec3.hpp>
#include <utility>

#include "gltf_io/asset.h"
#include "gltf_io/write.h"
#include "gltf_io/write_back.h"
#include "host/common/backend.h"
#include "host/common/errors.h"
#include "host/common/files.h"
#include "host/pipeline/filter_source.h"
#include "host/pipeline/mesh_session.h"
#include "host/pipeline/option_names.h"
#include "host/pipeline/resolution.h"
#include "host/pipeline/session.h"
#include "host/sampling/sample.h"
#include "host/synth/filter.h"
#include "host/synth/synthesize.h"
#include "host/wavelet/dwt.h"

#ifndef MESHWAVE_VERSION
#define MESHWAVE_VERSION "unknown"
#endif

namespace meshwave::api {

struct Asset::Impl {
  io::Asset asset;
};

struct EditSession::Impl {
  std::shared_ptr<const Asset::Impl> asset;  // keeps `loaded` alive
  const io::LoadedMesh* loaded = nullptr;
  bool from_arrays = false;
  std::vector<Triangle> array_triangles;  // arrays: written by save() as given
  std::unique_ptr<pipeline::MeshSession> session;
  std::string filter_spec;  // the preset or file the session's filter was set from (empty: none yet)
  std::string filter_text;  // that file's content when it was read (empty for a preset)
};

namespace {

// What messages call a mesh given as arrays (the file name of a loaded one).
constexpr const char* kArraysName = "arrays";

std::vector<Vec3> to_api(const std::vector<glm::dvec3>& points) {
  std::vector<Vec3> out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) out[i] = {points[i].x, points[i].y, points[i].z};
  return out;
}

// `points` as glm vectors; InputError "<what>[i] is not finite" on NaN or Inf.
std::vector<glm::dvec3> to_glm(const std::vector<Vec3>& points, const std::string& what) {
  std::vector<glm::dvec3> out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw InputError(what + "[" + std::to_string(i) + "] is not finite (NaN or Inf)");
    out[i] = {p[0], p[1], p[2]};
  }
  return out;
}

// The mesh's raw vertices: every used primitive's POSITION values, in order.
std::vector<glm::dvec3> raw_positions(const io::LoadedMesh& lm) {
  std::vector<glm::dvec3> raw;
  raw.reserve(lm.raw_vertices);
  for (const io::PrimitiveInfo& info : lm.primitives)
    if (info.used) raw.insert(raw.end(), info.positions.begin(), info.positions.end());
  return raw;
}

// New welded positions -> one per raw vertex, as gltf_io/write.h writes them
// (x + (new - old), exactly `new` where x is the welded position; a vertex no
// triangle uses keeps its position).
std::vector<Vec3> raw_from_welded(const io::LoadedMesh& lm, const std::vector<glm::dvec3>& welded) {
  std::vector<Vec3> raw;
  raw.reserve(lm.raw_vertices);
  for (std::size_t p = 0; p < lm.primitives.size(); ++p)
    if (lm.primitives[p].used)
      for (const glm::dvec3& y : io::moved_primitive_positions(lm, p, welded)) raw.push_back({y.x, y.y, y.z});
  return raw;
}

// Raw positions -> welded: each welded vertex moves by the mean displacement
// of its copies (exactly the copies' position when they all agree, so
// raw_from_welded's output comes back bit for bit).
std::vector<glm::dvec3> welded_from_raw(const io::LoadedMesh& lm, const std::vector<glm::dvec3>& raw) {
  const std::size_t n = lm.mesh.positions.size();
  std::vector<glm::dvec3> sum(n, glm::dvec3(0.0)), first(n, glm::dvec3(0.0));
  std::vector<std::uint32_t> count(n, 0);
  std::vector<char> agree(n, 1);
  std::size_t k = 0;
  for (std::size_t p = 0; p < lm.primitives.size(); ++p) {
    const io::PrimitiveInfo& info = lm.primitives[p];
    if (!info.used) continue;
    for (std::size_t v = 0; v < info.positions.size(); ++v, ++k) {
      const std::uint32_t w = lm.source.welded_of[p][v];
      if (w == io::kUnreferencedVertex) continue;
      if (count[w] == 0)
        first[w] = raw[k];
      else if (raw[k] != first[w])
        agree[w] = 0;
      sum[w] += raw[k] - info.positions[v];
      ++count[w];
    }
  }
  std::vector<glm::dvec3> welded(n);
  for (std::size_t w = 0; w < n; ++w) {
    const io::SourceMap::Origin o = lm.source.first_origin[w];
    const glm::dvec3 x = lm.primitives[o.primitive].positions[o.vertex];
    const glm::dvec3 old = lm.mesh.positions[w];
    if (count[w] == 0)
      welded[w] = old;
    else if (agree[w] && x == old)
      welded[w] = first[w];
    else
      welded[w] = old + sum[w] / double(count[w]);
  }
  return welded;
}

// A triangle of the arrays: every index a vertex.
void check_triangle(const Triangle& t, std::size_t f, std::size_t vertices) {
  for (int c = 0; c < 3; ++c)
    if (t[c] >= vertices)
      throw InputError("triangles[" + std::to_string(f) + "] references vertex " + std::to_string(t[c]) +
                       ", but there are " + std::to_string(vertices) + " vertices");
}

// Vertices and triangles as a one-mesh asset ("arrays", read like an OFF
// file): every index checked, then welded as a file's mesh is.
io::Asset asset_from_arrays(const std::vector<Vec3>& vertices, const std::vector<Triangle>& triangles) {
  if (vertices.empty()) throw InputError("vertices: the array is empty");
  if (triangles.empty()) throw InputError("triangles: the array is empty");
  if (vertices.size() > 0xfffffff0ull)
    throw InputError("vertices: " + std::to_string(vertices.size()) +
                     " vertices is more than 32-bit indices hold");
  io::PrimitiveInfo info;
  info.mode = 4;
  info.used = true;
  info.positions = to_glm(vertices, "vertices");
  info.triangles.reserve(triangles.size());
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    const Triangle& t = triangles[f];
    check_triangle(t, f, vertices.size());
    info.triangles.push_back({t[0], t[1], t[2]});
  }
  info.vertex_count = info.positions.size();
  info.triangle_count = info.triangles.size();
  io::LoadedMesh lm;
  lm.index = 0;
  lm.name = "meshwave";
  lm.instances.push_back(glm::dmat4(1.0));
  lm.primitives.push_back(std::move(info));
  io::weld_loaded_mesh(lm, 0.0);
  if (lm.mesh.triangles.empty())
    throw InputError("triangles: every triangle has fewer than three distinct vertices");
  io::Asset asset;
  asset.path = kArraysName;
  asset.format = io::AssetFormat::off;
  asset.meshes.push_back(std::move(lm));
  return asset;
}

// Writes vertices and triangles as given (a one-mesh OFF-like asset whose
// mesh is not welded, so the file keeps their order).
void write_arrays(const std::filesystem::path& path, const std::vector<glm::dvec3>& vertices,
                  const std::vector<Triangle>& triangles) {
  io::Asset asset;
  asset.path = kArraysName;
  asset.format = io::AssetFormat::off;
  io::LoadedMesh lm;
  lm.name = "meshwave";
  lm.mesh.positions = vertices;
  lm.mesh.triangles.reserve(triangles.size());
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    const Triangle& t = triangles[f];
    check_triangle(t, f, vertices.size());
    lm.mesh.triangles.push_back({t[0], t[1], t[2]});
  }
  asset.meshes.push_back(std::move(lm));
  io::write_asset(asset, 0, vertices, path);
}

// The session options `meshwave edit` / `filter` build from the same option
// values (tools/edit_common.h session_options_from), the others at their
// defaults.
pipeline::SessionOptions session_options(const EditSessionOptions& o) {
  pipeline::SessionOptions options;
  options.backend = pipeline::parse_backend(o.backend);
  options.sampling.mode = pipeline::parse_sampling_mode(o.sampling);
  options.sampling.resolution = pipeline::checked_resolution(o.resolution, "resolution");
  pipeline::check_resolution_memory(options.sampling.resolution, pipeline::kSessionBytesPerSample,
                                    "resolution");
  options.wavelet = o.wavelet.empty() ? synth::kDefaultWavelet : o.wavelet;
  pipeline::parse_family(options.wavelet);  // a clear error naming the families, before preparing
  if (o.proxy_vertices != 0 && (o.proxy_vertices < 4 || o.proxy_vertices > 0xffffffffll))
    throw UsageError("proxy_vertices " + std::to_string(o.proxy_vertices) +
                     " is out of range (a vertex count >= 4, or 0 for 1% of the vertices)");
  options.proxy.target_vertices = static_cast<std::uint32_t>(o.proxy_vertices);
  options.frames = pipeline::parse_edit_frames(o.frames);
  options.filter_transform = pipeline::parse_filter_transform(o.filter_transform);
  options.tangent_guard.enabled = o.tangent_guard;
  return options;
}

// The mesh a session edits: options.mesh, or the asset's only mesh with triangles.
const io::LoadedMesh& session_mesh(const io::Asset& asset, int mesh) {
  if (mesh >= 0) return io::select_mesh(asset, mesh);
  if (mesh != -1)
    throw UsageError("mesh " + std::to_string(mesh) +
                     ": expected a mesh index >= 0 (or none: the only mesh with triangles)");
  std::vector<const io::LoadedMesh*> with_triangles;
  std::string listing;
  for (const io::LoadedMesh& lm : asset.meshes)
    if (!lm.mesh.triangles.empty()) {
      with_triangles.push_back(&lm);
      listing += (listing.empty() ? "" : ", ") + std::to_string(lm.index) +
                 (lm.name.empty() ? "" : " \"" + lm.name + "\"");
    }
  if (with_triangles.empty()) throw InputError(asset.path.string() + ": no mesh has triangles");
  if (with_triangles.size() > 1)
    throw UsageError(asset.path.string() + ": " + std::to_string(with_triangles.size()) +
                     " meshes have triangles (" + listing + "); pick one with a mesh index");
  return *with_triangles.front();
}

std::unique_ptr<EditSession::Impl> open(std::shared_ptr<const Asset::Impl> asset, const EditSessionOptions& o,
                                        bool from_arrays) {
  // Everything that can be checked before the long work is checked first.
  const pipeline::SessionOptions options = session_options(o);
  auto impl = std::make_unique<EditSession::Impl>();
  impl->asset = std::move(asset);
  impl->from_arrays = from_arrays;
  impl->loaded = &session_mesh(impl->asset->asset, o.mesh);
  impl->session = pipeline::open_mesh_session(impl->asset->asset, *impl->loaded, nullptr, options);
  return impl;
}

}  // namespace

const char* version() {
  return MESHWAVE_VERSION;
}

// ---- Asset ---------------------------------------------------------------------

Asset::Asset(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

const std::filesystem::path& Asset::path() const {
  return impl_->asset.path;
}

std::vector<MeshSummary> Asset::meshes() const {
  std::vector<MeshSummary> out;
  for (const io::LoadedMesh& lm : impl_->asset.meshes)
    out.push_back({lm.index, lm.name, lm.raw_vertices, lm.raw_triangles, lm.mesh.positions.size()});
  return out;
}

std::vector<Vec3> Asset::positions(int index) const {
  const io::Asset& asset = impl_->asset;
  if (index < 0 || static_cast<std::size_t>(index) >= asset.meshes.size())
    throw InputError(asset.path.string() + ": mesh " + std::to_string(index) +
                     " does not exist (the file has " + std::to_string(asset.meshes.size()) + " meshes)");
  return to_api(raw_positions(asset.meshes[index]));
}

Asset load_asset(const std::filesystem::path& path) {
  auto impl = std::make_shared<Asset::Impl>();
  impl->asset = io::load_asset(path);
  return Asset(std::move(impl));
}

void write_mesh(const std::filesystem::path& path, const std::vector<Vec3>& vertices,
                const std::vector<Triangle>& triangles) {
  if (vertices.empty()) throw InputError("vertices: the array is empty");
  if (triangles.empty()) throw InputError("triangles: the array is empty");
  write_arrays(path, to_glm(vertices, "vertices"), triangles);
}

// ---- EditSession ---------------------------------------------------------------

EditSession::EditSession(const Asset& asset, const EditSessionOptions& options)
    : impl_(open(asset.impl_, options, false)) {}

EditSession::EditSession(const std::vector<Vec3>& vertices, const std::vector<Triangle>& triangles,
                         const EditSessionOptions& options) {
  if (options.mesh != -1 && options.mesh != 0)
    throw UsageError("mesh " + std::to_string(options.mesh) + ": a mesh given as arrays is mesh 0");
  auto asset = std::make_shared<Asset::Impl>();
  asset->asset = asset_from_arrays(vertices, triangles);
  impl_ = open(std::move(asset), options, true);
  impl_->array_triangles = triangles;
}

EditSession::~EditSession() = default;
EditSession::EditSession(EditSession&&) noexcept = default;
EditSession& EditSession::operator=(EditSession&&) noexcept = default;

int EditSession::mesh_index() const {
  return impl_->loaded->index;
}

void EditSession::set_frames(const std::string& frames) {
  impl_->session->set_frames(pipeline::parse_edit_frames(frames));
}

std::string EditSession::frames() const {
  return pipeline::to_string(impl_->session->options().frames);
}

std::vector<Vec3> EditSession::positions() const {
  return to_api(raw_positions(*impl_->loaded));
}

std::vector<Vec3> EditSession::proxy_positions() const {
  return to_api(impl_->session->proxy().positions);
}

std::vector<Triangle> EditSession::proxy_triangles() const {
  std::vector<Triangle> out;
  for (const glm::uvec3& t : impl_->session->proxy().triangles) out.push_back({t.x, t.y, t.z});
  return out;
}

std::vector<Vec3> EditSession::edit(const std::vector<Vec3>& proxy_positions, const std::string& filter) {
  const std::size_t expected = impl_->session->proxy().positions.size();
  if (proxy_positions.size() != expected)
    throw InputError("proxy_positions: " + std::to_string(proxy_positions.size()) + " positions for the " +
                     std::to_string(expected) + " vertices of the proxy");
  const std::vector<glm::dvec3> moved = to_glm(proxy_positions, "proxy_positions");
  // The per-filter work (the offset of g_M) is kept for the next call with
  // the same preset, or the same filter file with the same content (a file is
  // read again each time: it may have changed).
  std::error_code ec;
  std::string text;
  const bool is_file = !synth::is_filter_preset(filter) && std::filesystem::is_regular_file(filter, ec);
  if (is_file) {
    const std::vector<std::uint8_t> bytes = read_file_bytes(filter);
    text.assign(bytes.begin(), bytes.end());
  }
  if (impl_->filter_spec.empty() || filter != impl_->filter_spec || text != impl_->filter_text) {
    impl_->filter_spec.clear();
    impl_->session->set_filter(is_file ? synth::parse_filter_json(text, filter)
                                       : pipeline::load_filter(filter));
    impl_->filter_spec = filter;
    impl_->filter_text = std::move(text);
  }
  return raw_from_welded(*impl_->loaded, impl_->session->edit(moved));
}

std::vector<Vec3> EditSession::filter(const std::string& filter) {
  return edit(proxy_positions(), filter);
}

void EditSession::save(const std::filesystem::path& path, const std::vector<Vec3>& positions) const {
  const io::LoadedMesh& lm = *impl_->loaded;
  if (positions.size() != lm.raw_vertices)
    throw InputError("positions: " + std::to_string(positions.size()) + " positions for the " +
                     std::to_string(lm.raw_vertices) + " vertices of " +
                     (impl_->from_arrays
                          ? std::string(kArraysName)
                          : impl_->asset->asset.path.string() + " mesh " + std::to_string(lm.index)));
  const std::vector<glm::dvec3> raw = to_glm(positions, "positions");
  if (impl_->from_arrays) return write_arrays(path, raw, impl_->array_triangles);
  io::write_asset(impl_->asset->asset, lm.index, welded_from_raw(lm, raw), path);
}

}  // namespace meshwave::api
