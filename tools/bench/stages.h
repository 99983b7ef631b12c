// The stages of `meshwave bench --stage NAME` (tools/cmd_bench.cpp): one
// tools/bench/<stage>.cpp per stage, each registering how it benchmarks
// itself with a BenchRegistrar. A stage's runner gets the parsed Args of the
// bench command (the options every stage may read are declared there) and
// prints its own human report, or one JSON object with --json.
#pragma once

#include <functional>
#include <map>
#include <string>

#include "tools/cli.h"

namespace meshwave::cli {

struct BenchStage {
  std::string name;
  std::string summary;
  std::function<int(const Args&)> run;
};

void register_bench_stage(BenchStage stage);
const std::map<std::string, BenchStage>& bench_stages();

struct BenchRegistrar {
  explicit BenchRegistrar(BenchStage stage) { register_bench_stage(std::move(stage)); }
};

}  // namespace meshwave::cli
