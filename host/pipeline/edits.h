// Proxy edits as a script (paper §2 step 3: "Modify M_i to obtain M'_i";
// DESIGN.md step 3): an ordered list of operations, each a selection of proxy
// vertices (all; indices; inside a sphere; inside a box) and a transform
// (translate; rotate about an axis through a pivot; scale about a pivot)
// applied to the selected proxy positions. The connectivity never changes,
// so M'_i keeps P_i (the paper's "fix the parameterization P_i").
//
// The JSON form, with a worked example, is in docs/EDITS.md.
#pragma once

#include <cstddef>
#include <filesystem>
#include <glm/vec3.hpp>
#include <span>
#include <string>
#include <vector>

#include "host/mesh/mesh.h"

namespace meshwave::pipeline {

enum class SelectionKind { all, indices, sphere, box };

struct Selection {
  SelectionKind kind = SelectionKind::all;
  std::vector<std::size_t> indices;  // indices: proxy vertex indices
  glm::dvec3 center{0.0};            // sphere: centre
  double radius = 0.0;               // sphere: radius (a vertex on the sphere is inside)
  glm::dvec3 box_min{0.0};           // box: corners, axis-aligned, min <= max per axis
  glm::dvec3 box_max{0.0};
};

enum class TransformKind { translate, rotate, scale };

struct Transform {
  TransformKind kind = TransformKind::translate;
  glm::dvec3 translation{0.0};  // translate: offset
  glm::dvec3 axis{0, 0, 1};     // rotate: axis direction (normalized on parse)
  double degrees = 0.0;         // rotate: angle, right-handed about `axis`
  glm::dvec3 factors{1.0};      // scale: per-axis factors (a single number: uniform)
  bool has_pivot = false;       // rotate/scale: false = the centroid of the selected vertices
  glm::dvec3 pivot{0.0};
};

struct EditOperation {
  Selection selection;
  Transform transform;
  std::string label;  // "operations[3]" for messages
};

struct EditScript {
  std::vector<EditOperation> operations;
  std::string source;  // file name, for messages
};

// Parses an edits JSON (`source` names it in messages). Throws InputError
// naming the offending key and the expected form.
EditScript parse_edit_script(const std::string& text, const std::string& source);
// Reads and parses a file (IoError if it cannot be read).
EditScript load_edit_script(const std::filesystem::path& path);

enum class SelectFrom {
  input,    // selections test the proxy positions given to apply_edit_script
  current,  // selections test the positions left by the operations before
};

struct EditOptions {
  // Which positions sphere and box selections test (indices and all are
  // unaffected). Transforms always act on the current positions.
  SelectFrom select_from = SelectFrom::input;
};

struct EditReport {
  std::vector<std::size_t> selected;  // vertices each operation selected, in order
  std::vector<std::string> warnings;  // e.g. a selection that matches no vertex
};

// Applies the script to `proxy_positions` and returns the edited positions.
// Throws InputError when an index is out of range (naming the operation, the
// index and the vertex count); a selection matching no vertex is a warning in
// `report` (when given), not an error.
std::vector<glm::dvec3> apply_edit_script(const EditScript& script,
                                          std::span<const glm::dvec3> proxy_positions,
                                          const EditOptions& options = {}, EditReport* report = nullptr);

// The positions of an edited copy of proxy.glb (moved in Blender or any
// tool), matched to `proxy` by vertex order: the first triangle primitive's
// POSITION, one per proxy vertex, and its triangles must be the proxy's.
// Throws InputError naming the file when the vertex count or the
// connectivity changed, IoError when it cannot be read.
std::vector<glm::dvec3> read_edited_proxy(const std::filesystem::path& path, const Mesh& proxy);

}  // namespace meshwave::pipeline
