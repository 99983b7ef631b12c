// The library's exception hierarchy. Every error a user can cause is one of
// these; `assert` guards internal invariants only. The CLI maps each kind to
// an exit code (tools/meshwave.cpp): input/topology/solver/io -> 1, usage -> 2,
// vulkan and anything else -> 3.
#pragma once

#include <stdexcept>
#include <string>

namespace meshwave {

// Base of every meshwave error.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The input is malformed: a file, accessor, index or option value is wrong.
class InputError : public Error {
 public:
  using Error::Error;
};

// The mesh is valid but has the wrong topology for the operation (not a disc,
// non-manifold, too few boundary vertices...).
class TopologyError : public InputError {
 public:
  using InputError::InputError;
};

// A numerical solve failed (singular system, no convergence).
class SolverError : public Error {
 public:
  using Error::Error;
};

// A file could not be read or written.
class IoError : public Error {
 public:
  using Error::Error;
};

// The command line was used wrongly (unknown option, missing argument).
class UsageError : public Error {
 public:
  using Error::Error;
};

// A Vulkan call failed or no usable device exists.
class VulkanError : public Error {
 public:
  using Error::Error;
};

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
