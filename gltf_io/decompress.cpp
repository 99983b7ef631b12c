#include "gltf_io/decompress.h"

#include <draco/compression/decode.h>
#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <type_traits>

#include "gltf_io/gltf_common.h"
#include "host/common/errors.h"

namespace meshwave::io::gltf {
namespace {

using json = nlohmann::ordered_json;

constexpr const char* kMeshopt = "EXT_meshopt_compression";
constexpr const char* kDraco = "KHR_draco_mesh_compression";

struct Context {
  const std::string& file;
  std::size_t budget;
  std::size_t used = 0;

  [[noreturn]] void fail(const std::string& message) const { throw InputError(file + ": " + message); }

  // A non-negative integer member; `fallback` when absent and one is given.
  std::size_t integer(const json& object, const char* key, const std::string& what,
                      std::optional<std::size_t> fallback = std::nullopt) const {
    if (!object.is_object() || !object.contains(key)) {
      if (fallback) return *fallback;
      fail(what + ": " + key + " is missing");
    }
    const json& v = object[key];
    if (!v.is_number_integer() || v.get<long long>() < 0)
      fail(what + ": " + key + " is not a non-negative integer");
    return static_cast<std::size_t>(v.get<long long>());
  }

  void charge(std::size_t bytes, const std::string& what) {
    if (bytes > budget - std::min(budget, used))
      fail(what + ": decoding needs " + std::to_string(bytes) + " more bytes, beyond the budget of " +
           std::to_string(budget) +
           " decoded bytes for this input (the larger of 64 MiB and 256 per input byte)");
    used += bytes;
  }
};

const json* extension_of(const json& object, const char* name) {
  if (!object.is_object() || !object.contains("extensions")) return nullptr;
  const json& extensions = object["extensions"];
  if (!extensions.is_object() || !extensions.contains(name)) return nullptr;
  return &extensions[name];
}

void erase_extension(json& object, const char* name) {
  if (!object.is_object() || !object.contains("extensions") || !object["extensions"].is_object()) return;
  object["extensions"].erase(name);
  if (object["extensions"].empty()) object.erase("extensions");
}

void drop_extension_name(json& j, const char* name) {
  for (const char* key : {"extensionsUsed", "extensionsRequired"}) {
    if (!j.contains(key) || !j[key].is_array()) continue;
    json& list = j[key];
    for (std::size_t i = list.size(); i-- > 0;)
      if (list[i].is_string() && list[i].get<std::string>() == name) list.erase(i);
    if (list.empty()) j.erase(key);
  }
}

bool named_in(const json& j, const char* name) {
  for (const char* key : {"extensionsUsed", "extensionsRequired"})
    if (j.contains(key) && j[key].is_array())
      for (const json& n : j[key])
        if (n.is_string() && n.get<std::string>() == name) return true;
  return false;
}

// ---- EXT_meshopt_compression ------------------------------------------------

// For messages: the first mesh primitive whose attribute or indices read
// each bufferView ("mesh 0 primitive 0 POSITION"), by view index.
std::map<std::size_t, std::string> view_users(const json& j) {
  std::map<std::size_t, std::string> users;
  if (!j.contains("meshes") || !j["meshes"].is_array() || !j.contains("accessors") ||
      !j["accessors"].is_array())
    return users;
  const json& accessors = j["accessors"];
  auto note = [&](const json& index, const std::string& who) {
    if (!index.is_number_unsigned() || index.get<std::size_t>() >= accessors.size()) return;
    const json& a = accessors[index.get<std::size_t>()];
    if (!a.is_object() || !a.contains("bufferView") || !a["bufferView"].is_number_unsigned()) return;
    users.emplace(a["bufferView"].get<std::size_t>(), who);
  };
  for (std::size_t m = 0; m < j["meshes"].size(); ++m) {
    const json& mesh = j["meshes"][m];
    if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
    for (std::size_t p = 0; p < mesh["primitives"].size(); ++p) {
      const json& prim = mesh["primitives"][p];
      if (!prim.is_object()) continue;
      const std::string who = "mesh " + std::to_string(m) + " primitive " + std::to_string(p);
      if (prim.contains("indices")) note(prim["indices"], who + " indices");
      if (prim.contains("attributes") && prim["attributes"].is_object())
        for (const auto& [name, index] : prim["attributes"].items()) note(index, who + " " + name);
    }
  }
  return users;
}

void decode_meshopt_view(Context& ctx, json& j, std::vector<std::vector<std::uint8_t>>& buffers,
                         std::vector<char>& allocated, std::size_t index, const std::string& user) {
  json& view = j["bufferViews"][index];
  const std::string what =
      (user.empty() ? "" : user + ", ") + "bufferView " + std::to_string(index) + " (" + kMeshopt + ")";
  const json& ext = *extension_of(view, kMeshopt);
  if (!ext.is_object()) ctx.fail(what + ": the extension is not an object");
  const std::size_t source = ctx.integer(ext, "buffer", what);
  if (source >= buffers.size())
    ctx.fail(what + ": buffer " + std::to_string(source) + " does not resolve (" +
             std::to_string(buffers.size()) + " buffers)");
  if (is_meshopt_fallback_buffer(j["buffers"][source]))
    ctx.fail(what + ": the compressed data is in fallback buffer " + std::to_string(source));
  const std::size_t offset = ctx.integer(ext, "byteOffset", what, 0);
  const std::size_t length = ctx.integer(ext, "byteLength", what);
  if (offset > buffers[source].size() || length > buffers[source].size() - offset)
    ctx.fail(what + ": byteOffset " + std::to_string(offset) + " + byteLength " + std::to_string(length) +
             " overruns buffer " + std::to_string(source) + " of " + std::to_string(buffers[source].size()) +
             " bytes");
  const std::size_t stride = ctx.integer(ext, "byteStride", what);
  const std::size_t count = ctx.integer(ext, "count", what);
  if (!ext.contains("mode") || !ext["mode"].is_string()) ctx.fail(what + ": mode is missing");
  const std::string mode = ext["mode"].get<std::string>();
  const std::string filter = ext.contains("filter") && ext["filter"].is_string()
                                 ? ext["filter"].get<std::string>()
                                 : std::string("NONE");
  if (mode == "ATTRIBUTES") {
    if (stride == 0 || stride % 4 != 0 || stride > 256)
      ctx.fail(what + ": byteStride " + std::to_string(stride) + " is not a multiple of 4 in [4, 256]");
  } else if (mode == "TRIANGLES" || mode == "INDICES") {
    if (stride != 2 && stride != 4)
      ctx.fail(what + ": byteStride " + std::to_string(stride) + " is not 2 or 4");
    if (mode == "TRIANGLES" && count % 3 != 0)
      ctx.fail(what + ": count " + std::to_string(count) + " is not a multiple of 3 for TRIANGLES");
    if (filter != "NONE") ctx.fail(what + ": filter " + filter + " is only allowed with mode ATTRIBUTES");
  } else {
    ctx.fail(what + ": mode '" + mode + "' is not ATTRIBUTES, TRIANGLES or INDICES");
  }
  if (count > std::numeric_limits<std::size_t>::max() / 256)
    ctx.fail(what + ": count " + std::to_string(count) + " is too large");
  const std::size_t decoded = count * stride;

  // Where the decoded bytes go: the view's own place in its (fallback) buffer.
  const std::size_t target = ctx.integer(view, "buffer", what);
  if (target >= buffers.size())
    ctx.fail(what + ": buffer " + std::to_string(target) + " does not resolve (" +
             std::to_string(buffers.size()) + " buffers)");
  const std::size_t target_offset = ctx.integer(view, "byteOffset", what, 0);
  const std::size_t target_length = ctx.integer(view, "byteLength", what);
  if (decoded > target_length)
    ctx.fail(what + ": count " + std::to_string(count) + " x byteStride " + std::to_string(stride) +
             " is more than the view's byteLength " + std::to_string(target_length));
  if (!allocated[target]) {
    // A fallback buffer gets its declared length (charged to the budget once).
    const std::size_t declared =
        ctx.integer(j["buffers"][target], "byteLength", "buffer " + std::to_string(target));
    ctx.charge(declared, "buffer " + std::to_string(target));
    buffers[target].assign(declared, 0);
    allocated[target] = 1;
  }
  std::vector<std::uint8_t>& destination = buffers[target];
  if (target_offset > destination.size() || decoded > destination.size() - target_offset)
    ctx.fail(what + ": byteOffset " + std::to_string(target_offset) + " + " + std::to_string(decoded) +
             " decoded bytes overrun buffer " + std::to_string(target) + " of " +
             std::to_string(destination.size()) + " bytes");
  if (decoded == 0) ctx.fail(what + ": count is zero");

  std::uint8_t* out = destination.data() + target_offset;
  const unsigned char* in = buffers[source].data() + offset;
  int rc = 0;
  if (mode == "ATTRIBUTES") {
    rc = meshopt_decodeVertexBuffer(out, count, stride, in, length);
  } else if (mode == "TRIANGLES") {
    rc = meshopt_decodeIndexBuffer(out, count, stride, in, length);
  } else {
    rc = meshopt_decodeIndexSequence(out, count, stride, in, length);
  }
  if (rc != 0)
    ctx.fail(what + ": the " + mode + " stream does not decode (meshoptimizer error " + std::to_string(rc) +
             ")");
  if (filter == "OCTAHEDRAL") {
    if (stride != 4 && stride != 8) ctx.fail(what + ": OCTAHEDRAL needs byteStride 4 or 8");
    meshopt_decodeFilterOct(out, count, stride);
  } else if (filter == "QUATERNION") {
    if (stride != 8) ctx.fail(what + ": QUATERNION needs byteStride 8");
    meshopt_decodeFilterQuat(out, count, stride);
  } else if (filter == "EXPONENTIAL") {
    meshopt_decodeFilterExp(out, count, stride);
  } else if (filter != "NONE") {
    ctx.fail(what + ": filter '" + filter + "' is not NONE, OCTAHEDRAL, QUATERNION or EXPONENTIAL");
  }
  erase_extension(view, kMeshopt);
}

// ---- KHR_draco_mesh_compression ---------------------------------------------

// Writes one Draco attribute value as `components` values of type T.
template <class T>
bool put_value(const draco::PointAttribute& attribute, draco::AttributeValueIndex index, int components,
               bool normalized, std::uint8_t* destination) {
  T values[16];
  if constexpr (std::is_integral_v<T>) {
    const bool from_float =
        attribute.data_type() == draco::DT_FLOAT32 || attribute.data_type() == draco::DT_FLOAT64;
    if (normalized && from_float) {
      float f[16];
      if (!attribute.ConvertValue<float>(index, static_cast<int8_t>(components), f)) return false;
      constexpr double top = static_cast<double>(std::numeric_limits<T>::max());
      constexpr double bottom = std::is_signed_v<T> ? -1.0 : 0.0;
      for (int c = 0; c < components; ++c)
        values[c] = static_cast<T>(std::lround(std::clamp(static_cast<double>(f[c]), bottom, 1.0) * top));
      std::memcpy(destination, values, sizeof(T) * components);
      return true;
    }
  }
  if (!attribute.ConvertValue<T>(index, static_cast<int8_t>(components), values)) return false;
  std::memcpy(destination, values, sizeof(T) * components);
  return true;
}

bool put_component_value(int component_type, const draco::PointAttribute& attribute,
                         draco::AttributeValueIndex index, int components, bool normalized,
                         std::uint8_t* destination) {
  switch (component_type) {
    case kByte:
      return put_value<std::int8_t>(attribute, index, components, normalized, destination);
    case kUnsignedByte:
      return put_value<std::uint8_t>(attribute, index, components, normalized, destination);
    case kShort:
      return put_value<std::int16_t>(attribute, index, components, normalized, destination);
    case kUnsignedShort:
      return put_value<std::uint16_t>(attribute, index, components, normalized, destination);
    case kUnsignedInt:
      return put_value<std::uint32_t>(attribute, index, components, normalized, destination);
    case kFloat:
      return put_value<float>(attribute, index, components, normalized, destination);
    default:
      return false;
  }
}

struct DracoOutput {
  std::vector<std::uint8_t> bytes;
  std::size_t buffer = 0;  // its index in json.buffers
};

// Appends a view of `length` bytes at a 4-aligned offset of `output`; returns
// (view index, offset).
std::pair<std::size_t, std::size_t> add_view(Context& ctx, json& j, DracoOutput& output, std::size_t length,
                                             std::size_t stride, int target, const std::string& what) {
  const std::size_t pad = (4 - output.bytes.size() % 4) % 4;
  ctx.charge(length + pad, what);
  output.bytes.resize(output.bytes.size() + pad);
  const std::size_t offset = output.bytes.size();
  output.bytes.resize(offset + length, 0);
  json view = {{"buffer", output.buffer}, {"byteOffset", offset}, {"byteLength", length}};
  if (stride) view["byteStride"] = stride;
  view["target"] = target;
  if (!j.contains("bufferViews") || !j["bufferViews"].is_array()) j["bufferViews"] = json::array();
  j["bufferViews"].push_back(std::move(view));
  return {j["bufferViews"].size() - 1, offset};
}

json& accessor_at(Context& ctx, json& j, std::size_t index, const std::string& what) {
  if (!j.contains("accessors") || !j["accessors"].is_array() || index >= j["accessors"].size())
    ctx.fail(what + ": accessor " + std::to_string(index) + " does not resolve");
  json& a = j["accessors"][index];
  if (!a.is_object()) ctx.fail(what + ": accessor " + std::to_string(index) + " is not an object");
  if (a.contains("bufferView"))
    ctx.fail(what + ": accessor " + std::to_string(index) +
             " has a bufferView (a Draco-decoded accessor must have none; is it shared by two compressed "
             "primitives?)");
  return a;
}

void decode_draco_primitive(Context& ctx, json& j, const std::vector<std::vector<std::uint8_t>>& buffers,
                            DracoOutput& output, json& prim, const std::string& what) {
  const json& ext = *extension_of(prim, kDraco);
  if (!ext.is_object()) ctx.fail(what + ": the extension is not an object");
  const std::size_t view_index = ctx.integer(ext, "bufferView", what);
  if (!j.contains("bufferViews") || !j["bufferViews"].is_array() || view_index >= j["bufferViews"].size())
    ctx.fail(what + ": bufferView " + std::to_string(view_index) + " does not resolve");
  const json& view = j["bufferViews"][view_index];
  const std::string vwhat = what + " bufferView " + std::to_string(view_index);
  const std::size_t buffer = ctx.integer(view, "buffer", vwhat);
  if (buffer >= buffers.size()) ctx.fail(vwhat + ": buffer " + std::to_string(buffer) + " does not resolve");
  const std::size_t offset = ctx.integer(view, "byteOffset", vwhat, 0);
  const std::size_t length = ctx.integer(view, "byteLength", vwhat);
  if (offset > buffers[buffer].size() || length > buffers[buffer].size() - offset)
    ctx.fail(vwhat + " overruns buffer " + std::to_string(buffer));
  if (ctx.integer(prim, "mode", what, 4) != 4)
    ctx.fail(what + ": a Draco-compressed primitive must be TRIANGLES");
  if (!ext.contains("attributes") || !ext["attributes"].is_object())
    ctx.fail(what + ": attributes is missing");
  if (!prim.contains("attributes") || !prim["attributes"].is_object())
    ctx.fail(what + ": the primitive has no attributes");

  draco::DecoderBuffer stream;
  stream.Init(reinterpret_cast<const char*>(buffers[buffer].data() + offset), length);
  const auto geometry = draco::Decoder::GetEncodedGeometryType(&stream);
  if (!geometry.ok())
    ctx.fail(what + ": the Draco stream does not decode: " + geometry.status().error_msg_string());
  if (geometry.value() != draco::TRIANGULAR_MESH)
    ctx.fail(what + ": the Draco stream holds a point cloud, not a triangle mesh");
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&stream);
  if (!decoded.ok())
    ctx.fail(what + ": the Draco stream does not decode: " + decoded.status().error_msg_string());
  const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
  const std::size_t points = mesh->num_points();
  const std::size_t faces = mesh->num_faces();

