#pragma once
// Test helpers: where the shared recordings are, and a deliberately simple numeric CSV reader that
// does not share code with the library's readers (so tests can compare against it).

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace reachcast::testing {

/// ../shared/data relative to the project, or $REACHCAST_DATA.
inline std::filesystem::path shared_data() {
  if (const char* env = std::getenv("REACHCAST_DATA")) return env;
  return std::filesystem::path(REACHCAST_SOURCE_DIR) / ".." / "shared" / "data";
}

inline std::filesystem::path tro_training() { return shared_data() / "tro2016" / "training"; }

/// True when the environment says this is a CI run (CI=true), where missing data is a failure.
inline bool ci_run() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string(ci) == "true";
}

/// Empty if shared_data() is a folder, else the message saying where it was looked for.
inline std::string missing_shared_data() {
  std::error_code ec;
  if (std::filesystem::is_directory(shared_data(), ec)) return {};
  return "shared data not found at " + shared_data().string() + " (set REACHCAST_DATA)";
}

}  // namespace reachcast::testing

/// First statement of a test (or fixture SetUp) that reads ../shared/data: without the data the
/// test is skipped with a message naming the path, or fails under CI=true.
#define REACHCAST_REQUIRE_DATA()                                                        \
  do {                                                                                  \
    const std::string reachcast_missing_ = ::reachcast::testing::missing_shared_data(); \
    if (!reachcast_missing_.empty()) {                                                  \
      if (::reachcast::testing::ci_run()) {                                             \
        FAIL() << reachcast_missing_ << "; CI=true: missing data is a failure";         \
      }                                                                                 \
      GTEST_SKIP() << reachcast_missing_;                                               \
    }                                                                                   \
  } while (false)

namespace reachcast::testing {

/// Sorted list of the CSV files in a folder.
inline std::vector<std::filesystem::path> csv_files(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() == ".csv") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

/// Rows of numbers; a header line (starting with a letter) is skipped.
inline std::vector<std::vector<double>> read_numbers(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || std::isalpha(static_cast<unsigned char>(line[0]))) continue;
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace reachcast::testing
