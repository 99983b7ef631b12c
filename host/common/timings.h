// Wall times of named stages, for the caller who asks for them. A stage function takes
// an optional `StageTimes* times = nullptr` and adds its time there; its result struct
// holds only the result (times differ run to run, results must not).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace meshwave {

class StageTimes {
 public:
  // Adds `ms` to `stage` (a new stage is appended, so stages() lists them first seen first).
  void add(std::string_view stage, double ms) {
    for (auto& [name, total] : stages_)
      if (name == stage) {
        total += ms;
        return;
      }
    stages_.emplace_back(std::string(stage), ms);
  }
  // Milliseconds of `stage`; 0 when it never ran.
  double ms(std::string_view stage) const {
    for (const auto& [name, total] : stages_)
      if (name == stage) return total;
    return 0.0;
  }
  bool has(std::string_view stage) const {
    for (const auto& s : stages_)
      if (s.first == stage) return true;
    return false;
  }
  // Every stage of `other` added here, its name after `prefix`.
  void add_all(const StageTimes& other, std::string_view prefix = {}) {
    for (const auto& [name, total] : other.stages_) add(std::string(prefix) + name, total);
  }
  const std::vector<std::pair<std::string, double>>& stages() const { return stages_; }

 private:
  std::vector<std::pair<std::string, double>> stages_;
};

// Adds `ms` to `stage` of `times` when the caller asked for times (non-null).
inline void add_time(StageTimes* times, std::string_view stage, double ms) {
  if (times) times->add(stage, ms);
}

// The name of the index-th stage of a kind: indexed_stage("level", 2) = "level[2]".
inline std::string indexed_stage(std::string_view stage, std::size_t index) {
  return std::string(stage) + "[" + std::to_string(index) + "]";
}

}  // namespace meshwave
