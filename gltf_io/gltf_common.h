// Internal helpers of the glTF reader and writer: .glb containers, data URIs,
// base64, component types. Not for use outside gltf_io/ (tests build .glb
// files with it).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace meshwave::io::gltf {

inline constexpr int kByte = 5120, kUnsignedByte = 5121, kShort = 5122, kUnsignedShort = 5123,
                     kUnsignedInt = 5125, kFloat = 5126;
inline constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

// Bytes of one component of a glTF componentType; 0 when the type is unknown.
std::size_t component_size(int component_type);
// Components of a glTF accessor type ("VEC3" -> 3); 0 when unknown.
std::size_t type_components(const std::string& type);
// Bytes of one element, with the column padding glTF requires for 1- and
// 2-byte MAT2/MAT3 accessors.
std::size_t element_size(int component_type, const std::string& type);
// Reads one component at `p` as a double (normalized per glTF 2.0 §3.11 when
// `normalized`).
double read_component(const std::uint8_t* p, int component_type, bool normalized);
std::string component_type_name(int component_type);

struct GlbParts {
  std::string json;                              // the JSON chunk
  std::optional<std::vector<std::uint8_t>> bin;  // the BIN chunk, when present
};
// Parses a .glb container; throws InputError describing what is truncated or
// malformed (message without the file name).
GlbParts parse_glb(std::span<const std::uint8_t> bytes);
// Builds a .glb from JSON text and an optional BIN chunk (both padded).
std::vector<std::uint8_t> build_glb(const std::string& json, const std::vector<std::uint8_t>* bin);

bool is_data_uri(const std::string& uri);
// Decodes a base64 data: URI; throws InputError when it is not base64 or malformed.
std::vector<std::uint8_t> decode_data_uri(const std::string& uri);
std::string base64_encode(std::span<const std::uint8_t> bytes);
// Decodes %XX escapes of a relative URI (glTF URIs are RFC 3986 encoded).
std::string percent_decode(const std::string& uri);

}  // namespace meshwave::io::gltf
