#include "host/common/backend.h"

#include "host/common/errors.h"

namespace meshwave {

const char* to_string(Backend backend) {
  return backend == Backend::cpu ? "cpu" : "gpu";
}

}  // namespace meshwave
