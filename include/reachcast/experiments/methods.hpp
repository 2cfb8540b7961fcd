#pragma once
/// The prediction methods an experiment compares, by the names used on the command line, in
/// scores.csv and in the prediction folders.

#include <string>
#include <vector>

namespace reachcast {

enum class MethodKind {
  ioc,                ///< learned weights (uncut for single plans, cut for re-planning)
  aggressive,         ///< preset: accelerations + obstacles
  conservative,       ///< preset: accelerations + obstacles + partner distances
  min_jerk,           ///< minimum-jerk palm path + IK
  nearest_neighbour,  ///< retargeted nearest training reach
  gmm_gmr,            ///< GMM-GMR of the active person, early classification on a prefix
  gmm_gmr_joint,      ///< the same with the partner in the classification vector
};

/// One method of an experiment.
struct MethodSpec {
  std::string name;  ///< as given, e.g. "gmm-gmr-joint-10"
  MethodKind kind = MethodKind::ioc;
  /// Observed fraction of the motion used for the classification (gmm kinds), e.g. 0.1.
  double prefix = 0.0;

  /// Goal Set STOMP methods: seeded, so they run once per run and can re-plan.
  bool stochastic() const {
    return kind == MethodKind::ioc || kind == MethodKind::aggressive ||
           kind == MethodKind::conservative;
  }
  bool is_gmm() const { return kind == MethodKind::gmm_gmr || kind == MethodKind::gmm_gmr_joint; }
};

/// The default comparison: ioc, aggressive, conservative, min-jerk, nearest-neighbour,
/// gmm-gmr-{5,10,30}, gmm-gmr-joint-{5,10,30} (the paper's table plus the GMM table).
std::vector<std::string> default_methods();

/// Parses a method name: ioc, aggressive, conservative, min-jerk, nearest-neighbour,
/// gmm-gmr-P or gmm-gmr-joint-P with P an integer percentage in [1, 100].
/// @throws InputError naming the text and the valid names.
MethodSpec parse_method(const std::string& name);

/// Parses a list, rejecting duplicates and an empty list. @throws InputError.
std::vector<MethodSpec> parse_methods(const std::vector<std::string>& names);

/// Folder name of a condition: "<method>-replan" or "<method>-noreplan".
std::string condition_name(const std::string& method, bool replan);

}  // namespace reachcast
