#include "tools/bench/stages.h"

namespace meshwave::cli {

namespace {
std::map<std::string, BenchStage>& bench_registry() {
  static std::map<std::string, BenchStage> stages;
  return stages;
}
}  // namespace

void register_bench_stage(BenchStage stage) {
  std::string name = stage.name;
  bench_registry().emplace(std::move(name), std::move(stage));
}

const std::map<std::string, BenchStage>& bench_stages() {
  return bench_registry();
}

}  // namespace meshwave::cli
