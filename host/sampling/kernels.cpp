#include "host/sampling/kernels.h"

#include <map>
#include <memory>
#include <mutex>
#include <utility>

#include "host/gpu/shader_structs.h"
#include "meshwave/spirv/sampling_density_comp.h"
#include "meshwave/spirv/sampling_finish_comp.h"
#include "meshwave/spirv/sampling_gather_comp.h"
#include "meshwave/spirv/sampling_locate_comp.h"
#include "meshwave/spirv/sampling_relax_comp.h"
#include "meshwave/spirv/sampling_unfold_comp.h"
#include "meshwave/spirv/sampling_weights_comp.h"

namespace meshwave::sampling::detail {

const gpu::ComputePipeline& pipeline(gpu::Context& context, Kernel kernel) {
  static std::mutex mutex;
  static std::map<std::pair<gpu::Context*, Kernel>, std::unique_ptr<gpu::ComputePipeline>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[{&context, kernel}];
  if (slot) return *slot;
  using gpu::ComputePipeline;
  switch (kernel) {
    case Kernel::locate:
      slot = std::make_unique<ComputePipeline>(context, sampling_locate_comp, 8,
                                               sizeof(gpu::SamplingLocatePush));
      break;
    case Kernel::gather:
      slot = std::make_unique<ComputePipeline>(context, sampling_gather_comp, 5,
                                               sizeof(gpu::SamplingGatherPush));
      break;
    case Kernel::density:
      slot = std::make_unique<ComputePipeline>(context, sampling_density_comp, 4,
                                               sizeof(gpu::SamplingRelaxPush));
      break;
    case Kernel::weights:
      slot = std::make_unique<ComputePipeline>(context, sampling_weights_comp, 6,
                                               sizeof(gpu::SamplingRelaxPush));
      break;
    case Kernel::finish:
      slot =
          std::make_unique<ComputePipeline>(context, sampling_finish_comp, 2, sizeof(gpu::SamplingRelaxPush));
      break;
    case Kernel::relax:
      slot =
          std::make_unique<ComputePipeline>(context, sampling_relax_comp, 10, sizeof(gpu::SamplingRelaxPush));
      break;
    case Kernel::unfold:
      slot =
          std::make_unique<ComputePipeline>(context, sampling_unfold_comp, 4, sizeof(gpu::SamplingRelaxPush));
      break;
  }
  return *slot;
}

}  // namespace meshwave::sampling::detail
