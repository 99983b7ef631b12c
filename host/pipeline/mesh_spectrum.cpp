#include "host/pipeline/mesh_spectrum.h"

#include "host/common/errors.h"
#include "host/common/progress.h"
#include "host/pipeline/surface_source.h"

namespace meshwave::pipeline {

MeshSpectrum mesh_spectrum(const Mesh& mesh, const std::string& mesh_name,
                           const MeshSpectrumOptions& options) {
  sampling::SampledSurface surface;
  try {
    surface = pipeline::parameterized_surface(mesh);
  } catch (const InputError& e) {
    throw InputError(mesh_name + ": " + e.what());
  }
  const uint32_t n = options.sampling.resolution;
  progress("spectrum", "sampling " + std::to_string(n) + "x" + std::to_string(n) + " (" +
                           sampling::to_string(options.sampling.mode) + ")");
  MeshSpectrum out;
  out.grid = sampling::sample(surface, options.sampling, options.transform.backend);
  progress("spectrum", std::string("analysing (") + wavelet::to_string(options.transform.dwt.family) + ", " +
                           wavelet::to_string(options.transform.dwt.mode) + ")");
  out.signal = wavelet::analyse(out.grid.positions, static_cast<int>(n), options.transform);
  out.energies = wavelet::band_energies(out.signal.coefficients, out.signal.resolution, out.signal.levels);
  return out;
}

}  // namespace meshwave::pipeline
