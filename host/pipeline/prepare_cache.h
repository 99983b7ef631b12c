// The cache `meshwave prepare` writes (DIR/prepare.cache) and later stages read instead of
// recomputing steps 1-2 (DESIGN.md "Only 4-7 depend on the edit; 1, 2 ... are computed once
// per asset and cached").
//
// Format (version kPrepareCacheVersion), all little-endian:
//   magic    8 bytes  "MWPREP\r\n"
//   version  u32
//   key      u64      hash of the input's bytes (file + every buffer it loads) and the options
//   options  u32 length + UTF-8: the options the key covers, canonical text (for messages)
//   entries  u32 count, then per prepared part (a disc, or a part cut to one, host/pipeline/
//            mesh_session.h): i32 glTF mesh index, u32 part index,
//   payload  u64 length + bytes, followed by u64 hash64 of the payload:
//     mesh:  u32 vertices, u32 triangles, u64 hash64 of the triangles (of the part's disc,
//            to cross-check)
//     param: u32 method, f64 uv[vertices][2], u32 corners[4], u32 boundary count + u32[],
//            i32 flipped, f64 uv_area_sum, boundary_offset, residual, stretch_l2,
//            stretch_l2_initial, i32 stretch_rounds, i32 corners_moved
//     proxy: u32 vertices, u32 triangles, u32 original_vertex[], u32 triangles[][3],
//            f64 uv[][2], u32 corners[4], i32 flipped, f64 uv_area_sum, u32 target
//   grids    u32 count, then per relaxed sampling grid of the part (host/sampling/sample.h
//            GridSamples): u64 length + bytes, followed by u64 hash64 of the bytes:
//            u32 key length + UTF-8 key, u32 N, f32 uv[N*N][2], u32 located (0 or N*N),
//            per located sample u32 triangle, f32 barycentrics[3], u32 vertices (0 or the
//            disc's), per vertex its grid triangle and barycentrics (the same 16 bytes),
//            u32 levels, per level:
//            u32 resolution, u32 iterations, u8 converged, stalled, budget, backend,
//            f64 first_error, error, max_step, u32 submissions
// A reader refuses (InputError) a file with another magic, another version, a bad checksum,
// or a key made from another input or with other options. Version 5 dropped the proxy's
// per-vertex locations of version 4 (no stage read them): a version 4 file is refused as
// any other version, with "re-run meshwave prepare". Version 6 dropped the wall times
// (parameterization, proxy, per grid level) of version 5: the cache holds results only, so two
// runs on the same input write the same bytes. Version 7 added each kept grid's sample
// locations in the surface and the disc's vertex locations in the grid, so an edit from the
// cache locates nothing, and hashes by words (hash64).
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "gltf_io/asset.h"
#include "host/common/hash.h"
#include "host/param/parameterize.h"
#include "host/proxy/proxy.h"
#include "host/sampling/sample.h"

namespace meshwave {

inline constexpr uint32_t kPrepareCacheVersion = 7;
inline constexpr const char* kPrepareCacheFile = "prepare.cache";

// What a cache is made from: the input's content hash and the options.
struct PrepareCacheKey {
  uint64_t input_hash = 0;  // hash64 of the input file, its loaded buffers and the mesh index
  std::string options;      // canonical text of every option that changes the result
  uint64_t hash() const;    // combined key written to the file
};

// Hash of an input: the file's bytes (Asset::file_hash when the load computed it), every buffer the asset
// loaded (external .bin included) and the selected mesh index.
uint64_t hash_input(const io::Asset& asset, int mesh_index);

// Canonical options text of every option that changes the cached parameterization or proxy:
// "param=meanvalue;corners=auto;proxy_vertices=0;solver=umfpack;ordering=nested_dissection",
// plus stretch_iterations (stretch only) and the proxy's min_uv_shape, driver and guard_uv
// when they differ from their defaults.
std::string prepare_options_text(const param::ParameterizeOptions& param, const proxy::Options& proxy);

struct PreparedData {
  param::Parameterization param;
  proxy::Proxy proxy;
};

// One prepared part to write: the disc it was made for, its parameterization and proxy.
struct PreparedEntryRef {
  int mesh_index = 0;
  uint32_t part = 0;
  const Mesh* mesh = nullptr;
  const param::Parameterization* param = nullptr;
  const proxy::Proxy* proxy = nullptr;
  const std::vector<sampling::GridSamples>* grids = nullptr;  // relaxed grids to keep (or none)
};

// One prepared part as read (decode it with decode_prepared).
struct PreparedEntry {
  int mesh_index = 0;
  uint32_t part = 0;
  std::vector<uint8_t> payload;
  std::vector<sampling::GridSamples> grids;  // the part's kept grids
};

// Writes the cache atomically. Throws IoError.
void write_prepare_cache(const std::filesystem::path& file, const PrepareCacheKey& key,
                         const std::vector<PreparedEntryRef>& entries);
// Rewrites a cache from entries as read (their payloads and grids), e.g. with a grid added.
void write_prepare_cache_entries(const std::filesystem::path& file, const PrepareCacheKey& key,
                                 const std::vector<PreparedEntry>& entries);
// One entry (mesh 0, part 0).
void write_prepare_cache(const std::filesystem::path& file, const PrepareCacheKey& key, const Mesh& mesh,
                         const param::Parameterization& param, const proxy::Proxy& proxy);

// Reads every entry of a cache made with `expect`. Throws IoError or InputError (not a
// cache, other version, corrupt, another input, other options).
std::vector<PreparedEntry> read_prepare_cache_entries(const std::filesystem::path& file,
                                                      const PrepareCacheKey& expect);
// The same on a cache held in memory; `name` names it in errors.
std::vector<PreparedEntry> parse_prepare_cache_entries(std::span<const uint8_t> bytes,
                                                       const std::string& name,
                                                       const PrepareCacheKey& expect);
// Decodes one entry for `mesh` (the disc it was made for); `name` names the file in errors.
PreparedData decode_prepared(const PreparedEntry& entry, const Mesh& mesh, const std::string& name);

// Whether `entry` was made for `mesh` itself: the same vertex and triangle counts and the same
// triangles (hash64). For a part of the input the cache was made from (its key matched), this
// says that prepare found the part a disc and did not cut it (a cut adds seam copies).
bool prepared_for(const PreparedEntry& entry, const Mesh& mesh);

// Reads a cache of one entry made with `expect` for `mesh`. Throws IoError (unreadable) or InputError
// (not a cache, other version, corrupt, another input, other options, other mesh).
PreparedData read_prepare_cache(const std::filesystem::path& file, const PrepareCacheKey& expect,
                                const Mesh& mesh);

}  // namespace meshwave
