// File helpers every writer uses: outputs go to a temporary file beside the
// destination and are renamed into place, so a failed run never leaves a
// half-written file and never touches the input.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace meshwave {

// Reads a whole file; throws IoError naming the path.
std::vector<std::uint8_t> read_file_bytes(const std::filesystem::path& path);

// Writes `bytes` to `path` through `path.tmp-XXXX` + rename. Throws IoError
// naming the path when the directory is missing or unwritable.
void write_file_atomic(const std::filesystem::path& path, std::span<const std::uint8_t> bytes);
void write_file_atomic(const std::filesystem::path& path, const std::string& text);

// True when a and b name the same existing file (used to refuse writing over
// the input).
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

// Directory of the shared test data (../shared/data beside the checkout), from
// MESHWAVE_SHARED_DATA or the source tree; empty when absent.
std::filesystem::path shared_data_dir();

}  // namespace meshwave
