#pragma once
/// Output files that are never seen half-written.

#include <string>
#include <string_view>

namespace reachcast {

/// Refuses an output path that cannot take a file, before any work is done: an empty file name,
/// a path that exists and is not a regular file (a folder, a device, a pipe, a socket), or a
/// parent that exists and is not a folder. A missing parent folder is fine (it is created when
/// the file is written).
/// @throws InputError naming the path and what is expected.
void check_output_file(const std::string& path);

/// Refuses an output folder path that cannot take a folder: an empty name, a path that exists
/// and is not a folder, or a parent that exists and is not a folder.
/// @throws InputError naming the path and what is expected.
void check_output_folder(const std::string& path);

/// Writes `content` to `path` through a temporary file of a unique name in the same folder,
/// flushed to disk (fsync) and then renamed over `path`, so a reader (or a crash) sees the old
/// file or the complete new one, and concurrent writers of the same path each leave one complete
/// file. Missing parent folders are created. The path is checked as check_output_file says.
/// @throws InputError naming the path and the system's reason if it cannot be written.
void write_file_atomically(const std::string& path, std::string_view content);

}  // namespace reachcast
