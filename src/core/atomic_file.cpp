#include "reachcast/core/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "reachcast/core/error.hpp"

namespace reachcast {

namespace {

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISFIFO(mode)) return "a pipe";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// Flushes a folder's entries (the rename) to disk; failures are not errors (some file systems
// cannot sync folders).
void sync_folder(const std::filesystem::path& folder) {
  const int fd = ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

// The nearest existing ancestor of `path` must be a folder (the missing ones are created).
void check_parents(const std::string& path) {
  namespace fs = std::filesystem;
  struct stat info {};
  for (fs::path parent = fs::path(path).parent_path(); !parent.empty();
       parent = parent.parent_path()) {
    if (::stat(parent.c_str(), &info) == 0) {
      check_input(S_ISDIR(info.st_mode), path, ": ", parent.string(),
                  " exists and is not a folder, expected a folder to write into");
      return;
    }
    if (parent == parent.parent_path()) return;
  }
}

}  // namespace

void check_output_file(const std::string& path) {
  check_input(!path.empty() && !std::filesystem::path(path).filename().empty(),
              path.empty() ? "-o" : path, ": expected a file path, found ",
              path.empty() ? "an empty name" : "a folder name");
  struct stat info {};
  if (::stat(path.c_str(), &info) == 0) {
    check_input(S_ISREG(info.st_mode), path, ": exists and is ", kind_of(info.st_mode),
                ", expected a regular file or a new name");
  }
  check_parents(path);
}

void check_output_folder(const std::string& path) {
  check_input(!path.empty(), "-o: empty output folder name, expected a folder name");
  struct stat info {};
  if (::stat(path.c_str(), &info) == 0) {
    check_input(S_ISDIR(info.st_mode), path, ": exists and is ",
                S_ISREG(info.st_mode) ? "a file" : kind_of(info.st_mode),
                ", expected a folder or a new name");
  }
  check_parents(path);
}

void write_file_atomically(const std::string& path, std::string_view content) {
  namespace fs = std::filesystem;
  check_output_file(path);
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
    check_input(!ec, path, ": cannot create the folder ", target.parent_path().string(), " (",
                ec.message(), ")");
  }
  // Same folder as the target, so the rename cannot cross file systems; unique per process and
  // call (O_EXCL), so concurrent writers never share a temporary file.
  static std::atomic<unsigned> counter{0};
  std::string temporary;
  int fd = -1;
  for (int attempt = 0; fd < 0 && attempt < 100; ++attempt) {
    temporary = detail::concat(path, ".tmp.", ::getpid(), ".", counter++);
    fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0 && errno != EEXIST) break;
  }
  check_input(fd >= 0, path, ": cannot write the file (", std::strerror(errno), ")");
  const char* data = content.data();
  std::size_t left = content.size();
  int error = 0;
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      error = errno;
      break;
    }
    data += n;
    left -= std::size_t(n);
  }
  if (error == 0 && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  // The target may have become something else since the check (another process).
  struct stat info {};
  if (error == 0 && ::stat(path.c_str(), &info) == 0 && !S_ISREG(info.st_mode)) {
    ::unlink(temporary.c_str());
    throw InputError(detail::concat(path, ": exists and is ", kind_of(info.st_mode),
                                    ", expected a regular file or a new name"));
  }
  if (error == 0 && ::rename(temporary.c_str(), path.c_str()) != 0) error = errno;
  if (error != 0) {
    ::unlink(temporary.c_str());
    throw InputError(detail::concat(path, ": cannot write the file (", std::strerror(error), ")"));
  }
  sync_folder(target.parent_path());
}

}  // namespace reachcast
