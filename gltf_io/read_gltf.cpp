#include "gltf_io/read_gltf.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <limits>
#include <set>

#include "gltf_io/decompress.h"
#include "gltf_io/gltf_common.h"
#include "host/common/errors.h"
#include "host/common/files.h"

namespace meshwave::io::gltf {
namespace {

using json = nlohmann::ordered_json;

// Extensions this reader understands or that do not change geometry; any
// other name in extensionsRequired is refused.
const std::set<std::string> kSupportedRequired = {
    "KHR_mesh_quantization",
    "KHR_texture_transform",
    "KHR_materials_pbrSpecularGlossiness",
    "KHR_materials_unlit",
    "KHR_materials_clearcoat",
    "KHR_materials_sheen",
    "KHR_materials_transmission",
    "KHR_materials_volume",
    "KHR_materials_ior",
    "KHR_materials_specular",
    "KHR_materials_emissive_strength",
    "KHR_materials_iridescence",
    "KHR_materials_anisotropy",
    "KHR_materials_dispersion",
    "KHR_materials_variants",
    "KHR_lights_punctual",
    "KHR_texture_basisu",
    "EXT_texture_webp",
    "EXT_texture_avif",
    "KHR_xmp_json_ld",
    "EXT_mesh_gpu_instancing",
    // Decoded when read (gltf_io/decompress.h); the asset is uncompressed after.
    "KHR_draco_mesh_compression",
    "EXT_meshopt_compression",
};

struct BufferViewInfo {
  int buffer = 0;
  std::size_t offset = 0;
  std::size_t length = 0;
  std::size_t stride = 0;  // 0 = tightly packed
};

struct AccessorInfo {
  int component_type = 0;
  std::string type;
  bool normalized = false;
  std::size_t count = 0;
  int buffer_view = -1;
  std::size_t offset = 0;
  std::size_t element = 0;  // bytes per element
  bool sparse = false;
  std::size_t sparse_count = 0;
  int sparse_index_type = 0;
  int sparse_index_view = -1, sparse_value_view = -1;
  std::size_t sparse_index_offset = 0, sparse_value_offset = 0;
};

class Reader {
 public:
  Reader(Asset& asset) : asset_(asset), j_(asset.json), file_(asset.path.string()) {}