  // Indices.
  if (!prim.contains("indices")) ctx.fail(what + ": a Draco-compressed primitive needs indices");
  {
    const std::size_t index = ctx.integer(prim, "indices", what);
    const std::string iwhat = what + " indices accessor " + std::to_string(index);
    json& a = accessor_at(ctx, j, index, what);
    const std::size_t count = ctx.integer(a, "count", iwhat);
    if (count != 3 * faces)
      ctx.fail(iwhat + ": count is " + std::to_string(count) + " but the Draco stream decodes " +
               std::to_string(faces) + " triangles (" + std::to_string(3 * faces) + " indices)");
    const std::size_t component_type = ctx.integer(a, "componentType", iwhat);
    std::size_t size = 0;
    if (component_type == kUnsignedByte) size = 1;
    if (component_type == kUnsignedShort) size = 2;
    if (component_type == kUnsignedInt) size = 4;
    if (size == 0)
      ctx.fail(iwhat + ": componentType " + std::to_string(component_type) + " is not an index type");
    if (size < 4 && points > (std::size_t(1) << (8 * size)))
      ctx.fail(iwhat + ": " + std::to_string(points) + " decoded vertices do not fit " +
               component_type_name(static_cast<int>(component_type)) + " indices");
    const auto [view_id, at] = add_view(ctx, j, output, count * size, 0, kElementArrayBuffer, iwhat);
    std::uint8_t* p = output.bytes.data() + at;
    for (draco::FaceIndex f(0); f < mesh->num_faces(); ++f)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t v = mesh->face(f)[k].value();
        if (size == 1) p[0] = static_cast<std::uint8_t>(v);
        if (size == 2) {
          const std::uint16_t s = static_cast<std::uint16_t>(v);
          std::memcpy(p, &s, 2);
        }
        if (size == 4) std::memcpy(p, &v, 4);
        p += size;
      }
    a["bufferView"] = view_id;
    a.erase("byteOffset");
  }

