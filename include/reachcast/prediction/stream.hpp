#pragma once
/// The frame stream of `reachcast stream`: configuration lines in, one JSON update per update
/// period out (docs/formats.md, "Online stream").

#include <iosfwd>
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

/// What a stream did.
struct StreamSummary {
  int lines = 0, frames = 0, updates = 0, errors = 0;
};

/// Reads frames from `in` until its end, feeds them to `predictor` and writes one JSON line per
/// update (when update_due) and per malformed line to `out`, flushed after each. A line that
/// is not a frame is reported and skipped; the stream goes on.
StreamSummary run_stream(std::istream& in, std::ostream& out, OnlinePredictor* predictor);

}  // namespace reachcast
