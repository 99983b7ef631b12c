// Inverse sampling of the displacement (host/pipeline/inverse_sampling.h)
// and the deformation gather (host/pipeline/deformation_gather.h): the GPU kernels
// (shaders/pipeline_displace.comp) held to its CPU reference on fresh seeded inputs, the implicit grid
// triangles against SamplingGrid::triangles() and sampling::gather, and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "host/common/errors.h"
#include "host/pipeline/deformation_gather.h"
#include "host/pipeline/inverse_sampling.h"
#include "host/sampling/sample.h"
#include "tests/support/compare.h"
#include "tests/support/test_support.h"

namespace meshwave {
namespace {

using pipeline::DisplaceOptions;
using sampling::Location;

std::vector<float> random_values(std::size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> dist(-1.0f, 1.0f);
  std::vector<float> v(n);
  for (float& x : v) x = dist(rng);
  return v;
}

// Random locations in the grid's triangles, a few with no triangle.
std::vector<Location> random_locations(std::size_t count, uint32_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<uint32_t> triangle(0, 2 * (n - 1) * (n - 1) - 1);
  std::uniform_real_distribution<float> weight(0.0f, 1.0f);
  std::vector<Location> out(count);
  for (std::size_t i = 0; i < count; ++i) {
    float b0 = weight(rng), b1 = weight(rng) * (1 - b0);
    out[i] = {triangle(rng), b0, b1, 1 - b0 - b1};
    if (i % 97 == 5) out[i].triangle = sampling::kNoTriangle;
  }
  return out;
}

class InverseSamplingGpuTest : public test::GpuTest {};

TEST_F(InverseSamplingGpuTest, KernelMatchesCpuReference) {
  uint32_t seed = test::seed(700);
  for (uint32_t n : {2u, 64u, 256u}) {
    for (bool with_offset : {false, true}) {
      const std::size_t plane = std::size_t(n) * n, vertices = 5000 + n;  // not a multiple of 64
      const auto locations = random_locations(vertices, n, seed++);
      const auto inverse = random_values(3 * plane, seed++);
      const auto patch = random_values(3 * plane, seed++);
      const auto offset = with_offset ? random_values(3 * plane, seed++) : std::vector<float>{};
      std::vector<float> cpu(3 * vertices), gpu(3 * vertices, 9.0f);
      DisplaceOptions options;
      options.resolution = n;
      pipeline::displace_at_vertices_cpu<float>(cpu, locations, inverse, patch, offset, options);
      pipeline::displace_at_vertices_gpu(test::gpu(), gpu, locations, inverse, patch, offset, options);
      const double tolerance = 2e-6;  // |sum| <= 3: a few float roundings
      const test::Comparison d = test::compare(cpu, gpu, tolerance);
      EXPECT_TRUE(d.ok()) << "N " << n << (with_offset ? " offset" : "") << ": " << d.describe();
      EXPECT_LT(d.mean_error, 3e-7) << "N " << n << ": " << d.describe();
      for (std::size_t v = 5; v < vertices; v += 97) ASSERT_EQ(gpu[3 * v], 0.0f) << "vertex " << v;
    }
  }
}

TEST_F(InverseSamplingGpuTest, DeformationGatherMatchesCpuReference) {
  // A random triangulation's table over fresh seeded values.
  uint32_t seed = test::seed(800);
  for (std::size_t samples : {1u, 1000u, 65536u}) {
    const std::size_t vertices = 97;
    std::mt19937 rng(seed++);
    std::uniform_int_distribution<uint32_t> vertex(0, vertices - 1);
    std::vector<glm::uvec3> triangles(50);
    for (auto& t : triangles) t = {vertex(rng), vertex(rng), vertex(rng)};
    std::vector<Location> locations = random_locations(samples, 2, seed++);
    std::uniform_int_distribution<uint32_t> triangle(0, uint32_t(triangles.size()) - 1);
    for (auto& l : locations)
      if (l.triangle != sampling::kNoTriangle) l.triangle = triangle(rng);
    const auto table = pipeline::gather_table(locations, triangles, vertices);
    const auto raw = random_values(4 * vertices, seed++);
    std::vector<glm::vec4> values(vertices);
    for (std::size_t v = 0; v < vertices; ++v)
      values[v] = {raw[4 * v], raw[4 * v + 1], raw[4 * v + 2], raw[4 * v + 3]};
    std::vector<float> cpu(3 * samples), gpu(3 * samples, 9.0f);
    pipeline::gather_planar_cpu(cpu, table, values);
    pipeline::gather_planar_gpu(test::gpu(), gpu, table, values);
    const double tolerance = 1e-6;  // |values| <= 1, weights sum to 1
    const test::Comparison d = test::compare(cpu, gpu, tolerance);
    EXPECT_TRUE(d.ok()) << samples << " samples: " << d.describe();
    EXPECT_LT(d.mean_error, 2e-7) << samples << " samples: " << d.describe();
  }
  // Bad input names the sample or triangle.
  std::vector<glm::uvec3> triangles = {{0, 1, 2}};
  EXPECT_THROW(pipeline::gather_table(std::vector<Location>{{1, 1, 0, 0}}, triangles, 3), InputError);
  EXPECT_THROW(pipeline::gather_table(std::vector<Location>{{0, 1, 0, 0}}, triangles, 2), InputError);
  const auto table = pipeline::gather_table(std::vector<Location>{{0, 1, 0, 0}}, triangles, 3);
  std::vector<float> out(3);
  std::vector<glm::vec4> two(2);
  EXPECT_THROW(pipeline::gather_planar_cpu(out, table, two), InputError);
}

TEST(InverseSamplingCpu, ImplicitTrianglesAreTheGridsTriangles) {
  // The reference against sampling::gather over SamplingGrid::triangles() of
  // the summed signal, in double.
  const uint32_t n = 16;
  sampling::SamplingGrid grid;
  grid.resolution = n;
  const auto triangles = grid.triangles();
  const std::size_t plane = std::size_t(n) * n;
  const auto locations = random_locations(2000, n, 9);
  const auto a = random_values(3 * plane, test::seed(10)), b = random_values(3 * plane, test::seed(11)),
             c = random_values(3 * plane, test::seed(12));
  const std::vector<double> inverse(a.begin(), a.end()), patch(b.begin(), b.end()),
      offset(c.begin(), c.end());
  std::vector<glm::dvec3> sum(plane);
  for (std::size_t s = 0; s < plane; ++s)
    for (int k = 0; k < 3; ++k)
      sum[s][k] = inverse[k * plane + s] + patch[k * plane + s] + offset[k * plane + s];
  const auto expected = sampling::gather(locations, triangles, sum);
  std::vector<double> out(3 * locations.size());
  DisplaceOptions options;
  options.resolution = n;
  pipeline::displace_at_vertices_cpu<double>(out, locations, inverse, patch, offset, options);
  for (std::size_t v = 0; v < locations.size(); ++v)
    for (int k = 0; k < 3; ++k)
      ASSERT_NEAR(out[3 * v + k], expected[v][k], 1e-12) << "vertex " << v << " axis " << k;
}

TEST(InverseSamplingCpu, BadInputIsRejected) {
  const uint32_t n = 8;
  const std::size_t plane = n * n;
  std::vector<float> signal(3 * plane), out(6);
  std::vector<Location> locations = {{0, 1, 0, 0}, {2 * (n - 1) * (n - 1), 1, 0, 0}};
  DisplaceOptions options;
  options.resolution = n;
  try {
    pipeline::displace_at_vertices_cpu<float>(out, locations, signal, signal, {}, options);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 1"), std::string::npos) << e.what();
  }
  locations.pop_back();
  std::vector<float> wrong_out(4), short_signal(3 * plane - 1);
  EXPECT_THROW(pipeline::displace_at_vertices_cpu<float>(wrong_out, locations, signal, signal, {}, options),
               InputError);
  EXPECT_THROW(pipeline::displace_at_vertices_cpu<float>(out, locations, short_signal, signal, {}, options),
               InputError);
  EXPECT_THROW(
      pipeline::displace_at_vertices_cpu<float>(out, locations, signal, signal, short_signal, options),
      InputError);
  options.resolution = 1;
  EXPECT_THROW(pipeline::displace_at_vertices_cpu<float>(out, locations, signal, signal, {}, options),
               InputError);
}

}  // namespace
}  // namespace meshwave