  // Attributes.
  for (const auto& [name, id] : ext["attributes"].items()) {
    const std::string awhat = what + " attribute " + name;
    if (!id.is_number_integer() || id.get<long long>() < 0)
      ctx.fail(awhat + ": the Draco attribute id is not a non-negative integer");
    if (!prim["attributes"].contains(name))
      ctx.fail(awhat + ": named by the extension but not in the primitive's attributes");
    const std::size_t index = ctx.integer(prim["attributes"], name.c_str(), awhat);
    const std::string accessor_what = awhat + " accessor " + std::to_string(index);
    json& a = accessor_at(ctx, j, index, awhat);
    const std::size_t count = ctx.integer(a, "count", accessor_what);
    if (count != points)
      ctx.fail(accessor_what + ": count is " + std::to_string(count) + " but the Draco stream decodes " +
               std::to_string(points) + " vertices");
    const draco::PointAttribute* attribute = mesh->GetAttributeByUniqueId(id.get<std::uint32_t>());
    if (!attribute) ctx.fail(awhat + ": the Draco stream has no attribute with id " + id.dump());
    const int component_type = static_cast<int>(ctx.integer(a, "componentType", accessor_what));
    if (!a.contains("type") || !a["type"].is_string()) ctx.fail(accessor_what + ": type is missing");
    const std::string type = a["type"].get<std::string>();
    const std::size_t components = type_components(type);
    const std::size_t csize = component_size(component_type);
    if (csize == 0 || components == 0 || type.rfind("MAT", 0) == 0)
      ctx.fail(accessor_what + ": componentType " + std::to_string(component_type) + " / type " + type +
               " cannot hold a Draco attribute");
    if (attribute->num_components() != components)
      ctx.fail(accessor_what + ": type " + type + " has " + std::to_string(components) +
               " components but the Draco attribute has " + std::to_string(attribute->num_components()));
    const bool normalized =
        a.contains("normalized") && a["normalized"].is_boolean() && a["normalized"].get<bool>();
    const std::size_t element = csize * components;
    const std::size_t stride = (element + 3) / 4 * 4;
    const auto [view_id, at] = add_view(ctx, j, output, points ? (points - 1) * stride + element : 0,
                                        stride == element ? 0 : stride, kArrayBuffer, accessor_what);
    for (draco::PointIndex v(0); v < mesh->num_points(); ++v)
      if (!put_component_value(component_type, *attribute, attribute->mapped_index(v),
                               static_cast<int>(components), normalized,
                               output.bytes.data() + at + v.value() * stride))
        ctx.fail(accessor_what + ": the Draco attribute's values do not convert to " +
                 component_type_name(component_type));
    a["bufferView"] = view_id;
    a.erase("byteOffset");
    // Bounds of the decoded values: Draco's quantization moves them off the
    // bounds an encoder may have copied from the uncompressed data, and the
    // accessor's min/max must match what it holds (glTF 2.0 §3.6.2.5).
    if (a.contains("min") || a.contains("max") || name == "POSITION") {
      json low = json::array(), high = json::array();
      for (std::size_t c = 0; c < components; ++c) {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (std::size_t v = 0; v < points; ++v) {
          const double x =
              read_component(output.bytes.data() + at + v * stride + c * csize, component_type, false);
          lo = std::min(lo, x);
          hi = std::max(hi, x);
        }
        low.push_back(component_type == kFloat ? json(lo) : json(static_cast<long long>(lo)));
        high.push_back(component_type == kFloat ? json(hi) : json(static_cast<long long>(hi)));
      }
      a["min"] = std::move(low);
      a["max"] = std::move(high);
    }
  }
  erase_extension(prim, kDraco);
}

}  // namespace

