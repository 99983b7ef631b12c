#include "host/pipeline/edits.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>
#include <nlohmann/json.hpp>
#include <set>

#include "gltf_io/asset.h"
#include "host/common/errors.h"
#include "host/common/files.h"
#include "host/common/json_reader.h"

namespace meshwave::pipeline {

namespace {

using nlohmann::json;

class Reader : public JsonFieldReader {
 public:
  using JsonFieldReader::JsonFieldReader;

  const json& required(const json& object, const std::string& where, const std::string& key,
                       const std::string& expected) const {
    if (!object.contains(key)) fail(where + "." + key, expected + " (missing)");
    return object[key];
  }

  glm::dvec3 vec3(const json& value, const std::string& key) const {
    if (!value.is_array() || value.size() != 3)
      fail(key, "a point or vector [x, y, z] of three numbers", &value);
    glm::dvec3 v;
    for (int i = 0; i < 3; ++i) v[i] = number(value[i], key, "a point or vector [x, y, z] of three numbers");
    return v;
  }

  Selection selection(const json& value, const std::string& key) const {
    Selection s;
    const char* expected =
        "\"all\" or an object with one of \"indices\": [i, ...], \"sphere\": {\"center\", \"radius\"}, "
        "\"box\": {\"min\", \"max\"}";
    if (value.is_string()) {
      if (value.get<std::string>() != "all") fail(key, expected, &value);
      return s;
    }
    if (!value.is_object()) fail(key, expected, &value);
    only_keys(value, key, {"indices", "sphere", "box"});
    if (value.size() != 1) fail(key, std::string("exactly one of ") + expected, &value);
    if (value.contains("indices")) {
      const json& list = value["indices"];
      const std::string k = key + ".indices";
      if (!list.is_array() || list.empty())
        fail(k, "a non-empty list of proxy vertex indices (integers >= 0)", &list);
      s.kind = SelectionKind::indices;
      for (const auto& i : list) {
        if (!i.is_number_integer() || i.get<long long>() < 0)
          fail(k, "a non-empty list of proxy vertex indices (integers >= 0)", &i);
        s.indices.push_back(static_cast<std::size_t>(i.get<long long>()));
      }
    } else if (value.contains("sphere")) {
      const json& sphere = value["sphere"];
      const std::string k = key + ".sphere";
      if (!sphere.is_object()) fail(k, "{\"center\": [x, y, z], \"radius\": r}", &sphere);
      only_keys(sphere, k, {"center", "radius"});
      s.kind = SelectionKind::sphere;
      s.center = vec3(required(sphere, k, "center", "a point [x, y, z]"), k + ".center");
      s.radius = number(required(sphere, k, "radius", "a radius >= 0"), k + ".radius", "a radius >= 0");
      if (s.radius < 0) fail(k + ".radius", "a radius >= 0", &sphere["radius"]);
    } else {
      const json& box = value["box"];
      const std::string k = key + ".box";
      if (!box.is_object()) fail(k, "{\"min\": [x, y, z], \"max\": [x, y, z]}", &box);
      only_keys(box, k, {"min", "max"});
      s.kind = SelectionKind::box;
      s.box_min = vec3(required(box, k, "min", "a corner [x, y, z]"), k + ".min");
      s.box_max = vec3(required(box, k, "max", "a corner [x, y, z]"), k + ".max");
      for (int i = 0; i < 3; ++i)
        if (s.box_min[i] > s.box_max[i]) fail(k, "min <= max on every axis", &box);
    }
    return s;
  }

  void pivot(const json& object, const std::string& where, Transform& t) const {
    if (!object.contains("pivot")) return;
    t.has_pivot = true;
    t.pivot = vec3(object["pivot"], where + ".pivot");
  }

