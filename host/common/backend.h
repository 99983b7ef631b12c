// Which implementation of a kernel runs. Every GPU stage has a CPU reference
// with the same signature; the choice is made at run time.
#pragma once

#include <string>

#include "host/common/enum_names.h"

namespace meshwave {

enum class Backend { cpu, gpu };

inline constexpr EnumName<Backend> kBackendNames[] = {{Backend::gpu, "gpu"}, {Backend::cpu, "cpu"}};
const char* to_string(Backend backend);  // its name in kBackendNames

}  // namespace meshwave
