// Reading user-written JSON (edit scripts, filters) with errors that name the
// key and the expected form: `<source>: "<key>": expected <form>, got <value>`.
// Header-only; the includer links nlohmann_json.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <utility>

#include "host/common/errors.h"

namespace meshwave {

// Parses a user-written JSON document. Every way the text can fail is an
// InputError naming `source`: malformed JSON (with the byte offset), and a
// number too large for a double (`1e999`), which nlohmann::json reports as an
// out_of_range error, not a parse_error.
inline nlohmann::json parse_json_document(const std::string& text, const std::string& source) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(source + ": not valid JSON (byte " + std::to_string(e.byte) + ")");
  } catch (const nlohmann::json::exception& e) {
    std::string what = e.what();  // "[json.exception.out_of_range.406] number overflow parsing '1e999'"
    if (const std::size_t end = what.find("] ");
        what.rfind("[json.exception.", 0) == 0 && end != std::string::npos)
      what = what.substr(end + 2);
    throw InputError(source + ": not valid JSON (" + what + ")");
  }
}

class JsonFieldReader {
 public:
  using json = nlohmann::json;

  // `source` names the document in every message (a file name or "--filter").
  explicit JsonFieldReader(std::string source) : source_(std::move(source)) {}

  // Throws InputError naming `key`, the expected form, and what was there.
  [[noreturn]] void fail(const std::string& key, const std::string& expected,
                         const json* got = nullptr) const {
    std::string message = source_ + ": \"" + key + "\": expected " + expected;
    if (got) {
      std::string shown = got->dump();
      if (shown.size() > 60) shown = shown.substr(0, 57) + "...";
      message += ", got " + shown;
    }
    throw InputError(message);
  }

  // Fails on the first key of `object` not in `allowed`, listing the allowed ones.
  void only_keys(const json& object, const std::string& where, const std::set<std::string>& allowed) const {
    for (const auto& [key, value] : object.items()) {
      if (allowed.count(key)) continue;
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(join(where, key), "one of the keys " + list + " (unknown key)");
    }
  }

  // "where.key", or "key" at the top level.
  static std::string join(const std::string& where, const std::string& key) {
    return where.empty() ? key : where + "." + key;
  }

  // A finite number.
  double number(const json& value, const std::string& key, const std::string& expected) const {
    if (!value.is_number() || !std::isfinite(value.get<double>())) fail(key, expected, &value);
    return value.get<double>();
  }

 protected:
  std::string source_;
};

}  // namespace meshwave
