#include "gltf_io/gltf_common.h"

#include <algorithm>
#include <cctype>
#include <cstring>

#include "host/common/errors.h"

namespace meshwave::io::gltf {
namespace {

std::uint32_t read_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

void write_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) out.push_back(static_cast<std::uint8_t>(v >> (8 * k)));
}

constexpr char kBase64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

int base64_value(char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+' || c == '-') return 62;
  if (c == '/' || c == '_') return 63;
  return -1;
}

}  // namespace

std::size_t component_size(int t) {
  switch (t) {
    case kByte:
    case kUnsignedByte:
      return 1;
    case kShort:
    case kUnsignedShort:
      return 2;
    case kUnsignedInt:
    case kFloat:
      return 4;
    default:
      return 0;
  }
}

std::size_t type_components(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4") return 4;
  if (type == "MAT2") return 4;
  if (type == "MAT3") return 9;
  if (type == "MAT4") return 16;
  return 0;
}

std::size_t element_size(int component_type, const std::string& type) {
  const std::size_t c = component_size(component_type);
  if (type == "MAT2" && c == 1) return 8;   // 2 columns of 2 bytes padded to 4
  if (type == "MAT3" && c == 1) return 12;  // 3 columns of 3 bytes padded to 4
  if (type == "MAT3" && c == 2) return 24;  // 3 columns of 6 bytes padded to 8
  return c * type_components(type);
}

