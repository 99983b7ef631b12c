// The library's exception hierarchy is public (include/meshwave/errors.h);
// this adds what only the command-line tool needs: its exit codes (0 ok,
// input/topology/solver/io -> 1, usage -> 2, vulkan and anything else -> 3;
// tools/meshwave.cpp).
//
// The vocabulary types every module shares (Mesh, the errors, Backend, Stopwatch,
// progress) live in namespace meshwave; each module's own names live in its
// namespace (meshwave::param, meshwave::proxy, meshwave::sampling, ...).
#pragma once

#include <exception>

#include "meshwave/errors.h"

namespace meshwave {

// Exit codes of the command-line tool.
enum ExitCode : int {
  kExitOk = 0,
  kExitBadInput = 1,
  kExitUsage = 2,
  kExitInternal = 3,
};

// Maps an exception to the CLI's exit code.
int exit_code_for(const std::exception& error) noexcept;

}  // namespace meshwave
