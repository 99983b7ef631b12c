#include "host/common/backend.h"

#include "host/common/errors.h"

namespace meshwave {

const char* to_string(Backend backend) {
  return name_of<Backend>(kBackendNames, backend);
}

}  // namespace meshwave