std::size_t decoded_byte_budget(std::size_t input_bytes) {
  const std::size_t floor = std::size_t(64) << 20;
  if (input_bytes > std::numeric_limits<std::size_t>::max() / 256)
    return std::numeric_limits<std::size_t>::max();
  return std::max(floor, 256 * input_bytes);
}

namespace {

// Every integer value of key `key` anywhere in `j` (objects and arrays, depth first).
template <class F>
void for_each_reference(json& j, const char* key, const F& visit) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (it.key() == key && it.value().is_number_integer())
        visit(it.value());
      else
        for_each_reference(it.value(), key, visit);
    }
  } else if (j.is_array()) {
    for (json& element : j) for_each_reference(element, key, visit);
  }
}

// Removes the entries of j[list] that `used` marks 0 and renumbers every
// integer reference `key` (in `scope`) to the kept ones.
void drop_unused(json& j, const char* list, const char* key, json& scope, const std::vector<char>& used) {
  std::vector<std::int64_t> renumbered(used.size(), -1);
  std::int64_t next = 0;
  for (std::size_t i = 0; i < used.size(); ++i)
    if (used[i]) renumbered[i] = next++;
  for_each_reference(scope, key, [&](json& value) {
    const std::int64_t index = value.get<std::int64_t>();
    if (index >= 0 && static_cast<std::size_t>(index) < used.size() && renumbered[index] >= 0)
      value = renumbered[index];
  });
  json kept = json::array();
  for (std::size_t i = 0; i < used.size(); ++i)
    if (used[i]) kept.push_back(std::move(j[list][i]));
  j[list] = std::move(kept);
}

