// The library's exception hierarchy (public: installed as
// <meshwave/errors.h>). Every error a user can cause is one of these, with a
// one-line message naming the file, mesh, primitive or index at fault;
// `assert` guards internal invariants only. The types are exported from
// libmeshwave.so, so a program catches them by type across the library
// boundary. The CLI maps each kind to an exit code (host/common/errors.h).
#pragma once

#include <stdexcept>
#include <string>

#include "meshwave/export.h"

namespace meshwave {

// Base of every meshwave error.
class MESHWAVE_API Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The input is malformed: a file, accessor, index, array or option value is wrong.
class MESHWAVE_API InputError : public Error {
 public:
  using Error::Error;
};

// The mesh is valid but has the wrong topology for the operation (not a disc,
// non-manifold, too few boundary vertices...).
class MESHWAVE_API TopologyError : public InputError {
 public:
  using InputError::InputError;
};

// A numerical solve failed (singular system, no convergence).
class MESHWAVE_API SolverError : public Error {
 public:
  using Error::Error;
};

// A file could not be read or written.
class MESHWAVE_API IoError : public Error {
 public:
  using Error::Error;
};

// The command line or the API was used wrongly (unknown option, missing
// argument, an option value out of its range).
class MESHWAVE_API UsageError : public Error {
 public:
  using Error::Error;
};

// A Vulkan call failed or no usable device exists.
class MESHWAVE_API VulkanError : public Error {
 public:
  using Error::Error;
};

}  // namespace meshwave
