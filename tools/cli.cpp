#include "tools/cli.h"

#include <cstdio>
#include <sstream>

#include "host/common/errors.h"

namespace meshwave::cli {

namespace {
std::map<std::string, Command>& registry() {
  static std::map<std::string, Command> commands;
  return commands;
}
}  // namespace

void register_command(Command command) {
  // Every command takes --threads (tools/meshwave.cpp applies it).
  command.options.push_back({"threads", "N",
                             "host threads for the CPU stages, 1..64 (default: MESHWAVE_THREADS, else the "
                             "machine's cores, at most 16); results are the same for every count"});
  std::string name = command.name;
  registry().emplace(std::move(name), std::move(command));
}

const std::map<std::string, Command>& commands() {
  return registry();
}

Args::Args(const std::vector<std::string>& argv, const std::vector<OptionSpec>& spec,
           std::size_t min_positional, std::size_t max_positional) {
  auto find = [&](const std::string& name) -> const OptionSpec* {
    for (const OptionSpec& s : spec)
      if (s.name == name) return &s;
    return nullptr;
  };
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const std::string& arg = argv[i];
    if (arg.size() > 2 && arg.compare(0, 2, "--") == 0) {
      std::string name = arg.substr(2);
      std::optional<std::string> inline_value;
      if (const auto eq = name.find('='); eq != std::string::npos) {
        inline_value = name.substr(eq + 1);
        name = name.substr(0, eq);
      }
      const OptionSpec* s = find(name);
      if (!s) throw UsageError("unknown option --" + name + " (see --help)");
      if (!s->repeatable && values_.count(name)) throw UsageError("option --" + name + " given twice");
      if (s->value_name.empty()) {
        if (inline_value) throw UsageError("option --" + name + " takes no value");
        values_[name].push_back("1");
      } else if (inline_value) {
        values_[name].push_back(*inline_value);
      } else {
        if (i + 1 >= argv.size()) throw UsageError("option --" + name + " needs a value " + s->value_name);
        values_[name].push_back(argv[++i]);
      }
    } else if (arg == "-o") {
      if (!find("output")) throw UsageError("unknown option -o (see --help)");
      if (i + 1 >= argv.size()) throw UsageError("option -o needs a value");
      if (values_.count("output")) throw UsageError("option -o given twice");
      values_["output"].push_back(argv[++i]);
    } else if (arg.size() > 1 && arg[0] == '-' && arg != "-") {
      throw UsageError("unknown option " + arg + " (see --help)");
    } else {
      positional_.push_back(arg);
    }
  }
  if (positional_.size() < min_positional)
    throw UsageError(min_positional == 1 ? "missing input file (see --help)"
                                         : "missing arguments (see --help)");
  if (positional_.size() > max_positional)
    throw UsageError("unexpected argument '" + positional_[max_positional] + "' (see --help)");
}

bool Args::flag(const std::string& name) const {
  return values_.count(name) > 0;
}
bool Args::has(const std::string& name) const {
  return values_.count(name) > 0;
}

std::optional<std::string> Args::value(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second.back();
}

std::vector<std::string> Args::values(const std::string& name) const {
  auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

std::string Args::value_or(const std::string& name, const std::string& fallback) const {
  return value(name).value_or(fallback);
}

long long Args::int_or(const std::string& name, long long fallback) const {
  auto v = value(name);
  if (!v) return fallback;
  char* end = nullptr;
  const long long result = std::strtoll(v->c_str(), &end, 10);
  if (v->empty() || *end != '\0') throw UsageError("--" + name + " expects an integer, got '" + *v + "'");
  return result;
}

double Args::double_or(const std::string& name, double fallback) const {
  auto v = value(name);
  if (!v) return fallback;
  char* end = nullptr;
  const double result = std::strtod(v->c_str(), &end);
  if (v->empty() || *end != '\0') throw UsageError("--" + name + " expects a number, got '" + *v + "'");
  return result;
}

void print_json(const std::string& text) {
  std::fwrite(text.data(), 1, text.size(), stdout);
  std::fputc('\n', stdout);
  std::fflush(stdout);
}

}  // namespace meshwave::cli

namespace meshwave::cli {
bool parse_adaptive_method(const std::string& text) {
  if (text == "flow") return true;
  if (text == "relaxation") return false;
  throw UsageError("--method '" + text + "': expected flow or relaxation");
}

std::array<uint32_t, 4> parse_corners(const std::string& option, const std::string& text) {
  const std::string usage = "--" + option + " takes exactly 4 vertex indices a,b,c,d (got '" + text + "')";
  std::array<uint32_t, 4> corners{};
  std::stringstream in(text);
  std::string item;
  int k = 0;
  while (std::getline(in, item, ',')) {
    if (k == 4) throw UsageError(usage);
    size_t used = 0;
    unsigned long long v = 0;
    try {
      v = std::stoull(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || item.empty() || item[0] == '-' || v > 0xfffffffeull)
      throw UsageError("--" + option + ": '" + item + "' is not a vertex index (expected a,b,c,d)");
    corners[k++] = uint32_t(v);
  }
  if (k != 4) throw UsageError(usage);
  return corners;
}

}  // namespace meshwave::cli