  void run(std::span<const std::uint8_t> bytes) {
    std::optional<std::vector<std::uint8_t>> bin;
    std::string text;
    if (asset_.format == AssetFormat::glb) {
      GlbParts parts;
      try {
        parts = parse_glb(bytes);
      } catch (const InputError& e) {
        fail(e.what());
      }
      text = std::move(parts.json);
      bin = std::move(parts.bin);
    } else {
      text.assign(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    }
    try {
      j_ = json::parse(text);
    } catch (const json::exception& e) {
      fail(std::string("bad JSON: ") + e.what());
    }
    if (!j_.is_object()) fail("bad JSON: the top level is not an object");
    check_asset_and_extensions();
    read_buffers(bin);
    input_bytes_ = bytes.size();
    for (const auto& buffer : asset_.buffers) input_bytes_ += buffer.size();
    const DecompressLimits limits{input_bytes_};
    if (decompress_meshopt(j_, asset_.buffers, file_, limits))
      asset_.decoded_extensions.push_back("EXT_meshopt_compression");
    if (decompress_draco(j_, asset_.buffers, file_, limits))
      asset_.decoded_extensions.push_back("KHR_draco_mesh_compression");
    if (!asset_.decoded_extensions.empty()) drop_unused_views_and_buffers(j_, asset_.buffers);
    read_buffer_views();
    read_accessors();
    check_references();
    read_meshes();
    compute_instances();
  }

 private:
  [[noreturn]] void fail(const std::string& message) const { throw InputError(file_ + ": " + message); }

  // The most elements an accessor without a bufferView may have.
  std::size_t view_less_limit() const {
    return std::max<std::size_t>(std::size_t(1) << 20, 16 * input_bytes_);
  }

  const json& array(const json& object, const char* key, const std::string& what) const {
    static const json empty = json::array();
    if (!object.is_object() || !object.contains(key)) return empty;
    const json& a = object[key];
    if (!a.is_array()) fail(what + "." + key + " is not an array");
    return a;
  }
  std::size_t count_of(const char* key) const { return array(j_, key, "glTF").size(); }

  // Non-negative integer member or `fallback` when absent.
  long long integer(const json& object, const char* key, const std::string& what,
                    long long fallback = -1) const {
    if (!object.contains(key)) return fallback;
    const json& v = object[key];
    if (!v.is_number_integer()) fail(what + "." + key + " is not an integer");
    const long long value = v.get<long long>();
    if (value < 0) fail(what + "." + key + " is negative (" + std::to_string(value) + ")");
    return value;
  }
  // integer() for a code that must fit an int (componentType, mode): a larger
  // value would otherwise wrap into a valid code (2^32 + 5126 into FLOAT).
  int code(const json& object, const char* key, const std::string& what, long long fallback = -1) const {
    const long long value = integer(object, key, what, fallback);
    if (value > std::numeric_limits<int>::max())
      fail(what + "." + key + " = " + std::to_string(value) + " is out of range");
    return static_cast<int>(value);
  }
  // Index member: -1 when absent, error when it does not resolve.
  int reference(const json& object, const char* key, const std::string& what, const char* target) const {
    const long long value = integer(object, key, what);
    if (value < 0) return -1;
    const std::size_t n = count_of(target);
    if (static_cast<std::size_t>(value) >= n)
      fail(what + "." + key + " = " + std::to_string(value) + " does not resolve (" + std::to_string(n) +
           " " + target + ")");
    return static_cast<int>(value);
  }
  void check_index_value(const json& v, const std::string& what, const char* target) const {
    if (!v.is_number_integer() || v.get<long long>() < 0) fail(what + " is not a non-negative integer");
    const std::size_t n = count_of(target);
    if (static_cast<std::size_t>(v.get<long long>()) >= n)
      fail(what + " = " + std::to_string(v.get<long long>()) + " does not resolve (" + std::to_string(n) +
           " " + target + ")");
  }
  const json& object_at(const char* key, std::size_t i) const {
    const json& o = j_[key][i];
    if (!o.is_object()) fail(std::string(key) + "[" + std::to_string(i) + "] is not an object");
    return o;
  }

  void check_asset_and_extensions() {
    if (!j_.contains("asset") || !j_["asset"].is_object()) fail("missing the required 'asset' object");
    const json& asset = j_["asset"];
    if (!asset.contains("version") || !asset["version"].is_string()) fail("asset.version is missing");
    const std::string version = asset["version"].get<std::string>();
    if (version.rfind("2.", 0) != 0) fail("asset.version is '" + version + "' (only glTF 2.x is supported)");
    for (const json& name : array(j_, "extensionsUsed", "glTF")) {
      if (!name.is_string()) fail("extensionsUsed holds a non-string");
      used_extensions_.insert(name.get<std::string>());
    }
    for (const json& name : array(j_, "extensionsRequired", "glTF")) {
      if (!name.is_string()) fail("extensionsRequired holds a non-string");
      const std::string n = name.get<std::string>();
      if (!kSupportedRequired.count(n))
        fail("extensionsRequired names '" + n + "', which meshwave does not support");
      used_extensions_.insert(n);
    }
  }

  void read_buffers(std::optional<std::vector<std::uint8_t>>& bin) {
    const json& buffers = array(j_, "buffers", "glTF");
    asset_.buffers.resize(buffers.size());
    for (std::size_t i = 0; i < buffers.size(); ++i) {
      const std::string what = "buffer " + std::to_string(i);
      const json& b = object_at("buffers", i);
      const long long length = integer(b, "byteLength", what);
      if (length < 1) fail(what + ": byteLength is missing or zero");
      std::vector<std::uint8_t> data;
      if (!b.contains("uri") && is_meshopt_fallback_buffer(b)) {
        // Filled by decompress_meshopt from the compressed views.
        continue;
      }
      if (b.contains("uri")) {
        if (!b["uri"].is_string()) fail(what + ": uri is not a string");
        const std::string uri = b["uri"].get<std::string>();
        if (is_data_uri(uri)) {
          try {
            data = decode_data_uri(uri);
          } catch (const InputError& e) {
            fail(what + ": " + e.what());
          }
        } else {
          if (uri.find("://") != std::string::npos)
            fail(what + ": external URL '" + uri + "' is not supported");
          const std::filesystem::path file = asset_.path.parent_path() / percent_decode(uri);
          try {
            data = read_file_bytes(file);
          } catch (const IoError& e) {
            throw IoError(file_ + ": " + what + " uri '" + uri + "': " + e.what());
          }
        }
      } else if (i == 0 && asset_.format == AssetFormat::glb) {
        if (!bin) fail(what + " has no uri and the .glb has no BIN chunk");
        data = std::move(*bin);
        bin.reset();
      } else {
        fail(what + " has no uri" +
             (asset_.format == AssetFormat::glb ? " (only buffer 0 may use the BIN chunk)" : ""));
      }
      if (data.size() < static_cast<std::size_t>(length))
        fail(what + ": byteLength is " + std::to_string(length) + " but its data has only " +
             std::to_string(data.size()) + " bytes" + (b.contains("uri") ? "" : " (short BIN chunk)"));
      data.resize(static_cast<std::size_t>(length));
      asset_.buffers[i] = std::move(data);
    }
  }

  void read_buffer_views() {
    const json& views = array(j_, "bufferViews", "glTF");
    views_.resize(views.size());
    for (std::size_t i = 0; i < views.size(); ++i) {
      const std::string what = "bufferView " + std::to_string(i);
      const json& v = object_at("bufferViews", i);
      BufferViewInfo& info = views_[i];
      info.buffer = reference(v, "buffer", what, "buffers");
      if (info.buffer < 0) fail(what + ": buffer is missing");
      info.offset = static_cast<std::size_t>(integer(v, "byteOffset", what, 0));
      const long long length = integer(v, "byteLength", what);
      if (length < 1) fail(what + ": byteLength is missing or zero");
      info.length = static_cast<std::size_t>(length);
      const std::size_t buffer_length = asset_.buffers[info.buffer].size();
      if (info.offset > buffer_length || info.length > buffer_length - info.offset)
        fail(what + " (byteOffset " + std::to_string(info.offset) + " + byteLength " +
             std::to_string(info.length) + ") overruns buffer " + std::to_string(info.buffer) + " of " +
             std::to_string(buffer_length) + " bytes");
      const long long stride = integer(v, "byteStride", what, 0);
      if (stride != 0 && (stride < 4 || stride > 252 || stride % 4 != 0))
        fail(what + ": byteStride " + std::to_string(stride) + " is not a multiple of 4 in [4, 252]");
      info.stride = static_cast<std::size_t>(stride);
    }
  }

  void read_accessors() {
    const json& accessors = array(j_, "accessors", "glTF");
    accessors_.resize(accessors.size());
    for (std::size_t i = 0; i < accessors.size(); ++i) {
      const std::string what = "accessor " + std::to_string(i);
      const json& a = object_at("accessors", i);
      AccessorInfo& info = accessors_[i];
      info.component_type = code(a, "componentType", what);
      if (component_size(info.component_type) == 0)
        fail(what + ": componentType " + std::to_string(info.component_type) +
             " is not a glTF component type");
      if (!a.contains("type") || !a["type"].is_string()) fail(what + ": type is missing");
      info.type = a["type"].get<std::string>();
      if (type_components(info.type) == 0)
        fail(what + ": type '" + info.type + "' is not a glTF accessor type");
      if (a.contains("normalized")) {
        if (!a["normalized"].is_boolean()) fail(what + ": normalized is not a boolean");
        info.normalized = a["normalized"].get<bool>();
        if (info.normalized && (info.component_type == kFloat || info.component_type == kUnsignedInt))
          fail(what + ": normalized is not allowed with " + component_type_name(info.component_type));
      }
      const long long count = integer(a, "count", what);
      if (count < 1) fail(what + ": count is missing or zero");
      // A cap that keeps every offset computation below far from overflow.
      if (count > (1ll << 28)) fail(what + ": count " + std::to_string(count) + " is too large (limit 2^28)");
      info.count = static_cast<std::size_t>(count);
      info.element = element_size(info.component_type, info.type);
      info.buffer_view = reference(a, "bufferView", what, "bufferViews");
      info.offset = static_cast<std::size_t>(integer(a, "byteOffset", what, 0));
      if (info.buffer_view >= 0) {
        const BufferViewInfo& view = views_[info.buffer_view];
        const std::size_t stride = view.stride ? view.stride : info.element;
        if (stride < info.element)
          fail(what + ": bufferView " + std::to_string(info.buffer_view) + " byteStride " +
               std::to_string(stride) + " is smaller than the element size " + std::to_string(info.element));
        const std::size_t needed = info.offset + stride * (info.count - 1) + info.element;
        if (info.count > (SIZE_MAX / 2) / stride || needed > view.length)
          fail(what + " (byteOffset " + std::to_string(info.offset) + ", count " +
               std::to_string(info.count) + ", stride " + std::to_string(stride) + ") overruns bufferView " +
               std::to_string(info.buffer_view) + " of " + std::to_string(view.length) + " bytes");
      } else if (info.offset != 0) {
        fail(what + ": byteOffset without a bufferView");
      } else if (info.count > view_less_limit()) {
        // An accessor without a bufferView is all zeros (plus its sparse values): it costs
        // memory the file does not hold, so its count is bounded by the input's size.
        fail(what + ": count " + std::to_string(info.count) + " without a bufferView is more than a " +
             std::to_string(input_bytes_) + "-byte input can justify (limit " +
             std::to_string(view_less_limit()) + " elements: the larger of 2^20 and 16 per input byte)");
      }
      if (a.contains("sparse")) read_sparse(a["sparse"], info, what);
    }
  }

  void read_sparse(const json& s, AccessorInfo& info, const std::string& accessor) {
    const std::string what = accessor + ".sparse";
    if (!s.is_object()) fail(what + " is not an object");
    const long long count = integer(s, "count", what);
    if (count < 1 || static_cast<std::size_t>(count) > info.count)
      fail(what + ": count " + std::to_string(count) + " is not in [1, " + std::to_string(info.count) + "]");
    info.sparse = true;
    info.sparse_count = static_cast<std::size_t>(count);
    if (!s.contains("indices") || !s["indices"].is_object()) fail(what + ".indices is missing");
    if (!s.contains("values") || !s["values"].is_object()) fail(what + ".values is missing");
    const json& indices = s["indices"];
    const json& values = s["values"];
    info.sparse_index_type = code(indices, "componentType", what + ".indices");
    if (info.sparse_index_type != kUnsignedByte && info.sparse_index_type != kUnsignedShort &&
        info.sparse_index_type != kUnsignedInt)
      fail(what + ".indices: componentType " + std::to_string(info.sparse_index_type) +
           " is not an unsigned integer type");
    info.sparse_index_view = reference(indices, "bufferView", what + ".indices", "bufferViews");
    info.sparse_value_view = reference(values, "bufferView", what + ".values", "bufferViews");
    if (info.sparse_index_view < 0 || info.sparse_value_view < 0) fail(what + ": bufferView is missing");
    info.sparse_index_offset = static_cast<std::size_t>(integer(indices, "byteOffset", what + ".indices", 0));
    info.sparse_value_offset = static_cast<std::size_t>(integer(values, "byteOffset", what + ".values", 0));
    const std::size_t index_bytes =
        info.sparse_index_offset + info.sparse_count * component_size(info.sparse_index_type);
    if (index_bytes > views_[info.sparse_index_view].length)
      fail(what + ".indices overrun bufferView " + std::to_string(info.sparse_index_view));
    const std::size_t value_bytes = info.sparse_value_offset + info.sparse_count * info.element;
    if (value_bytes > views_[info.sparse_value_view].length)
      fail(what + ".values overrun bufferView " + std::to_string(info.sparse_value_view));
  }

  const std::uint8_t* view_data(int view) const {
    const BufferViewInfo& v = views_[view];
    return asset_.buffers[v.buffer].data() + v.offset;
  }

  // Decodes an accessor into count * components doubles, sparse applied.
  std::vector<double> decode(int index, const std::string& what) const {
    const AccessorInfo& a = accessors_[index];
    std::vector<double> out(a.count * type_components(a.type));
    decode_to(out.data(), index, what);
    return out;
  }

  // The same into `out` (count * components doubles; a dvec3 array for VEC3).
  void decode_to(double* out, int index, const std::string& what) const {
    const AccessorInfo& a = accessors_[index];
    const std::size_t components = type_components(a.type);
    const std::size_t csize = component_size(a.component_type);
    auto read_element = [&](const std::uint8_t* p, double* dst) {
      // Matrix columns may be padded; only VEC/SCALAR accessors are decoded here.
      for (std::size_t c = 0; c < components; ++c)
        dst[c] = read_component(p + c * csize, a.component_type, a.normalized);
    };
    if (a.buffer_view >= 0) {
      const std::size_t stride = views_[a.buffer_view].stride ? views_[a.buffer_view].stride : a.element;
      const std::uint8_t* base = view_data(a.buffer_view) + a.offset;
      if (a.component_type == kFloat && components <= 4) {
        // The common case (every POSITION without quantization), without a switch per value.
        for (std::size_t i = 0; i < a.count; ++i) {
          float f[4];
          std::memcpy(f, base + i * stride, components * sizeof(float));
          for (std::size_t c = 0; c < components; ++c) out[i * components + c] = f[c];
        }
      } else {
        for (std::size_t i = 0; i < a.count; ++i) read_element(base + i * stride, &out[i * components]);
      }
    } else {
      std::fill(out, out + a.count * components, 0.0);
    }
    if (a.sparse) {
      const std::uint8_t* indices = view_data(a.sparse_index_view) + a.sparse_index_offset;
      const std::uint8_t* values = view_data(a.sparse_value_view) + a.sparse_value_offset;
      const std::size_t isize = component_size(a.sparse_index_type);
      double previous = -1.0;
      for (std::size_t k = 0; k < a.sparse_count; ++k) {
        const double target = read_component(indices + k * isize, a.sparse_index_type, false);
        if (target >= static_cast<double>(a.count))
          fail(what + ": sparse index " + std::to_string(k) + " = " +
               std::to_string(static_cast<long long>(target)) + " is out of range (count " +
               std::to_string(a.count) + ")");
        if (target <= previous)
          fail(what + ": sparse indices are not strictly increasing at " + std::to_string(k));
        previous = target;
        read_element(values + k * a.element, &out[static_cast<std::size_t>(target) * components]);
      }
    }
  }

  void check_references() {
    // Scenes and the node hierarchy.
    if (j_.contains("scene")) reference(j_, "scene", "glTF", "scenes");
    const std::size_t node_count = count_of("nodes");
    std::vector<int> parent(node_count, -1);
    for (std::size_t i = 0; i < count_of("scenes"); ++i) {
      const std::string what = "scene " + std::to_string(i);
      for (const json& n : array(object_at("scenes", i), "nodes", what))
        check_index_value(n, what + " node", "nodes");
    }
    for (std::size_t i = 0; i < node_count; ++i) {
      const std::string what = "node " + std::to_string(i);
      const json& n = object_at("nodes", i);
      reference(n, "mesh", what, "meshes");
      reference(n, "camera", what, "cameras");
      reference(n, "skin", what, "skins");
      for (const json& c : array(n, "children", what)) {
        check_index_value(c, what + " child", "nodes");
        const std::size_t child = c.get<std::size_t>();
        if (parent[child] >= 0 || child == i)
          fail("node " + std::to_string(child) + " has more than one parent (nodes " +
               std::to_string(parent[child]) + " and " + std::to_string(i) + ")");
        parent[child] = static_cast<int>(i);
      }
      if (n.contains("matrix")) {
        const json& m = n["matrix"];
        if (!m.is_array() || m.size() != 16) fail(what + ".matrix does not have 16 numbers");
        for (const json& x : m)
          if (!x.is_number()) fail(what + ".matrix holds a non-number");
      }
      const std::pair<const char*, std::size_t> trs[] = {{"translation", 3}, {"rotation", 4}, {"scale", 3}};
      for (auto [key, size] : trs)
        if (n.contains(key)) {
          const json& v = n[key];
          if (!v.is_array() || v.size() != size)
            fail(what + "." + key + " does not have " + std::to_string(size) + " numbers");
          for (const json& x : v)
            if (!x.is_number()) fail(what + "." + key + " holds a non-number");
        }
    }
    // A cycle leaves nodes that no root reaches.
    std::vector<char> reached(node_count, 0);
    std::vector<std::size_t> stack;
    for (std::size_t i = 0; i < node_count; ++i)
      if (parent[i] < 0) stack.push_back(i);
    while (!stack.empty()) {
      const std::size_t n = stack.back();
      stack.pop_back();
      reached[n] = 1;
      for (const json& c : array(j_["nodes"][n], "children", "node")) stack.push_back(c.get<std::size_t>());
    }
    for (std::size_t i = 0; i < node_count; ++i)
      if (!reached[i]) fail("node " + std::to_string(i) + " is part of a cycle in the node hierarchy");
    parent_ = std::move(parent);

    for (std::size_t i = 0; i < count_of("meshes"); ++i) {
      const std::string what = "mesh " + std::to_string(i);
      const json& m = object_at("meshes", i);
      const json& primitives = array(m, "primitives", what);
      if (primitives.empty()) fail(what + " has no primitives");
      for (std::size_t p = 0; p < primitives.size(); ++p) {
        const std::string pw = what + " primitive " + std::to_string(p);
        const json& prim = primitives[p];
        if (!prim.is_object()) fail(pw + " is not an object");
        reference(prim, "indices", pw, "accessors");
        reference(prim, "material", pw, "materials");
        if (prim.contains("attributes")) {
          if (!prim["attributes"].is_object()) fail(pw + ".attributes is not an object");
          for (const auto& [name, value] : prim["attributes"].items())
            check_index_value(value, pw + " attribute " + name, "accessors");
        }
        for (const json& target : array(prim, "targets", pw)) {
          if (!target.is_object()) fail(pw + " morph target is not an object");
          for (const auto& [name, value] : target.items())
            check_index_value(value, pw + " target " + name, "accessors");
        }
      }
    }
    for (std::size_t i = 0; i < count_of("skins"); ++i) {
      const std::string what = "skin " + std::to_string(i);
      const json& s = object_at("skins", i);
      reference(s, "inverseBindMatrices", what, "accessors");
      reference(s, "skeleton", what, "nodes");
      for (const json& joint : array(s, "joints", what)) check_index_value(joint, what + " joint", "nodes");
    }
    for (std::size_t i = 0; i < count_of("animations"); ++i) {
      const std::string what = "animation " + std::to_string(i);
      const json& a = object_at("animations", i);
      const json& samplers = array(a, "samplers", what);
      for (std::size_t s = 0; s < samplers.size(); ++s) {
        reference(samplers[s], "input", what + " sampler " + std::to_string(s), "accessors");
        reference(samplers[s], "output", what + " sampler " + std::to_string(s), "accessors");
      }
      const json& channels = array(a, "channels", what);
      for (std::size_t c = 0; c < channels.size(); ++c) {
        const std::string cw = what + " channel " + std::to_string(c);
        const long long sampler = integer(channels[c], "sampler", cw);
        if (sampler < 0 || static_cast<std::size_t>(sampler) >= samplers.size())
          fail(cw + ".sampler = " + std::to_string(sampler) + " does not resolve");
        if (channels[c].contains("target")) reference(channels[c]["target"], "node", cw + ".target", "nodes");
      }
    }
    for (std::size_t i = 0; i < count_of("textures"); ++i) {
      const std::string what = "texture " + std::to_string(i);
      reference(object_at("textures", i), "source", what, "images");
      reference(object_at("textures", i), "sampler", what, "samplers");
    }
    for (std::size_t i = 0; i < count_of("images"); ++i)
      reference(object_at("images", i), "bufferView", "image " + std::to_string(i), "bufferViews");
    for (std::size_t i = 0; i < count_of("materials"); ++i)
      check_texture_references(object_at("materials", i), "material " + std::to_string(i));
  }

  // Every member named "*Texture" (core and extensions) must resolve its index.
  void check_texture_references(const json& object, const std::string& what) {
    if (!object.is_object()) return;
    for (const auto& [key, value] : object.items()) {
      if (!value.is_object()) continue;
      if (key.size() > 7 && key.compare(key.size() - 7, 7, "Texture") == 0 && value.contains("index"))
        reference(value, "index", what + "." + key, "textures");
      check_texture_references(value, what + "." + key);
    }
  }

  // The triangles of a primitive from its vertex indices, by mode (glTF 2.0
  // §3.7.2.1): TRIANGLES takes them in threes; TRIANGLE_STRIP's triangle i is
  // (v_i, v_{i+1+i%2}, v_{i+2-i%2}) and TRIANGLE_FAN's (v_{i+1}, v_{i+2}, v_0),
  // which keeps the winding of the first triangle. Strip and fan triangles
  // that repeat a vertex (the degenerate ones strips use to restart) are
  // dropped: they have no area.
  void triangles_from_corners(PrimitiveInfo& info, const std::vector<std::uint32_t>& corners,
                              const std::string& what) {
    info.triangles.clear();
    if (info.mode == 4) {
      if (corners.size() % 3 != 0)
        fail(what + ": " + std::to_string(corners.size()) +
             " vertex indices is not a multiple of 3 for TRIANGLES");
      info.triangles.resize(corners.size() / 3);
      for (std::size_t t = 0; t < info.triangles.size(); ++t)
        info.triangles[t] = {corners[3 * t], corners[3 * t + 1], corners[3 * t + 2]};
      return;
    }
    if (corners.size() < 3)
      fail(what + ": " + std::to_string(corners.size()) + " vertex indices make no triangle (" +
           (info.mode == 5 ? "TRIANGLE_STRIP" : "TRIANGLE_FAN") + " needs at least 3)");
    for (std::size_t i = 0; i + 2 < corners.size(); ++i) {
      const glm::uvec3 t = info.mode == 5
                               ? glm::uvec3(corners[i], corners[i + 1 + i % 2], corners[i + 2 - i % 2])
                               : glm::uvec3(corners[i + 1], corners[i + 2], corners[0]);
      if (t.x == t.y || t.y == t.z || t.z == t.x) continue;
      info.triangles.push_back(t);
    }
  }

  void read_meshes() {
    const bool quantized = used_extensions_.count("KHR_mesh_quantization") > 0;
    const json& meshes = array(j_, "meshes", "glTF");
    asset_.meshes.resize(meshes.size());
    for (std::size_t m = 0; m < meshes.size(); ++m) {
      LoadedMesh& lm = asset_.meshes[m];
      lm.index = static_cast<int>(m);
      const json& mesh = meshes[m];
      if (mesh.contains("name") && mesh["name"].is_string()) lm.name = mesh["name"].get<std::string>();
      const std::string mesh_what =
          "mesh " + std::to_string(m) + (lm.name.empty() ? "" : " \"" + lm.name + "\"");
      const json& primitives = mesh["primitives"];
      lm.primitives.resize(primitives.size());
      for (std::size_t p = 0; p < primitives.size(); ++p) {
        PrimitiveInfo& info = lm.primitives[p];
        const std::string what = mesh_what + " primitive " + std::to_string(p);
        const json& prim = primitives[p];
        info.mode = code(prim, "mode", what, 4);
        if (info.mode > 6)
          fail(what + ": mode " + std::to_string(info.mode) + " is not a glTF primitive mode");
        static const char* kModes[] = {"POINTS",    "LINES",          "LINE_LOOP",   "LINE_STRIP",
                                       "TRIANGLES", "TRIANGLE_STRIP", "TRIANGLE_FAN"};
        const json empty_attributes = json::object();
        const json& attributes = prim.contains("attributes") ? prim["attributes"] : empty_attributes;
        info.indices_accessor = reference(prim, "indices", what, "accessors");
        // TRIANGLE_STRIP and TRIANGLE_FAN are converted to triangles below;
        // points and lines have no surface.
        if (info.mode < 4) {
          info.skipped_reason = std::string("mode ") + std::to_string(info.mode) + " (" + kModes[info.mode] +
                                ") has no triangles";
          continue;
        }
        if (!attributes.contains("POSITION")) {
          info.skipped_reason = "no POSITION attribute";
          continue;
        }
        info.position_accessor = attributes["POSITION"].get<int>();
        const AccessorInfo& pa = accessors_[info.position_accessor];
        const std::string pwhat = what + " POSITION accessor " + std::to_string(info.position_accessor);
        if (pa.type != "VEC3") fail(pwhat + ": type is " + pa.type + " (need VEC3)");
        const bool position_type_ok =
            pa.component_type == kFloat || (quantized && pa.component_type != kUnsignedInt);
        if (!position_type_ok)
          fail(pwhat + ": componentType " + component_type_name(pa.component_type) +
               " is not allowed for POSITION" +
               (quantized ? "" : " (only FLOAT without KHR_mesh_quantization)"));
        static_assert(sizeof(glm::dvec3) == 3 * sizeof(double));
        info.vertex_count = pa.count;
        info.positions.resize(pa.count);
        decode_to(&info.positions.data()->x, info.position_accessor, pwhat);
        for (std::size_t v = 0; v < pa.count; ++v) {
          const glm::dvec3& p3 = info.positions[v];
          if (!std::isfinite(p3.x) || !std::isfinite(p3.y) || !std::isfinite(p3.z))
            fail(pwhat + ": vertex " + std::to_string(v) + " is not finite (NaN or Inf)");
        }
        for (const auto& [name, value] : attributes.items()) {
          const std::size_t count = accessors_[value.get<int>()].count;
          if (count != pa.count)
            fail(what + " attribute " + name + " has count " + std::to_string(count) + ", POSITION has " +
                 std::to_string(pa.count));
        }
        if (attributes.contains("NORMAL")) {
          info.normal_accessor = attributes["NORMAL"].get<int>();
          const AccessorInfo& na = accessors_[info.normal_accessor];
          const std::string nwhat = what + " NORMAL accessor " + std::to_string(info.normal_accessor);
          if (na.type != "VEC3") fail(nwhat + ": type is " + na.type + " (need VEC3)");
          const bool normal_type_ok =
              na.component_type == kFloat ||
              (quantized && na.normalized && (na.component_type == kByte || na.component_type == kShort));
          if (!normal_type_ok)
            fail(nwhat + ": componentType " + component_type_name(na.component_type) +
                 (na.normalized ? " normalized" : "") + " is not allowed for NORMAL");
          info.normals.resize(na.count);
          decode_to(&info.normals.data()->x, info.normal_accessor, nwhat);
        }
        if (attributes.contains("TANGENT")) {
          info.tangent_accessor = attributes["TANGENT"].get<int>();
          const AccessorInfo& ta = accessors_[info.tangent_accessor];
          const std::string twhat = what + " TANGENT accessor " + std::to_string(info.tangent_accessor);
          if (ta.type != "VEC4") fail(twhat + ": type is " + ta.type + " (need VEC4)");
          const bool tangent_type_ok =
              ta.component_type == kFloat ||
              (quantized && ta.normalized && (ta.component_type == kByte || ta.component_type == kShort));
          if (!tangent_type_ok)
            fail(twhat + ": componentType " + component_type_name(ta.component_type) +
                 (ta.normalized ? " normalized" : "") + " is not allowed for TANGENT");
          const std::vector<double> t4 = decode(info.tangent_accessor, twhat);
          info.tangents.resize(ta.count);
          for (std::size_t v = 0; v < ta.count; ++v)
            info.tangents[v] = {t4[4 * v], t4[4 * v + 1], t4[4 * v + 2], t4[4 * v + 3]};
          // The texture coordinates the tangents follow (glTF 2.0 §3.9.3: the
          // normal texture's), for carrying them through an edit.
          long long set = 0;
          const int material = prim.contains("material") ? prim["material"].get<int>() : -1;
          if (material >= 0) {
            const json& m = j_["materials"][material];
            if (m.is_object() && m.contains("normalTexture") && m["normalTexture"].is_object())
              set = integer(m["normalTexture"], "texCoord",
                            "material " + std::to_string(material) + ".normalTexture", 0);
          }
          const std::string uv_name = "TEXCOORD_" + std::to_string(set);
          if (attributes.contains(uv_name)) {
            const int uv_accessor = attributes[uv_name].get<int>();
            const AccessorInfo& ua = accessors_[uv_accessor];
            const bool uv_type_ok = ua.type == "VEC2" && (ua.component_type == kFloat || ua.normalized ||
                                                          (quantized && ua.component_type != kUnsignedInt));
            if (uv_type_ok) {
              const std::vector<double> u2 =
                  decode(uv_accessor, what + " " + uv_name + " accessor " + std::to_string(uv_accessor));
              info.tangent_uv.resize(ua.count);
              for (std::size_t v = 0; v < ua.count; ++v) info.tangent_uv[v] = {u2[2 * v], u2[2 * v + 1]};
            }
          }
        }
        std::vector<std::uint32_t> corners;
        if (info.indices_accessor >= 0) {
          const AccessorInfo& ia = accessors_[info.indices_accessor];
          const std::string iwhat = what + " indices accessor " + std::to_string(info.indices_accessor);
          if (ia.type != "SCALAR") fail(iwhat + ": type is " + ia.type + " (need SCALAR)");
          if (ia.normalized) fail(iwhat + ": indices must not be normalized");
          if (ia.component_type != kUnsignedByte && ia.component_type != kUnsignedShort &&
              ia.component_type != kUnsignedInt)
            fail(iwhat + ": componentType " + component_type_name(ia.component_type) +
                 " is not an index type (UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT)");
          auto out_of_range = [&](std::size_t k, double value) {
            fail(iwhat + ": index " + std::to_string(k) + " = " +
                 std::to_string(static_cast<long long>(value)) + " is out of range (POSITION count " +
                 std::to_string(pa.count) + ")");
          };
          if (ia.component_type == kUnsignedInt && !ia.sparse && ia.buffer_view >= 0) {
            // The common case, read as it is stored.
            const std::size_t stride = views_[ia.buffer_view].stride ? views_[ia.buffer_view].stride : 4;
            const std::uint8_t* base = view_data(ia.buffer_view) + ia.offset;
            corners.resize(ia.count);
            if (stride == 4)
              std::memcpy(corners.data(), base, ia.count * 4);
            else
              for (std::size_t k = 0; k < ia.count; ++k) std::memcpy(&corners[k], base + k * stride, 4);
            for (std::size_t k = 0; k < corners.size(); ++k)
              if (corners[k] >= pa.count) out_of_range(k, corners[k]);
          } else {
            const std::vector<double> values = decode(info.indices_accessor, iwhat);
            corners.resize(values.size());
            for (std::size_t k = 0; k < values.size(); ++k) {
              if (values[k] >= static_cast<double>(pa.count)) out_of_range(k, values[k]);
              corners[k] = static_cast<std::uint32_t>(values[k]);
            }
          }
        } else {
          corners.resize(pa.count);
          for (std::size_t k = 0; k < pa.count; ++k) corners[k] = static_cast<std::uint32_t>(k);
        }
        triangles_from_corners(info, corners, what);
        info.triangle_count = info.triangles.size();
        info.used = true;
      }
    }
  }

  glm::dmat4 local_transform(const json& node) const {
    if (node.contains("matrix")) {
      glm::dmat4 m(1.0);
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) m[c][r] = node["matrix"][c * 4 + r].get<double>();
      return m;
    }
    glm::dmat4 t(1.0), r(1.0), s(1.0);
    if (node.contains("translation"))
      t = glm::translate(glm::dmat4(1.0), glm::dvec3(node["translation"][0].get<double>(),
                                                     node["translation"][1].get<double>(),
                                                     node["translation"][2].get<double>()));
    if (node.contains("rotation")) {
      const json& q = node["rotation"];
      r = glm::mat4_cast(glm::normalize(
          glm::dquat(q[3].get<double>(), q[0].get<double>(), q[1].get<double>(), q[2].get<double>())));
    }
    if (node.contains("scale"))
      s = glm::scale(glm::dmat4(1.0),
                     glm::dvec3(node["scale"][0].get<double>(), node["scale"][1].get<double>(),
                                node["scale"][2].get<double>()));
    return t * r * s;
  }

