// Fuzzes the 12-column joint-centre reader (parse_joint_centre_csv) and the fit of its frames to
// configurations.
#include <algorithm>

#include "fuzz_support.hpp"
#include "reachcast/io/joint_centres.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace reachcast;
  static const HumanModel model = HumanModel::load_default();
  fuzz::run([&] {
    JointCentreRecording r = parse_joint_centre_csv(fuzz::text_of(data, size), "fuzz.csv");
    fuzz::require(r.num_frames() >= 2 && r.points.allFinite(), "a non-finite point");
    // The fit is iterative per frame: a few frames cover its cases.
    r.points.conservativeResize(Eigen::NoChange, std::min<Index>(r.num_frames(), 8));
    r.time.resize(std::size_t(r.points.cols()));
    FitOptions options;
    options.max_iterations = 20;
    const Recording fitted = fit_configurations(r, model, options);
    fuzz::require(fitted.positions.allFinite(), "a non-finite fitted configuration");
  });
  return 0;
}
