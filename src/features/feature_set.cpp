#include "reachcast/features/feature_set.hpp"

#include <algorithm>
#include <cmath>

#include "reachcast/core/error.hpp"

namespace reachcast {
namespace {

// Names of the registered groups, "a, b, c".
std::string registered_groups() {
  std::string list;
  for (const auto& make : registered_terms()) {
    list += (list.empty() ? "" : ", ") + make(FeatureSetOptions{})->group();
  }
  return list;
}

}  // namespace

bool FeatureSetOptions::includes(std::string_view group) const {
  return groups.empty() || std::find(groups.begin(), groups.end(), group) != groups.end();
}

void FeatureSetOptions::validate() const {
  check_option(std::isfinite(obstacle_clearance) && obstacle_clearance > 0,
               "FeatureSetOptions.obstacle_clearance: found ", obstacle_clearance,
               ", expected a finite clearance > 0 (metres)");
  std::vector<std::string> known;
  for (const auto& make : registered_terms()) known.push_back(make(FeatureSetOptions{})->group());
  for (std::size_t g = 0; g < groups.size(); ++g) {
    check_option(std::find(known.begin(), known.end(), groups[g]) != known.end(),
                 "FeatureSetOptions.groups: found '", groups[g], "', expected some of ",
                 registered_groups());
    check_option(std::find(groups.begin(), groups.begin() + std::ptrdiff_t(g), groups[g]) ==
                     groups.begin() + std::ptrdiff_t(g),
                 "FeatureSetOptions.groups: found '", groups[g], "' twice, expected each once");
  }
}

const std::vector<std::string>& all_feature_names() {
  static const std::vector<std::string> names = FeatureSet().names();
  return names;
}

FeatureSet::FeatureSet(const FeatureSetOptions& options) : options_(options) {
  options_.validate();
  for (const auto& make : registered_terms()) {
    std::shared_ptr<const FeatureTerm> term = make(options_);
    if (options_.includes(term->group())) terms_.push_back(std::move(term));
  }
  index_terms();
}

FeatureSet::FeatureSet(std::vector<std::shared_ptr<const FeatureTerm>> terms)
    : terms_(std::move(terms)) {
  check_input(!terms_.empty(), "FeatureSet: found no term, expected at least one");
  for (const auto& term : terms_) {
    check_input(term != nullptr, "FeatureSet: found a null term, expected terms");
  }
  index_terms();
}

void FeatureSet::index_terms() {
  for (const auto& term : terms_) {
    offsets_.push_back(size());
    for (const auto& name : term->names()) {
      check_input(find(name) < 0, "FeatureSet: feature '", name,
                  "' appears twice, expected unique names");
      names_.push_back(name);
    }
    checks_collisions_ = checks_collisions_ || term->checks_collisions();
  }
}

int FeatureSet::find(std::string_view name) const {
  for (int k = 0; k < size(); ++k) {
    if (names_[std::size_t(k)] == name) return k;
  }
  return -1;
}

int FeatureSet::index(std::string_view name) const {
  const int k = find(name);
  if (k >= 0) return k;
  const auto& all = all_feature_names();
  const bool known = std::find(all.begin(), all.end(), name) != all.end();
  check_input(!known, "feature '", name,
              "': found a feature of a group this set does not hold (FeatureSetOptions.groups), "
              "expected one of the set's ",
              size(), " features");
  throw InputError(detail::concat("feature '", name,
                                  "': unknown name, expected one of smoothness/config_length, "
                                  "smoothness/task_jerk, distance/wrist-elbow, posture/rElbowZ, "
                                  "obstacle/penetration, ... (",
                                  all.size(), " names, see all_feature_names())"));
}

int FeatureSet::term_of(int k) const {
  check_argument(k >= 0 && k < size(), "FeatureSet::term_of: feature ", k, " of ", size());
  return int(std::upper_bound(offsets_.begin(), offsets_.end(), k) - offsets_.begin()) - 1;
}

int FeatureSet::find_group(std::string_view group) const {
  for (std::size_t t = 0; t < terms_.size(); ++t) {
    if (terms_[t]->group() == group) return int(t);
  }
  return -1;
}

std::vector<std::string> FeatureSet::groups() const {
  std::vector<std::string> out;
  for (const auto& term : terms_) out.push_back(term->group());
  return out;
}

FeatureWorkspace FeatureSet::make_workspace(Index num_waypoints) const {
  constexpr Index kPad = TrajectoryKinematics::kPadding;
  FeatureWorkspace ws;
  ws.kinematics.configurations.resize(kNumDof, num_waypoints + 2 * kPad);
  ws.kinematics.joint_centres.resize(TrajectoryKinematics::kRows, num_waypoints + 2 * kPad);
  for (const auto& term : terms_) {
    ws.terms.push_back(term->make_workspace(num_waypoints));
    ws.made_for.push_back(term.get());
  }
  ws.active.assign(terms_.size(), false);
  ws.penetration.reserve(std::size_t(num_waypoints));
  return ws;
}

void FeatureSet::evaluate(const Trajectory& trajectory,
                          const FeatureContext& context,
                          FeatureWorkspace* workspace,
                          Eigen::Ref<Vector> phi) const {
  evaluate_impl(trajectory, context, nullptr, workspace, nullptr, phi);
}

bool FeatureSet::evaluate_within(const Trajectory& trajectory,
                                 const FeatureContext& context,
                                 FeatureWorkspace* workspace,
                                 Eigen::Ref<Vector> phi,
                                 std::span<const double> allowed_depth) const {
  check_argument(Index(allowed_depth.size()) == trajectory.num_waypoints(),
                 "FeatureSet::evaluate_within: allowed_depth has ", allowed_depth.size(),
                 " entries, expected one per waypoint (", trajectory.num_waypoints(), ")");
  bool rejected = false;
  evaluate_impl(trajectory, context, nullptr, workspace, nullptr, phi, allowed_depth.data(),
                &rejected);
  return !rejected;
}

double FeatureSet::evaluate_weighted(const Trajectory& trajectory,
                                     const FeatureContext& context,
                                     const Vector& weights,
                                     FeatureWorkspace* workspace,
                                     Eigen::Ref<Vector> per_waypoint,
                                     Eigen::Ref<Vector> phi) const {
  check_argument(weights.size() == size(), "FeatureSet::evaluate_weighted: weights has ",
                 weights.size(), " entries, expected ", size());
  check_argument(per_waypoint.size() == trajectory.num_waypoints(),
                 "FeatureSet::evaluate_weighted: per_waypoint has ", per_waypoint.size(),
                 " entries, expected one per waypoint (", trajectory.num_waypoints(), ")");
  return evaluate_impl(trajectory, context, weights.data(), workspace, per_waypoint.data(), phi);
}

double FeatureSet::evaluate_impl(const Trajectory& trajectory,
                                 const FeatureContext& context,
                                 const double* weights,
                                 FeatureWorkspace* workspace,
                                 double* per_waypoint,
                                 Eigen::Ref<Vector> phi,
                                 const double* allowed_depth,
                                 bool* rejected) const {
  check_argument(context.model != nullptr, "FeatureSet::evaluate: FeatureContext.model is null");
  check_argument(workspace != nullptr, "FeatureSet::evaluate: workspace is null");
  check_argument(trajectory.positions.rows() == kNumDof, "FeatureSet::evaluate: trajectory has ",
                 trajectory.positions.rows(), " rows, expected ", kNumDof);
  check_argument(trajectory.num_waypoints() >= 1,
                 "FeatureSet::evaluate: trajectory has no waypoint");
  check_argument(std::isfinite(trajectory.dt) && trajectory.dt > 0,
                 "FeatureSet::evaluate: trajectory dt is ", trajectory.dt, ", expected > 0");
  check_argument(phi.size() == size(), "FeatureSet::evaluate: phi has ", phi.size(),
                 " entries, expected ", size());
  check_argument(context.history.cols() == 0 || context.history.rows() == kNumDof,
                 "FeatureSet::evaluate: history has ", context.history.rows(), " rows, expected ",
                 kNumDof);
  check_argument(context.partner_forecast.empty() ||
                     Index(context.partner_forecast.size()) == trajectory.num_waypoints(),
                 "FeatureSet::evaluate: partner_forecast has ", context.partner_forecast.size(),
                 " states, expected one per waypoint (", trajectory.num_waypoints(), ")");

  FeatureWorkspace& ws = *workspace;
  const Index n = trajectory.num_waypoints();
  const int num_terms = int(terms_.size());
  // Term workspaces follow the set they were made for (a workspace may be reused across sets).
  if (ws.made_for.size() != terms_.size() ||
      !std::equal(ws.made_for.begin(), ws.made_for.end(), terms_.begin(),
                  [](const FeatureTerm* a, const auto& b) { return a == b.get(); })) {
    ws.terms.clear();
    ws.made_for.clear();
    for (const auto& term : terms_) {
      ws.terms.push_back(term->make_workspace(n));
      ws.made_for.push_back(term.get());
    }
    ws.active.assign(terms_.size(), false);
  }
  phi.setZero();
  ws.in_collision = false;
  ws.penetration.assign(std::size_t(n), 0.0);

  // The shared kinematics of the terms that can contribute in this context, computed once.
  KinematicsNeeds needs;
  bool any_uniform = false;
  for (int t = 0; t < num_terms; ++t) {
    const FeatureTerm& term = *terms_[std::size_t(t)];
    ws.active[std::size_t(t)] = term.active(context);
    if (!ws.active[std::size_t(t)]) continue;
    needs |= term.needs();
    any_uniform = any_uniform || term.split() == FeatureTerm::Split::uniform;
  }
  compute_kinematics(*context.model, trajectory, context.history, needs, &ws.fk, &ws.kinematics);

  if (per_waypoint) std::fill(per_waypoint, per_waypoint + n, 0.0);
  TermOutput out;
  out.in_collision = &ws.in_collision;
  out.penetration = ws.penetration.data();
  auto evaluate_term = [&](int t) {
    const FeatureTerm& term = *terms_[std::size_t(t)];
    const int offset = offsets_[std::size_t(t)];
    out.phi = phi.data() + offset;
    out.per_waypoint = term.split() == FeatureTerm::Split::per_waypoint ? per_waypoint : nullptr;
    term.evaluate(context, ws.kinematics, weights ? weights + offset : nullptr,
                  ws.terms[std::size_t(t)].get(), out);
  };
  if (allowed_depth) {
    // The penetration checks first: a rejected trajectory skips the terms.
    for (int t = 0; t < num_terms; ++t) {
      const FeatureTerm& term = *terms_[std::size_t(t)];
      if (!ws.active[std::size_t(t)] || !term.checks_collisions()) continue;
      out.phi = phi.data() + offsets_[std::size_t(t)];
      if (term.exceeds_penetration(context, ws.kinematics, ws.terms[std::size_t(t)].get(),
                                   allowed_depth, out)) {
        *rejected = true;
        return 0.0;
      }
    }
    phi.setZero();
    ws.in_collision = false;
    std::fill(ws.penetration.begin(), ws.penetration.end(), 0.0);
  }
  for (int t = 0; t < num_terms; ++t) {
    if (ws.active[std::size_t(t)]) evaluate_term(t);
  }
  if (!per_waypoint) return 0.0;

  // Trajectory-level terms after the per-waypoint sum: w·Φ_term / N on every waypoint.
  double total = 0.0;
  for (Index i = 0; i < n; ++i) total += per_waypoint[i];
  for (int t = 0; any_uniform && t < num_terms; ++t) {
    const FeatureTerm& term = *terms_[std::size_t(t)];
    if (term.split() != FeatureTerm::Split::uniform || !ws.active[std::size_t(t)]) continue;
    const int offset = offsets_[std::size_t(t)];
    double cost = 0.0;
    for (int k = 0; k < term.size(); ++k) cost += weights[offset + k] * phi[offset + k];
    const double share = cost / double(n);
    for (Index i = 0; i < n; ++i) per_waypoint[i] += share;
    total += cost;
  }
  return total;
}

}  // namespace reachcast
