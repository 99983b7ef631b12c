// Detail transfer (host/pipeline/transfer.h, paper §4): a flat base gains a
// wavy detail mesh's fine waves but not its smooth shape; a mesh transferred
// onto itself with `replace` is unchanged; the GPU and CPU backends agree;
// bad options are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <vector>

#include "host/common/errors.h"
#include "host/generate/generate.h"
#include "host/pipeline/session.h"
#include "host/pipeline/transfer.h"
#include "host/synth/filter.h"
#include "tests/support/test_support.h"
#include "tests/transfer_test_meshes.h"

namespace meshwave {
namespace {

using test::fine_waves;
using test::wavy_saddle;
constexpr double kWave = test::kTransferWave;

pipeline::TransferOptions fast_options(Backend backend) {
  pipeline::TransferOptions options;
  options.sampling.mode = sampling::SamplingMode::regular;
  options.sampling.resolution = 128;
  options.detail_levels = 3;
  options.match_scale = false;
  options.backend = backend;
  return options;
}

TEST(Transfer, FlatBaseGainsTheFineWavesButNotTheSmoothShape) {
  const Mesh base = generate::square_grid(97);  // another vertex count and connectivity
  const Mesh detail = wavy_saddle();
  for (const pipeline::DetailFrames frames : {pipeline::DetailFrames::local, pipeline::DetailFrames::world}) {
    pipeline::TransferOptions options = fast_options(Backend::cpu);
    options.frames = frames;
    const pipeline::TransferResult result = pipeline::transfer_details(base, detail, options);
    ASSERT_EQ(result.positions.size(), base.positions.size());
    double dot = 0, expected2 = 0, actual2 = 0, worst_tangential = 0;
    for (std::size_t v = 0; v < base.positions.size(); ++v) {
      const glm::dvec3 p = base.positions[v], q = result.positions[v];
      const double expected = fine_waves(p.x, p.y);
      dot += expected * q.z;
      expected2 += expected * expected;
      actual2 += q.z * q.z;
      worst_tangential = std::max(worst_tangential, glm::length(glm::dvec2(q - p)));
    }
    const double correlation = dot / std::sqrt(expected2 * actual2);
    const double amplitude = std::sqrt(actual2 / expected2);
    const char* name = pipeline::to_string(frames);
    // The saddle's 0.075 corner height would dominate if the coarse shape leaked.
    std::cout << name << ": correlation " << correlation << ", amplitude " << amplitude << "\n";
    EXPECT_GT(correlation, 0.95) << name;
    EXPECT_GT(amplitude, 0.8) << name;
    EXPECT_LT(amplitude, 1.1) << name;
    EXPECT_LT(worst_tangential, 0.5 * kWave) << name << ": detail moved vertices along the flat base";
    EXPECT_NEAR(result.max_displacement, kWave, 0.3 * kWave) << name;
  }
}

// On a base standing in the xz plane (normal -y), local frames turn the
// detail's z waves into waves along the base's normal; world frames would add
// them in z, i.e. along the base's surface.
TEST(Transfer, LocalFramesCarryDetailAlongTheBaseNormal) {
  Mesh base = generate::square_grid(97);
  for (glm::dvec3& p : base.positions) p = {p.x, 0.0, p.y};
  const Mesh detail = wavy_saddle();
  for (const pipeline::DetailFrames frames : {pipeline::DetailFrames::local, pipeline::DetailFrames::world}) {
    pipeline::TransferOptions options = fast_options(Backend::cpu);
    options.frames = frames;
    const pipeline::TransferResult result = pipeline::transfer_details(base, detail, options);
    double along_normal = 0, along_surface = 0, dot = 0, expected2 = 0;
    for (std::size_t v = 0; v < base.positions.size(); ++v) {
      const glm::dvec3 d = result.positions[v] - base.positions[v];
      along_normal += d.y * d.y;
      along_surface += d.x * d.x + d.z * d.z;
      const double expected = -fine_waves(base.positions[v].x, base.positions[v].z);  // normal is -y
      dot += expected * d.y;
      expected2 += expected * expected;
    }
    if (frames == pipeline::DetailFrames::local) {
      EXPECT_GT(along_normal, 100 * along_surface) << "local frames: the waves must stand on the base";
      EXPECT_GT(dot / std::sqrt(expected2 * along_normal), 0.95);
    } else {
      EXPECT_GT(along_surface, 20 * along_normal) << "world frames: the z waves stay in z";
    }
  }
}

TEST(Transfer, OntoItselfWithReplaceChangesNothing) {
  const Mesh mesh = wavy_saddle();
  pipeline::TransferOptions options = fast_options(Backend::cpu);
  options.replace = true;
  const pipeline::TransferResult result = pipeline::transfer_details(mesh, mesh, options);
  double worst = 0;
  std::size_t worst_vertex = 0;
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const double d = glm::length(result.positions[v] - mesh.positions[v]);
    if (d > worst) worst = d, worst_vertex = v;
  }
  EXPECT_LT(worst, 1e-9) << "vertex " << worst_vertex;
}

class TransferGpu : public test::GpuTest {};

TEST_F(TransferGpu, BackendsAgree) {
  const Mesh base = generate::spherical_cap(24, 64, 1.0);
  const Mesh detail = wavy_saddle();
  pipeline::TransferOptions cpu = fast_options(Backend::cpu), gpu = fast_options(Backend::gpu);
  cpu.match_scale = gpu.match_scale = true;
  const auto a = pipeline::transfer_details(base, detail, cpu);
  const auto b = pipeline::transfer_details(base, detail, gpu);
  ASSERT_EQ(a.positions.size(), b.positions.size());
  const double diagonal = 2.0;  // the cap spans about [-1, 1]^2
  double worst = 0, sum = 0;
  std::size_t first_bad = SIZE_MAX;
  for (std::size_t v = 0; v < a.positions.size(); ++v) {
    const double d = glm::length(a.positions[v] - b.positions[v]);
    worst = std::max(worst, d);
    sum += d;
    if (d > 1e-4 * diagonal && first_bad == SIZE_MAX) first_bad = v;
  }
  EXPECT_EQ(first_bad, SIZE_MAX) << "first vertex beyond 1e-4 x diagonal: " << first_bad;
  EXPECT_LT(sum / a.positions.size(), 1e-5 * diagonal);
  EXPECT_GT(a.max_displacement, 0.5 * kWave) << "the cap must gain the waves";
  std::cout << "transfer GPU vs CPU: max " << worst << ", mean " << sum / a.positions.size() << "\n";
}

TEST(Transfer, RefusesBadOptionsAndNonDiscs) {
  const Mesh mesh = generate::square_grid(33);
  pipeline::TransferOptions options = fast_options(Backend::cpu);
  options.detail_levels = 0;
  EXPECT_THROW(pipeline::transfer_details(mesh, mesh, options), InputError);
  options.detail_levels = 99;
  try {
    pipeline::transfer_details(mesh, mesh, options);
    FAIL() << "99 levels of a 128 grid";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("outside 1.."), std::string::npos) << e.what();
  }
  options.detail_levels = 2;
  options.gain = std::nan("");
  EXPECT_THROW(pipeline::transfer_details(mesh, mesh, options), InputError);
  options.gain = 1;
  Mesh closed;
  closed.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  closed.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  EXPECT_THROW(pipeline::transfer_details(mesh, closed, options), TopologyError);
}

}  // namespace
}  // namespace meshwave