  Transform transform(const json& op, const std::string& where) const {
    const int count = int(op.contains("translate")) + int(op.contains("rotate")) + int(op.contains("scale"));
    if (count != 1)
      fail(where, "exactly one transform key: \"translate\", \"rotate\" or \"scale\" (found " +
                      std::to_string(count) + ")");
    Transform t;
    if (op.contains("translate")) {
      t.kind = TransformKind::translate;
      t.translation = vec3(op["translate"], where + ".translate");
    } else if (op.contains("rotate")) {
      const json& r = op["rotate"];
      const std::string k = where + ".rotate";
      if (!r.is_object())
        fail(k, "{\"axis\": [x, y, z], \"degrees\": a, \"pivot\": [x, y, z] (optional)}", &r);
      only_keys(r, k, {"axis", "degrees", "pivot"});
      t.kind = TransformKind::rotate;
      t.axis = vec3(required(r, k, "axis", "an axis direction [x, y, z]"), k + ".axis");
      const double length = glm::length(t.axis);
      if (!(length > 0)) fail(k + ".axis", "a non-zero axis direction [x, y, z]", &r["axis"]);
      t.axis /= length;
      t.degrees =
          number(required(r, k, "degrees", "an angle in degrees"), k + ".degrees", "an angle in degrees");
      pivot(r, k, t);
    } else {
      const json& s = op["scale"];
      const std::string k = where + ".scale";
      const char* expected = "{\"factor\": f or [fx, fy, fz], \"pivot\": [x, y, z] (optional)}";
      if (!s.is_object()) fail(k, expected, &s);
      only_keys(s, k, {"factor", "pivot"});
      t.kind = TransformKind::scale;
      const json& f = required(s, k, "factor", "a factor f or [fx, fy, fz]");
      if (f.is_number())
        t.factors = glm::dvec3(number(f, k + ".factor", "a factor f or [fx, fy, fz]"));
      else
        t.factors = vec3(f, k + ".factor");
      pivot(s, k, t);
    }
    return t;
  }
};

bool selected(const Selection& s, const glm::dvec3& p) {
  switch (s.kind) {
    case SelectionKind::all:
      return true;
    case SelectionKind::indices:
      return false;  // handled by the caller
    case SelectionKind::sphere: {
      const glm::dvec3 d = p - s.center;
      return glm::dot(d, d) <= s.radius * s.radius;
    }
    case SelectionKind::box:
      return p.x >= s.box_min.x && p.y >= s.box_min.y && p.z >= s.box_min.z && p.x <= s.box_max.x &&
             p.y <= s.box_max.y && p.z <= s.box_max.z;
  }
  return false;
}

const char* selection_name(SelectionKind kind) {
  switch (kind) {
    case SelectionKind::all:
      return "all";
    case SelectionKind::indices:
      return "indices";
    case SelectionKind::sphere:
      return "sphere";
    case SelectionKind::box:
      return "box";
  }
  return "?";
}

// Rodrigues' rotation of `v` about the unit `axis` by `radians`.
glm::dvec3 rotate(const glm::dvec3& v, const glm::dvec3& axis, double radians) {
  const double c = std::cos(radians), s = std::sin(radians);
  return v * c + glm::cross(axis, v) * s + axis * glm::dot(axis, v) * (1.0 - c);
}

}  // namespace

EditScript parse_edit_script(const std::string& text, const std::string& source) {
  json root = parse_json_document(text, source);
  Reader reader(source);
  const json* operations = &root;
  if (root.is_object()) {
    reader.only_keys(root, "(top level)", {"operations"});
    if (!root.contains("operations")) reader.fail("operations", "a list of operations (missing)");
    operations = &root["operations"];
  }
  if (!operations->is_array())
    reader.fail("operations",
                "a list of operations {\"select\": ..., \"translate\"|\"rotate\"|\"scale\": ...}",
                operations);
  EditScript script;
  script.source = source;
  for (std::size_t i = 0; i < operations->size(); ++i) {
    const std::string where = "operations[" + std::to_string(i) + "]";
    const json& op = (*operations)[i];
    if (!op.is_object())
      reader.fail(where, "an operation {\"select\": ..., \"translate\"|\"rotate\"|\"scale\": ...}", &op);
    reader.only_keys(op, where, {"select", "translate", "rotate", "scale"});
    EditOperation operation;
    operation.label = where;
    if (!op.contains("select"))
      reader.fail(where + ".select",
                  "a selection: \"all\", {\"indices\"}, {\"sphere\"} or {\"box\"} (missing)");
    operation.selection = reader.selection(op["select"], where + ".select");
    operation.transform = reader.transform(op, where);
    script.operations.push_back(std::move(operation));
  }
  return script;
}

EditScript load_edit_script(const std::filesystem::path& path) {
  const auto bytes = read_file_bytes(path);
  return parse_edit_script(std::string(bytes.begin(), bytes.end()), path.string());
}

std::vector<glm::dvec3> apply_edit_script(const EditScript& script,
                                          std::span<const glm::dvec3> proxy_positions,
                                          const EditOptions& options, EditReport* report) {
  std::vector<glm::dvec3> positions(proxy_positions.begin(), proxy_positions.end());
  std::vector<std::size_t> chosen;
  for (const EditOperation& op : script.operations) {
    chosen.clear();
    const std::span<const glm::dvec3> tested =
        options.select_from == SelectFrom::input ? proxy_positions : std::span<const glm::dvec3>(positions);
    if (op.selection.kind == SelectionKind::indices) {
      std::vector<bool> seen(positions.size(), false);
      for (std::size_t index : op.selection.indices) {
        if (index >= positions.size())
          throw InputError(script.source + ": \"" + op.label + ".select.indices\": index " +
                           std::to_string(index) + " is out of range (the proxy has " +
                           std::to_string(positions.size()) + " vertices)");
        if (!seen[index]) chosen.push_back(index);
        seen[index] = true;
      }
    } else {
      for (std::size_t i = 0; i < positions.size(); ++i)
        if (selected(op.selection, tested[i])) chosen.push_back(i);
    }
    if (report) report->selected.push_back(chosen.size());
    if (chosen.empty()) {
      if (report)
        report->warnings.push_back(script.source + ": " + op.label + ": the " +
                                   selection_name(op.selection.kind) +
                                   " selection matches no proxy vertex; the operation does nothing");
      continue;
    }
    const Transform& t = op.transform;
    glm::dvec3 pivot = t.pivot;
    if (!t.has_pivot) {
      pivot = glm::dvec3(0.0);
      for (std::size_t i : chosen) pivot += positions[i];
      pivot /= double(chosen.size());
    }
    const double radians = t.degrees * glm::pi<double>() / 180.0;
    for (std::size_t i : chosen) {
      glm::dvec3& p = positions[i];
      switch (t.kind) {
        case TransformKind::translate:
          p += t.translation;
          break;
        case TransformKind::rotate:
          p = pivot + rotate(p - pivot, t.axis, radians);
          break;
        case TransformKind::scale:
          p = pivot + (p - pivot) * t.factors;
          break;
      }
    }
  }
  return positions;
}

std::vector<glm::dvec3> read_edited_proxy(const std::filesystem::path& path, const Mesh& proxy) {
  io::LoadOptions options;
  options.weld_tolerance = 0.0;
  const io::Asset asset = io::load_asset(path, options);
  const std::string name = path.string();
  for (const io::LoadedMesh& loaded : asset.meshes) {
    for (const io::PrimitiveInfo& primitive : loaded.primitives) {
      if (primitive.mode != 4) continue;
      if (primitive.positions.size() != proxy.positions.size())
        throw InputError(name + ": the edited proxy has " + std::to_string(primitive.positions.size()) +
                         " vertices, the proxy " + std::to_string(proxy.positions.size()) +
                         " (move vertices only; the vertex count and order must stay)");
      if (primitive.triangles.size() != proxy.triangles.size())
        throw InputError(name + ": the edited proxy has " + std::to_string(primitive.triangles.size()) +
                         " triangles, the proxy " + std::to_string(proxy.triangles.size()) +
                         " (the connectivity changed)");
      for (std::size_t t = 0; t < proxy.triangles.size(); ++t)
        if (primitive.triangles[t] != proxy.triangles[t])
          throw InputError(name + ": triangle " + std::to_string(t) +
                           " of the edited proxy differs from the proxy's" +
                           " (the connectivity changed; move vertices only)");
      return primitive.positions;
    }
  }
  throw InputError(name + ": no triangle primitive to read the edited proxy from");
}

}  // namespace meshwave::pipeline