// Cuts the bytes no bufferView covers out of every buffer (a Draco stream
// beside an image in one GLB chunk): the views' ranges are kept, merged where
// they overlap, each moved to an offset of the same remainder mod 16 as
// before (so every accessor keeps its alignment), and the views' byteOffsets
// follow. A buffer whose views are not all well formed is left as it is.
void compact_buffers(json& j, std::vector<std::vector<std::uint8_t>>& buffers) {
  if (!j.contains("bufferViews") || !j["bufferViews"].is_array()) return;
  json& views = j["bufferViews"];
  for (std::size_t b = 0; b < buffers.size(); ++b) {
    struct Range {
      std::size_t begin, end;
    };
    std::vector<Range> ranges;
    bool well_formed = true;
    for (const json& view : views) {
      if (!view.is_object() || !view.contains("buffer") || !view["buffer"].is_number_integer()) {
        well_formed = false;
        break;
      }
      if (view["buffer"].get<std::int64_t>() != static_cast<std::int64_t>(b)) continue;
      const json offset = view.value("byteOffset", json(0)), length = view.value("byteLength", json());
      if (!offset.is_number_unsigned() || !length.is_number_unsigned() ||
          offset.get<std::size_t>() > buffers[b].size() ||
          length.get<std::size_t>() > buffers[b].size() - offset.get<std::size_t>()) {
        well_formed = false;
        break;
      }
      ranges.push_back({offset.get<std::size_t>(), offset.get<std::size_t>() + length.get<std::size_t>()});
    }
    if (!well_formed || ranges.empty()) continue;
    std::sort(ranges.begin(), ranges.end(), [](const Range& x, const Range& y) { return x.begin < y.begin; });
    std::vector<Range> merged;
    for (const Range& r : ranges)
      if (!merged.empty() && r.begin <= merged.back().end)
        merged.back().end = std::max(merged.back().end, r.end);
      else
        merged.push_back(r);
    std::size_t covered = 0;
    for (const Range& r : merged) covered += r.end - r.begin;
    if (covered + 16 * merged.size() >= buffers[b].size()) continue;  // nothing worth cutting
    std::vector<std::uint8_t> bytes;
    std::vector<std::size_t> moved_to(merged.size());
    for (std::size_t m = 0; m < merged.size(); ++m) {
      while (bytes.size() % 16 != merged[m].begin % 16) bytes.push_back(0);
      moved_to[m] = bytes.size();
      bytes.insert(bytes.end(), buffers[b].begin() + merged[m].begin, buffers[b].begin() + merged[m].end);
    }
    for (json& view : views) {
      if (view["buffer"].get<std::int64_t>() != static_cast<std::int64_t>(b)) continue;
      const std::size_t offset = view.value("byteOffset", std::size_t(0));
      std::size_t m = 0;  // the merged range holding the view: the last one beginning at or before it
      while (m + 1 < merged.size() && merged[m + 1].begin <= offset) ++m;
      view["byteOffset"] = moved_to[m] + (offset - merged[m].begin);
    }
    buffers[b] = std::move(bytes);
    j["buffers"][b]["byteLength"] = buffers[b].size();
  }
}

}  // namespace