namespace meshwave {
namespace {

// Known bumps: an egg-crate ripple of wavelength `wavelength` and height
// `height`; zero-mean on every scale coarser than its wavelength, so all of it
// lies in the finest levels.
double bumps_at(double x, double y, double wavelength, double height) {
  const double k = 2 * 3.14159265358979 / wavelength;
  return height * std::sin(k * x) * std::sin(k * y);
}

class TransferKnownAnswer : public test::GpuTest, public ::testing::WithParamInterface<Backend> {};

// Issue 15: a flat DETAIL carries no detail, so BASE must not move. Its
// samples at BASE's adaptive uv are irregular in the plane, and that
// irregularity is all its high band holds; the default normal frames drop it.
TEST_P(TransferKnownAnswer, AFlatDetailLeavesTheBaseUnchanged) {
  const Mesh base = generate::bumpy_disc(30, 90, 8, 11);
  const Mesh flat = generate::square_grid(64);
  pipeline::TransferOptions options = fast_options(GetParam());
  options.sampling.mode = sampling::SamplingMode::adaptive;
  options.detail_levels = 2;
  const double diagonal = pipeline::bounding_box_diagonal(base.positions);
  const auto result = pipeline::transfer_details(base, flat, options);
  std::printf("flat detail, normal frames: base moved by %.3g x diagonal\n",
              result.max_displacement / diagonal);
  EXPECT_LE(result.max_displacement, 1e-5 * diagonal);
  // The tangent frames carry the grid's irregularity: the measure can fail.
  options.frames = pipeline::DetailFrames::local;
  const auto local = pipeline::transfer_details(base, flat, options);
  std::printf("flat detail, local frames: base moved by %.3g x diagonal\n",
              local.max_displacement / diagonal);
  EXPECT_GT(local.max_displacement, 1e-4 * diagonal);
}

// DETAIL = a flat BASE plus a known ripple along z: BASE gains the ripple.
// (On a curved base the two meshes' parameterizations differ by a few
// thousandths of the square, which shifts the ripple's phase: 34 % RMS error
// on a dome of height 0.15 at this wavelength, with any frames.)
TEST_P(TransferKnownAnswer, BasePlusKnownBumpsGivesTheBumps) {
  const double sigma = 1.0 / 16, height = 0.005;  // 16 samples of a 256 grid per wavelength
  const Mesh base = generate::square_grid(97);
  Mesh detail = generate::square_grid(257);  // another vertex count and connectivity
  for (auto& p : detail.positions) p.z += bumps_at(p.x, p.y, sigma, height);
  pipeline::TransferOptions options = fast_options(GetParam());
  options.sampling.resolution = 256;
  options.detail_levels = 3;
  const auto result = pipeline::transfer_details(base, detail, options);
  double error_squares = 0, bump_squares = 0, worst = 0;
  for (std::size_t v = 0; v < base.positions.size(); ++v) {
    const glm::dvec3 p = base.positions[v];
    const double bump = bumps_at(p.x, p.y, sigma, height);
    const glm::dvec3 expected = p + glm::dvec3(0, 0, bump);
    const double e = glm::length(result.positions[v] - expected);
    error_squares += e * e;
    bump_squares += bump * bump;
    worst = std::max(worst, e);
  }
  const double relative = std::sqrt(error_squares / bump_squares);
  std::printf("known bumps: RMS error %.3g of the bumps' RMS, worst %.3g of their height\n", relative,
              worst / height);
  // Measured 9 %: the rippled sheet's own parameterization is not exactly the
  // identity, and the base's vertices read the grid piecewise linearly.
  EXPECT_LT(relative, 0.15);
  EXPECT_LT(worst, 0.3 * height);
}

INSTANTIATE_TEST_SUITE_P(Backends, TransferKnownAnswer, ::testing::Values(Backend::cpu, Backend::gpu),
                         [](const auto& info) { return std::string(to_string(info.param)); });

// Transfer goes through the synthesizer (paper §4): g_D on the transferred
// detail, per band and per region, g_M on the base's own spectrum.
TEST_P(TransferKnownAnswer, TheFilterScalesAndConfinesTheTransfer) {
  const double sigma = 1.0 / 16, height = 0.005;
  const Mesh base = generate::square_grid(97);
  Mesh detail = generate::square_grid(257);
  for (auto& p : detail.positions) p.z += bumps_at(p.x, p.y, sigma, height);
  pipeline::TransferOptions options = fast_options(GetParam());
  options.sampling.resolution = 256;
  options.detail_levels = 3;
  options.fold_repair.enabled = false;
  const auto plain = pipeline::transfer_details(base, detail, options);
  // Half the gain on every band: half the displacement (linear, exact up to rounding).
  options.filter = synth::parse_filter_json(R"({"deformation": [{"gain": 0.5}]})", "half.json");
  const auto half = pipeline::transfer_details(base, detail, options);
  double worst = 0;
  for (std::size_t v = 0; v < base.positions.size(); ++v) {
    const glm::dvec3 expected = base.positions[v] + 0.5 * (plain.positions[v] - base.positions[v]);
    worst = std::max(worst, glm::length(half.positions[v] - expected));
  }
  EXPECT_LT(worst, 1e-6 * height) << "g_D = 0.5 must halve the transfer";
  // A disc region with g_D = 0 outside it: nothing moves away from the disc.
  options.filter = synth::parse_filter_json(
      R"({"deformation": [{"gain": 0}],
          "regions": [{"disc": {"center": [0.5, 0.5], "radius": 0.2}, "soft_edge": 0.05, "deformation": 1}]})",
      "region.json");
  const auto confined = pipeline::transfer_details(base, detail, options);
  double inside = 0, outside = 0;
  for (std::size_t v = 0; v < base.positions.size(); ++v) {
    const double d = glm::length(confined.positions[v] - base.positions[v]);
    const double r = glm::length(glm::dvec2(base.positions[v]) - glm::dvec2(0.5));
    if (r < 0.15) inside = std::max(inside, d);
    // The region's soft edge ends at 0.25; a level-3 coefficient's synthesis
    // reaches about 28 samples (0.11) past the block its mask value is taken over.
    if (r > 0.4) outside = std::max(outside, d);
  }
  std::printf("region transfer: largest move inside %.3g, outside %.3g (ripple height %.3g)\n", inside,
              outside, height);
  EXPECT_GT(inside, 0.5 * height);
  EXPECT_LT(outside, 1e-3 * height);
  // g_M on the base: smoothing its own details removes a ripple the base has.
  Mesh rippled_base = generate::square_grid(97);
  for (auto& p : rippled_base.positions) p.z += bumps_at(p.x, p.y, sigma, height);
  options.filter = synth::preset_filter("smooth-details=3");
  const Mesh flat = generate::square_grid(64);
  const auto smoothed = pipeline::transfer_details(rippled_base, flat, options);
  double left = 0, before = 0;
  for (std::size_t v = 0; v < rippled_base.positions.size(); ++v) {
    left += smoothed.positions[v].z * smoothed.positions[v].z;
    before += rippled_base.positions[v].z * rippled_base.positions[v].z;
  }
  std::printf("g_M = 0 on 3 levels: %.3g of the base's ripple left\n", std::sqrt(left / before));
  EXPECT_LT(std::sqrt(left / before), 0.3);
  // A region in another wavelet is refused with its label.
  options.filter = synth::parse_filter_json(R"({"regions": [{"disc": {"center": [0.5, 0.5], "radius": 0.2},
                                                             "wavelet": "haar"}]})",
                                            "haar.json");
  EXPECT_THROW(pipeline::transfer_details(base, detail, options), InputError);
}

