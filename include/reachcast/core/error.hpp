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

/// At most about `max` characters of `text` for a message: control characters (line breaks...)
/// escaped as \n, \r, \t or \xHH so that the message stays one line, and a long text cut with
/// "..." and its total length, so that a huge field is never echoed whole.
inline std::string excerpt(std::string_view text, std::size_t max = 60) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  std::size_t used = 0;
  for (; used < text.size() && out.size() <= max; ++used) {
    const unsigned char c = static_cast<unsigned char>(text[used]);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      out += {'\\', 'x', kHex[c >> 4], kHex[c & 15]};
    } else {
      out += char(c);
    }
  }
  if (used == text.size() && out.size() <= max) return out;
  out.resize(max - 3);
  return out + "... (" + std::to_string(text.size()) + " characters)";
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
