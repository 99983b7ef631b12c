// `meshwave devices`: the Vulkan devices meshwave can use, and which it picks.
#include <cstdio>
#include <nlohmann/json.hpp>

#include "host/gpu/context.h"
#include "tools/cli.h"

namespace meshwave::cli {
namespace {

int run_devices(const Args& args) {
  gpu::Context& context = gpu::Context::shared();
  const auto& p = context.properties();
  if (args.flag("json")) {
    nlohmann::json j;
    j["device"] = {{"name", context.device_name()},
                   {"api_version", std::to_string(VK_VERSION_MAJOR(p.apiVersion)) + "." +
                                       std::to_string(VK_VERSION_MINOR(p.apiVersion)) + "." +
                                       std::to_string(VK_VERSION_PATCH(p.apiVersion))},
                   {"unified_memory", context.unified_memory()},
                   {"timestamp_period_ns", context.timestamp_period_ns()},
                   {"validation", context.validation_enabled()}};
    print_json(j.dump());
  } else {
    std::printf("device: %s (Vulkan %u.%u.%u)%s\n", context.device_name().c_str(),
                VK_VERSION_MAJOR(p.apiVersion), VK_VERSION_MINOR(p.apiVersion),
                VK_VERSION_PATCH(p.apiVersion), context.unified_memory() ? ", unified memory" : "");
  }
  return 0;
}

const CommandRegistrar registrar({
    "devices",
    "show the Vulkan device meshwave uses",
    "meshwave devices [--json]",
    "Creates the Vulkan context as every GPU command does (MESHWAVE_DEVICE picks the\n"
    "device, MESHWAVE_VALIDATION=1 enables the validation layer) and prints it.",
    {{"json", "", "print one JSON object"}},
    0,
    0,
    run_devices,
});

}  // namespace
}  // namespace meshwave::cli