// The paper's Fig. 6d: the same transfer through the DFT's dyadic bands. A
// ripple confined to a disc of DETAIL arrives in both, but the DFT rings far
// from the disc and the wavelets do not; a flat DETAIL moves nothing in both.
TEST_P(TransferKnownAnswer, FourierTransferRingsWhereTheWaveletOneStaysLocal) {
  const double sigma = 1.0 / 16, height = 0.005;
  const Mesh base = generate::square_grid(97);
  Mesh detail = generate::square_grid(257);
  for (auto& p : detail.positions) {
    const double r = glm::length(glm::dvec2(p) - glm::dvec2(0.5));
    const double window = r < 0.15  ? 1.0
                          : r < 0.2 ? 0.5 + 0.5 * std::cos(3.14159265358979 * (r - 0.15) / 0.05)
                                    : 0.0;
    p.z += window * bumps_at(p.x, p.y, sigma, height);
  }
  pipeline::TransferOptions options = fast_options(GetParam());
  options.sampling.resolution = 256;
  options.detail_levels = 3;
  options.fold_repair.enabled = false;
  auto measure = [&](pipeline::DetailTransform transform, double& inside, double& far) {
    options.transform = transform;
    const auto result = pipeline::transfer_details(base, detail, options);
    inside = far = 0;
    for (std::size_t v = 0; v < base.positions.size(); ++v) {
      const double d = glm::length(result.positions[v] - base.positions[v]);
      const double r = glm::length(glm::dvec2(base.positions[v]) - glm::dvec2(0.5));
      if (r < 0.1) inside = std::max(inside, d);
      if (r > 0.35) far = std::max(far, d);
    }
  };
  double wavelet_inside, wavelet_far, fourier_inside, fourier_far;
  measure(pipeline::DetailTransform::wavelet, wavelet_inside, wavelet_far);
  measure(pipeline::DetailTransform::fourier, fourier_inside, fourier_far);
  std::printf("windowed ripple: wavelets inside %.3g far %.3g; Fourier inside %.3g far %.3g (height %.3g)\n",
              wavelet_inside, wavelet_far, fourier_inside, fourier_far, height);
  EXPECT_GT(wavelet_inside, 0.5 * height);
  // The ripple's frequency (16 samples a period) sits on the edge of level 3
  // and 4 of the DFT's bands, so the DFT keeps less of it (measured 0.49).
  EXPECT_GT(fourier_inside, 0.3 * height);
  EXPECT_LT(wavelet_far, 1e-3 * height);
  EXPECT_GT(fourier_far, 10 * wavelet_far + 1e-6 * height);
  // A flat DETAIL: nothing, through either.
  const Mesh flat = generate::square_grid(64);
  options.transform = pipeline::DetailTransform::fourier;
  EXPECT_LE(pipeline::transfer_details(base, flat, options).max_displacement, 1e-12);
}

}  // namespace
}  // namespace meshwave
