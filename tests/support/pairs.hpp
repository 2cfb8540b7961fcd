#pragma once
// A T-RO training pair of the shared data, read by the library's pair reader (for tests that need a
// real active motion and its partner).

#include <cstddef>

#include "reachcast/io/recording.hpp"
#include "support/data.hpp"

namespace reachcast::testing {

/// Pair `index` (in name order) of the T-RO training folder, the circular DoFs read with `model`.
inline LoadedPair tro_training_pair(std::size_t index, const HumanModel& model) {
  RecordingOptions options;
  options.model = &model;
  return load_pair(
      pair_folders((tro_training() / "human_one").string(), (tro_training() / "human_two").string())
          .at(index),
      options);
}

}  // namespace reachcast::testing
