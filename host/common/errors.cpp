#include "host/common/errors.h"

namespace meshwave {

int exit_code_for(const std::exception& error) noexcept {
  if (dynamic_cast<const UsageError*>(&error)) return kExitUsage;
  if (dynamic_cast<const InputError*>(&error)) return kExitBadInput;
  if (dynamic_cast<const SolverError*>(&error)) return kExitBadInput;
  if (dynamic_cast<const IoError*>(&error)) return kExitBadInput;
  return kExitInternal;
}

}  // namespace meshwave