  void compute_instances() {
    const std::size_t node_count = count_of("nodes");
    std::vector<std::size_t> roots;
    if (count_of("scenes") > 0) {
      const std::size_t scene = j_.contains("scene") ? j_["scene"].get<std::size_t>() : 0;
      for (const json& n : array(j_["scenes"][scene], "nodes", "scene"))
        roots.push_back(n.get<std::size_t>());
    } else {
      for (std::size_t i = 0; i < node_count; ++i)
        if (parent_[i] < 0) roots.push_back(i);
    }
    std::vector<std::pair<std::size_t, glm::dmat4>> stack;
    for (std::size_t r : roots) stack.push_back({r, glm::dmat4(1.0)});
    while (!stack.empty()) {
      auto [n, parent_world] = stack.back();
      stack.pop_back();
      const json& node = j_["nodes"][n];
      const glm::dmat4 world = parent_world * local_transform(node);
      if (node.contains("mesh")) asset_.meshes[node["mesh"].get<std::size_t>()].instances.push_back(world);
      for (const json& c : array(node, "children", "node")) stack.push_back({c.get<std::size_t>(), world});
    }
  }

  Asset& asset_;
  json& j_;
  std::string file_;
  std::set<std::string> used_extensions_;
  std::vector<BufferViewInfo> views_;
  std::vector<AccessorInfo> accessors_;
  std::vector<int> parent_;
  std::size_t input_bytes_ = 0;  // the file's bytes and every buffer it loads
};

}  // namespace

void read_gltf(Asset& asset, std::span<const std::uint8_t> bytes) {
  Reader(asset).run(bytes);
}

}  // namespace meshwave::io::gltf
