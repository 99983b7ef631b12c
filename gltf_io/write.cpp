#include "gltf_io/write.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <limits>

#include "gltf_io/gltf_common.h"
#include "gltf_io/write_back.h"
#include "host/common/errors.h"
#include "host/common/files.h"
#include "host/common/progress.h"
#include "host/mesh/normals.h"
#include "host/mesh/vertex_rotations.h"

namespace meshwave::io {
namespace {

using json = nlohmann::ordered_json;
using namespace gltf;

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// New binary data appended to the asset, as one blob of 4-byte aligned views.
class Blob {
 public:
  // Appends a float array as a new bufferView (buffer index filled in later);
  // returns the view's index in `views`.
  std::size_t add_floats(const std::vector<float>& values, int target) {
    while (bytes.size() % 4) bytes.push_back(0);
    const std::size_t offset = bytes.size();
    bytes.resize(offset + values.size() * sizeof(float));
    if (!values.empty()) std::memcpy(bytes.data() + offset, values.data(), values.size() * sizeof(float));
    views.push_back({offset, values.size() * sizeof(float), target});
    return views.size() - 1;
  }
  std::size_t add_bytes(const void* data, std::size_t size, int target) {
    while (bytes.size() % 4) bytes.push_back(0);
    const std::size_t offset = bytes.size();
    bytes.resize(offset + size);
    if (size) std::memcpy(bytes.data() + offset, data, size);
    views.push_back({offset, size, target});
    return views.size() - 1;
  }
  struct View {
    std::size_t offset, length;
    int target;
  };
  std::vector<std::uint8_t> bytes;
  std::vector<View> views;
};

// A pending accessor whose bufferView is an index into Blob::views.
struct PendingAccessor {
  std::size_t blob_view;
  json accessor;  // everything but "bufferView"
};

json vec3_bounds(const std::vector<float>& v, bool min) {
  float b[3] = {std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity(),
                std::numeric_limits<float>::infinity()};
  if (!min) b[0] = b[1] = b[2] = -std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < v.size(); ++i) {
    float& x = b[i % 3];
    x = min ? std::min(x, v[i]) : std::max(x, v[i]);
  }
  // -0.0 and +0.0 compare equal; the validator wants the exact extreme value,
  // and either is the same number for it.
  return json::array({b[0], b[1], b[2]});
}

std::string mime_for(const std::string& uri, const json& image) {
  if (image.contains("mimeType") && image["mimeType"].is_string())
    return image["mimeType"].get<std::string>();
  const std::string ext = lower_extension(uri);
  if (ext == ".png") return "image/png";
  if (ext == ".jpg" || ext == ".jpeg") return "image/jpeg";
  if (ext == ".webp") return "image/webp";
  if (ext == ".ktx2") return "image/ktx2";
  return "application/octet-stream";
}

std::filesystem::path resource_path(const Asset& asset, const std::string& uri) {
  return asset.path.parent_path() / percent_decode(uri);
}

// Seam-aware angle-weighted normals for every primitive of one mesh: the
// vertices welded into one position share a normal only where the input's
// normals agreed (within ~1 degree), so hard edges stay split.
std::vector<std::vector<glm::dvec3>> recompute_normals(
    const LoadedMesh& lm, const std::vector<std::vector<glm::dvec3>>& out_positions) {
  const double kSameNormal = 0.9998;
  std::vector<std::vector<std::uint32_t>> group(lm.primitives.size());
  // Each welded vertex's normal groups in order of creation: a list through `next` in one flat
  // array (one group per vertex is the common case; no allocation per vertex).
  struct GroupNode {
    glm::dvec3 normal;
    std::uint32_t id, next;
  };
  std::vector<GroupNode> nodes;
  nodes.reserve(lm.mesh.positions.size());
  std::vector<std::uint32_t> head(lm.mesh.positions.size(), kUnreferencedVertex),
      tail(lm.mesh.positions.size(), kUnreferencedVertex);
  std::uint32_t group_count = 0;
  for (std::size_t p = 0; p < lm.primitives.size(); ++p) {
    const PrimitiveInfo& info = lm.primitives[p];
    if (!info.used) continue;
    group[p].assign(info.positions.size(), kUnreferencedVertex);
    for (std::size_t v = 0; v < info.positions.size(); ++v) {
      const std::uint32_t w = lm.source.welded_of[p][v];
      if (w == kUnreferencedVertex) continue;
      // Vertices without an input normal (a primitive without NORMAL) join any group.
      const glm::dvec3 n = info.normals.empty() ? glm::dvec3(0.0) : info.normals[v];
      const double length = glm::length(n);
      std::uint32_t g = kUnreferencedVertex;
      for (std::uint32_t at = head[w]; at != kUnreferencedVertex; at = nodes[at].next) {
        const double ln = glm::length(nodes[at].normal);
        if (length == 0.0 || ln == 0.0 || glm::dot(n, nodes[at].normal) >= kSameNormal * length * ln) {
          g = nodes[at].id;
          break;
        }
      }
      if (g == kUnreferencedVertex) {
        g = group_count++;
        const auto node = static_cast<std::uint32_t>(nodes.size());
        nodes.push_back({n, g, kUnreferencedVertex});
        (tail[w] == kUnreferencedVertex ? head[w] : nodes[tail[w]].next) = node;
        tail[w] = node;
      }
      group[p][v] = g;
    }
  }
  // The triangles that add to the normals, in primitive and triangle order, and each group's
  // corners among them: the sums are gathered per group on the host threads, in that order.
  struct TriangleRef {
    std::uint32_t primitive, triangle;
  };
  std::vector<TriangleRef> refs;
  for (std::size_t p = 0; p < lm.primitives.size(); ++p) {
    const PrimitiveInfo& info = lm.primitives[p];
    if (!info.used) continue;
    for (std::size_t i = 0; i < info.triangles.size(); ++i) {
      const glm::uvec3 t = info.triangles[i];
      const std::uint32_t g0 = group[p][t.x], g1 = group[p][t.y], g2 = group[p][t.z];
      if (g0 == kUnreferencedVertex || g1 == kUnreferencedVertex || g2 == kUnreferencedVertex) continue;
      const std::uint32_t w0 = lm.source.welded_of[p][t.x], w1 = lm.source.welded_of[p][t.y],
                          w2 = lm.source.welded_of[p][t.z];
      if (w0 == w1 || w1 == w2 || w0 == w2) continue;  // collapsed by welding
      refs.push_back({std::uint32_t(p), std::uint32_t(i)});
    }
  }
  const CornerLists lists = corner_lists(group_count, refs.size(), [&](std::size_t r, int k) {
    return group[refs[r].primitive][lm.primitives[refs[r].primitive].triangles[refs[r].triangle][k]];
  });
  std::vector<glm::dvec3> sums(group_count, glm::dvec3(0.0));
  gather_angle_weighted_sums(sums, lists, [&](std::uint32_t r, glm::dvec3* x) {
    const std::vector<glm::dvec3>& at = out_positions[refs[r].primitive];
    const glm::uvec3 t = lm.primitives[refs[r].primitive].triangles[refs[r].triangle];
    x[0] = at[t.x], x[1] = at[t.y], x[2] = at[t.z];
  });
  std::vector<std::vector<glm::dvec3>> normals(lm.primitives.size());
  for (std::size_t p = 0; p < lm.primitives.size(); ++p) {
    const PrimitiveInfo& info = lm.primitives[p];
    if (!info.used) continue;
    normals[p].resize(info.positions.size());
    for (std::size_t v = 0; v < info.positions.size(); ++v) {
      const std::uint32_t g = group[p][v];
      const glm::dvec3 s = g == kUnreferencedVertex ? glm::dvec3(0.0) : sums[g];
      const double length = glm::length(s);
      if (length > 0.0)
        normals[p][v] = s / length;
      else if (!info.normals.empty() && glm::length(info.normals[v]) > 0.0)
        normals[p][v] = glm::normalize(info.normals[v]);
      else
        normals[p][v] = glm::dvec3(0.0, 0.0, 1.0);
    }
  }
  return normals;
}

// Per-vertex direction of increasing u on the surface (dP/du of every
// triangle, weighted by its corner angle at the vertex), made orthogonal to
// the vertex's normal: the direction MikkTSpace's tangent takes, up to its
// splitting rules. Zero where the uv are degenerate.
std::vector<glm::dvec3> uv_tangents(const std::vector<glm::dvec3>& x, const std::vector<glm::dvec2>& uv,
                                    const std::vector<glm::uvec3>& triangles,
                                    const std::vector<glm::dvec3>& normals) {
  std::vector<glm::dvec3> sum(x.size(), glm::dvec3(0.0));
  for (const glm::uvec3& t : triangles) {
    const glm::dvec3 e1 = x[t.y] - x[t.x], e2 = x[t.z] - x[t.x];
    const glm::dvec2 d1 = uv[t.y] - uv[t.x], d2 = uv[t.z] - uv[t.x];
    const double det = d1.x * d2.y - d2.x * d1.y;
    if (!(std::abs(det) > 0)) continue;
    const glm::dvec3 dpdu = (e1 * d2.y - e2 * d1.y) / det;
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 a = x[t[(k + 1) % 3]] - x[t[k]], b = x[t[(k + 2) % 3]] - x[t[k]];
      const double la = glm::length(a), lb = glm::length(b);
      if (!(la > 0 && lb > 0)) continue;
      const double angle = std::acos(std::clamp(glm::dot(a, b) / (la * lb), -1.0, 1.0));
      sum[t[k]] += angle * dpdu;
    }
  }
  for (std::size_t v = 0; v < x.size(); ++v) {
    glm::dvec3 t = sum[v] - glm::dot(sum[v], normals[v]) * normals[v];
    const double length = glm::length(t);
    sum[v] = length > 1e-12 * (glm::length(sum[v]) + 1e-300) ? t / length : glm::dvec3(0.0);
  }
  return sum;
}

