#include "reachcast/core/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "reachcast/core/error.hpp"

namespace reachcast {

void write_file_atomically(const std::string &path, std::string_view content) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  check_input(!target.filename().empty(), path,
              ": expected a file path, found a folder");
  std::error_code ec;
  if (target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
    check_input(!ec, path, ": cannot create the folder ",
                target.parent_path().string(), " (", ec.message(), ")");
  }
  // Same folder as the target, so the rename cannot cross file systems; unique
  // per process and call, so concurrent writers never share a temporary file.
  static std::atomic<unsigned> counter{0};
  const std::string temporary =
      detail::concat(path, ".tmp.", ::getpid(), ".", counter++);
  const int fd =
      ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  check_input(fd >= 0, path, ": cannot write the file (", std::strerror(errno),
              ")");
  const char *data = content.data();
  std::size_t left = content.size();
  int error = 0;
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR)
        continue;
      error = errno;
      break;
    }
    data += n;
    left -= std::size_t(n);
  }
  if (error == 0 && ::fsync(fd) != 0)
    error = errno;
  if (::close(fd) != 0 && error == 0)
    error = errno;
  if (error == 0 && ::rename(temporary.c_str(), path.c_str()) != 0)
    error = errno;
  if (error != 0) {
    ::unlink(temporary.c_str());
    throw InputError(detail::concat(path, ": cannot write the file (",
                                    std::strerror(error), ")"));
  }
}

} // namespace reachcast
