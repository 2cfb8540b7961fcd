#pragma once
// Parsing of the JSON input files (scene, weights, joint limits): bounded nesting, and messages
// that never echo more than an excerpt of the input.

#include <string>
#include <string_view>

#include "reachcast/core/error.hpp"
#include "reachcast/core/input.hpp"

namespace reachcast::detail {

/// `message` with every quoted part ('…') cut to an excerpt: nlohmann's messages quote the last
/// token read, which can be as long as the file.
inline std::string bounded_quotes(const std::string& message) {
  std::string out;
  std::size_t i = 0;
  while (i < message.size()) {
    const std::size_t open = message.find('\'', i);
    if (open == std::string::npos) break;
    std::size_t close = message.rfind('\'');
    if (close <= open) break;
    // Only the outermost quotes: the token itself may contain quotes.
    out += message.substr(i, open + 1 - i);
    out += excerpt(std::string_view(message).substr(open + 1, close - open - 1));
    out += '\'';
    i = close + 1;
  }
  out += message.substr(i);
  return out;
}

/// Parses JSON text of an input file; `source` names it in messages.
/// @throws InputError "source: invalid JSON: …" for nesting deeper than kMaxJsonDepth, a syntax
/// error (with line and column), a number out of the range of a double, or invalid UTF-8.
template <typename Json>
Json parse_json_input(const std::string& text, const std::string& source) {
  check_json_nesting(text, source);
  try {
    return Json::parse(text);
  } catch (const typename Json::out_of_range&) {
    throw InputError(source +
                     ": invalid JSON: a number out of the range of a double (expected finite "
                     "numbers, e.g. 0.25 or 1e-3)");
  } catch (const typename Json::exception& e) {
    // "[json.exception.parse_error.101] parse error at line L, column C: …": keep the part after
    // the tag, with the echoed token cut.
    std::string what = e.what();
    const auto tag = what.find("] ");
    if (tag != std::string::npos) what = what.substr(tag + 2);
    throw InputError(source + ": invalid JSON: " + bounded_quotes(what));
  }
}

/// A JSON value as shown in a message: a scalar as an excerpt of its text, an array or object by
/// its size only (never serialised recursively).
template <typename Json>
std::string shown_json(const Json& value) {
  if (value.is_array()) return "an array of " + std::to_string(value.size()) + " elements";
  if (value.is_object()) return "an object of " + std::to_string(value.size()) + " members";
  if (value.is_string()) return "\"" + excerpt(value.template get_ref<const std::string&>()) + "\"";
  return excerpt(value.dump());
}

}  // namespace reachcast::detail
