// libFuzzer harness: the OFF / OBJ / PLY readers behind load_asset
// (OpenMesh's, with meshwave's header and comment handling and checks).
// OpenMesh reads from a path, so the bytes go to a scratch file whose
// extension follows the content: "ply" at the start is PLY, a first word
// ending in "OFF" (OFF, COFF, NOFF, STOFF...) is OFF, anything else OBJ.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string_view>

#include "gltf_io/asset.h"
#include "host/mesh/topology.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

const char* extension_for(std::string_view text) {
  if (text.substr(0, 3) == "ply") return ".ply";
  const std::size_t end = text.find_first_of(" \t\r\n");
  const std::string_view word = text.substr(0, end == std::string_view::npos ? text.size() : end);
  if (word.size() >= 3 && word.substr(word.size() - 3) == "OFF") return ".off";
  return ".obj";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::filesystem::path path =
      meshwave::fuzz::scratch_dir() / (std::string("fuzz") + extension_for(text));
  {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f || (size && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) {
      std::perror("meshwave fuzz: writing the scratch file");
      std::abort();
    }
  }
  meshwave::fuzz::guarded([&] {
    meshwave::io::LoadOptions options;
    options.require_triangles = false;
    meshwave::io::Asset asset = meshwave::io::load_asset(path, options);
    for (meshwave::io::LoadedMesh& lm : asset.meshes) (void)meshwave::topology(lm.mesh);
  });
  std::remove(path.c_str());
  return 0;
}
