// Reading meshes: glTF 2.0 (.gltf with external files or base64 data URIs,
// .glb; gltf_io/read_gltf.h) and OFF/OBJ/PLY (meshwave's own bounded
// readers; OpenMesh's importer builds the mesh, so faces are kept or dropped
// as OpenMesh's readers did; gltf_io/read_off_obj_ply.h). DESIGN.md "The pipeline":
// the first arrow, glTF -> Mesh M (welded by host/mesh/weld.h, checked).
//
// Semantics (decided here, relied on by every later stage):
// - Each glTF *mesh* (not each node instance) becomes one LoadedMesh. Its
//   triangle primitives (TRIANGLES, and TRIANGLE_STRIP / TRIANGLE_FAN
//   converted to triangles with the spec's winding, degenerate restart
//   triangles dropped; points and lines are reported and skipped) are welded
//   together by position in the mesh's LOCAL space (the space of its POSITION
//   accessors: for KHR_mesh_quantization that is the raw integer
//   space before the node's dequantizing transform). Welding never crosses
//   meshes or instances. Positions are written back in the same local space
//   (gltf_io/write.h), so an edit never has to undo a node transform.
// - The world transforms of the mesh's instances in the default scene are in
//   LoadedMesh::instances, for stages that want world space.
// - The welded Mesh holds only vertices referenced by a triangle, and drops
//   triangles that weld to fewer than three distinct vertices (counted in
//   dropped_triangles).
// - An OFF/OBJ/PLY file is one mesh with index 0 and one "primitive" 0. OFF
//   comments (`#` to the end of a line) are allowed anywhere. Positions are
//   read at single precision (as OpenMesh's readers, used before, read them).
//   Every element a header declares must be in the file (a truncated file is
//   an InputError naming the element), and memory grows only with what the
//   file holds, never with what a header or a face's vertex count claims.
//
// Unlike tinygltf 2.7 (which this reader does not use for parsing, because
// write-back must edit the input's own JSON and tinygltf silently accepts
// the faults below), every reference, range and type is checked: indices out
// of range, accessors overrunning their buffer view, views overrunning their
// buffer, wrong componentTypes, unresolved references, NaN/Inf positions,
// unknown extensionsRequired, short or truncated .glb chunks, missing buffer
// files, and accessors without a bufferView (all zeros) of more elements than
// the input justifies (the larger of 2^20 and 16 per byte of the file and its
// buffers), so a small file cannot make the loader allocate gigabytes. Every fault throws InputError (or
// IoError for unreadable files) with one line naming the file, mesh, primitive, accessor and index.
#pragma once

#include <cstdint>
#include <filesystem>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "host/mesh/mesh.h"

