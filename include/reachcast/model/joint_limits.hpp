#pragma once
/// Joint limits of the 23 planned DoFs, derived from training recordings
/// (derive_joint_limits in io/recording.hpp; the model file's limits are loose
/// and partly wrong for the data).

#include <array>
#include <string>

#include "reachcast/core/types.hpp"

namespace reachcast {

/// Per-DoF flags, indexable as flags[i] and callable as flags(i).
struct DofFlags : std::array<bool, kNumDof> {
  bool operator()(int dof) const { return (*this)[size_t(dof)]; }
};

/// Box limits per DoF. A bounded circular DoF is limited to the arc [lower,
/// upper] with lower ∈ (−π, π] and upper − lower < 2π; angles are compared as
/// they are (no wrapping), so bring a recording into the limits' 2π lift first
/// (wrap_into, wrap_into_limits). An unbounded DoF (a circular one whose data
/// covers nearly the whole circle) has lower = −π, upper = π.
struct JointLimits {
  Configuration lower = Configuration::Zero();
  Configuration upper = Configuration::Zero();
  DofFlags bounded{};   ///< false: no limit on this DoF
  DofFlags circular{};  ///< the limits are an arc of the circle (revolute DoFs)
  std::string source;   ///< where the limits come from (e.g. the training folders)
  double margin = 0.0;  ///< absolute margin added around the data (informational)

  /// True if every bounded DoF lies in [lower − tol, upper + tol].
  bool contains(const Configuration& q, double tol = 0.0) const;
  /// q with every bounded DoF clamped into [lower, upper].
  Configuration clamp(const Configuration& q) const;
  /// upper − lower per DoF (2π for unbounded DoFs).
  Configuration range() const;
  /// Same as range().
  Configuration span() const { return range(); }

  /// The JSON object {"source", "margin", "<DoF name>": {"lower", "upper",
  /// "bounded", "circular"}} for the 23 DoFs, indented by 2, no final newline
  /// (e.g. the `joint_limits` member of a weights file).
  std::string to_json() const;
  /// Parses the JSON of to_json() (the layout load reads).
  /// @param origin names the file or field in messages.
  /// @throws InputError naming origin and the field.
  static JointLimits from_json(const std::string& text, const std::string& origin);

  /// Writes to_json() and a newline, atomically.
  void save(const std::string& path) const;
  /// Reads the JSON written by save ("bounded" defaults to true, "circular" to
  /// false).
  /// @throws InputError naming the file and the field.
  static JointLimits load(const std::string& path);
};

/// `limits` widened where needed so that q lies `margin` inside them.
JointLimits limits_including(const JointLimits& limits, const Configuration& q, double margin);

/// The limits file shipped for the T-RO model (models/tro2016_limits.json, beside the model file).
std::string default_limits_path();

/// `angle` shifted by 2πk into [lower, lower + 2π).
double wrap_into(double angle, double lower);

}  // namespace reachcast
