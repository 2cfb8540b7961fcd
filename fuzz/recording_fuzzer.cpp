// Fuzzes the recording reader of the commands (parse_recording: the 50-column configuration CSV,
// or the 12-column joint-centre CSV and its fit) and what the commands do with an accepted
// recording first: the report and a trajectory.
#include <cmath>

#include "fuzz_support.hpp"
#include "reachcast/core/input.hpp"
#include "reachcast/io/read_recording.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace reachcast;
  static const HumanModel model = HumanModel::load_default();
  fuzz::run([&] {
    RecordingOptions options;
    options.model = &model;
    const Recording r = parse_recording(fuzz::text_of(data, size), "fuzz.csv", options);
    fuzz::require(r.num_frames() >= 2, "fewer than 2 frames");
    fuzz::require(r.positions.allFinite(), "a non-finite position");
    fuzz::require(std::isfinite(r.duration()) && r.duration() > 0, "a non-finite duration");
    fuzz::require(r.report.dt_min >= kMinTimeStep && r.report.dt_max <= kMaxTimeStep,
                  "a time step out of range");
    fuzz::require(!r.report.summary().empty(), "an empty report");
    const Trajectory t = to_trajectory(r, 10);
    fuzz::require(t.positions.allFinite() && std::isfinite(t.dt) && t.dt > 0,
                  "a non-finite trajectory");
  });
  return 0;
}