namespace meshwave::io {

// Marks an original vertex that no triangle references (it keeps its position
// on write-back).
inline constexpr std::uint32_t kUnreferencedVertex = 0xffffffffu;

// Where the welded vertices came from, so new positions can be written back
// to every original glTF vertex.
struct SourceMap {
  // welded_of[p][i]: welded vertex index of vertex i of primitive p's POSITION
  // accessor (p indexes mesh.primitives in glTF order; skipped primitives have
  // an empty vector), or kUnreferencedVertex.
  std::vector<std::vector<std::uint32_t>> welded_of;
  struct Origin {
    std::uint32_t primitive = 0;  // glTF primitive index within the mesh
    std::uint32_t vertex = 0;     // vertex index within that primitive's POSITION accessor
  };
  // first_origin[w]: the first original vertex welded into w (in primitive,
  // then vertex order).
  std::vector<Origin> first_origin;
};

// One glTF primitive as read.
struct PrimitiveInfo {
  int mode = 4;                    // glTF primitive mode (4 = TRIANGLES)
  bool used = false;               // true when its triangles are part of the welded mesh
  std::string skipped_reason;      // why it was skipped (empty when used)
  int position_accessor = -1;      // accessor index of POSITION (-1 for OFF/OBJ/PLY)
  int normal_accessor = -1;        // accessor index of NORMAL, -1 when absent
  int indices_accessor = -1;       // accessor index of indices, -1 when non-indexed
  std::size_t vertex_count = 0;    // POSITION count
  std::size_t triangle_count = 0;  // triangles before welding
  // Decoded POSITION values (local space, sparse applied, dequantized per the
  // accessor's `normalized`), one per accessor element.
  std::vector<glm::dvec3> positions;
  // Decoded NORMAL values when the primitive has them (empty otherwise).
  std::vector<glm::dvec3> normals;
  int tangent_accessor = -1;  // accessor index of TANGENT, -1 when absent
  // Decoded TANGENT values (xyz and the handedness w) when the primitive has
  // them (empty otherwise).
  std::vector<glm::dvec4> tangents;
  // With TANGENT: the TEXCOORD set they were built for (the material's
  // normalTexture.texCoord, else 0), decoded; empty when the primitive lacks it.
  std::vector<glm::dvec2> tangent_uv;
  // Triangles as indices into `positions` (before welding).
  std::vector<glm::uvec3> triangles;
};

struct LoadedMesh {
  Mesh mesh;         // welded, local space, CCW triangles
  std::string name;  // glTF mesh name (or the file stem for OFF/OBJ/PLY)
  int index = 0;     // glTF mesh index
  std::vector<PrimitiveInfo> primitives;
  SourceMap source;
  std::size_t raw_vertices = 0;       // sum of POSITION counts of the used primitives
  std::size_t raw_triangles = 0;      // triangles of the used primitives before welding
  std::size_t dropped_triangles = 0;  // triangles that welded to < 3 distinct vertices
  // Local-to-world transforms of the nodes of the default scene that
  // instance this mesh (empty when no node does; identity for OFF/OBJ/PLY).
  std::vector<glm::dmat4> instances;
};

enum class AssetFormat { gltf, glb, off, obj, ply };

// A parsed input file.
struct Asset {
  std::filesystem::path path;  // as given
  AssetFormat format = AssetFormat::gltf;
  // The glTF JSON as read, member order kept (null for OFF/OBJ/PLY).
  nlohmann::ordered_json json;
  // Bytes of every glTF buffer (index = buffers[] index); for .glb buffer 0
  // without uri is the BIN chunk (exactly byteLength bytes).
  std::vector<std::vector<std::uint8_t>> buffers;
  std::vector<LoadedMesh> meshes;  // one per glTF mesh, in index order
  // Compression extensions the input used, decoded when read (json and
  // buffers above hold the uncompressed asset; gltf_io/decompress.h).
  std::vector<std::string> decoded_extensions;
  // hash64 (host/common/hash.h) of the file's bytes as read, when LoadOptions::hash_file asked
  // for it (.gltf and .glb): a prepare cache's key is made from it without reading the file
  // again.
  std::optional<std::uint64_t> file_hash;
};

struct LoadOptions {
  // Vertices closer than this (Euclidean, local space) are welded into one,
  // transitively (clusters are the connected components of the "closer than
  // the tolerance" relation, so the result does not depend on vertex order);
  // 0 = exact position match (+0.0 and -0.0 are the same value).
  double weld_tolerance = 0.0;
  // Require at least one triangle in the whole file (a file without any is an
  // InputError "no triangles").
  bool require_triangles = true;
  // Fill Asset::file_hash (for a prepare cache's key: `prepare`, and commands given --prep).
  bool hash_file = false;
};

// Reads, checks and welds every mesh of `path`. Throws InputError / IoError.
Asset load_asset(const std::filesystem::path& path, const LoadOptions& options = {});

// As load_asset, on the bytes of a .gltf or .glb held in memory: `path` names
// it in messages, is where its relative buffer URIs resolve, and its
// extension (.gltf or .glb, else InputError) is checked as a file's would be.
// OFF/OBJ/PLY are read from files only (OpenMesh's readers take a path).
Asset load_gltf_bytes(std::span<const std::uint8_t> bytes, const std::filesystem::path& path,
                      const LoadOptions& options = {});

// Picks one mesh of an asset: mesh_index >= 0 selects it (error when out of
// range or without triangles); -1 selects the only mesh whose welded
// topology is a disc, and otherwise throws TopologyError listing every mesh
// with its topology.
const LoadedMesh& select_mesh(const Asset& asset, int mesh_index);

// Convenience: load_asset + select_mesh, returning a copy of the mesh.
LoadedMesh load_mesh(const std::filesystem::path& path, int mesh_index = -1, const LoadOptions& options = {});

// Rebuilds lm.mesh, lm.source, raw counts and dropped_triangles from
// lm.primitives (the used ones), welding with `tolerance`.
void weld_loaded_mesh(LoadedMesh& lm, double tolerance);

}  // namespace meshwave::io