// TANGENT after the edit (gltf_io/write.h: WriteOptions::update_tangents).
std::vector<std::vector<glm::dvec4>> carried_tangents(
    const LoadedMesh& lm, const std::vector<std::vector<glm::dvec3>>& out_positions,
    const std::vector<std::vector<glm::dvec3>>& written_normals) {
  std::vector<std::vector<glm::dvec4>> tangents(lm.primitives.size());
  bool any = false;
  for (const PrimitiveInfo& info : lm.primitives)
    any = any || (info.used && !info.tangents.empty() && info.normal_accessor >= 0);
  if (!any) return tangents;
  std::vector<std::vector<glm::dvec3>> in_positions(lm.primitives.size());
  for (std::size_t p = 0; p < lm.primitives.size(); ++p)
    if (lm.primitives[p].used) in_positions[p] = lm.primitives[p].positions;
  const std::vector<std::vector<glm::dvec3>> before = recompute_normals(lm, in_positions);
  const std::vector<std::vector<glm::dvec3>> after =
      written_normals.empty() ? recompute_normals(lm, out_positions) : written_normals;
  for (std::size_t p = 0; p < lm.primitives.size(); ++p) {
    const PrimitiveInfo& info = lm.primitives[p];
    // Without NORMAL a client computes flat normals and ignores TANGENT (glTF 2.0 §3.7.2.1).
    if (!info.used || info.tangents.empty() || info.normal_accessor < 0) continue;
    const std::vector<glm::dvec3>& x0 = info.positions;
    const std::vector<glm::dvec3>& x1 = out_positions[p];
    // The neighbourhood's rotation (host/mesh/vertex_rotations.h), where the
    // tangents' texture coordinates give no frame.
    std::vector<glm::dmat3> fitted(x0.size());
    vertex_rotations(fitted, info.triangles, x0, x1);
    // With the tangents' texture coordinates, the frame (uv tangent, normal)
    // before and after gives the turn; elsewhere the neighbourhood's Kabsch fit.
    const bool have_uv = info.tangent_uv.size() == x0.size();
    std::vector<glm::dvec3> uv_before, uv_after;
    if (have_uv) {
      uv_before = uv_tangents(x0, info.tangent_uv, info.triangles, before[p]);
      uv_after = uv_tangents(x1, info.tangent_uv, info.triangles, after[p]);
    }
    tangents[p].resize(info.tangents.size());
    for (std::size_t v = 0; v < info.tangents.size(); ++v) {
      glm::dvec3 normal = written_normals.empty() ? info.normals[v] : written_normals[p][v];
      const double normal_length = glm::length(normal);
      normal = normal_length > 0 ? normal / normal_length : after[p][v];
      const glm::dvec3 nb = before[p][v], na = after[p][v];
      glm::dmat3 rotation;
      if (have_uv && glm::length(uv_before[v]) > 0 && glm::length(uv_after[v]) > 0) {
        // R = F_after F_before^T with F = [t, n x t, n] orthonormal.
        const glm::dmat3 f0(uv_before[v], glm::cross(nb, uv_before[v]), nb);
        const glm::dmat3 f1(uv_after[v], glm::cross(na, uv_after[v]), na);
        rotation = f1 * glm::transpose(f0);
      } else {
        rotation = fitted[v];
      }
      glm::dvec3 t = rotation * glm::dvec3(info.tangents[v]);
      t -= glm::dot(t, normal) * normal;
      double length = glm::length(t);
      if (!(length > 1e-12)) {
        // The tangent was along the normal: any direction in the tangent plane.
        t = glm::cross(normal, std::abs(normal.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0));
        length = glm::length(t);
      }
      tangents[p][v] = glm::dvec4(t / length, info.tangents[v].w);
    }
  }
  return tangents;
}

