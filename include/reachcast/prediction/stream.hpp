#pragma once
/// The frame stream of `reachcast stream`: configuration lines in, one JSON update per update
/// period out (docs/formats.md, "Online stream"; the line formats in stream_format.hpp).

#include <iosfwd>
#include <string>

#include "reachcast/core/types.hpp"
#include "reachcast/prediction/online.hpp"
#include "reachcast/prediction/stream_format.hpp"

namespace reachcast {

/// What a stream did.
struct StreamSummary {
  int lines = 0, frames = 0, updates = 0, errors = 0;
};

/// Reads frames from `in` until its end, feeds them to `predictor` and writes one JSON line per
/// update (when update_due) and per malformed line to `out`, flushed after each. A line that
/// is not a frame is reported and skipped; the stream goes on.
StreamSummary run_stream(std::istream& in, std::ostream& out, OnlinePredictor* predictor);

}  // namespace reachcast
