// Which implementation of a kernel runs. Every GPU stage has a CPU reference
// with the same signature; the choice is made at run time.
#pragma once

#include <string>

namespace meshwave {

enum class Backend { cpu, gpu };

// "cpu" or "gpu"; throws UsageError naming the valid choices otherwise.
const char* to_string(Backend backend);

}  // namespace meshwave