void drop_unused_views_and_buffers(json& j, std::vector<std::vector<std::uint8_t>>& buffers) {
  if (j.contains("bufferViews") && j["bufferViews"].is_array()) {
    const std::size_t count = j["bufferViews"].size();
    std::vector<char> used(count, 0);
    for_each_reference(j, "bufferView", [&](json& value) {
      const std::int64_t index = value.get<std::int64_t>();
      if (index >= 0 && static_cast<std::size_t>(index) < count) used[index] = 1;
    });
    if (std::find(used.begin(), used.end(), 0) != used.end())
      drop_unused(j, "bufferViews", "bufferView", j, used);
  }
  if (j.contains("buffers") && j["buffers"].is_array() && j["buffers"].size() == buffers.size()) {
    // Buffers are renumbered only where every reference is a bufferView's (an
    // extension's own "buffer" elsewhere keeps them as they are).
    const std::size_t count = buffers.size();
    std::vector<char> used(count, 0);
    std::size_t references = 0, view_references = 0;
    for_each_reference(j, "buffer", [&](json&) { ++references; });
    json empty = json::array();
    json& views = j.contains("bufferViews") && j["bufferViews"].is_array() ? j["bufferViews"] : empty;
    for_each_reference(views, "buffer", [&](json& value) {
      ++view_references;
      const std::int64_t index = value.get<std::int64_t>();
      if (index >= 0 && static_cast<std::size_t>(index) < count) used[index] = 1;
    });
    if (references == view_references && std::find(used.begin(), used.end(), 0) != used.end()) {
      drop_unused(j, "buffers", "buffer", views, used);
      std::vector<std::vector<std::uint8_t>> kept;
      for (std::size_t b = 0; b < count; ++b)
        if (used[b]) kept.push_back(std::move(buffers[b]));
      buffers = std::move(kept);
    }
    compact_buffers(j, buffers);
  }
}

