// Sampling quality on real discs of ../shared/data (parameterized by
// host/param), at N = 64: the same conditions as on the generated surfaces.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include "gltf_io/asset.h"
#include "host/mesh/cut.h"
#include "host/pipeline/surface_source.h"
#include "host/sampling/measures.h"
#include "host/sampling/sample.h"
#include "tests/support/test_support.h"

namespace meshwave::sampling {
namespace {

// A disc of ../shared/data: its file and, for a file of several meshes, which one (-1: the only one).
struct Disc {
  const char* file;
  int mesh = -1;
};

class SamplingRealDataTest : public test::GpuTest, public ::testing::WithParamInterface<Disc> {};

TEST_P(SamplingRealDataTest, AdaptiveIsUniformAndNeverWorse) {
  MESHWAVE_SHARED_DATA_OR_SKIP(path, GetParam().file);
  const pipeline::LoadedSurface loaded = pipeline::load_sampled_surface(path, GetParam().mesh);
  std::map<SamplingMode, double> uniformity;
  for (SamplingMode mode :
       {SamplingMode::regular, SamplingMode::zhou, SamplingMode::adaptive, SamplingMode::adaptive_literal}) {
    SamplingOptions options;
    options.mode = mode;
    options.resolution = 64;
    // As in sampling_quality_test: zhou/literal never reach their criterion; a lower cap keeps it fast.
    if (mode == SamplingMode::zhou || mode == SamplingMode::adaptive_literal)
      options.relax.iteration_cap = 300;
    const SamplingGrid grid =
        sample(loaded.surface, options, mode == SamplingMode::adaptive ? Backend::gpu : Backend::cpu);
    const SamplingMeasures m = measure(loaded.surface, grid, mode == SamplingMode::adaptive);
    uniformity[mode] = m.uniformity;
    std::printf("%-26s %-17s uniformity %.4f folded %llu iterations %u\n", GetParam().file, to_string(mode),
                m.uniformity, (unsigned long long)m.folded_cells, grid.iterations());
    EXPECT_EQ(m.folded_cells, 0u) << to_string(mode);
    if (mode == SamplingMode::adaptive) {
      EXPECT_TRUE(grid.converged);
      EXPECT_LT(m.fidelity_rms, 0.01);
    }
  }
  EXPECT_LE(uniformity[SamplingMode::adaptive], 0.01);
  for (SamplingMode other : {SamplingMode::regular, SamplingMode::zhou}) {
    EXPECT_LE(uniformity[SamplingMode::adaptive], uniformity[other] + 1e-3) << to_string(other);
    if (uniformity[other] > 0.01) {
      EXPECT_LT(uniformity[SamplingMode::adaptive], uniformity[other]);
    }
  }
}

// Issue #18's bar at working resolutions: adaptive (the density flow) stops on its criterion
// at N = 128 and 256 (and 512 on SheenCloth), below regular, with no folded cell, in at most 3 s
// at 256 (wall time, asserted loosely at 3x for a loaded machine; docs/SAMPLING.md has the figures).
TEST_P(SamplingRealDataTest, AdaptiveConvergesAtWorkingResolutions) {
  MESHWAVE_SHARED_DATA_OR_SKIP(path, GetParam().file);
  const pipeline::LoadedSurface loaded = pipeline::load_sampled_surface(path, GetParam().mesh);
  std::vector<uint32_t> resolutions = {128, 256};
  if (std::string(GetParam().file).find("SheenCloth") != std::string::npos) resolutions.push_back(512);
  for (uint32_t n : resolutions) {
    SamplingOptions options;
    options.resolution = n;
    StageTimes times;
    const SamplingGrid grid = sample(loaded.surface, options, Backend::gpu, &times);
    const SamplingMeasures m = measure(loaded.surface, grid, false);
    SamplingOptions regular_options = options;
    regular_options.mode = SamplingMode::regular;
    const SamplingMeasures regular =
        measure(loaded.surface, sample(loaded.surface, regular_options, Backend::gpu), false);
    std::printf("%-26s N = %4u adaptive %.4f (regular %.4f), folded %llu, %u rounds and sweeps, %.0f ms\n",
                GetParam().file, n, m.uniformity, regular.uniformity, (unsigned long long)m.folded_cells,
                grid.iterations(), times.ms("sample"));
    EXPECT_TRUE(grid.converged) << "N = " << n;
    EXPECT_LE(m.uniformity, 0.01) << "N = " << n;
    EXPECT_LE(m.uniformity, regular.uniformity + 1e-4) << "N = " << n;  // flat: both ~1e-6
    EXPECT_EQ(m.folded_cells, 0u) << "N = " << n;
    if (n == 256) {
      EXPECT_LT(times.ms("sample"), 9000.0);
    }
  }
}

// Issue #18's bar on a closed scan cut to a disc, as prepare/edit/filter cut it
// (docs/CLOSED_MESHES.md): the bunny's ears get branches of the cut and its mean-value map
// squeezes them (g = a / mean(a) spans 0.006..113 at N = 256), so the flow's full rounds fold
// and only clipped rounds (EqualizeOptions::fold_clip, on by default) move it; at N = 512 the
// map upsampled from 256 nodes folds and is untangled from itself (untangle_from_map).
class SamplingCutRealDataTest : public test::GpuTest {};

TEST_F(SamplingCutRealDataTest, CutBunnyConvergesAtWorkingResolutions) {
  MESHWAVE_SHARED_DATA_OR_SKIP(path, "bunny00.off");
  const io::Asset asset = io::load_asset(path);
  const std::vector<MeshPart> parts = split_parts(asset.meshes.at(0).mesh);
  ASSERT_EQ(parts.size(), 1u);
  const DiscCut cut = cut_to_disc(parts[0].mesh);
  ASSERT_TRUE(cut.was_cut);
  const SampledSurface surface = pipeline::parameterized_surface(cut.disc);
  for (uint32_t n : {128u, 256u, 512u}) {
    SamplingOptions options;
    options.resolution = n;
    StageTimes times;
    const SamplingGrid grid = sample(surface, options, Backend::gpu, &times);
    const SamplingMeasures m = measure(surface, grid, false);
    SamplingOptions regular_options = options;
    regular_options.mode = SamplingMode::regular;
    const SamplingMeasures regular = measure(surface, sample(surface, regular_options, Backend::gpu), false);
    std::printf(
        "cut bunny00.off N = %4u adaptive %.4f (regular %.4f), folded %llu, %u rounds and sweeps, %.0f ms\n",
        n, m.uniformity, regular.uniformity, (unsigned long long)m.folded_cells, grid.iterations(),
        times.ms("sample"));
    ASSERT_FALSE(grid.levels.empty());
    EXPECT_EQ(grid.levels.back().method, LevelMethod::flow)
        << "N = " << n << ": the relaxation's grid was kept";
    EXPECT_TRUE(grid.converged) << "N = " << n;
    EXPECT_LE(m.uniformity, 0.01) << "N = " << n;
    EXPECT_LT(m.uniformity, regular.uniformity) << "N = " << n;
    EXPECT_EQ(m.folded_cells, 0u) << "N = " << n;
    if (n == 256) {
      EXPECT_LT(times.ms("sample"), 9000.0);
    }
  }
}

// Every disc of ../shared/data (README.md there): the seven of docs/SAMPLING.md's table.
INSTANTIATE_TEST_SUITE_P(Discs, SamplingRealDataTest,
                         ::testing::Values(Disc{"nefertiti.off"}, Disc{"mushroom.off"},
                                           Disc{"mannequin-devil.off"}, Disc{"SimpleSparseAccessor.gltf"},
                                           Disc{"MorphPrimitivesTest.glb"}, Disc{"TransmissionTest.glb", 0},
                                           Disc{"SheenCloth/SheenCloth.gltf"}),
                         [](const auto& info) {
                           std::string name = info.param.file;
                           name = name.substr(name.find('/') + 1);
                           name = name.substr(0, name.find('.'));
                           for (char& c : name)
                             if (c == '-') c = '_';
                           return name;
                         });

}  // namespace
}  // namespace meshwave::sampling
