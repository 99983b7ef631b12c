// A filter as the command line and the library name it: a preset spec
// (synth::preset_filter) or the path of a filter JSON file, read here and
// parsed by synth::parse_filter_json (docs/FILTERS.md).
#pragma once

#include <string>

#include "host/synth/filter.h"

namespace meshwave::pipeline {

// A preset spec, or else the path of a filter JSON file (InputError when it
// is neither, IoError if it cannot be read). A preset name is taken before
// any file of that name (synth::is_filter_preset).
synth::Filter load_filter(const std::string& preset_or_path);

}  // namespace meshwave::pipeline
