// libFuzzer harness: the edits JSON parser (host/pipeline/edits.h
// parse_edit_script), and the parsed script applied to a 3 x 3 grid of proxy
// positions with both selection modes.
#include <cstddef>
#include <cstdint>
#include <string>

#include "host/pipeline/edits.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  static const meshwave::Mesh grid = meshwave::fuzz::prepare_cache_mesh();
  meshwave::fuzz::guarded([&] {
    const meshwave::pipeline::EditScript script = meshwave::pipeline::parse_edit_script(text, "fuzz.json");
    for (const auto from : {meshwave::pipeline::SelectFrom::input, meshwave::pipeline::SelectFrom::current}) {
      meshwave::pipeline::EditOptions options;
      options.select_from = from;
      meshwave::pipeline::EditReport report;
      (void)meshwave::pipeline::apply_edit_script(script, grid.positions, options, &report);
    }
  });
  return 0;
}
