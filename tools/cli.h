// Command registry and a small option parser for the `meshwave` tool. Each
// command lives in tools/cmd_<name>.cpp and registers itself with a
// CommandRegistrar; main() dispatches, prints --help, and turns exceptions
// into one-line messages and exit codes (0 ok, 1 bad input, 2 usage, 3 device
// or internal error).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "host/pipeline/resolution.h"

namespace meshwave::cli {

struct OptionSpec {
  std::string name;         // long name without dashes, e.g. "resolution"
  std::string value_name;   // empty for a flag, e.g. "N"
  std::string help;         // one line
  bool repeatable = false;  // may be given more than once
};

// Parsed arguments of one command. Throws UsageError on unknown options,
// missing values, wrong positional counts or malformed numbers.
class Args {
 public:
  Args(const std::vector<std::string>& argv, const std::vector<OptionSpec>& spec, std::size_t min_positional,
       std::size_t max_positional);
  bool flag(const std::string& name) const;
  bool has(const std::string& name) const;
  std::optional<std::string> value(const std::string& name) const;
  std::vector<std::string> values(const std::string& name) const;
  std::string value_or(const std::string& name, const std::string& fallback) const;
  long long int_or(const std::string& name, long long fallback) const;
  double double_or(const std::string& name, double fallback) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> positional_;
};

struct Command {
  std::string name;
  std::string summary;              // one line for `meshwave --help`
  std::string usage;                // "meshwave info IN [--json]"
  std::string description;          // paragraph(s) for `meshwave info --help`
  std::vector<OptionSpec> options;  // documented in --help
  std::size_t min_positional = 0;
  std::size_t max_positional = 0;
  std::function<int(const Args&)> run;
};

void register_command(Command command);
const std::map<std::string, Command>& commands();

struct CommandRegistrar {
  explicit CommandRegistrar(Command command) { register_command(std::move(command)); }
};

// Prints `text` followed by a newline on stdout (the --json channel).
void print_json(const std::string& text);

// Four vertex indices "a,b,c,d" given to `--<option>` (the corners of a
// parameterization, in boundary order); throws UsageError naming the option.
std::array<uint32_t, 4> parse_corners(const std::string& option, const std::string& text);

// The check of --resolution against this machine's memory, and an edit
// session's bytes per sample, are the library's (host/pipeline/resolution.h).
using pipeline::check_resolution_memory;
using pipeline::kSessionBytesPerSample;

// `--method` of adaptive sampling: "flow" (true) or "relaxation" (false); throws UsageError.
bool parse_adaptive_method(const std::string& text);

}  // namespace meshwave::cli
