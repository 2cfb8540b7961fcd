#pragma once
/// Names of enum values, one table per enum: `to_string`, parsing and the list of accepted names
/// all read the same table, so the command line, the files and the messages agree.
///
/// An enum opts in by specialising EnumNames next to its declaration:
/// ```
/// template <>
/// struct EnumNames<SeedTiming> {
///   static constexpr std::array<std::pair<SeedTiming, std::string_view>, 2> values{
///       {{SeedTiming::minimum_jerk, "minimum-jerk"}, {SeedTiming::uniform, "uniform"}}};
/// };
/// ```

#include <array>
#include <string>
#include <string_view>
#include <utility>

#include "reachcast/core/error.hpp"

namespace reachcast {

template <class E>
struct EnumNames;

template <class E>
concept NamedEnum = requires {
  EnumNames<E>::values;
};

/// The table's name of `value` ("unknown" for a value outside the table).
template <NamedEnum E>
std::string to_string(E value) {
  for (const auto& [v, name] : EnumNames<E>::values) {
    if (v == value) return std::string(name);
  }
  return "unknown";
}

/// "a, b or c": the accepted names, for messages and help.
template <NamedEnum E>
std::string enum_choices() {
  std::string out;
  const auto& values = EnumNames<E>::values;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out += i + 1 == values.size() ? " or " : ", ";
    out += values[i].second;
  }
  return out;
}

/// The value named `text`. @throws OptionError naming `what`, the text and the accepted names.
template <NamedEnum E>
E parse_enum(std::string_view text, std::string_view what) {
  for (const auto& [v, name] : EnumNames<E>::values) {
    if (name == text) return v;
  }
  throw OptionError(
      detail::concat(what, ": '", excerpt(text), "' is not known, expected ", enum_choices<E>()));
}

}  // namespace reachcast
