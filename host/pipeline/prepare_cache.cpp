#include "host/pipeline/prepare_cache.h"

#include <bit>
#include <cstdio>
#include <cstring>
#include <type_traits>

#include "host/common/errors.h"
#include "host/common/files.h"

namespace meshwave {
namespace {

constexpr char kMagic[8] = {'M', 'W', 'P', 'R', 'E', 'P', '\r', '\n'};

static_assert(std::endian::native == std::endian::little, "the cache format is little-endian");

class Writer {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::size_t at = bytes.size();
    bytes.resize(at + sizeof(T));
    std::memcpy(bytes.data() + at, &v, sizeof(T));
  }
  template <class T>
  void put_array(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (v.empty()) return;
    const std::size_t at = bytes.size();
    bytes.resize(at + v.size() * sizeof(T));
    std::memcpy(bytes.data() + at, v.data(), v.size() * sizeof(T));
  }
  std::vector<uint8_t> bytes;
};

class Reader {
 public:
  Reader(std::span<const uint8_t> bytes, const std::string& file) : bytes_(bytes), file_(file) {}
  template <class T>
  T get() {
    T v;
    need(sizeof(T));
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <class T>
  void get_array(std::vector<T>& v, size_t count) {
    need(count * sizeof(T));
    v.resize(count);
    if (count == 0) return;  // an empty vector's data() may be null, which memcpy may not take
    std::memcpy(v.data(), bytes_.data() + pos_, count * sizeof(T));
    pos_ += count * sizeof(T);
  }
  std::span<const uint8_t> take(size_t count) {
    need(count);
    auto s = bytes_.subspan(pos_, count);
    pos_ += count;
    return s;
  }
  size_t remaining() const { return bytes_.size() - pos_; }

 private:
  void need(size_t count) const {
    if (count > bytes_.size() - pos_)
      throw InputError(file_ + ": truncated prepare cache (re-run meshwave prepare)");
  }
  std::span<const uint8_t> bytes_;
  size_t pos_ = 0;
  std::string file_;
};

}  // namespace

namespace {
// The triangles a preparation was made for (the cut disc's, in order).
uint64_t triangles_hash(const Mesh& mesh) {
  return hash64(std::span(reinterpret_cast<const uint8_t*>(mesh.triangles.data()),
                          mesh.triangles.size() * sizeof(glm::uvec3)));
}
}  // namespace

uint64_t PrepareCacheKey::hash() const {
  const uint64_t h = hash64(std::span(reinterpret_cast<const uint8_t*>(&input_hash), sizeof(input_hash)));
  return hash64(std::span(reinterpret_cast<const uint8_t*>(options.data()), options.size()), h);
}

uint64_t hash_input(const io::Asset& asset, int mesh_index) {
  // The file's hash as load_asset computed it (LoadOptions::hash_file), else from the file.
  uint64_t h = asset.file_hash ? *asset.file_hash : hash64(read_file_bytes(asset.path));
  for (const auto& buffer : asset.buffers) h = hash64(buffer, h);
  const int32_t index = mesh_index;
  return hash64(std::span(reinterpret_cast<const uint8_t*>(&index), sizeof(index)), h);
}

std::string prepare_options_text(const param::ParameterizeOptions& param, const proxy::Options& proxy) {
  std::string corners = "auto";
  if (param.corners)
    corners = std::to_string((*param.corners)[0]) + "," + std::to_string((*param.corners)[1]) + "," +
              std::to_string((*param.corners)[2]) + "," + std::to_string((*param.corners)[3]);
  std::string text = std::string("param=") + to_string(param.method) + ";corners=" + corners +
                     ";proxy_vertices=" + std::to_string(proxy.target_vertices) +
                     ";solver=" + to_string(param.solver);
  if (param.solver == param::Solver::umfpack || param.solver == param::Solver::amg)  // amg: its fallback
    text +=
        std::string(";ordering=") + (param.ordering == param::Ordering::amd ? "amd" : "nested_dissection");
  if (param.method == param::Method::stretch)
    text += ";stretch_iterations=" + std::to_string(param.stretch_iterations);
  // Proxy options that change the decimation (defaults: nothing added, so
  // the common text stays short).
  if (proxy.min_uv_shape != proxy::Options{}.min_uv_shape) {
    char shape[40];
    std::snprintf(shape, sizeof shape, "%.17g", proxy.min_uv_shape);
    text += std::string(";min_uv_shape=") + shape;
  }
  if (proxy.driver != proxy::Options{}.driver)
    text += std::string(";driver=") + (proxy.driver == proxy::Driver::openmesh ? "openmesh" : "lazy_queue");
  if (proxy.guard_uv != proxy::Options{}.guard_uv) text += ";guard_uv=off";
  return text;
}

namespace {

std::vector<uint8_t> prepared_payload(const Mesh& mesh, const param::Parameterization& param,
                                      const proxy::Proxy& proxy) {
  Writer payload;
  payload.put(uint32_t(mesh.positions.size()));
  payload.put(uint32_t(mesh.triangles.size()));
  payload.put(triangles_hash(mesh));
  payload.put(uint32_t(param.method));
  payload.put_array(param.uv);
  payload.put(param.corners);
  payload.put(uint32_t(param.boundary.size()));
  payload.put_array(param.boundary);
  payload.put(int32_t(param.flipped));
  for (double d :
       {param.uv_area_sum, param.boundary_offset, param.residual, param.stretch_l2, param.stretch_l2_initial})
    payload.put(d);
  payload.put(int32_t(param.stretch_rounds));
  payload.put(int32_t(param.corners_moved));
  payload.put(uint32_t(proxy.mesh.positions.size()));
  payload.put(uint32_t(proxy.mesh.triangles.size()));
  payload.put_array(proxy.original_vertex);
  payload.put_array(proxy.mesh.triangles);
  payload.put_array(proxy.uv);
  payload.put(proxy.corners);
  payload.put(int32_t(proxy.flipped));
  payload.put(proxy.uv_area_sum);
  payload.put(proxy.target_vertices);

  return std::move(payload.bytes);
}

}  // namespace

namespace {

struct RawEntry {
  int mesh_index;
  uint32_t part;
  const std::vector<uint8_t>* payload;
  const std::vector<sampling::GridSamples>* grids;
};

void write_raw_entries(const std::filesystem::path& file, const PrepareCacheKey& key,
                       const std::vector<RawEntry>& entries) {
  Writer out;
  out.bytes.insert(out.bytes.end(), kMagic, kMagic + 8);
  out.put(kPrepareCacheVersion);
  out.put(key.hash());
  out.put(uint32_t(key.options.size()));
  out.bytes.insert(out.bytes.end(), key.options.begin(), key.options.end());
  out.put(uint32_t(entries.size()));
  for (const RawEntry& e : entries) {
    const std::vector<uint8_t>& payload = *e.payload;
    out.put(int32_t(e.mesh_index));
    out.put(uint32_t(e.part));
    out.put(uint64_t(payload.size()));
    out.bytes.insert(out.bytes.end(), payload.begin(), payload.end());
    out.put(hash64(payload));
    const std::size_t grids = e.grids ? e.grids->size() : 0;
    out.put(uint32_t(grids));
    for (std::size_t g = 0; g < grids; ++g) {
      const sampling::GridSamples& grid = (*e.grids)[g];
      Writer w;
      w.put(uint32_t(grid.key.size()));
      w.bytes.insert(w.bytes.end(), grid.key.begin(), grid.key.end());
      w.put(grid.resolution);
      w.put_array(grid.uv);
      w.put(uint32_t(grid.locations.size()));
      w.put_array(grid.locations);
      w.put(uint32_t(grid.vertices.size()));
      w.put_array(grid.vertices);
      w.put(uint32_t(grid.levels.size()));
      for (const sampling::LevelReport& l : grid.levels) {
        w.put(l.resolution);
        w.put(l.iterations);
        for (bool b : {l.converged, l.stalled, l.budget}) w.put(uint8_t(b));
        w.put(uint8_t(l.backend == Backend::gpu));
        w.put(uint8_t(l.method == sampling::LevelMethod::flow));
        for (double d : {l.first_error, l.error, l.max_step}) w.put(d);
        w.put(l.submissions);
        w.put(l.retries);
      }
      out.put(uint64_t(w.bytes.size()));
      out.bytes.insert(out.bytes.end(), w.bytes.begin(), w.bytes.end());
      out.put(hash64(w.bytes));
    }
  }
  write_file_atomic(file, out.bytes);
}

}  // namespace

void write_prepare_cache(const std::filesystem::path& file, const PrepareCacheKey& key,
                         const std::vector<PreparedEntryRef>& entries) {
  std::vector<std::vector<uint8_t>> payloads;
  for (const PreparedEntryRef& e : entries) payloads.push_back(prepared_payload(*e.mesh, *e.param, *e.proxy));
  std::vector<RawEntry> raw;
  for (std::size_t i = 0; i < entries.size(); ++i)
    raw.push_back({entries[i].mesh_index, entries[i].part, &payloads[i], entries[i].grids});
  write_raw_entries(file, key, raw);
}

void write_prepare_cache_entries(const std::filesystem::path& file, const PrepareCacheKey& key,
                                 const std::vector<PreparedEntry>& entries) {
  std::vector<RawEntry> raw;
  for (const PreparedEntry& e : entries) raw.push_back({e.mesh_index, e.part, &e.payload, &e.grids});
  write_raw_entries(file, key, raw);
}

void write_prepare_cache(const std::filesystem::path& file, const PrepareCacheKey& key, const Mesh& mesh,
                         const param::Parameterization& param, const proxy::Proxy& proxy) {
  write_prepare_cache(file, key, {PreparedEntryRef{0, 0, &mesh, &param, &proxy}});
}

std::vector<PreparedEntry> read_prepare_cache_entries(const std::filesystem::path& file,
                                                      const PrepareCacheKey& expect) {
  return parse_prepare_cache_entries(read_file_bytes(file), file.string(), expect);
}

std::vector<PreparedEntry> parse_prepare_cache_entries(std::span<const uint8_t> bytes,
                                                       const std::string& name,
                                                       const PrepareCacheKey& expect) {
  Reader in(bytes, name);
  const auto magic = in.take(8);
  if (std::memcmp(magic.data(), kMagic, 8) != 0) throw InputError(name + ": not a meshwave prepare cache");
  const uint32_t version = in.get<uint32_t>();
  if (version != kPrepareCacheVersion)
    throw InputError(name + ": prepare cache version " + std::to_string(version) +
                     ", this build reads version " + std::to_string(kPrepareCacheVersion) +
                     " (re-run meshwave prepare)");
  const uint64_t key = in.get<uint64_t>();
  const uint32_t options_size = in.get<uint32_t>();
  const auto options_bytes = in.take(options_size);
  const std::string options(options_bytes.begin(), options_bytes.end());
  if (options != expect.options)
    throw InputError(name + ": the cache was made with other options (" + options + ", wanted " +
                     expect.options + "); re-run meshwave prepare");
  if (key != expect.hash())
    throw InputError(
        name + ": the cache was made from another input (content hash differs); re-run meshwave prepare");
  const uint32_t count = in.get<uint32_t>();
  std::vector<PreparedEntry> entries;
  for (uint32_t i = 0; i < count; ++i) {
    PreparedEntry e;
    e.mesh_index = in.get<int32_t>();
    e.part = in.get<uint32_t>();
    const uint64_t payload_size = in.get<uint64_t>();
    const auto payload_bytes = in.take(payload_size);
    const uint64_t checksum = in.get<uint64_t>();
    if (checksum != hash64(payload_bytes))
      throw InputError(name + ": corrupt prepare cache (checksum mismatch)");
    e.payload.assign(payload_bytes.begin(), payload_bytes.end());
    const uint32_t grids = in.get<uint32_t>();
    for (uint32_t g = 0; g < grids; ++g) {
      const uint64_t size = in.get<uint64_t>();
      const auto bytes = in.take(size);
      if (in.get<uint64_t>() != hash64(bytes))
        throw InputError(name + ": corrupt prepare cache (grid checksum)");
      Reader r(bytes, name);
      sampling::GridSamples grid;
      const auto key = r.take(r.get<uint32_t>());
      grid.key.assign(key.begin(), key.end());
      grid.resolution = r.get<uint32_t>();
      if (grid.resolution == 0 || grid.resolution > 4096)
        throw InputError(name + ": corrupt prepare cache (grid size)");
      r.get_array(grid.uv, std::size_t(grid.resolution) * grid.resolution);
      const uint32_t located = r.get<uint32_t>();
      if (located != 0 && located != grid.uv.size())
        throw InputError(name + ": corrupt prepare cache (grid locations)");
      r.get_array(grid.locations, located);
      const uint32_t vertices = r.get<uint32_t>();
      if (vertices > (1u << 28)) throw InputError(name + ": corrupt prepare cache (grid vertex locations)");
      r.get_array(grid.vertices, vertices);
      const uint32_t levels = r.get<uint32_t>();
      if (levels > 16) throw InputError(name + ": corrupt prepare cache (grid levels)");
      for (uint32_t l = 0; l < levels; ++l) {
        sampling::LevelReport level;
        level.resolution = r.get<uint32_t>();
        level.iterations = r.get<uint32_t>();
        level.converged = r.get<uint8_t>() != 0;
        level.stalled = r.get<uint8_t>() != 0;
        level.budget = r.get<uint8_t>() != 0;
        level.backend = r.get<uint8_t>() ? Backend::gpu : Backend::cpu;
        level.method = r.get<uint8_t>() ? sampling::LevelMethod::flow : sampling::LevelMethod::relaxation;
        level.first_error = r.get<double>();
        level.error = r.get<double>();
        level.max_step = r.get<double>();
        level.submissions = r.get<uint32_t>();
        level.retries = r.get<uint32_t>();
        grid.levels.push_back(level);
      }
      if (r.remaining() != 0) throw InputError(name + ": corrupt prepare cache (grid trailing bytes)");
      e.grids.push_back(std::move(grid));
    }
    entries.push_back(std::move(e));
  }
  if (in.remaining() != 0) throw InputError(name + ": corrupt prepare cache (trailing bytes)");
  return entries;
}

PreparedData decode_prepared(const PreparedEntry& entry, const Mesh& mesh, const std::string& name) {
  const std::span<const uint8_t> payload_bytes(entry.payload);
  Reader p(payload_bytes, name);
  const uint32_t n = p.get<uint32_t>(), nt = p.get<uint32_t>();
  const uint64_t triangles = p.get<uint64_t>();
  if (n != mesh.positions.size() || nt != mesh.triangles.size())
    throw InputError(name + ": the cache is for a mesh of " + std::to_string(n) + " vertices / " +
                     std::to_string(nt) + " triangles, not " + std::to_string(mesh.positions.size()) + " / " +
                     std::to_string(mesh.triangles.size()));
  if (triangles != triangles_hash(mesh))
    throw InputError(name +
                     ": the cache is for a mesh of the same size but other triangles (another cut or "
                     "input); re-run meshwave prepare");
  PreparedData d;
  const uint32_t method = p.get<uint32_t>();
  if (method > uint32_t(param::Method::stretch)) throw InputError(name + ": corrupt prepare cache (method)");
  d.param.method = param::Method(method);
  p.get_array(d.param.uv, n);
  d.param.corners = p.get<std::array<uint32_t, 4>>();
  p.get_array(d.param.boundary, p.get<uint32_t>());
  d.param.flipped = p.get<int32_t>();
  d.param.uv_area_sum = p.get<double>();
  d.param.boundary_offset = p.get<double>();
  d.param.residual = p.get<double>();
  d.param.stretch_l2 = p.get<double>();
  d.param.stretch_l2_initial = p.get<double>();
  d.param.stretch_rounds = p.get<int32_t>();
  d.param.corners_moved = p.get<int32_t>();
  const uint32_t pn = p.get<uint32_t>(), pt = p.get<uint32_t>();
  p.get_array(d.proxy.original_vertex, pn);
  p.get_array(d.proxy.mesh.triangles, pt);
  p.get_array(d.proxy.uv, pn);
  d.proxy.corners = p.get<std::array<uint32_t, 4>>();
  d.proxy.flipped = p.get<int32_t>();
  d.proxy.uv_area_sum = p.get<double>();
  d.proxy.target_vertices = p.get<uint32_t>();
  if (p.remaining() != 0) throw InputError(name + ": corrupt prepare cache (trailing bytes)");
  for (uint32_t v : d.proxy.original_vertex)
    if (v >= n) throw InputError(name + ": corrupt prepare cache (proxy vertex out of range)");
  for (const glm::uvec3& t : d.proxy.mesh.triangles)
    if (t.x >= pn || t.y >= pn || t.z >= pn)
      throw InputError(name + ": corrupt prepare cache (proxy triangle)");
  d.proxy.mesh.positions.resize(pn);
  for (uint32_t i = 0; i < pn; ++i) d.proxy.mesh.positions[i] = mesh.positions[d.proxy.original_vertex[i]];
  return d;
}

bool prepared_for(const PreparedEntry& entry, const Mesh& mesh) {
  Reader p(std::span<const uint8_t>(entry.payload), "prepare cache");
  if (p.remaining() < 16) return false;
  const uint32_t n = p.get<uint32_t>(), nt = p.get<uint32_t>();
  return n == mesh.positions.size() && nt == mesh.triangles.size() &&
         p.get<uint64_t>() == triangles_hash(mesh);
}

PreparedData read_prepare_cache(const std::filesystem::path& file, const PrepareCacheKey& expect,
                                const Mesh& mesh) {
  const std::vector<PreparedEntry> entries = read_prepare_cache_entries(file, expect);
  if (entries.size() != 1)
    throw InputError(file.string() + ": the cache holds " + std::to_string(entries.size()) +
                     " prepared parts, not one");
  return decode_prepared(entries[0], mesh, file.string());
}

}  // namespace meshwave
