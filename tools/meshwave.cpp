// meshwave: wavelet-domain editing of glTF triangle meshes on Vulkan compute.
#include <cstdio>
#include <exception>
#include <limits>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <string>
#include <vector>

#include "host/common/errors.h"
#include "host/common/parallel.h"
#include "host/common/progress.h"
#include "host/gpu/context.h"
#include "tools/cli.h"

namespace {

void print_overview() {
  std::printf(
      "meshwave — edit glTF triangle meshes in the wavelet domain (Vulkan compute)\n\n"
      "usage: meshwave <command> [options]\n\ncommands:\n");
  for (const auto& [name, command] : meshwave::cli::commands())
    std::printf("  %-10s %s\n", name.c_str(), command.summary.c_str());
  std::printf(
      "\n`meshwave <command> --help` documents every option.\n"
      "Exit codes: 0 ok, 1 bad input, 2 usage, 3 device or internal error.\n"
      "Environment: MESHWAVE_DEVICE=<index|name> picks the Vulkan device; MESHWAVE_VALIDATION=1\n"
      "enables VK_LAYER_KHRONOS_validation (=sync: with synchronization validation), and any\n"
      "validation message then makes the command exit 3.\n");
}

void print_command_help(const meshwave::cli::Command& command) {
  std::printf("usage: %s\n\n%s\n", command.usage.c_str(), command.summary.c_str());
  if (!command.description.empty()) std::printf("\n%s\n", command.description.c_str());
  std::printf("\noptions:\n");
  for (const auto& option : command.options) {
    std::string left = (option.name == "output" ? "-o, --" : "--") + option.name;
    if (!option.value_name.empty()) left += " " + option.value_name;
    std::printf("  %-28s %s\n", left.c_str(), option.help.c_str());
  }
  std::printf("  %-28s %s\n", "--help", "show this help");
}

}  // namespace

int main(int argc, char** argv) {
#ifdef __GLIBC__
  // A command allocates and frees arrays of tens of MB (a million-vertex mesh's positions,
  // triangles and maps) over and over. glibc maps each one freshly above its threshold and
  // gives freed heap back to the kernel, so every array's first touch page-faults again: a
  // quarter of `edit --prep`'s time at 1M vertices. Keep freed memory for reuse instead:
  // the largest threshold glibc accepts (32 MiB), no trimming, and the heap grown by 64 MiB
  // at a time (docs/BENCHMARKS.md, "Large assets"). One arena for every thread: a thread
  // of its own (prepare's grid beside the proxy, the picture beside the cache) then reuses the
  // memory the main thread freed instead of touching a fresh arena's pages, which also raised
  // prepare's peak (docs/BENCHMARKS.md, "Large assets", fourth round).
  mallopt(M_ARENA_MAX, 1);
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
  mallopt(M_TOP_PAD, 64 << 20);
#endif
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_overview();
    return args.empty() ? meshwave::kExitUsage : meshwave::kExitOk;
  }
  if (args[0] == "--version") {
    std::printf("meshwave 0.1.0\n");
    return 0;
  }
  const auto& commands = meshwave::cli::commands();
  const auto it = commands.find(args[0]);
  if (it == commands.end()) {
    std::fprintf(stderr, "meshwave: unknown command '%s' (see meshwave --help)\n", args[0].c_str());
    return meshwave::kExitUsage;
  }
  const meshwave::cli::Command& command = it->second;
  std::vector<std::string> rest(args.begin() + 1, args.end());
  for (const std::string& a : rest)
    if (a == "--help" || a == "-h") {
      print_command_help(command);
      return 0;
    }
  int code = meshwave::kExitInternal;
  try {
    meshwave::cli::Args parsed(rest, command.options, command.min_positional, command.max_positional);
    meshwave::set_progress_enabled(!parsed.flag("quiet"));
    if (parsed.has("threads")) {
      const long long threads = parsed.int_or("threads", 0);
      if (threads < 1 || threads > 64)
        throw meshwave::UsageError("--threads N: expected a whole number of threads in 1..64, got " +
                                   std::to_string(threads));
      meshwave::set_host_threads(static_cast<unsigned>(threads));
    }
    code = command.run(parsed);
    meshwave::trace("command done");
  } catch (const std::exception& error) {
    std::fprintf(stderr, "meshwave %s: %s\n", command.name.c_str(), error.what());
    code = meshwave::exit_code_for(error);
  } catch (...) {
    std::fprintf(stderr, "meshwave %s: unknown internal error\n", command.name.c_str());
    code = meshwave::kExitInternal;
  }
  // With MESHWAVE_VALIDATION set, any validation message (context creation,
  // the command, teardown: the context is destroyed here, before the count
  // is read) is a device error: exit 3, whatever the command returned.
  meshwave::gpu::Context::release_shared();
  meshwave::trace("released the device");
  if (const uint64_t messages = meshwave::gpu::Context::validation_message_count()) {
    std::fprintf(stderr, "meshwave %s: %llu Vulkan validation message(s) (MESHWAVE_VALIDATION): exit %d\n",
                 command.name.c_str(), static_cast<unsigned long long>(messages), meshwave::kExitInternal);
    return meshwave::kExitInternal;
  }
  return code;
}