double read_component(const std::uint8_t* p, int t, bool normalized) {
  switch (t) {
    case kByte: {
      const double v = static_cast<std::int8_t>(p[0]);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case kUnsignedByte:
      return normalized ? p[0] / 255.0 : p[0];
    case kShort: {
      std::int16_t s;
      std::memcpy(&s, p, 2);
      return normalized ? std::max(s / 32767.0, -1.0) : s;
    }
    case kUnsignedShort: {
      std::uint16_t s;
      std::memcpy(&s, p, 2);
      return normalized ? s / 65535.0 : s;
    }
    case kUnsignedInt: {
      std::uint32_t u;
      std::memcpy(&u, p, 4);
      return normalized ? u / 4294967295.0 : u;
    }
    case kFloat: {
      float f;
      std::memcpy(&f, p, 4);
      return f;
    }
    default:
      return 0.0;
  }
}

std::string component_type_name(int t) {
  switch (t) {
    case kByte:
      return "BYTE (5120)";
    case kUnsignedByte:
      return "UNSIGNED_BYTE (5121)";
    case kShort:
      return "SHORT (5122)";
    case kUnsignedShort:
      return "UNSIGNED_SHORT (5123)";
    case kUnsignedInt:
      return "UNSIGNED_INT (5125)";
    case kFloat:
      return "FLOAT (5126)";
    default:
      return "unknown componentType " + std::to_string(t);
  }
}

GlbParts parse_glb(std::span<const std::uint8_t> bytes) {
  if (bytes.size() < 12)
    throw InputError("truncated .glb: " + std::to_string(bytes.size()) + " bytes, header needs 12");
  if (std::memcmp(bytes.data(), "glTF", 4) != 0) throw InputError("not a .glb: magic is not 'glTF'");
  const std::uint32_t version = read_u32(bytes.data() + 4);
  if (version != 2) throw InputError(".glb container version " + std::to_string(version) + " (need 2)");
  const std::uint64_t length = read_u32(bytes.data() + 8);
  if (length > bytes.size())
    throw InputError("truncated .glb: header says " + std::to_string(length) + " bytes, file has " +
                     std::to_string(bytes.size()));
  GlbParts parts;
  std::uint64_t offset = 12;
  int chunk = 0;
  while (offset < length) {
    if (length - offset < 8)
      throw InputError("truncated .glb: chunk " + std::to_string(chunk) + " header cut off");
    const std::uint64_t chunk_length = read_u32(bytes.data() + offset);
    const std::uint32_t type = read_u32(bytes.data() + offset + 4);
    if (chunk_length > length - offset - 8)
      throw InputError("truncated .glb: chunk " + std::to_string(chunk) + " says " +
                       std::to_string(chunk_length) + " bytes, only " + std::to_string(length - offset - 8) +
                       " remain");
    const std::uint8_t* data = bytes.data() + offset + 8;
    if (chunk == 0) {
      if (type != 0x4E4F534Au) throw InputError("malformed .glb: first chunk is not JSON");
      parts.json.assign(reinterpret_cast<const char*>(data), chunk_length);
    } else if (type == 0x004E4942u) {
      if (parts.bin) throw InputError("malformed .glb: more than one BIN chunk");
      parts.bin.emplace(data, data + chunk_length);
    }  // other chunk types are ignored, as glTF 2.0 §4.4.3.3 allows
    offset += 8 + chunk_length;
    ++chunk;
  }
  if (chunk == 0) throw InputError("malformed .glb: no JSON chunk");
  return parts;
}

std::vector<std::uint8_t> build_glb(const std::string& json, const std::vector<std::uint8_t>* bin) {
  std::string padded_json = json;
  while (padded_json.size() % 4) padded_json.push_back(' ');
  std::size_t bin_padded = 0;
  if (bin) bin_padded = (bin->size() + 3) / 4 * 4;
  const std::size_t total = 12 + 8 + padded_json.size() + (bin ? 8 + bin_padded : 0);
  if (total > 0xffffffffu) throw IoError(".glb would exceed 4 GiB");
  std::vector<std::uint8_t> out;
  out.reserve(total);
  write_u32(out, 0x46546C67u);  // "glTF"
  write_u32(out, 2);
  write_u32(out, static_cast<std::uint32_t>(total));
  write_u32(out, static_cast<std::uint32_t>(padded_json.size()));
  write_u32(out, 0x4E4F534Au);
  out.insert(out.end(), padded_json.begin(), padded_json.end());
  if (bin) {
    write_u32(out, static_cast<std::uint32_t>(bin_padded));
    write_u32(out, 0x004E4942u);
    out.insert(out.end(), bin->begin(), bin->end());
    out.resize(out.size() + (bin_padded - bin->size()), 0);
  }
  return out;
}

bool is_data_uri(const std::string& uri) {
  return uri.rfind("data:", 0) == 0;
}

std::vector<std::uint8_t> decode_data_uri(const std::string& uri) {
  const std::size_t comma = uri.find(',');
  if (comma == std::string::npos) throw InputError("malformed data: URI (no comma)");
  const std::string header = uri.substr(5, comma - 5);
  if (header.size() < 7 || header.compare(header.size() - 7, 7, ";base64") != 0)
    throw InputError("data: URI is not base64 (" + header.substr(0, 60) + ")");
  std::vector<std::uint8_t> out;
  out.reserve((uri.size() - comma) * 3 / 4);
  std::uint32_t acc = 0;
  int bits = 0;
  std::size_t padding = 0;
  for (std::size_t i = comma + 1; i < uri.size(); ++i) {
    const char c = uri[i];
    if (c == '=') {
      ++padding;
      continue;
    }
    if (c == '\n' || c == '\r' || c == ' ') continue;
    const int v = base64_value(c);
    if (v < 0 || padding)
      throw InputError("data: URI has an invalid base64 character at offset " + std::to_string(i));
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<std::uint8_t>(acc >> bits));
      acc &= (1u << bits) - 1;
    }
  }
  if (padding > 2) throw InputError("data: URI has malformed base64 padding");
  return out;
}

std::string base64_encode(std::span<const std::uint8_t> bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t v = bytes[i] << 16 | bytes[i + 1] << 8 | bytes[i + 2];
    out += kBase64[v >> 18];
    out += kBase64[(v >> 12) & 63];
    out += kBase64[(v >> 6) & 63];
    out += kBase64[v & 63];
  }
  if (i + 1 == bytes.size()) {
    const std::uint32_t v = bytes[i] << 16;
    out += kBase64[v >> 18];
    out += kBase64[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const std::uint32_t v = bytes[i] << 16 | bytes[i + 1] << 8;
    out += kBase64[v >> 18];
    out += kBase64[(v >> 12) & 63];
    out += kBase64[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

std::string percent_decode(const std::string& uri) {
  std::string out;
  out.reserve(uri.size());
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(static_cast<unsigned char>(uri[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(uri[i + 2]))) {
      out += static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

}  // namespace meshwave::io::gltf