bool is_meshopt_fallback_buffer(const json& buffer) {
  const json* ext = extension_of(buffer, kMeshopt);
  return ext && ext->is_object() && ext->contains("fallback") && (*ext)["fallback"].is_boolean() &&
         (*ext)["fallback"].get<bool>();
}

bool decompress_meshopt(json& j, std::vector<std::vector<std::uint8_t>>& buffers, const std::string& file,
                        const DecompressLimits& limits) {
  Context ctx{file, decoded_byte_budget(limits.input_bytes)};
  bool present = named_in(j, kMeshopt);
  if (j.contains("buffers") && j["buffers"].is_array() && j["buffers"].size() != buffers.size())
    ctx.fail("internal: buffers out of step with the JSON");
  // A buffer that is not a fallback already holds its data (so does a fallback
  // with a uri of its own).
  std::vector<char> allocated(buffers.size(), 1);
  for (std::size_t b = 0; b < buffers.size(); ++b)
    if (is_meshopt_fallback_buffer(j["buffers"][b]) && buffers[b].empty()) allocated[b] = 0;
  if (j.contains("bufferViews") && j["bufferViews"].is_array()) {
    std::map<std::size_t, std::string> users;
    bool users_known = false;
    for (std::size_t v = 0; v < j["bufferViews"].size(); ++v)
      if (extension_of(j["bufferViews"][v], kMeshopt)) {
        present = true;
        if (!users_known) users = view_users(j), users_known = true;
        const auto user = users.find(v);
        decode_meshopt_view(ctx, j, buffers, allocated, v,
                            user == users.end() ? std::string() : user->second);
      }
  }
  for (std::size_t b = 0; b < buffers.size(); ++b)
    if (!allocated[b]) {
      // A fallback buffer no view decodes into: it has no data; keep its length of zeros.
      const std::size_t declared = ctx.integer(j["buffers"][b], "byteLength", "buffer " + std::to_string(b));
      ctx.charge(declared, "buffer " + std::to_string(b));
      buffers[b].assign(declared, 0);
    }
  if (j.contains("buffers") && j["buffers"].is_array())
    for (json& buffer : j["buffers"]) erase_extension(buffer, kMeshopt);
  if (present) drop_extension_name(j, kMeshopt);
  return present;
}

