// Wavelets against Fourier on one local edit (host/pipeline/fourier_compare.h,
// the paper's Fig. 5j): lifting the middle of a bumpy disc through its proxy
// with the smooth-deformation filter, the wavelet synthesis leaves the far
// vertices (farther than 0.15 in uv from every vertex the raw deformation
// moves) almost still, the Fourier synthesis with the same gains does not.
#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <iostream>
#include <vector>

#include "host/generate/generate.h"
#include "host/pipeline/fourier_compare.h"
#include "host/pipeline/session.h"
#include "host/synth/filter.h"
#include "tests/support/test_support.h"

namespace meshwave {
namespace {

TEST(FourierCompare, WaveletsStayLocalWhereFourierRings) {
  pipeline::SessionOptions options;
  options.backend = Backend::cpu;
  options.sampling.mode = sampling::SamplingMode::regular;
  options.sampling.resolution = 128;
  options.proxy.target_vertices = 120;
  pipeline::EditSession session(generate::bumpy_disc(24, 72, 6, 11), options);
  // Lift the proxy vertices near the disc's centre by 0.3.
  std::vector<glm::dvec3> moved = session.proxy().mesh.positions;
  int lifted = 0;
  for (glm::dvec3& p : moved)
    if (glm::length(glm::dvec2(p)) < 0.3) p.z += 0.3, ++lifted;
  ASSERT_GT(lifted, 2);
  const pipeline::FourierComparison c =
      pipeline::compare_with_fourier(session, moved, synth::preset_filter("smooth-deformation"));
  std::cout << "far vertices " << c.far_vertices << "; far max / RMS: raw " << c.raw.far_max << " / "
            << c.raw.far_rms << ", wavelet " << c.wavelet.far_max << " / " << c.wavelet.far_rms
            << ", fourier " << c.fourier.far_max << " / " << c.fourier.far_rms << "; max "
            << c.wavelet.max_displacement << " / " << c.fourier.max_displacement << "\n";
  ASSERT_GT(c.far_vertices, 300u);
  EXPECT_EQ(c.raw.far_max, 0.0) << "far vertices are outside the raw deformation by definition";
  // Both move the handle by about the lift.
  EXPECT_GT(c.wavelet.max_displacement, 0.2);
  EXPECT_GT(c.fourier.max_displacement, 0.2);
  // The wavelet synthesis stays local; the Fourier one rings far away.
  // (Measured: far RMS 8.8e-5 vs 1.9e-3, far max 7.6e-4 vs 6.7e-3.)
  EXPECT_LT(c.wavelet.far_max, 1e-2 * 0.3);
  EXPECT_GT(c.fourier.far_rms, 10 * c.wavelet.far_rms);
  EXPECT_GT(c.fourier.far_max, 3 * c.wavelet.far_max);
}

}  // namespace
}  // namespace meshwave
