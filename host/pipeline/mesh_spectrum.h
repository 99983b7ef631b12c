// The wavelet spectrum of a disc mesh (`meshwave spectrum`): paper steps 1, 4
// and 5 without a proxy. The mesh is parameterized onto the square (mean-value
// weights), its geometry signal sampled on an N x N grid, the signal
// transformed (host/wavelet/signal.h) and the energy of its coefficients
// summed per channel, level and subband (host/wavelet/spectrum.h).
#pragma once

#include <string>
#include <vector>

#include "host/mesh/mesh.h"
#include "host/sampling/sample.h"
#include "host/wavelet/signal.h"
#include "host/wavelet/spectrum.h"

namespace meshwave::pipeline {

struct MeshSpectrumOptions {
  // Mode (default adaptive) and side N (default 256) of the grid; a power of two.
  sampling::SamplingOptions sampling{};
  // Family (default db3), mode, levels (default: down to an 8x8 LL band),
  // boundary handling (default odd extension) and backend (default gpu) of
  // the transform; the grid is sampled on the same backend.
  wavelet::SignalTransformOptions transform{};
};

struct MeshSpectrum {
  sampling::SamplingGrid grid;                // the samples of the geometry signal
  wavelet::WaveletSignal signal;              // their coefficients (resolved levels, mode, boundary)
  std::vector<wavelet::BandEnergy> energies;  // per channel, level and subband, coarse to fine
};

// Parameterizes, samples and transforms `mesh` (a disc). Errors of the
// parameterization are prefixed with `mesh_name` (e.g. "in.glb mesh 0").
MeshSpectrum mesh_spectrum(const Mesh& mesh, const std::string& mesh_name,
                           const MeshSpectrumOptions& options);

}  // namespace meshwave::pipeline
