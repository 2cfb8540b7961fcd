#pragma once
/// The line formats of `reachcast stream` (docs/formats.md, "Online stream"): frame lines in, one
/// JSON object per update or malformed line out, and the reader of those objects.

#include <optional>
#include <string>

#include "reachcast/core/types.hpp"
#include "reachcast/prediction/online.hpp"

namespace reachcast {

/// One frame line: the time step and the active configuration, and the partner's if the line
/// has 100 fields.
struct StreamFrame {
  double time_step = 0.0;
  Configuration active = Configuration::Zero();
  bool has_partner = false;
  Configuration partner = Configuration::Zero();
};

/// A line that is not a frame: the 1-based field that is wrong (0: the line as a whole) and why.
struct StreamError {
  int field = 0;
  std::string message;
};

/// Parses one frame line (50 or 100 comma-separated numbers, the 50-column recording format
/// once or twice). `first`: the time step is ignored (the stream starts at time 0). Returns
/// false and fills `error` for a malformed line.
bool parse_stream_frame(const std::string& line,
                        bool first,
                        StreamFrame* frame,
                        StreamError* error);

/// The JSON object of an update (one line, no newline).
std::string update_json(const OnlineUpdate& update);

/// The JSON object of a malformed line (one line, no newline).
std::string stream_error_json(int line, const StreamError& error);

/// The update of one line that update_json wrote (goals, posterior, the most likely goal's
/// remainder with its palm path and configurations, status, latency); std::nullopt for an error
/// object of stream_error_json. `source` names the line in messages.
/// @throws InputError naming `source` for a line that is neither, or values out of range
/// (probabilities outside [0, 1], a remainder whose times, palm points and configurations differ
/// in number or are not evenly spaced).
std::optional<OnlineUpdate> parse_update_json(const std::string& line, const std::string& source);

}  // namespace reachcast