std::vector<float> to_floats(const std::vector<glm::dvec3>& v) {
  std::vector<float> out(v.size() * 3);
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 3; ++k) out[3 * i + k] = static_cast<float>(v[i][k]);
  return out;
}

// OFF, OBJ or PLY (ASCII) with the vertices and triangles exactly as given:
// unreferenced and coincident vertices are kept, and a triangle fan that is
// not manifold is written as it is. %.17g round-trips every double (and so
// every float an input held) exactly.
void write_text_mesh(const std::filesystem::path& output, const Mesh& mesh, const std::string& ext) {
  std::string text;
  text.reserve(mesh.positions.size() * 64 + mesh.triangles.size() * 24);
  char line[128];
  auto vertex_line = [&](const char* prefix, const glm::dvec3& p) {
    std::snprintf(line, sizeof line, "%s%.17g %.17g %.17g\n", prefix, p.x, p.y, p.z);
    text += line;
  };
  if (ext == ".off") {
    text += "OFF\n" + std::to_string(mesh.positions.size()) + " " + std::to_string(mesh.triangles.size()) +
            " 0\n";
    for (const glm::dvec3& p : mesh.positions) vertex_line("", p);
    for (const glm::uvec3& t : mesh.triangles) {
      std::snprintf(line, sizeof line, "3 %u %u %u\n", t.x, t.y, t.z);
      text += line;
    }
  } else if (ext == ".obj") {
    text += "# written by meshwave\n";
    for (const glm::dvec3& p : mesh.positions) vertex_line("v ", p);
    for (const glm::uvec3& t : mesh.triangles) {
      std::snprintf(line, sizeof line, "f %u %u %u\n", t.x + 1, t.y + 1, t.z + 1);
      text += line;
    }
  } else {
    text += "ply\nformat ascii 1.0\ncomment written by meshwave\nelement vertex " +
            std::to_string(mesh.positions.size()) +
            "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
            std::to_string(mesh.triangles.size()) + "\nproperty list uchar int vertex_indices\nend_header\n";
    for (const glm::dvec3& p : mesh.positions) vertex_line("", p);
    for (const glm::uvec3& t : mesh.triangles) {
      std::snprintf(line, sizeof line, "3 %u %u %u\n", t.x, t.y, t.z);
      text += line;
    }
  }
  write_file_atomic(output, text);
}

