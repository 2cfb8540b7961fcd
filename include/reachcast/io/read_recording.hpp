#pragma once
/// The one reader of recordings that every command uses: the 50-column
/// configuration CSV (T-RO 2016 / ICRA 2015) or the 12-column joint-centre CSV
/// (uola), told apart by the field count of the first data line. Joint centres
/// are fitted to configurations of the 23-DoF model (fit_configurations) and the
/// fit residual is kept in report.fit.

#include <string>
#include <string_view>

#include "reachcast/io/joint_centres.hpp"
#include "reachcast/io/recording.hpp"

namespace reachcast {

/// Number of columns of the joint-centre CSV: shoulder, elbow, wrist and hand
/// marker, x y z each.
inline constexpr int kJointCentreColumns = 12;

/// Reads a recording in either format. A 50-column file is read as
/// read_configuration_csv does; a 12-column file as read_joint_centre_csv at
/// options.joint_centre_rate, then fitted with `fit` on options.model (nullptr:
/// the default model) and cleaned with the options' thresholds (the fit is
/// continuous, so no Euler repair).
/// @throws InputError "file:line: found N fields, expected 50 (...) or 12
/// (...)" for a first data line with another field count, and everything
/// the format's reader and fit_configurations throw.
Recording read_recording(const std::string& path,
                         const RecordingOptions& options = {},
                         const FitOptions& fit = {});

/// Reads recording text as read_recording does; `source` names it in messages.
Recording parse_recording(std::string_view text,
                          const std::string& source,
                          const RecordingOptions& options = {},
                          const FitOptions& fit = {});

}  // namespace reachcast
