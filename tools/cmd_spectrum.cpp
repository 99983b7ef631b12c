// `meshwave spectrum IN --resolution N --wavelet W [--sampling MODE] [--mode M]
//  [--levels L] [--mesh I] [--backend gpu|cpu] [-o DIR] [--json]` (issue 5):
// parameterizes the mesh, samples its geometry signal on an N x N grid, and
// reports the energy of the signal's wavelet coefficients per level and
// subband (the boundary-safe transform of host/wavelet/signal.h: the signal
// minus its Coons boundary interpolant), plus DIR/spectrum.png, the
// log-magnitude of the coefficients per channel in the Mallat layout of
// docs/WAVELETS.md.
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "gltf_io/asset.h"
#include "host/common/backend.h"
#include "host/common/errors.h"
#include "host/common/progress.h"
#include "host/param/parameterize.h"
#include "host/pipeline/mesh_spectrum.h"
#include "host/pipeline/option_names.h"
#include "host/sampling/sample.h"
#include "host/wavelet/signal.h"
#include "host/wavelet/spectrum.h"
#include "tools/cli.h"

namespace meshwave::cli {
namespace {

int run_spectrum(const Args& args) {
  const std::filesystem::path input = args.positional().at(0);
  const long long resolution = args.int_or("resolution", 256);
  if (resolution < 64 || resolution > 4096)
    throw UsageError("--resolution must be a power of two in 64..4096");
  pipeline::MeshSpectrumOptions options;
  wavelet::SignalTransformOptions& transform = options.transform;
  transform.dwt.family = pipeline::parse_family(args.value_or("wavelet", "db3"));
  transform.dwt.mode = args.has("mode") ? pipeline::parse_mode(*args.value("mode"))
                                        : wavelet::default_mode(transform.dwt.family);
  transform.dwt.levels = static_cast<int>(args.int_or("levels", 0));
  transform.backend = pipeline::parse_backend(args.value_or("backend", "gpu"));
  // The N x N picture and energies of the surface itself: the Coons residual
  // (edits transform the 2N x 2N odd extension, whose band holds reflections).
  transform.boundary = wavelet::BoundaryHandling::coons_residual;
  wavelet::resolve_levels(static_cast<int>(resolution), transform.dwt);  // bad N/levels/mode before any work
  options.sampling.mode = pipeline::parse_sampling_mode(args.value_or("sampling", "adaptive"));
  options.sampling.resolution = static_cast<uint32_t>(resolution);
  const long long mesh_arg = args.int_or("mesh", -1);
  if (mesh_arg < -1 || mesh_arg > 1000000) throw UsageError("--mesh must be a mesh index >= 0");
  set_progress_enabled(!args.flag("quiet"));

  progress("spectrum", "reading " + input.string());
  const io::LoadedMesh loaded = io::load_mesh(input, static_cast<int>(mesh_arg));
  const pipeline::MeshSpectrum spectrum =
      pipeline::mesh_spectrum(loaded.mesh, input.string() + " mesh " + std::to_string(loaded.index), options);
  const wavelet::WaveletSignal& signal = spectrum.signal;
  const auto& energies = spectrum.energies;

  std::filesystem::path picture;
  if (const auto dir = args.value("output")) {
    std::error_code ec;
    std::filesystem::create_directories(*dir, ec);
    if (ec || !std::filesystem::is_directory(*dir))
      throw IoError(*dir + ": cannot create the output folder (" + ec.message() + ")");
    picture = std::filesystem::path(*dir) / "spectrum.png";
    wavelet::coefficient_picture(signal.coefficients, signal.resolution, signal.levels).write_png(picture);
    progress("spectrum", "wrote " + picture.string());
  }

  const char* channel_names[] = {"x", "y", "z"};
  if (args.flag("json")) {
    nlohmann::json out;
    out["input"] = input.string();
    out["mesh"] = loaded.index;
    out["resolution"] = signal.resolution;
    out["levels"] = signal.levels;
    out["wavelet"] = wavelet::to_string(signal.dwt.family);
    out["mode"] = wavelet::to_string(signal.dwt.mode);
    out["boundary"] = wavelet::to_string(signal.boundary);
    out["sampling"] = sampling::to_string(spectrum.grid.mode);
    out["backend"] = to_string(transform.backend);
    nlohmann::json bands = nlohmann::json::array();
    for (const auto& e : energies)
      bands.push_back({{"channel", channel_names[e.channel]},
                       {"level", e.level},
                       {"band", wavelet::to_string(e.band)},
                       {"energy", e.energy},
                       {"fraction", e.fraction}});
    out["bands"] = bands;
    if (!picture.empty()) out["picture"] = picture.string();
    print_json(out.dump());
  } else {
    std::printf("%s: %dx%d, %s/%s, %d levels, boundary %s\n", input.string().c_str(), signal.resolution,
                signal.resolution, wavelet::to_string(signal.dwt.family), wavelet::to_string(signal.dwt.mode),
                signal.levels, wavelet::to_string(signal.boundary));
    std::printf("%-3s %-5s %-4s %14s %9s\n", "ch", "level", "band", "energy", "fraction");
    for (const auto& e : energies)
      std::printf("%-3s %-5d %-4s %14.6g %9.6f\n", channel_names[e.channel], e.level,
                  wavelet::to_string(e.band), e.energy, e.fraction);
  }
  return 0;
}

const CommandRegistrar registrar({
    "spectrum",
    "energy of the geometry signal per wavelet level and subband, and its picture",
    "meshwave spectrum IN --resolution N --wavelet W [--sampling MODE] [-o DIR] [--json]",
    "Parameterizes IN (mean-value weights), samples its geometry signal on an N x N grid and\n"
    "transforms the signal minus its Coons boundary interpolant (N x N; edits transform the odd extension, "
    "docs/WAVELETS.md).\n"
    "Prints the energy (sum of squared coefficients) of every band per channel x, y, z, coarse to\n"
    "fine, and with -o writes DIR/spectrum.png: log10 |coefficient| per channel, subbands outlined.",
    {
        {"resolution", "N", "grid side, a power of two in 64..4096 (default 256)"},
        {"wavelet", "W", "haar, db2, db3 (default), db4, cdf97"},
        {"mode", "MODE", "periodization or symmetric (default: symmetric for cdf97, else periodization)"},
        {"levels", "L", "decomposition depth (default: down to an 8x8 LL band)"},
        {"sampling", "MODE", "regular, zhou, adaptive (default), adaptive-literal"},
        {"mesh", "I", "glTF mesh index (default: the only or first disc)"},
        {"backend", "gpu|cpu", "where sampling and the transform run (default gpu)"},
        {"output", "DIR", "write DIR/spectrum.png"},
        {"json", "", "print one JSON object"},
        {"quiet", "", "no progress on stderr"},
    },
    1,
    1,
    run_spectrum,
});

}  // namespace
}  // namespace meshwave::cli
