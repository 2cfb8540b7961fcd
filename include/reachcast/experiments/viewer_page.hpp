#pragma once
/// The browser viewer: one self-contained HTML page (three.js bundled at build time, the motions
/// embedded as JSON, nothing fetched when it is opened) showing the scene's obstacles, people as
/// capsules over time, recorded and predicted motions overlaid with a toggle each, play/pause, a
/// time slider and the palm paths. The embedded data format is in docs/viewer.md.
///
/// The page only knows points and capsules between them (ViewerBody), so a motion of the 23-DoF
/// model (model_body, its forward kinematics) and a recording of points only are shown alike.

#include <string>
#include <vector>

#include "reachcast/core/types.hpp"
#include "reachcast/experiments/experiment.hpp"
#include "reachcast/io/recording.hpp"
#include "reachcast/model/human_model.hpp"
#include "reachcast/prediction/online.hpp"
#include "reachcast/scene/scene.hpp"

namespace reachcast {

/// True if this build bundled the viewer (its npm packages were installed at build time).
bool viewer_available();
/// @throws InputError saying how to get the viewer unless viewer_available().
void require_viewer();

/// What a motion is, for its colour and legend entry.
enum class ViewerRole { recorded, partner, predicted };
/// "recorded", "partner", "predicted".
const char* to_string(ViewerRole role);

/// A capsule between two points of a body (a == b: a ball).
struct ViewerLink {
  std::string name;
  int a = 0, b = 0;     ///< indices into ViewerBody::point_names
  double radius = 0.0;  ///< metres
};

/// One moving body: named points per frame and the capsules drawn between them.
struct ViewerBody {
  std::string label;  ///< legend entry, e.g. "recorded", "ioc-noreplan"
  ViewerRole role = ViewerRole::recorded;
  bool visible = true;       ///< shown when the page opens (the legend toggles it)
  std::vector<double> time;  ///< frame times (s), increasing
  std::vector<std::string> point_names;
  Matrix points;  ///< 3·P × F, rows 3p..3p+2 being point p (world frame, m); F = time.size()
  std::vector<ViewerLink> links;
  int path_point = -1;  ///< point whose path is drawn as a line (the palm); −1: none
};

/// One update of online prediction as the page shows it (a line of `reachcast stream`): the
/// candidate goals with their probabilities and the predicted remainder's palm path.
struct ViewerUpdate {
  double time = 0.0;  ///< recording time of the update (s)
  std::vector<std::string> goal_names;
  std::vector<Vector3> goal_positions;
  std::vector<double> probabilities;  ///< one per goal
  int most_likely = -1;               ///< index into the goals; −1: none
  std::vector<double> remainder_time;
  Matrix remainder_palm;  ///< 3 × remainder_time.size() (empty: no remainder)
};

/// A motion and what surrounds it, shown at once on a common clock.
struct ViewerEpisode {
  std::string name;
  std::vector<ViewerBody> bodies;
  std::vector<ViewerUpdate> online;  ///< online updates over the motion (times increasing)
};

/// The update as the page shows it: every goal with its probability, the reported remainder of
/// the most likely one.
ViewerUpdate viewer_update(const OnlineUpdate& update);

/// The updates of a `reachcast stream` output (one JSON object per line; the error objects of
/// malformed input lines are skipped). @throws InputError naming the file and line for a line
/// that is not an update or an error object, or updates whose times do not increase.
std::vector<ViewerUpdate> read_stream_updates(const std::string& path);

/// The body of a configuration motion of the model: per frame the model's forward kinematics,
/// drawn as partner_body's capsules (pelvis, torso, head, upper arm, forearm, hand); palm path.
ViewerBody model_body(const HumanModel& model,
                      const Recording& motion,
                      const std::string& label,
                      ViewerRole role);

/// A predicted person and their partner at the same times: the recording (label "recorded"), the
/// partner if given ("partner") and each prediction (labelled as given), all of the model.
/// @throws InputError naming both files if the partner's frame count differs from the recording's,
/// or if the labels and predictions differ in number.
ViewerEpisode recorded_episode(const HumanModel& model,
                               const std::string& name,
                               const Recording& recording,
                               const Recording* partner,
                               const std::vector<Recording>& predictions,
                               const std::vector<std::string>& labels);

/// The page: `title`, the scene's obstacles and the episodes (a selector when more than one),
/// with their online updates if any. Positions are written to 0.1 mm and times to 10 µs.
/// @throws InputError if the viewer was not built (viewer_available()), there is no episode, or a
/// body is malformed (no frame, times not increasing, points not 3·P × F, a link or path point out
/// of range, a radius not positive, a value not finite).
std::string viewer_page(const std::string& title,
                        const Scene& scene,
                        const std::vector<ViewerEpisode>& episodes);

/// Episodes of an experiment's output: per test motion the recording, the partner and the run-0
/// prediction of each condition (condition_name) read back from OUT/predictions, in the order of
/// the score rows. `conditions` empty: every condition; else only these.
std::vector<ViewerEpisode> experiment_episodes(const HumanModel& model,
                                               const ExperimentInput& input,
                                               const ExperimentResult& result,
                                               const std::string& out_dir,
                                               const std::vector<std::string>& conditions = {});

/// Writes OUT/viewer/<motion>.html for every test motion of an experiment (recording, partner,
/// scene and every condition's run-0 prediction; ioc and min-jerk shown when the page opens) and
/// returns the report's Markdown section linking them, relative to OUT. Without the viewer in
/// this build, writes nothing and the section says so.
std::string write_experiment_viewer_pages(const HumanModel& model,
                                          const ExperimentInput& input,
                                          const ExperimentResult& result,
                                          const std::string& out_dir);

}  // namespace reachcast
