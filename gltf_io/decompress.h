// Compressed glTF in: KHR_draco_mesh_compression (Draco, Debian's libdraco)
// and EXT_meshopt_compression (meshoptimizer's codecs, Debian's
// libmeshoptimizer). Internal to gltf_io/ (the reader calls it).
//
// Both are decoded once, when the asset is read, into the plain glTF they
// stand for, so every later stage and the writer see an uncompressed asset:
// - EXT_meshopt_compression: every compressed bufferView is decoded (vertex
//   codec, index codec or index sequence, then the OCTAHEDRAL, QUATERNION or
//   EXPONENTIAL filter) into its place in the fallback buffer, which becomes
//   an ordinary buffer holding the decoded bytes; the view's and the
//   buffer's extension objects are removed.
// - KHR_draco_mesh_compression: every compressed primitive's stream is
//   decoded; each attribute the extension names, and the indices, are
//   written in their accessor's componentType into one new buffer (without
//   a uri; the writer embeds it), the accessors get bufferViews of it, and
//   the primitive's extension object is removed.
// The bufferViews and buffers left unused are then removed
// (drop_unused_views_and_buffers).
// The extension names are then dropped from extensionsUsed/Required, so the
// asset written back is valid uncompressed glTF (edited primitives were to be
// written uncompressed anyway; the unedited ones are decompressed too, which
// makes the output larger than the input: docs/FORMATS.md).
//
// Memory: the decoded bytes of a file may not exceed
// max(64 MiB, 256 x the input's bytes); a stream that claims more is refused
// before anything is allocated for it. Every fault (a stream that does not
// decode, counts that disagree with the accessors, a component count or
// stride that does not match) throws InputError naming the file, mesh,
// primitive, bufferView or accessor.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace meshwave::io::gltf {

struct DecompressLimits {
  std::size_t input_bytes = 0;  // the file's and its buffers' bytes (the budget scales with it)
};

// The budget of decoded bytes for an input of `input_bytes`.
std::size_t decoded_byte_budget(std::size_t input_bytes);

// Decodes every EXT_meshopt_compression bufferView of `json` in place (see
// above). `buffers[i]` holds buffer i's bytes; a fallback buffer arrives
// empty and leaves holding the decoded data. `file` prefixes messages.
// Returns whether the extension was present.
bool decompress_meshopt(nlohmann::ordered_json& json, std::vector<std::vector<std::uint8_t>>& buffers,
                        const std::string& file, const DecompressLimits& limits);

// Decodes every KHR_draco_mesh_compression primitive of `json` in place (see
// above), appending one buffer to `buffers` and to json.buffers when any is
// present. Returns whether the extension was present.
bool decompress_draco(nlohmann::ordered_json& json, std::vector<std::vector<std::uint8_t>>& buffers,
                      const std::string& file, const DecompressLimits& limits);

// After decoding: removes every bufferView nothing refers to any longer (a
// Draco stream's view, a meshopt view's compressed bytes live in its buffer)
// and every buffer no bufferView uses (the meshopt data buffer once all its
// views are decoded), renumbering the "bufferView" and "buffer" references of
// the whole JSON. The compressed bytes are then not written back: an output
// is the size of the uncompressed asset, not that plus the compressed one.
// References that are not valid indices are left for the reader to refuse.
void drop_unused_views_and_buffers(nlohmann::ordered_json& json,
                                   std::vector<std::vector<std::uint8_t>>& buffers);

// True when buffer `buffer` of `json` is an EXT_meshopt_compression fallback
// buffer (it has no data of its own until decompress_meshopt fills it).
bool is_meshopt_fallback_buffer(const nlohmann::ordered_json& buffer);

}  // namespace meshwave::io::gltf
