#include "reachcast/baselines/gmm_gmr.hpp"

#include <chrono>

#include <algorithm>
#include <cmath>
#include <map>

#include "reachcast/core/error.hpp"
#include "reachcast/core/parallel.hpp"
#include "reachcast/core/random.hpp"
#include "reachcast/model/kinematics.hpp"

namespace reachcast {

using namespace dof;

const std::array<int, kGmmGmrDofs>& gmm_gmr_dofs() {
  static const std::array<int, kGmmGmrDofs> dofs = {
      kPelvisTransX, kPelvisTransY, kPelvisTransZ, kPelvisRotZ, kTorsoX, kTorsoZ,
      kTorsoY,       kShoulderY1,   kShoulderX,    kShoulderY2, kElbowZ, kElbowX,
      kElbowY,       kWristZ,       kWristX,       kWristY};
  return dofs;
}

Matrix gmm_gmr_points(const Recording& recording, int num_points) {
  check_argument(num_points >= 2, "gmm_gmr_points: num_points = ", num_points,
                 ". Violated constraint: num_points >= 2");
  const Trajectory traj = to_trajectory(recording, num_points);
  Matrix out(1 + kGmmGmrDofs, num_points);
  for (int t = 0; t < num_points; ++t) out(0, t) = double(t);
  const auto& dofs = gmm_gmr_dofs();
  for (int r = 0; r < kGmmGmrDofs; ++r) out.row(1 + r) = traj.positions.row(dofs[size_t(r)]);
  // Pelvis translation relative to the first frame (rows 1..3), as the compound files.
  out.middleRows(1, 3).colwise() -= Vector(out.block(1, 0, 3, 1));
  return out;
}

int goal_class(const HumanModel& model, const Scene& scene, const Recording& recording) {
  check_input(recording.num_frames() >= 1, "goal_class: ", recording.path,
              ": found 0 frames, expected at least 1");
  KinematicsData data;
  const Configuration q = recording.positions.col(recording.num_frames() - 1);
  forward_kinematics(model, q, &data);
  return scene.nearest_obstacle(data.point(Point::palm));
}

double gmm_gmr_blend(double tau) {
  const double t = std::clamp(tau, 0.0, 1.0);
  return t * t * t * (10.0 + t * (-15.0 + 6.0 * t));
}

void GmmGmrOptions::validate() const {
  auto check = [](bool ok, const char* field, double value, const char* constraint) {
    check_option(ok, "GmmGmrOptions::", field, " = ", value, ". Violated constraint: ", constraint);
  };
  check(classification_components >= 1, "classification_components", classification_components,
        "classification_components >= 1");
  check(joint_classification_components >= 1, "joint_classification_components",
        joint_classification_components, "joint_classification_components >= 1");
  check(regression_components >= 1, "regression_components", regression_components,
        "regression_components >= 1");
  check(num_points >= 2, "num_points", num_points, "num_points >= 2");
  check(std::isfinite(min_points_per_component) && min_points_per_component >= 1,
        "min_points_per_component", min_points_per_component, "min_points_per_component >= 1");
  check(threads >= 0 && threads <= kMaxThreads, "threads", threads, "0 <= threads <= 1024");
  em.validate();
}

GmmGmrModel GmmGmrModel::fit(const std::vector<Recording>& actives,
                             const std::vector<Recording>* partners,
                             const std::vector<int>& labels,
                             const GmmGmrOptions& options) {
  options.validate();
  check_input(!actives.empty(),
              "GmmGmrModel::fit: actives: found 0 recordings, expected "
              "at least 1");
  check_input(labels.size() == actives.size(), "GmmGmrModel::fit: labels: found ", labels.size(),
              " labels, expected one per active recording (", actives.size(), ")");
  check_input(partners == nullptr || partners->size() == actives.size(),
              "GmmGmrModel::fit: partners: found ", partners ? partners->size() : 0,
              " recordings, expected one per active recording (", actives.size(), ")");

  GmmGmrModel p;
  p.joint_ = partners != nullptr;
  p.num_points_ = options.num_points;
  const int np = options.num_points;
  const int dim_active = 1 + kGmmGmrDofs;
  const int dim_class = dim_active + (p.joint_ ? kGmmGmrDofs : 0);

  std::map<int, std::vector<size_t>> members;
  for (size_t i = 0; i < labels.size(); ++i) members[labels[i]].push_back(i);
  for (const auto& [label, idx] : members) p.labels_.push_back(label);
  const int num_classes = int(p.labels_.size());

  // Per class: the stacked points (dim_class × motions·np).
  std::vector<Matrix> data(static_cast<size_t>(num_classes));
  for (int c = 0; c < num_classes; ++c) {
    const auto& idx = members[p.labels_[size_t(c)]];
    Matrix& x = data[size_t(c)];
    x.resize(dim_class, Index(idx.size()) * np);
    for (size_t m = 0; m < idx.size(); ++m) {
      x.block(0, Index(m) * np, dim_active, np) = gmm_gmr_points(actives[idx[m]], np);
      if (p.joint_) {
        x.block(dim_active, Index(m) * np, kGmmGmrDofs, np) =
            gmm_gmr_points((*partners)[idx[m]], np).bottomRows(kGmmGmrDofs);
      }
    }
  }

  // Jobs: (class, kind) with kind 0 = classification, 1 = regression; each its own seed.
  std::vector<GmmFitResult> fits(static_cast<size_t>(2 * num_classes));
  parallel_for(2 * num_classes, options.threads, [&](int job, int) {
    const int c = job / 2, kind = job % 2;
    const Matrix& x = data[size_t(c)];
    GmmFitOptions o = options.em;
    const int wanted = kind == 0 ? (p.joint_ ? options.joint_classification_components
                                             : options.classification_components)
                                 : options.regression_components;
    const int cap =
        std::max(1, int(std::floor(double(x.cols()) / options.min_points_per_component)));
    o.num_components = std::min(wanted, cap);
    o.seed = RandomStream(options.em.seed, std::uint64_t(c), std::uint64_t(kind)).next_u64();
    if (kind == 0) {
      fits[size_t(job)] = fit_gaussian_mixture(x, o);
    } else {
      fits[size_t(job)] = fit_gaussian_mixture(x.topRows(dim_active), o);
    }
  });

  p.usable_ = true;
  p.message_.clear();
  const Matrix times = Eigen::RowVectorXd::LinSpaced(np, 0.0, double(np - 1));
  for (int c = 0; c < num_classes; ++c) {
    const GmmFitResult& fc = fits[size_t(2 * c)];
    const GmmFitResult& fr = fits[size_t(2 * c + 1)];
    GmmGmrClassReport rep;
    rep.label = p.labels_[size_t(c)];
    rep.motions = int(members[rep.label].size());
    rep.classification_status = fc.status;
    rep.regression_status = fr.status;
    rep.classification_components = int(fc.mixture.num_components());
    rep.regression_components = int(fr.mixture.num_components());
    rep.classification_iterations = fc.iterations;
    rep.regression_iterations = fr.iterations;
    rep.message = "classification: " + fc.message + "; regression: " + fr.message;
    ClassModel model;
    if (fc.usable() && fr.usable()) {
      model.classification = fc.mixture;
      model.regression = fr.mixture;
      model.mean = gaussian_mixture_regression(fr.mixture, times).means;
    } else {
      p.usable_ = false;
      if (!p.message_.empty()) p.message_ += "; ";
      p.message_ += "class " + std::to_string(rep.label) + ": " + rep.message;
    }
    p.reports_.push_back(std::move(rep));
    p.models_.push_back(std::move(model));
  }
  if (p.usable_) p.message_ = "ok";
  return p;
}

int GmmGmrModel::class_index(int label) const {
  const auto it = std::lower_bound(labels_.begin(), labels_.end(), label);
  check_input(it != labels_.end() && *it == label, "GmmGmrModel: label: found ", label,
              ", expected one of the fitted classes");
  return int(it - labels_.begin());
}

int GmmGmrModel::prefix_points(double fraction) const {
  const int count = int(std::ceil(fraction * double(num_points_) - 1e-9));
  return std::clamp(count, 1, num_points_);
}

Vector GmmGmrModel::class_log_likelihoods(const Recording& observed,
                                          const Recording* partner,
                                          double fraction) const {
  check_input(std::isfinite(fraction) && fraction > 0.0 && fraction <= 1.0,
              "GmmGmrModel: fraction: found ", fraction, ", expected in (0, 1]");
  check_input(!joint_ || partner != nullptr,
              "GmmGmrModel: partner: found none, expected the partner's recording (the "
              "predictor was fitted with partners)");
  const int count = prefix_points(fraction);
  const Matrix active = gmm_gmr_points(observed, num_points_).leftCols(count);
  if (!joint_) return class_log_likelihoods(active, nullptr);
  const Matrix other = gmm_gmr_points(*partner, num_points_).leftCols(count);
  return class_log_likelihoods(active, &other);
}

Vector GmmGmrModel::class_log_likelihoods(const Matrix& active, const Matrix* partner) const {
  check_argument(usable_, "GmmGmrModel: not usable: ", message_);
  check_input(!joint_ || partner != nullptr,
              "GmmGmrModel: partner: found none, expected the partner's motion (the predictor "
              "was fitted with partners)");
  const Index count = active.cols();
  Matrix x(active.rows() + (joint_ ? kGmmGmrDofs : 0), count);
  x.topRows(active.rows()) = active;
  if (joint_) {
    check_argument(partner->cols() == count, "GmmGmrModel: partner has ", partner->cols(),
                   " points, expected ", count);
    x.bottomRows(kGmmGmrDofs) = partner->bottomRows(kGmmGmrDofs);
  }
  Vector out(Index(models_.size()));
  for (size_t c = 0; c < models_.size(); ++c)
    out[Index(c)] = models_[c].classification.log_densities(x).sum();
  return out;
}

int GmmGmrModel::classify(const Recording& observed,
                          const Recording* partner,
                          double fraction) const {
  Index best;
  class_log_likelihoods(observed, partner, fraction).maxCoeff(&best);
  return labels_[size_t(best)];
}

const Matrix& GmmGmrModel::class_mean(int label) const {
  check_argument(usable_, "GmmGmrModel: not usable: ", message_);
  return models_[size_t(class_index(label))].mean;
}

Trajectory GmmGmrModel::predict(const Recording& observed,
                                const Recording* partner,
                                double fraction,
                                int num_waypoints,
                                int* recognised_class) const {
  check_input(num_waypoints >= 2, "GmmGmrModel::predict: num_waypoints: found ", num_waypoints,
              ", expected >= 2");
  check_input(observed.num_frames() >= 2, "GmmGmrModel::predict: ", observed.path, ": found ",
              observed.num_frames(), " frames, expected at least 2");
  const int label = classify(observed, partner, fraction);
  if (recognised_class) *recognised_class = label;
  return mean_motion(label, observed.positions.col(0), observed.duration(), num_waypoints);
}

Trajectory GmmGmrModel::mean_motion(int label,
                                    const Configuration& start,
                                    double duration,
                                    int num_waypoints) const {
  check_input(num_waypoints >= 2, "GmmGmrModel::mean_motion: num_waypoints: found ", num_waypoints,
              ", expected >= 2");
  const Matrix& mean = class_mean(label);
  const auto& dofs = gmm_gmr_dofs();

  // Regressed values (absolute) at waypoint time index u_j = (np − 1)·j/(N − 1), linear.
  Matrix reg(kGmmGmrDofs, num_waypoints);
  for (int j = 0; j < num_waypoints; ++j) {
    const double u = double(num_points_ - 1) * double(j) / double(num_waypoints - 1);
    const int i0 = std::min(int(std::floor(u)), num_points_ - 2);
    const double a = u - double(i0);
    reg.col(j) = (1.0 - a) * mean.col(i0) + a * mean.col(i0 + 1);
  }
  for (int r = 0; r < 3; ++r) reg.row(r).array() += start[dofs[size_t(r)]];

  Vector offset(kGmmGmrDofs);
  for (int r = 0; r < kGmmGmrDofs; ++r) offset[r] = start[dofs[size_t(r)]] - reg(r, 0);

  Trajectory traj;
  traj.positions = start.replicate(1, num_waypoints);
  traj.dt = duration / double(num_waypoints - 1);
  for (int j = 0; j < num_waypoints; ++j) {
    const double keep = 1.0 - gmm_gmr_blend(double(j) / double(num_waypoints - 1));
    for (int r = 0; r < kGmmGmrDofs; ++r)
      traj.positions(dofs[size_t(r)], j) = reg(r, j) + keep * offset[r];
  }
  return traj;
}

Matrix gmm_gmr_prefix_points(const Motion& observed, double duration, int num_points) {
  check_input(observed.num_frames() >= 1,
              "GMM-GMR: no observed frame, expected the observed "
              "prefix of the reach");
  check_input(std::isfinite(duration) && duration > 0, "GMM-GMR: duration ", duration,
              " s, expected a positive number");
  check_argument(num_points >= 2, "gmm_gmr_prefix_points: num_points = ", num_points);
  const double dt = duration / double(num_points - 1);
  const double seen = observed.duration() + 1e-9 * duration;
  std::vector<double> times;
  for (int t = 0; t < num_points && (t == 0 || double(t) * dt <= seen); ++t) {
    times.push_back(double(t) * dt);
  }
  if (int(times.size()) == num_points) times.back() = duration;
  const Matrix q = interpolate(observed, times);
  Matrix out(1 + kGmmGmrDofs, q.cols());
  for (Index t = 0; t < q.cols(); ++t) out(0, t) = double(t);
  const auto& dofs = gmm_gmr_dofs();
  for (int r = 0; r < kGmmGmrDofs; ++r) out.row(1 + r) = q.row(dofs[size_t(r)]);
  out.middleRows(1, 3).colwise() -= Vector(out.block(1, 0, 3, 1));
  return out;
}

GmmGmrPredictor::GmmGmrPredictor(std::string name,
                                 const HumanModel& human,
                                 std::shared_ptr<const GmmGmrModel> model,
                                 double fraction)
    : name_(std::move(name)), human_(&human), model_(std::move(model)), fraction_(fraction) {
  check_argument(model_ != nullptr && model_->usable(), "GmmGmrPredictor: the model is not usable");
  check_option(std::isfinite(fraction) && fraction > 0 && fraction <= 1, name_,
               ": observed fraction ", fraction, ", expected in (0, 1]");
}

Prediction GmmGmrPredictor::predict(const PredictionRequest& request) const {
  const auto started = std::chrono::steady_clock::now();
  const int np = model_->num_points();
  const Matrix active = gmm_gmr_prefix_points(request.observed, request.duration, np);
  int label = 0;
  Index best = 0;
  if (model_->joint()) {
    check_input(request.observed_partner.num_frames() > 0, name_, ": ", request.name,
                ": no observed partner frames, expected the partner's motion (joint variant)");
    const Matrix partner = gmm_gmr_prefix_points(request.observed_partner, request.duration, np);
    check_input(partner.cols() == active.cols(), name_, ": ", request.name,
                ": the partner's observation covers ", partner.cols(), " points, expected ",
                active.cols(), " as the active person's");
    model_->class_log_likelihoods(active, &partner).maxCoeff(&best);
  } else {
    model_->class_log_likelihoods(active, nullptr).maxCoeff(&best);
  }
  label = model_->labels()[size_t(best)];
  Prediction p;
  p.trajectory = model_->mean_motion(label, request.start, request.duration, request.num_waypoints);
  p.recognised = label;
  p.goal_error = final_goal_error(*human_, p.trajectory, request.goal);
  p.message = "class " + std::to_string(label) + " from " + std::to_string(active.cols()) +
              " observed points";
  p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return p;
}

namespace {

// The percentage P of "<prefix>P" (an integer in [1, 100]), or −1.
int method_percent(const std::string& method, const std::string& prefix) {
  if (method.rfind(prefix, 0) != 0) return -1;
  const std::string digits = method.substr(prefix.size());
  if (digits.empty() || digits.size() > 3) return -1;
  for (const char c : digits) {
    if (c < '0' || c > '9') return -1;
  }
  const int p = std::stoi(digits);
  return p >= 1 && p <= 100 ? p : -1;
}

}  // namespace

PredictorEntry gmm_gmr_entry(bool joint) {
  PredictorEntry e;
  const std::string prefix = joint ? "gmm-gmr-joint-" : "gmm-gmr-";
  e.name = prefix + "P";
  e.help = joint ? "GMM-GMR classifying both persons' first P % of the reach"
                 : "GMM-GMR classifying the first P % of the reach, then its class's mean motion";
  e.matches = [prefix](const std::string& method) { return method_percent(method, prefix) > 0; };
  e.make = [prefix, joint](const std::string& method, bool, const PredictorContext& context,
                           std::string* why) -> std::unique_ptr<Predictor> {
    if (context.scene == nullptr || context.scene->empty()) {
      *why = "no scene (the goal classes of GMM-GMR are the scene's boxes)";
      return nullptr;
    }
    if (context.training == nullptr || context.training->empty()) {
      *why = "no training motions";
      return nullptr;
    }
    const auto model = context.shared<GmmGmrModel>(prefix, [&] {
      std::vector<Recording> actives, partners;
      std::vector<int> labels;
      for (const auto& pair : *context.training) {
        actives.push_back(pair.active);
        partners.push_back(pair.partner);
        labels.push_back(goal_class(*context.model, *context.scene, pair.active));
      }
      GmmGmrOptions options;
      options.threads = context.threads;
      return std::make_shared<const GmmGmrModel>(
          GmmGmrModel::fit(actives, joint ? &partners : nullptr, labels, options));
    });
    if (!model->usable()) {
      *why = "not usable: " + model->message();
      return nullptr;
    }
    return std::make_unique<GmmGmrPredictor>(method, *context.model, model,
                                             method_percent(method, prefix) / 100.0);
  };
  return e;
}

}  // namespace reachcast
