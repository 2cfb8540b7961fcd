// Output files: refused when they cannot take a file, never half-written, unique temporary names.
#include "reachcast/core/atomic_file.hpp"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "reachcast/core/error.hpp"

namespace reachcast {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("reachcast_atomic_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no InputError";
}

TEST(AtomicFile, CreatesMissingFoldersAndReplacesARegularFile) {
  const fs::path dir = fresh_dir("create");
  const fs::path p = dir / "a" / "b" / "out.csv";
  write_file_atomically(p.string(), "one\n");
  EXPECT_EQ(slurp(p), "one\n");
  write_file_atomically(p.string(), "two\n");
  EXPECT_EQ(slurp(p), "two\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(p.parent_path()), fs::directory_iterator()), 1);
}

TEST(AtomicFile, RefusesAnOutputThatIsNotARegularFile) {
  const fs::path dir = fresh_dir("refuse");
  // A link to the device, never the device itself: a regression must not replace /dev/full.
  const fs::path device = dir / "full";
  fs::create_symlink("/dev/full", device);
  EXPECT_THAT(message_of([&] { write_file_atomically(device.string(), "x"); }),
              HasSubstr("full: exists and is a device"));
  EXPECT_TRUE(fs::is_symlink(device));
  EXPECT_TRUE(fs::is_character_file(device));

  const fs::path fifo = dir / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THAT(message_of([&] { write_file_atomically(fifo.string(), "x"); }),
              HasSubstr("exists and is a pipe"));
  EXPECT_TRUE(fs::is_fifo(fifo));

  EXPECT_THAT(message_of([&] { write_file_atomically(dir.string(), "x"); }),
              HasSubstr("exists and is a folder"));
  EXPECT_THAT(message_of([&] { write_file_atomically(dir.string() + "/", "x"); }),
              HasSubstr("expected a file path"));

  const fs::path file = dir / "file";
  std::ofstream(file) << "keep\n";
  EXPECT_THAT(message_of([&] { write_file_atomically((file / "out.csv").string(), "x"); }),
              HasSubstr("exists and is not a folder"));
  EXPECT_EQ(slurp(file), "keep\n");
  // Only the link, the fifo and the file: no temporary file left behind.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 3);
}

TEST(AtomicFile, OutputFolderIsNeverAFile) {
  const fs::path dir = fresh_dir("folder");
  std::ofstream(dir / "file") << "keep\n";
  EXPECT_THAT(message_of([&] { check_output_folder((dir / "file").string()); }),
              HasSubstr("exists and is a file"));
  EXPECT_NO_THROW(check_output_folder(dir.string()));
  EXPECT_NO_THROW(check_output_folder((dir / "new" / "deeper").string()));
  EXPECT_THROW(check_output_folder((dir / "file" / "sub").string()), InputError);
}

// Two processes writing the same output many times both finish, and the file is always one of
// the complete contents.
TEST(AtomicFile, ConcurrentWritersOfTheSameFileBothFinish) {
  const fs::path dir = fresh_dir("concurrent");
  const fs::path p = dir / "out.txt";
  const std::string a(200000, 'a'), b(300000, 'b');
  pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    int failures = 0;
    for (int i = 0; i < 50; ++i) {
      try {
        write_file_atomically(p.string(), a);
      } catch (...) {
        ++failures;
      }
    }
    ::_exit(failures == 0 ? 0 : 1);
  }
  int failures = 0;
  for (int i = 0; i < 50; ++i) {
    try {
      write_file_atomically(p.string(), b);
    } catch (...) {
      ++failures;
    }
    const std::string now = slurp(p);
    EXPECT_TRUE(now == a || now == b) << now.size() << " bytes";
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_EQ(failures, 0);
  const std::string last = slurp(p);
  EXPECT_TRUE(last == a || last == b);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

}  // namespace
}  // namespace reachcast
