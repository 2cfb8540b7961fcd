#pragma once
/// Output files that are never seen half-written.

#include <string>
#include <string_view>

namespace reachcast {

/// Writes `content` to `path` through a temporary file in the same folder,
/// flushed to disk and then renamed over `path`, so a reader (or a crash) sees
/// the old file or the complete new one. Missing parent folders are created.
/// @throws InputError naming the path and the system's reason if it cannot be
/// written.
void write_file_atomically(const std::string& path, std::string_view content);

}  // namespace reachcast