void check_output(const Asset& asset, const std::filesystem::path& output, bool force) {
  if (output.empty()) throw UsageError("no output path given");
  if (!force && same_file(asset.path, output))
    throw IoError(output.string() + ": is the input file; refusing to overwrite it (pass --force)");
  std::error_code ec;
  const std::filesystem::path dir = output.parent_path().empty() ? "." : output.parent_path();
  if (!std::filesystem::is_directory(dir, ec))
    throw IoError(output.string() + ": folder " + dir.string() + " does not exist");
  if (std::filesystem::is_directory(output, ec)) throw IoError(output.string() + ": is a directory");
}

}  // namespace

void write_asset(const Asset& asset, int mesh_index, const std::vector<glm::dvec3>& positions,
                 const std::filesystem::path& output, const WriteOptions& options) {
  write_asset(asset, std::vector<MeshPositions>{{mesh_index, positions}}, output, options);
}

void write_asset(const Asset& asset, const std::vector<MeshPositions>& edits,
                 const std::filesystem::path& output, const WriteOptions& options) {
  const std::string out_name = output.string();
  const std::string ext = lower_extension(output);
  check_output(asset, output, options.force);
  for (const MeshPositions& e : edits) {
    if (e.mesh_index < 0 || static_cast<std::size_t>(e.mesh_index) >= asset.meshes.size())
      throw InputError(asset.path.string() + ": mesh " + std::to_string(e.mesh_index) + " does not exist");
    const LoadedMesh& lm = asset.meshes[e.mesh_index];
    if (e.positions.size() != lm.mesh.positions.size())
      throw InputError(asset.path.string() + ": mesh " + std::to_string(e.mesh_index) + ": " +
                       std::to_string(e.positions.size()) + " new positions for " +
                       std::to_string(lm.mesh.positions.size()) + " welded vertices");
    for (std::size_t w = 0; w < e.positions.size(); ++w)
      if (!std::isfinite(e.positions[w].x) || !std::isfinite(e.positions[w].y) ||
          !std::isfinite(e.positions[w].z))
        throw InputError(asset.path.string() + ": mesh " + std::to_string(e.mesh_index) +
                         ": new position of vertex " + std::to_string(w) + " is not finite");
  }

  const bool mesh_format = asset.format == AssetFormat::off || asset.format == AssetFormat::obj ||
                           asset.format == AssetFormat::ply;
  if (mesh_format) {
    // The file's own vertices, in its order and number (gltf_io/asset.h), each
    // moved as its welded vertex moved; the triangles as read.
    const LoadedMesh& lm = asset.meshes.at(0);
    Mesh mesh;
    if (lm.primitives.empty()) {
      // A mesh made in memory (no file read): written as it is.
      mesh = lm.mesh;
      for (const MeshPositions& e : edits) mesh.positions = e.positions;
    } else {
      mesh.positions = lm.primitives[0].positions;
      mesh.triangles = lm.primitives[0].triangles;
      for (const MeshPositions& e : edits) mesh.positions = moved_primitive_positions(lm, 0, e.positions);
    }
    if (ext == ".off" || ext == ".obj" || ext == ".ply") return write_text_mesh(output, mesh, ext);
    if (ext == ".glb" || ext == ".gltf") {
      PlainMeshOptions plain;
      plain.name = asset.meshes[0].name;
      return write_plain_mesh(output, mesh, plain);
    }
    throw UsageError(out_name + ": unknown output type '" + ext + "' (need .off, .obj, .ply, .glb or .gltf)");
  }
  if (ext != ".glb" && ext != ".gltf")
    throw UsageError(out_name + ": a glTF input can only be written as .glb or .gltf (got '" + ext + "')");
  const bool out_glb = ext == ".glb";

  json j = asset.json;
  Blob blob;
  std::vector<PendingAccessor> pending;
  // Accessor indices assigned in order after the existing ones.
  const std::size_t first_accessor = j.contains("accessors") ? j["accessors"].size() : 0;
  auto add_accessor = [&](std::size_t view, json accessor) {
    pending.push_back({view, std::move(accessor)});
    return static_cast<int>(first_accessor + pending.size() - 1);
  };

  for (const MeshPositions& e : edits) {
    const LoadedMesh& lm = asset.meshes[e.mesh_index];
    const std::string mesh_what = asset.path.string() + ": mesh " + std::to_string(e.mesh_index);
    // New positions of every original vertex.
    std::vector<std::vector<glm::dvec3>> out_positions(lm.primitives.size());
    for (std::size_t p = 0; p < lm.primitives.size(); ++p) {
      const PrimitiveInfo& info = lm.primitives[p];
      if (!info.used) continue;
      out_positions[p] = moved_primitive_positions(lm, p, e.positions);
      for (std::size_t v = 0; v < info.positions.size(); ++v) {
        const glm::dvec3 y = out_positions[p][v];
        for (int k = 0; k < 3; ++k)
          if (!std::isfinite(static_cast<float>(y[k])))
            throw InputError(mesh_what + " primitive " + std::to_string(p) + ": new position of vertex " +
                             std::to_string(v) + " overflows float");
        // Round to what is stored, so normals match the written geometry.
        out_positions[p][v] = glm::dvec3(glm::vec3(y));
      }
    }
    // Only a primitive with NORMAL gets normals (written, or carrying its TANGENT): a mesh
    // without any skips the work (a quarter of an edit's time at a million vertices).
    bool any_normal = false;
    for (const PrimitiveInfo& info : lm.primitives)
      any_normal = any_normal || (info.used && info.normal_accessor >= 0);
    const std::vector<std::vector<glm::dvec3>> normals = options.recompute_normals && any_normal
                                                             ? recompute_normals(lm, out_positions)
                                                             : std::vector<std::vector<glm::dvec3>>{};
    const std::vector<std::vector<glm::dvec4>> tangents =
        options.update_tangents ? carried_tangents(lm, out_positions, normals)
                                : std::vector<std::vector<glm::dvec4>>(lm.primitives.size());

    json& mesh_json = j["meshes"][e.mesh_index];
    json& primitives = mesh_json["primitives"];
    std::size_t old_target_count = 0;
    if (options.as_morph_target) {
      for (const json& prim : primitives)
        old_target_count =
            std::max<std::size_t>(old_target_count, prim.contains("targets") ? prim["targets"].size() : 0);
      // Adding a target changes the length of animated weights; refuse rather than corrupt them.
      if (j.contains("animations"))
        for (std::size_t a = 0; a < j["animations"].size(); ++a)
          for (const json& channel : j["animations"][a].value("channels", json::array()))
            if (channel.contains("target") && channel["target"].value("path", "") == "weights" &&
                channel["target"].contains("node")) {
              const json& node = j["nodes"][channel["target"]["node"].get<std::size_t>()];
              if (node.contains("mesh") && node["mesh"].get<int>() == e.mesh_index)
                throw InputError(mesh_what +
                                 ": cannot add a morph target: its weights are animated by animation " +
                                 std::to_string(a));
            }
    }
    for (std::size_t p = 0; p < lm.primitives.size(); ++p) {
      const PrimitiveInfo& info = lm.primitives[p];
      json& prim = primitives[p];
      if (!info.used) {
        if (options.as_morph_target) {
          // Every primitive of a mesh needs the same number of targets: a zero
          // displacement (an accessor without bufferView is all zeros).
          if (!prim.contains("attributes") || !prim["attributes"].contains("POSITION"))
            throw InputError(mesh_what + " primitive " + std::to_string(p) +
                             ": cannot add a morph target to a primitive without POSITION");
          const std::size_t count =
              j["accessors"][prim["attributes"]["POSITION"].get<std::size_t>()]["count"].get<std::size_t>();
          json zero = {{"componentType", kFloat},
                       {"count", count},
                       {"type", "VEC3"},
                       {"min", {0, 0, 0}},
                       {"max", {0, 0, 0}}};
          pending.push_back({SIZE_MAX, std::move(zero)});
          if (!prim.contains("targets")) prim["targets"] = json::array();
          prim["targets"].push_back({{"POSITION", static_cast<int>(first_accessor + pending.size() - 1)}});
        }
        continue;
      }
      std::vector<float> pos = to_floats(out_positions[p]);
      const bool has_normal = info.normal_accessor >= 0 && options.recompute_normals;
      if (!options.as_morph_target) {
        const std::size_t view = blob.add_floats(pos, kArrayBuffer);
        prim["attributes"]["POSITION"] = add_accessor(view, {{"componentType", kFloat},
                                                             {"count", info.positions.size()},
                                                             {"type", "VEC3"},
                                                             {"min", vec3_bounds(pos, true)},
                                                             {"max", vec3_bounds(pos, false)}});
        if (has_normal) {
          const std::size_t nview = blob.add_floats(to_floats(normals[p]), kArrayBuffer);
          prim["attributes"]["NORMAL"] = add_accessor(
              nview, {{"componentType", kFloat}, {"count", info.positions.size()}, {"type", "VEC3"}});
        }
        if (!tangents[p].empty()) {
          std::vector<float> t(4 * tangents[p].size());
          for (std::size_t v = 0; v < tangents[p].size(); ++v)
            for (int k = 0; k < 4; ++k) t[4 * v + k] = static_cast<float>(tangents[p][v][k]);
          const std::size_t tview = blob.add_floats(t, kArrayBuffer);
          prim["attributes"]["TANGENT"] = add_accessor(
              tview, {{"componentType", kFloat}, {"count", info.positions.size()}, {"type", "VEC4"}});
        }
      } else {
        // Displacement = written position - input position, in float.
        std::vector<float> delta(pos.size());
        for (std::size_t v = 0; v < info.positions.size(); ++v)
          for (int k = 0; k < 3; ++k)
            delta[3 * v + k] = pos[3 * v + k] - static_cast<float>(info.positions[v][k]);
        json target;
        const std::size_t view = blob.add_floats(delta, kArrayBuffer);
        target["POSITION"] = add_accessor(view, {{"componentType", kFloat},
                                                 {"count", info.positions.size()},
                                                 {"type", "VEC3"},
                                                 {"min", vec3_bounds(delta, true)},
                                                 {"max", vec3_bounds(delta, false)}});
        if (has_normal) {
          std::vector<float> ndelta = to_floats(normals[p]);
          for (std::size_t v = 0; v < info.positions.size(); ++v)
            for (int k = 0; k < 3; ++k) ndelta[3 * v + k] -= static_cast<float>(info.normals[v][k]);
          const std::size_t nview = blob.add_floats(ndelta, kArrayBuffer);
          target["NORMAL"] = add_accessor(
              nview, {{"componentType", kFloat}, {"count", info.positions.size()}, {"type", "VEC3"}});
        }
        if (!tangents[p].empty()) {
          // A morph target's TANGENT is the xyz displacement of the tangent (glTF 2.0 §3.7.2.2).
          std::vector<float> tdelta(3 * tangents[p].size());
          for (std::size_t v = 0; v < tangents[p].size(); ++v)
            for (int k = 0; k < 3; ++k)
              tdelta[3 * v + k] =
                  static_cast<float>(tangents[p][v][k]) - static_cast<float>(info.tangents[v][k]);
          const std::size_t tview = blob.add_floats(tdelta, kArrayBuffer);
          target["TANGENT"] = add_accessor(
              tview, {{"componentType", kFloat}, {"count", info.positions.size()}, {"type", "VEC3"}});
        }
        if (!prim.contains("targets")) prim["targets"] = json::array();
        prim["targets"].push_back(std::move(target));
      }
    }
    if (options.as_morph_target) {
      if (mesh_json.contains("weights"))
        mesh_json["weights"].push_back(1.0);
      else {
        json weights = json::array();
        for (std::size_t k = 0; k < old_target_count; ++k) weights.push_back(0.0);
        weights.push_back(1.0);
        mesh_json["weights"] = weights;
      }
      if (mesh_json.contains("extras") && mesh_json["extras"].is_object() &&
          mesh_json["extras"].contains("targetNames") && mesh_json["extras"]["targetNames"].is_array())
        mesh_json["extras"]["targetNames"].push_back(options.morph_target_name);
      else if (old_target_count == 0 && (!mesh_json.contains("extras") || mesh_json["extras"].is_object()))
        mesh_json["extras"]["targetNames"] = json::array({options.morph_target_name});
      if (j.contains("nodes"))
        for (json& node : j["nodes"])
          if (node.contains("mesh") && node["mesh"].get<int>() == e.mesh_index && node.contains("weights"))
            node["weights"].push_back(1.0);
    }
  }

  trace("write: new attributes");
  // Place the blob and external resources.
  std::vector<std::pair<std::filesystem::path, std::vector<std::uint8_t>>> side_files;
  if (!j.contains("buffers")) j["buffers"] = json::array();
  if (!j.contains("bufferViews")) j["bufferViews"] = json::array();
  std::vector<std::uint8_t> bin;
  bool have_bin = false;
  int blob_buffer = -1;
  std::size_t blob_offset = 0;
  const bool input_bin =
      asset.format == AssetFormat::glb && !asset.buffers.empty() && !j["buffers"][0].contains("uri");
  auto data_uri = [](const std::string& mime, std::span<const std::uint8_t> bytes) {
    return "data:" + mime + ";base64," + base64_encode(bytes);
  };
  if (out_glb) {
    have_bin = true;
    if (input_bin) {
      bin = asset.buffers[0];
      while (bin.size() % 4) bin.push_back(0);
      blob_offset = bin.size();
      bin.insert(bin.end(), blob.bytes.begin(), blob.bytes.end());
      blob_buffer = 0;
    } else {
      // A new buffer 0 holds the BIN chunk; every existing buffer moves up one.
      bin = blob.bytes;
      for (json& view : j["bufferViews"]) view["buffer"] = view["buffer"].get<int>() + 1;
      j["buffers"].insert(j["buffers"].begin(), json::object());
      blob_buffer = 0;
    }
    // Self-contained without URIs (the validator warns on data: URIs in a
    // .glb): every other buffer is folded into the BIN chunk (its views
    // repointed to buffer 0 at the shifted offset) and external images become
    // bufferViews of it.
    std::vector<std::size_t> base(j["buffers"].size(), 0);
    for (std::size_t b = 1; b < j["buffers"].size(); ++b) {
      const std::size_t src = input_bin ? b : b - 1;
      while (bin.size() % 4) bin.push_back(0);
      base[b] = bin.size();
      bin.insert(bin.end(), asset.buffers[src].begin(), asset.buffers[src].end());
    }
    for (json& view : j["bufferViews"]) {
      const std::size_t b = view["buffer"].get<std::size_t>();
      if (b == 0) continue;
      view["buffer"] = 0;
      view["byteOffset"] = view.value("byteOffset", std::size_t{0}) + base[b];
    }
    j["buffers"] = json::array({j["buffers"][0]});
    if (j.contains("images"))
      for (json& image : j["images"])
        if (image.contains("uri") && image["uri"].is_string()) {
          const std::string uri = image["uri"].get<std::string>();
          const std::vector<std::uint8_t> bytes =
              is_data_uri(uri) ? decode_data_uri(uri) : read_file_bytes(resource_path(asset, uri));
          while (bin.size() % 4) bin.push_back(0);
          j["bufferViews"].push_back(
              {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes.size()}});
          bin.insert(bin.end(), bytes.begin(), bytes.end());
          image["mimeType"] = mime_for(uri, image);
          image["bufferView"] = j["bufferViews"].size() - 1;
          image.erase("uri");
        }
    if (bin.empty()) bin.resize(4, 0);
    j["buffers"][0]["byteLength"] = bin.size();
  } else {
    if (input_bin) j["buffers"][0]["uri"] = data_uri("application/octet-stream", asset.buffers[0]);
    // Buffers without a uri of their own (decoded Draco or meshopt data,
    // gltf_io/decompress.h) are embedded too.
    for (std::size_t b = 0; b < j["buffers"].size() && b < asset.buffers.size(); ++b)
      if (!j["buffers"][b].contains("uri"))
        j["buffers"][b]["uri"] = data_uri("application/octet-stream", asset.buffers[b]);
    if (!blob.bytes.empty()) {
      blob_buffer = static_cast<int>(j["buffers"].size());
      j["buffers"].push_back(
          {{"byteLength", blob.bytes.size()}, {"uri", data_uri("application/octet-stream", blob.bytes)}});
    }
    // External files the output refers to must be beside it.
    std::error_code ec;
    const std::filesystem::path in_dir = asset.path.parent_path().empty() ? "." : asset.path.parent_path();
    const std::filesystem::path out_dir = output.parent_path().empty() ? "." : output.parent_path();
    if (!std::filesystem::equivalent(in_dir, out_dir, ec)) {
      auto copy_resource = [&](const std::string& uri) {
        if (is_data_uri(uri)) return;
        const std::filesystem::path target = out_dir / percent_decode(uri);
        std::vector<std::uint8_t> bytes = read_file_bytes(resource_path(asset, uri));
        if (std::filesystem::exists(target, ec)) {
          if (read_file_bytes(target) == bytes) return;
          if (!options.force)
            throw IoError(target.string() +
                          ": exists with other content; refusing to overwrite the resource '" + uri +
                          "' the output needs (pass --force)");
        }
        side_files.push_back({target, std::move(bytes)});
      };
      for (const json& buffer : j["buffers"])
        if (buffer.contains("uri")) copy_resource(buffer["uri"].get<std::string>());
      if (j.contains("images"))
        for (const json& image : j["images"])
          if (image.contains("uri") && image["uri"].is_string())
            copy_resource(image["uri"].get<std::string>());
    }
  }
  // Append the new views and accessors.
  const std::size_t first_view = j["bufferViews"].size();
  for (const Blob::View& v : blob.views) {
    json view = {{"buffer", blob_buffer}, {"byteOffset", blob_offset + v.offset}, {"byteLength", v.length}};
    if (v.target) view["target"] = v.target;
    j["bufferViews"].push_back(std::move(view));
  }
  if (!j.contains("accessors")) j["accessors"] = json::array();
  for (PendingAccessor& a : pending) {
    json accessor;
    if (a.blob_view != SIZE_MAX) accessor["bufferView"] = first_view + a.blob_view;
    for (auto& [key, value] : a.accessor.items()) accessor[key] = value;
    j["accessors"].push_back(std::move(accessor));
  }
  if (j["bufferViews"].empty()) j.erase("bufferViews");
  if (j["buffers"].empty()) j.erase("buffers");

  for (const auto& [path, bytes] : side_files) {
    std::error_code ec;
    std::filesystem::create_directories(path.parent_path(), ec);
    write_file_atomic(path, bytes);
  }
  if (out_glb) {
    trace("write: bin assembled");
    const std::vector<std::uint8_t> glb = build_glb(j.dump(), have_bin ? &bin : nullptr);
    trace("write: glb built");
    write_file_atomic(output, glb);
    trace("write: file written");
  } else {
    write_file_atomic(output, j.dump(2) + "\n");
  }
}

