#include "reachcast/prediction/stream.hpp"

#include <istream>
#include <ostream>

#include "reachcast/core/error.hpp"

namespace reachcast {

StreamSummary run_stream(std::istream& in, std::ostream& out, OnlinePredictor* predictor) {
  StreamSummary s;
  std::string line;
  double time = 0.0;
  while (std::getline(in, line)) {
    s.lines++;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    StreamFrame frame;
    StreamError error;
    const bool first = predictor->frames() == 0;
    bool ok = parse_stream_frame(line, first, &frame, &error);
    if (ok) {
      try {
        predictor->observe(time + frame.time_step, frame.active,
                           frame.has_partner ? &frame.partner : nullptr);
        time += frame.time_step;
      } catch (const InputError& e) {
        error = {0, e.what()};
        ok = false;
      }
    }
    if (!ok) {
      s.errors++;
      out << stream_error_json(s.lines, error) << std::endl;
      continue;
    }
    s.frames++;
    if (predictor->update_due()) {
      out << update_json(predictor->update()) << std::endl;
      s.updates++;
    }
  }
  return s;
}

}  // namespace reachcast
