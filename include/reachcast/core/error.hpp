#pragma once
/// Errors for input that is invalid by itself. Algorithmic failure is reported as a status in the
/// result structs, never with these exceptions.

#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace reachcast {

/// Invalid input: a bad file, field, option or value. The message names where (file, line, column
/// or field), what was found and what is expected, in one line.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

/// An option value outside its allowed range (an options struct's validate(), a command-line
/// value): invalid input like any other, so the command-line tool exits with code 2.
class OptionError : public InputError {
 public:
  explicit OptionError(const std::string& message) : InputError(message) {}
};

/// At most `max` characters of `text` for a message, cut with "..." and the total length, so a
/// huge field is never echoed whole.
inline std::string excerpt(std::string_view text, std::size_t max = 60) {
  if (text.size() <= max) return std::string(text);
  return std::string(text.substr(0, max - 3)) + "... (" + std::to_string(text.size()) +
         " characters)";
}

namespace detail {
template <typename... Parts>
std::string concat(Parts&&... parts) {
  std::ostringstream out;
  out.precision(10);
  (out << ... << std::forward<Parts>(parts));
  return out.str();
}
}  // namespace detail

/// Throws InputError with the concatenated message parts unless `condition` holds.
template <typename... Parts>
void check_input(bool condition, Parts&&... parts) {
  if (!condition) throw InputError(detail::concat(std::forward<Parts>(parts)...));
}

/// Throws OptionError with the concatenated message parts unless `condition` holds.
template <typename... Parts>
void check_option(bool condition, Parts&&... parts) {
  if (!condition) throw OptionError(detail::concat(std::forward<Parts>(parts)...));
}

/// Throws std::invalid_argument (API misuse by a programmer) unless `condition` holds.
template <typename... Parts>
void check_argument(bool condition, Parts&&... parts) {
  if (!condition) throw std::invalid_argument(detail::concat(std::forward<Parts>(parts)...));
}

}  // namespace reachcast
