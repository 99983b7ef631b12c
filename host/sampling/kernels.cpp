#include "host/sampling/kernels.h"

#include <map>
#include <memory>
#include <mutex>
#include <tuple>
#include <utility>

#include "host/sampling/locate_gpu_structs.h"
#include "host/sampling/relax_gpu_structs.h"
#include "meshwave/spirv/sampling_cell_area_comp.h"
#include "meshwave/spirv/sampling_density_comp.h"
#include "meshwave/spirv/sampling_finish_comp.h"
#include "meshwave/spirv/sampling_gather_comp.h"
#include "meshwave/spirv/sampling_locate_comp.h"
#include "meshwave/spirv/sampling_relax_comp.h"
#include "meshwave/spirv/sampling_weights_comp.h"

namespace meshwave::sampling::detail {

const gpu::ComputePipeline& pipeline(gpu::Context& context, Kernel kernel, Variant variant) {
  // Allocated once and never freed, emptied per context (gpu::Context::on_destroy).
  static std::mutex& mutex = *new std::mutex;
  static auto& cache =
      *new std::map<std::tuple<gpu::Context*, Kernel, Variant>, std::unique_ptr<gpu::ComputePipeline>>;
  static const bool hooked =
      (gpu::Context::on_destroy([](gpu::Context& gone) {
         std::lock_guard<std::mutex> lock(mutex);
         std::erase_if(cache, [&](const auto& e) { return std::get<0>(e.first) == &gone; });
       }),
       true);
  (void)hooked;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[{&context, kernel, variant}];
  if (slot) return *slot;
  using gpu::BindingKind;
  using gpu::ComputePipeline;
  const uint32_t relax_push = sizeof(SamplingRelaxPush);
  constexpr BindingKind S = BindingKind::storage_buffer, T = BindingKind::uniform_texel_buffer;
  switch (kernel) {
    case Kernel::locate:
      slot = std::make_unique<ComputePipeline>(context, sampling_locate_comp,
                                               std::vector<BindingKind>{S, T, T, T, T, T, T, S, S, T},
                                               sizeof(SamplingLocatePush), gpu::Specialization{{variant}});
      break;
    case Kernel::gather:
      slot = std::make_unique<ComputePipeline>(context, sampling_gather_comp, 5, sizeof(SamplingGatherPush));
      break;
    case Kernel::density:
      slot = std::make_unique<ComputePipeline>(
          context, sampling_density_comp, std::vector<BindingKind>{S, S, T, S, T, S, T, T}, relax_push,
          gpu::Specialization{{variant & 1u, (variant >> 1) & 1u, (variant >> 2) & 1u, (variant >> 3) & 1u}});
      break;
    case Kernel::cell_area:
      slot = std::make_unique<ComputePipeline>(context, sampling_cell_area_comp,
                                               std::vector<BindingKind>{S, T, T, T, S}, relax_push,
                                               gpu::Specialization{{variant}});
      break;
    case Kernel::weights:
      slot = std::make_unique<ComputePipeline>(
          context, sampling_weights_comp, std::vector<BindingKind>{S, S, T, T, T, S, S}, relax_push,
          gpu::Specialization{{variant & 1u, (variant >> 1) & 1u, (variant >> 2) & 1u}});
      break;
    case Kernel::finish:
      slot = std::make_unique<ComputePipeline>(context, sampling_finish_comp, 3, relax_push);
      break;
    case Kernel::relax:
      slot = std::make_unique<ComputePipeline>(
          context, sampling_relax_comp, std::vector<BindingKind>{S, S, T, T, T, S, T, T, T, S, S, T, T, T, S},
          relax_push, gpu::Specialization{{variant}});
      break;
  }
  return *slot;
}

}  // namespace meshwave::sampling::detail