bool decompress_draco(json& j, std::vector<std::vector<std::uint8_t>>& buffers, const std::string& file,
                      const DecompressLimits& limits) {
  Context ctx{file, decoded_byte_budget(limits.input_bytes)};
  bool present = named_in(j, kDraco);
  DracoOutput output;
  output.buffer = buffers.size();
  bool any = false;
  if (j.contains("meshes") && j["meshes"].is_array())
    for (std::size_t m = 0; m < j["meshes"].size(); ++m) {
      json& mesh = j["meshes"][m];
      if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
      for (std::size_t p = 0; p < mesh["primitives"].size(); ++p) {
        json& prim = mesh["primitives"][p];
        if (!extension_of(prim, kDraco)) continue;
        present = any = true;
        const std::string what =
            "mesh " + std::to_string(m) + " primitive " + std::to_string(p) + " (" + kDraco + ")";
        decode_draco_primitive(ctx, j, buffers, output, prim, what);
      }
    }
  if (any) {
    if (output.bytes.empty()) output.bytes.resize(4, 0);
    if (!j.contains("buffers") || !j["buffers"].is_array()) j["buffers"] = json::array();
    j["buffers"].push_back({{"byteLength", output.bytes.size()}});
    buffers.push_back(std::move(output.bytes));
  }
  if (present) drop_extension_name(j, kDraco);
  return present;
}

}  // namespace meshwave::io::gltf
