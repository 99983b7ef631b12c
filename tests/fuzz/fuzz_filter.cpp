// libFuzzer harness: the filter JSON parser (host/synth/filter.h
// parse_filter_json, presets included through "preset"), and the parsed
// filter's gains resolved, globally and per region, for 1 to 8 levels.
#include <cstddef>
#include <cstdint>
#include <string>

#include "host/synth/filter.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  meshwave::fuzz::guarded([&] {
    const meshwave::synth::Filter filter = meshwave::synth::parse_filter_json(text, "fuzz.json");
    for (uint32_t levels = 1; levels <= 8; ++levels) {
      (void)meshwave::synth::resolve_global_gains(filter, levels);
      for (const meshwave::synth::Region& region : filter.regions)
        (void)meshwave::synth::resolve_region_gains(filter, region, levels);
    }
  });
  return 0;
}