void write_plain_mesh(const std::filesystem::path& output, const Mesh& mesh,
                      const PlainMeshOptions& options) {
  const std::string name = output.string();
  const std::string ext = lower_extension(output);
  if (ext != ".glb" && ext != ".gltf")
    throw UsageError(name + ": plain meshes are written as .glb or .gltf (got '" + ext + "')");
  if (mesh.positions.empty() || mesh.triangles.empty())
    throw InputError(name + ": cannot write an empty mesh");
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.triangles[f][k] >= mesh.positions.size())
        throw InputError(name + ": triangle " + std::to_string(f) + " references vertex " +
                         std::to_string(mesh.triangles[f][k]) + " of " +
                         std::to_string(mesh.positions.size()));
  if (!options.uv.empty() && options.uv.size() != mesh.positions.size())
    throw InputError(name + ": " + std::to_string(options.uv.size()) + " uv for " +
                     std::to_string(mesh.positions.size()) + " vertices");
  for (std::size_t v = 0; v < mesh.positions.size(); ++v)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(static_cast<float>(mesh.positions[v][k])))
        throw InputError(name + ": vertex " + std::to_string(v) + " is not finite in float");
  {
    std::error_code ec;
    const std::filesystem::path dir = output.parent_path().empty() ? "." : output.parent_path();
    if (!std::filesystem::is_directory(dir, ec))
      throw IoError(name + ": folder " + dir.string() + " does not exist");
  }
  Blob blob;
  const std::vector<float> pos = to_floats(mesh.positions);
  json accessors = json::array();
  json attributes;
  blob.add_floats(pos, kArrayBuffer);
  accessors.push_back({{"bufferView", 0},
                       {"componentType", kFloat},
                       {"count", mesh.positions.size()},
                       {"type", "VEC3"},
                       {"min", vec3_bounds(pos, true)},
                       {"max", vec3_bounds(pos, false)}});
  attributes["POSITION"] = 0;
  if (options.normals) {
    Mesh rounded = mesh;
    for (glm::dvec3& p : rounded.positions) p = glm::dvec3(glm::vec3(p));
    blob.add_floats(to_floats(angle_weighted_normals(rounded)), kArrayBuffer);
    attributes["NORMAL"] = accessors.size();
    accessors.push_back({{"bufferView", blob.views.size() - 1},
                         {"componentType", kFloat},
                         {"count", mesh.positions.size()},
                         {"type", "VEC3"}});
  }
  if (!options.uv.empty()) {
    std::vector<float> uv(options.uv.size() * 2);
    for (std::size_t v = 0; v < options.uv.size(); ++v) {
      uv[2 * v] = static_cast<float>(options.uv[v].x);
      uv[2 * v + 1] = static_cast<float>(options.uv[v].y);
    }
    blob.add_floats(uv, kArrayBuffer);
    attributes["TEXCOORD_0"] = accessors.size();
    accessors.push_back({{"bufferView", blob.views.size() - 1},
                         {"componentType", kFloat},
                         {"count", options.uv.size()},
                         {"type", "VEC2"}});
  }
  std::vector<std::uint32_t> indices(mesh.triangles.size() * 3);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) indices[3 * f + k] = mesh.triangles[f][k];
  blob.add_bytes(indices.data(), indices.size() * 4, kElementArrayBuffer);
  const std::size_t index_accessor = accessors.size();
  accessors.push_back({{"bufferView", blob.views.size() - 1},
                       {"componentType", kUnsignedInt},
                       {"count", indices.size()},
                       {"type", "SCALAR"}});

  json j;
  j["asset"] = {{"version", "2.0"}, {"generator", "meshwave"}};
  j["scene"] = 0;
  j["scenes"] = json::array({{{"nodes", {0}}}});
  j["nodes"] = json::array({{{"mesh", 0}, {"name", options.name}}});
  j["meshes"] = json::array(
      {{{"name", options.name},
        {"primitives",
         json::array({{{"attributes", attributes}, {"indices", index_accessor}, {"mode", 4}}})}}});
  j["accessors"] = accessors;
  json views = json::array();
  for (const Blob::View& v : blob.views)
    views.push_back(
        {{"buffer", 0}, {"byteOffset", v.offset}, {"byteLength", v.length}, {"target", v.target}});
  j["bufferViews"] = views;
  if (ext == ".glb") {
    j["buffers"] = json::array({{{"byteLength", blob.bytes.size()}}});
    write_file_atomic(output, build_glb(j.dump(), &blob.bytes));
  } else {
    j["buffers"] =
        json::array({{{"byteLength", blob.bytes.size()},
                      {"uri", "data:application/octet-stream;base64," + base64_encode(blob.bytes)}}});
    write_file_atomic(output, j.dump(2) + "\n");
  }
}

}  // namespace meshwave::io
