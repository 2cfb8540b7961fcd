// Fuzzes the line formats of `reachcast stream`: every line of the input as a frame line
// (parse_stream_frame) and as an output line (parse_update_json), and the output written again
// from an accepted update, which must read back to the same update.
#include <cmath>
#include <string>

#include "fuzz_support.hpp"
#include "reachcast/prediction/stream_format.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace reachcast;
  const std::string text = fuzz::text_of(data, size);
  std::size_t begin = 0;
  for (int line_number = 1; begin <= text.size(); ++line_number) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(begin, end - begin);
    begin = end + 1;
    StreamFrame frame;
    StreamError error;
    if (parse_stream_frame(line, line_number == 1, &frame, &error)) {
      fuzz::require(frame.active.allFinite() && frame.partner.allFinite(), "a non-finite frame");
      fuzz::require(line_number == 1 || (frame.time_step > 0 && frame.time_step <= 1),
                    "a time step out of range");
    } else {
      fuzz::require(!error.message.empty() && error.field >= 0, "a frame error without a reason");
    }
    fuzz::run([&] {
      const auto update = parse_update_json(line, "fuzz:" + std::to_string(line_number));
      if (!update) return;
      for (const auto& g : update->goals) {
        fuzz::require(g.probability >= 0 && g.probability <= 1, "a probability out of [0, 1]");
      }
      fuzz::require(update->most_likely < int(update->goals.size()), "most_likely out of range");
      const auto again = parse_update_json(update_json(*update), "fuzz: written");
      fuzz::require(again && again->goals.size() == update->goals.size() &&
                        again->most_likely == update->most_likely,
                    "an accepted update that does not read back");
    });
  }
  return 0;
}
