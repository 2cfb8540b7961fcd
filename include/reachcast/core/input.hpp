#pragma once
/// Bounds every reader applies to its input, and the bounded reading of input files. The limits
/// are far beyond any real recording or scene; they exist so that hostile or broken input is
/// refused quickly with a clear message (docs/formats.md, "Limits of the readers").

#include <cstddef>
#include <string>
#include <string_view>

namespace reachcast {

/// Largest recording file (50- or 12-column CSV): 64 MiB, over an hour of frames at 100 Hz.
inline constexpr std::size_t kMaxRecordingBytes = std::size_t(64) << 20;
/// Largest line of a CSV file, in bytes.
inline constexpr std::size_t kMaxLineBytes = std::size_t(64) << 10;
/// Largest JSON file (scene, weights, joint limits): 16 MiB.
inline constexpr std::size_t kMaxJsonBytes = std::size_t(16) << 20;
/// Deepest nesting of arrays and objects in a JSON file (the formats need 4).
inline constexpr int kMaxJsonDepth = 64;
/// Most obstacles in a scene: every planning step checks every arm sphere against every obstacle.
inline constexpr int kMaxObstacles = 1000;
/// Largest magnitude of a position (m) or an angle (rad) in any input file.
inline constexpr double kMaxCoordinate = 100.0;
/// Range of a recording's time step after its first row (s).
inline constexpr double kMinTimeStep = 1e-6;
inline constexpr double kMaxTimeStep = 1.0;

/// Limits of one input file.
struct InputFileLimits {
  std::size_t max_bytes = kMaxJsonBytes;
  /// Longest line in bytes (0: no limit).
  std::size_t max_line = 0;
};

/// Reads a whole input file. `what` names the expected content in messages (e.g. "scene JSON").
/// Regular files, pipes and devices are read; the reading stops as soon as a limit is exceeded, so
/// an endless or huge input is refused quickly.
/// @throws InputError naming the path for a missing or unreadable file, a folder, a file larger
/// than limits.max_bytes, or a line longer than limits.max_line.
std::string read_input_file(const std::string& path,
                            std::string_view what,
                            const InputFileLimits& limits);

/// Refuses JSON text whose arrays and objects nest deeper than `max_depth` (checked before
/// parsing, so no recursive step ever sees such a value).
/// @throws InputError "source: line L, column C: ..." at the first level too deep.
void check_json_nesting(std::string_view text,
                        const std::string& source,
                        int max_depth = kMaxJsonDepth);

}  // namespace reachcast
