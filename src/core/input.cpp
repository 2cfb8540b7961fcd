#include "reachcast/core/input.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "reachcast/core/error.hpp"

namespace reachcast {

namespace {

std::string size_text(std::size_t bytes) {
  if (bytes >= (std::size_t(1) << 20) && bytes % (std::size_t(1) << 20) == 0) {
    return std::to_string(bytes >> 20) + " MiB";
  }
  if (bytes >= 1024 && bytes % 1024 == 0) return std::to_string(bytes >> 10) + " KiB";
  return std::to_string(bytes) + " bytes";
}

}  // namespace

std::string read_input_file(const std::string& path,
                            std::string_view what,
                            const InputFileLimits& limits) {
  check_input(!path.empty(), "empty file name, expected a ", what, " file");
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  check_input(fd >= 0, path, ": cannot open the file (", std::strerror(errno), "), expected a ",
              what, " file");
  struct stat info {};
  if (::fstat(fd, &info) != 0 || S_ISDIR(info.st_mode)) {
    ::close(fd);
    throw InputError(detail::concat(path, ": is a folder, expected a ", what, " file"));
  }
  if (S_ISREG(info.st_mode) && std::size_t(info.st_size) > limits.max_bytes) {
    ::close(fd);
    throw InputError(detail::concat(path, ": ", size_text(std::size_t(info.st_size)),
                                    ", larger than the limit of ", size_text(limits.max_bytes),
                                    " for a ", what, " file"));
  }
  std::string text;
  if (S_ISREG(info.st_mode)) text.reserve(std::size_t(info.st_size));
  char buffer[1 << 16];
  std::size_t line_start = 0;  // offset of the current line in `text`
  int line = 1;
  while (true) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      ::close(fd);
      throw InputError(detail::concat(path, ": cannot read the file (", std::strerror(error), ")"));
    }
    if (n == 0) break;
    if (text.size() + std::size_t(n) > limits.max_bytes) {
      ::close(fd);
      throw InputError(detail::concat(path, ": larger than the limit of ",
                                      size_text(limits.max_bytes), " for a ", what, " file"));
    }
    const std::size_t from = text.size();
    text.append(buffer, std::size_t(n));
    if (limits.max_line == 0) continue;
    // Every line completed in this chunk, and the one still open at its end.
    bool too_long = false;
    for (std::size_t i = from; i < text.size() && !too_long; ++i) {
      if (text[i] != '\n') continue;
      too_long = i - line_start > limits.max_line;
      if (!too_long) {
        line_start = i + 1;
        ++line;
      }
    }
    if (too_long || text.size() - line_start > limits.max_line) {
      ::close(fd);
      throw InputError(detail::concat(path, ":", line, ": line longer than the limit of ",
                                      size_text(limits.max_line), " (expected a ", what, " file)"));
    }
  }
  ::close(fd);
  return text;
}

void check_json_nesting(std::string_view text, const std::string& source, int max_depth) {
  int depth = 0, line = 1;
  std::size_t line_start = 0;
  bool in_string = false, escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      line_start = i + 1;
    }
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      check_input(++depth <= max_depth, source, ": line ", line, ", column ", i - line_start + 1,
                  ": arrays and objects nested deeper than the limit of ", max_depth,
                  " levels (expected the documented layout, see docs/formats.md)");
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
}

}  // namespace reachcast
