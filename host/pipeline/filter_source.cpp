#include "host/pipeline/filter_source.h"

#include <filesystem>
#include <vector>

#include "host/common/errors.h"
#include "host/common/files.h"

namespace meshwave::pipeline {

synth::Filter load_filter(const std::string& preset_or_path) {
  if (synth::is_filter_preset(preset_or_path)) return synth::preset_filter(preset_or_path);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(preset_or_path, ec)) {
    std::string presets;
    for (const std::string& name : synth::preset_names()) presets += (presets.empty() ? "" : ", ") + name;
    throw InputError("filter '" + preset_or_path + "' is neither a preset (" + presets +
                     ") nor a readable JSON file");
  }
  const std::vector<std::uint8_t> bytes = read_file_bytes(preset_or_path);
  return synth::parse_filter_json(std::string(bytes.begin(), bytes.end()), preset_or_path);
}

}  // namespace meshwave::pipeline
