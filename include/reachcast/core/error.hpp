#pragma once
/// Errors for input that is invalid by itself. Algorithmic failure is reported as a status in the
/// result structs, never with these exceptions.

#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace reachcast {

/// Invalid input: a bad file, field, option or value. The message names where (file, line, column
/// or field), what was found and what is expected, in one line.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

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

/// Throws std::invalid_argument (API misuse by a programmer) unless `condition` holds.
template <typename... Parts>
void check_argument(bool condition, Parts&&... parts) {
  if (!condition) throw std::invalid_argument(detail::concat(std::forward<Parts>(parts)...));
}

}  // namespace reachcast
