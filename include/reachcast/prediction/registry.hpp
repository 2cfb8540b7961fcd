#pragma once
/// The registry of prediction methods: every method reachcast offers, by the name used on the
/// command line, in scores.csv and in the Python module. The experiment runners, the `predict`
/// command and the online predictor make their predictors through it, so a method added to it
/// (its own files and one registration line in registry.cpp) reaches all of them.

#include <string>
#include <vector>

#include "reachcast/baselines/presets.hpp"
#include "reachcast/planning/predictor_registry.hpp"

namespace reachcast {

/// Every method of reachcast: ioc, aggressive, conservative, min-jerk, nearest-neighbour,
/// gmm-gmr-P, gmm-gmr-joint-P.
const PredictorRegistry& predictors();

/// The methods of the default comparison: the paper's table plus the GMM-GMR table.
std::vector<std::string> default_methods();

/// The learned cost ("ioc"): Goal Set STOMP on the learned weights, the whole-demonstration
/// weights for single plans and the cut ones for re-planning.
PredictorEntry ioc_entry();
/// The hand-tuned presets ("aggressive", "conservative") on Goal Set STOMP.
PredictorEntry preset_entry(Preset preset);

}  // namespace reachcast
