#include "host/common/backend.h"

#include "host/common/errors.h"

namespace meshwave {

Backend parse_backend(const std::string& name) {
  if (name == "cpu") return Backend::cpu;
  if (name == "gpu") return Backend::gpu;
  throw UsageError("unknown backend '" + name + "' (choose gpu or cpu)");
}

const char* to_string(Backend backend) { return backend == Backend::cpu ? "cpu" : "gpu"; }

}  // namespace meshwave
