// One table of names per enum: `to_string` reads it, and the parsers of the
// front-ends (host/pipeline/option_names.h) read the same table, so a name is
// written once.
#pragma once

#include <span>

namespace meshwave {

template <typename E>
struct EnumName {
  E value;
  const char* name;
};

// The name of `value` in `names`, "?" for a value the table lacks.
template <typename E>
constexpr const char* name_of(std::span<const EnumName<E>> names, E value) {
  for (const EnumName<E>& n : names)
    if (n.value == value) return n.name;
  return "?";
}

}  // namespace meshwave
