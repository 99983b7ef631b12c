// MESHWAVE_API marks what libmeshwave.so exports. Every module is compiled
// with -fvisibility=hidden (CMakeLists.txt), so only the public API of
// <meshwave/meshwave.h> and the error types of <meshwave/errors.h> are
// visible to a program linking the shared library.
#pragma once

#if defined(_WIN32)
#define MESHWAVE_API
#else
#define MESHWAVE_API __attribute__((visibility("default")))
#endif
