// Bounded reading of input files and the bounded echo of values in messages.
#include "reachcast/core/input.hpp"

#include <sys/stat.h>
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

fs::path temp_dir() {
  const fs::path dir =
      fs::temp_directory_path() / ("reachcast_input_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no InputError";
}

TEST(ReadInputFile, ReadsAWholeFile) {
  const fs::path p = temp_dir() / "a.txt";
  std::ofstream(p) << "1,2\n3,4\n";
  EXPECT_EQ(read_input_file(p.string(), "test", {100, 10}), "1,2\n3,4\n");
}

TEST(ReadInputFile, RefusesAFolderAndAMissingFile) {
  EXPECT_THAT(message_of([] { read_input_file(temp_dir().string(), "scene JSON", {}); }),
              HasSubstr("is a folder, expected a scene JSON file"));
  EXPECT_THAT(message_of([] { read_input_file("/nonexistent/x.json", "scene JSON", {}); }),
              HasSubstr("/nonexistent/x.json: cannot open"));
}

TEST(ReadInputFile, RefusesAFileBeyondTheSizeLimitWithoutReadingIt) {
  const fs::path p = temp_dir() / "big.csv";
  {
    std::ofstream out(p);
    out << std::string(1000, '1');
  }
  EXPECT_THAT(message_of([&] {
                read_input_file(p.string(), "test", {999, 0});
              }),
              HasSubstr("larger than the limit of 999 bytes"));
  EXPECT_NO_THROW(read_input_file(p.string(), "test", {1000, 0}));
}

TEST(ReadInputFile, StopsAnEndlessDeviceAtTheFirstLongLine) {
  // /dev/zero never ends and has no line break: refused after one line's worth of bytes.
  EXPECT_THAT(message_of([] {
                read_input_file("/dev/zero", "CSV", {kMaxRecordingBytes, 4096});
              }),
              HasSubstr("/dev/zero:1: line longer than the limit of 4 KiB"));
  EXPECT_THAT(message_of([] {
                read_input_file("/dev/zero", "JSON", {1 << 20, 0});
              }),
              HasSubstr("larger than the limit of 1 MiB"));
}

TEST(ReadInputFile, NamesTheLineThatIsTooLong) {
  const fs::path p = temp_dir() / "long.csv";
  std::ofstream(p) << "1,2\n3,4\n" << std::string(200, '5') << "\n6\n";
  EXPECT_THAT(message_of([&] {
                read_input_file(p.string(), "test", {10000, 100});
              }),
              HasSubstr("long.csv:3: line longer than the limit of 100 bytes"));
}

TEST(JsonNesting, RefusesDeepNestingWithItsPosition) {
  const std::string deep =
      "{\"a\":\n  " + std::string(100000, '[') + std::string(100000, ']') + "}";
  EXPECT_THAT(message_of([&] { check_json_nesting(deep, "deep.json"); }),
              HasSubstr("deep.json: line 2, column 66: arrays and objects nested deeper than the "
                        "limit of 64 levels"));
  const std::string ok = std::string(64, '[') + std::string(64, ']');
  EXPECT_NO_THROW(check_json_nesting(ok, "ok.json"));
  EXPECT_THROW(check_json_nesting("[" + ok + "]", "ok.json"), InputError);
}

TEST(JsonNesting, IgnoresBracketsInStrings) {
  EXPECT_NO_THROW(check_json_nesting("{\"a\": \"" + std::string(1000, '[') + "\\\"[\"}", "s.json"));
}

TEST(Excerpt, CutsLongValuesAndSaysTheirLength) {
  EXPECT_EQ(excerpt("short"), "short");
  const std::string long_value(10'000'000, '7');
  const std::string shown = excerpt(long_value);
  EXPECT_LE(shown.size(), 90u);
  EXPECT_THAT(shown, HasSubstr("(10000000 characters)"));
  EXPECT_EQ(shown.substr(0, 57), std::string(57, '7'));
  EXPECT_EQ(excerpt(std::string(60, 'x')), std::string(60, 'x'));
}

// A value with line breaks or other control characters is echoed on one line.
TEST(Excerpt, EscapesControlCharacters) {
  EXPECT_EQ(excerpt("sP\n"), "sP\\n");
  EXPECT_EQ(excerpt(std::string("a\r\tb\0c", 6)), "a\\r\\tb\\x00c");
  const std::string lines(1000, '\n');
  const std::string shown = excerpt(lines);
  EXPECT_EQ(shown.find('\n'), std::string::npos);
  EXPECT_LE(shown.size(), 90u);
}

TEST(OptionError, IsAnInputError) {
  EXPECT_THROW(check_option(false, "--threads: ", -5), InputError);
  EXPECT_THROW(check_option(false, "x"), OptionError);
  EXPECT_NO_THROW(check_option(true, "x"));
}

}  // namespace
}  // namespace reachcast
