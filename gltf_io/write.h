// Writing meshes back (DESIGN.md "The pipeline", last arrow: "glTF <- M'
// (normals recomputed, every other attribute and all the rest of the asset
// kept)").
//
// write_asset edits the input's own JSON instead of re-serializing a model
// (tinygltf 2.7's writer drops extensions and unknown members): for every
// triangle primitive of an edited mesh it appends a float VEC3 POSITION
// accessor (min/max exact) and, when the primitive had NORMAL, a recomputed
// angle-weighted NORMAL accessor (and a TANGENT carried with the edit,
// WriteOptions::update_tangents), and repoints the attributes. Every other
// JSON member and every existing buffer byte is kept (the old accessors stay,
// unused). Positions are in the mesh's local space (gltf_io/asset.h).
//
// Where the positions go, by output extension:
// - .glb: self-contained. A .glb input's BIN buffer (buffer 0) gets the new
//   data appended; a .gltf input gets a new buffer 0 (BIN) with every
//   bufferView.buffer renumbered. Every other buffer is then folded into the
//   BIN chunk (its views repointed to buffer 0 at shifted offsets) and images
//   with a uri become bufferViews, so no URI is left (the validator warns on
//   data: URIs in a .glb).
// - .gltf: the new data is a new buffer with a data: URI; a .glb input's BIN
//   buffer becomes a data: URI; external files the input references
//   (buffers, images) are copied beside the output when it is in another
//   folder.
// - .off/.obj/.ply (only for OFF/OBJ/PLY inputs): ASCII, the file's own vertices in its
//   order and number, %.17g (round-trips every value exactly).
// Every file is written to a temporary name and renamed; the input is never
// overwritten unless `force`.
#pragma once

#include <filesystem>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "gltf_io/asset.h"
#include "host/mesh/mesh.h"

namespace meshwave::io {

struct WriteOptions {
  // Allow the output to be the input file itself.
  bool force = false;
  // Instead of replacing POSITION, add the displacement (new - old) as a new
  // morph target of every primitive of the mesh, with weight 1 in mesh.weights
  // and in the weights of every node instancing the mesh (NORMAL of the base
  // is kept; the target gets a NORMAL delta when the primitive has NORMAL).
  bool as_morph_target = false;
  // Name of the added morph target (appended to mesh.extras.targetNames).
  std::string morph_target_name = "meshwave";
  // Recompute NORMAL (angle-weighted, split where the input's normals were
  // split) for primitives that have one; false keeps the input's NORMAL.
  bool recompute_normals = true;
  // Carry TANGENT with the edit, for primitives that have TANGENT and NORMAL:
  // each input tangent is turned by the rotation that best maps the vertex's
  // neighbourhood (the edges of its triangles and its normal) before the
  // edit onto after it (a Kabsch fit: the turn of the tangent plane and the
  // twist about the normal), then made orthogonal to the written NORMAL and
  // unit length; the handedness w is kept. Carrying, rather than recomputing
  // MikkTSpace tangents, keeps whatever convention the asset's normal maps
  // were baked with, and turns the tangent frames of a rigidly moved region
  // rigidly. false keeps the input's TANGENT.
  bool update_tangents = true;
};

// New welded positions for one mesh: positions[w] replaces
// asset.meshes[mesh_index].mesh.positions[w].
struct MeshPositions {
  int mesh_index = 0;
  std::vector<glm::dvec3> positions;
};

// Writes `asset` with the given meshes' positions replaced to `output`.
// Each original vertex k welded into w gets x_k + (new_w - old_w) (exactly
// new_w when x_k == old_w, so exact welding writes new_w bit for bit).
// Throws InputError (bad mesh index, wrong position count, non-finite
// position), IoError (cannot write; the output is the input and !force).
void write_asset(const Asset& asset, const std::vector<MeshPositions>& edits,
                 const std::filesystem::path& output, const WriteOptions& options = {});
void write_asset(const Asset& asset, int mesh_index, const std::vector<glm::dvec3>& positions,
                 const std::filesystem::path& output, const WriteOptions& options = {});

struct PlainMeshOptions {
  std::string name = "meshwave";  // the glTF mesh and node name
  bool normals = true;            // write angle-weighted NORMAL
  // Optional per-vertex uv written as TEXCOORD_0 (empty: none). Must have one
  // entry per vertex.
  std::vector<glm::dvec2> uv;
};

// Writes a plain Mesh as a new minimal glTF (one scene, node, mesh,
// primitive; float positions, uint32 indices) to `output` (.glb, or .gltf
// with an embedded data: URI), atomically. Throws InputError on an empty or
// out-of-range mesh, IoError when it cannot be written.
void write_plain_mesh(const std::filesystem::path& output, const Mesh& mesh,
                      const PlainMeshOptions& options = {});

}  // namespace meshwave::io
