#include "reachcast/learning/objective.hpp"

#include <algorithm>
#include <cmath>

#include "reachcast/core/error.hpp"

namespace reachcast {

void FeatureData::add(const Eigen::Ref<const Vector>& demonstration,
                      const Eigen::Ref<const Matrix>& samples,
                      int group) {
  if (phi.size() == 0 && offsets.size() == 1) phi.resize(demonstration.size(), 0);
  check_argument(
      demonstration.size() == phi.rows() && (samples.cols() == 0 || samples.rows() == phi.rows()),
      "FeatureData::add: demonstration has ", demonstration.size(), " features and samples ",
      samples.rows(), " rows (expected ", phi.rows(), ")");
  check_argument(groups.size() == offsets.size() - 1,
                 "FeatureData::add: groups must be set for every demonstration or none");
  const Index start = phi.cols();
  phi.conservativeResize(Eigen::NoChange, start + 1 + samples.cols());
  phi.col(start) = demonstration;
  if (samples.cols() > 0) phi.middleCols(start + 1, samples.cols()) = samples;
  offsets.push_back(phi.cols());
  groups.push_back(group);
}

FeatureData FeatureData::subset(const std::vector<int>& demos) const {
  FeatureData out;
  out.names = names;
  Index columns = 0;
  for (int d : demos) {
    check_argument(d >= 0 && d < num_demonstrations(), "FeatureData::subset: demonstration ", d,
                   " out of range [0, ", num_demonstrations(), ")");
    columns += offsets[d + 1] - offsets[d];
  }
  out.phi.resize(phi.rows(), columns);
  Index at = 0;
  for (int d : demos) {
    const Index n = offsets[d + 1] - offsets[d];
    out.phi.middleCols(at, n) = phi.middleCols(offsets[d], n);
    at += n;
    out.offsets.push_back(at);
    out.groups.push_back(group(d));
  }
  return out;
}

void FeatureData::validate() const {
  check_input(!offsets.empty() && offsets.front() == 0 && offsets.back() == phi.cols(),
              "FeatureData.offsets: found ", offsets.size(), " offsets ending at ",
              offsets.empty() ? Index(-1) : offsets.back(), " (expected 0, …, ", phi.cols(), ")");
  for (std::size_t d = 1; d < offsets.size(); ++d) {
    check_input(offsets[d] > offsets[d - 1], "FeatureData.offsets[", d, "]: found ", offsets[d],
                " after ", offsets[d - 1],
                " (expected strictly increasing: each demonstration has its own column)");
  }
  check_input(names.size() == std::size_t(phi.rows()), "FeatureData.names: found ", names.size(),
              " names (expected one per feature row, ", phi.rows(), ")");
  check_input(groups.empty() || groups.size() == offsets.size() - 1, "FeatureData.groups: found ",
              groups.size(), " groups (expected 0 or one per demonstration, ", offsets.size() - 1,
              ")");
  for (int d = 0; d < num_demonstrations(); ++d) {
    for (Index c = offsets[d]; c < offsets[d + 1]; ++c) {
      for (Index k = 0; k < phi.rows(); ++k) {
        check_input(std::isfinite(phi(k, c)), "FeatureData.phi: demonstration ", d,
                    (c == offsets[d] ? " itself" : " sample "),
                    (c == offsets[d] ? Index(0) : c - offsets[d] - 1), ", feature ", names[k],
                    ": found ", phi(k, c), " (expected a finite number)");
      }
    }
  }
}

IocObjective::IocObjective(
    Objective kind, Matrix differences, std::vector<Index> offsets, Vector base, double regularizer)
    : kind_(kind),
      differences_(std::move(differences)),
      offsets_(std::move(offsets)),
      base_(std::move(base)),
      regularizer_(regularizer) {
  check_argument(!offsets_.empty() && offsets_.front() == 0 &&
                     offsets_.back() == differences_.cols() &&
                     std::is_sorted(offsets_.begin(), offsets_.end()),
                 "IocObjective: offsets must increase from 0 to the number of columns (",
                 differences_.cols(), ")");
  check_argument(base_.size() == 0 || base_.size() == differences_.cols(),
                 "IocObjective: base has ", base_.size(), " entries (expected 0 or ",
                 differences_.cols(), ")");
  check_argument(std::isfinite(regularizer_) && regularizer_ >= 0,
                 "IocObjective: regularizer = ", regularizer_, ": must be finite and ≥ 0");
}

IocObjective IocObjective::from_data(Objective kind,
                                     const FeatureData& data,
                                     const std::vector<int>& learned,
                                     const Vector& scale,
                                     const Vector& fixed,
                                     double regularizer) {
  check_argument(scale.size() == Index(learned.size()), "IocObjective::from_data: ", scale.size(),
                 " scales for ", learned.size(), " learned features");
  check_argument(fixed.size() == 0 || fixed.size() == data.phi.rows(),
                 "IocObjective::from_data: fixed has ", fixed.size(), " entries (expected 0 or ",
                 data.phi.rows(), ")");
  const int num_demos = data.num_demonstrations();
  Matrix differences(Index(learned.size()), data.total_samples());
  Vector base = fixed.size() > 0 ? Vector(data.total_samples()) : Vector();
  std::vector<Index> offsets{0};
  Index at = 0;
  for (int d = 0; d < num_demos; ++d) {
    const Index n = data.num_samples(d);
    const auto demo = data.demonstration(d);
    for (Index s = 0; s < n; ++s) {
      const auto sample = data.phi.col(data.offsets[d] + 1 + s);
      for (std::size_t k = 0; k < learned.size(); ++k) {
        differences(Index(k), at + s) = scale[Index(k)] * (sample[learned[k]] - demo[learned[k]]);
      }
      if (base.size() > 0) base[at + s] = fixed.dot(sample - demo);
    }
    at += n;
    offsets.push_back(at);
  }
  return IocObjective(kind, std::move(differences), std::move(offsets), std::move(base),
                      regularizer);
}

double IocObjective::loss(const Vector& w, Vector* gradient, bool* overflow) const {
  check_argument(w.size() == dimension(), "IocObjective::loss: w has ", w.size(),
                 " entries (expected ", dimension(), ")");
  if (overflow) *overflow = false;
  // a = −(w·ΔΦ + b): the log-weight of each sample relative to its demonstration.
  Vector a = -(differences_.transpose() * w);
  if (base_.size() > 0) a -= base_;
  // coefficient of each sample in the gradient: ∂L/∂w = −ΔΦ · coeff
  Vector coeff(a.size());
  double total = 0.0;
  const int num_demos = num_demonstrations();
  if (kind_ == Objective::paper) {
    for (int d = 0; d < num_demos; ++d) {
      const Index begin = offsets_[d], n = offsets_[d + 1] - begin;
      if (n == 0) continue;
      const auto seg = a.segment(begin, n);
      // log(e^0 + Σ e^{a_s}) with the largest term factored out.
      const double m = std::max(0.0, seg.maxCoeff());
      const double sum = std::exp(-m) + (seg.array() - m).exp().sum();
      const double lse = m + std::log(sum);
      total += lse;
      coeff.segment(begin, n) = (seg.array() - lse).exp().matrix();
    }
  } else {
    bool clamped = false;
    for (Index c = 0; c < a.size(); ++c) {
      double e = a[c];
      if (e > kMaxExponent) {
        e = kMaxExponent;
        clamped = true;
      }
      coeff[c] = std::exp(e);
      total += coeff[c];
    }
    if (overflow) *overflow = clamped;
  }
  if (gradient) *gradient = -(differences_ * coeff);
  return total;
}

double IocObjective::value(const Vector& w, Vector* gradient, bool* overflow) const {
  double f = loss(w, gradient, overflow);
  if (regularizer_ > 0) {
    f += regularizer_ * w.lpNorm<1>();
    if (gradient) *gradient += regularizer_ * w.cwiseSign();
  }
  return f;
}

Vector IocObjective::demonstration_losses(const Vector& w) const {
  Vector out = Vector::Zero(num_demonstrations());
  Vector a = -(differences_.transpose() * w);
  if (base_.size() > 0) a -= base_;
  for (int d = 0; d < num_demonstrations(); ++d) {
    const Index begin = offsets_[d], n = offsets_[d + 1] - begin;
    if (n == 0) continue;
    const auto seg = a.segment(begin, n);
    if (kind_ == Objective::paper) {
      const double m = std::max(0.0, seg.maxCoeff());
      out[d] = m + std::log(std::exp(-m) + (seg.array() - m).exp().sum());
    } else {
      out[d] = seg.array().min(kMaxExponent).exp().sum();
    }
  }
  return out;
}

Vector paper_demonstration_losses(const FeatureData& data, const Vector& effective_weights) {
  check_argument(effective_weights.size() == data.phi.rows(),
                 "paper_demonstration_losses: ", effective_weights.size(), " weights for ",
                 data.phi.rows(), " features");
  Vector out = Vector::Zero(data.num_demonstrations());
  for (int d = 0; d < data.num_demonstrations(); ++d) {
    const Index n = data.num_samples(d);
    if (n == 0) continue;
    const double demo_cost = effective_weights.dot(data.demonstration(d));
    const Vector a = -((data.samples(d).transpose() * effective_weights).array() - demo_cost);
    const double m = std::max(0.0, a.maxCoeff());
    out[d] = m + std::log(std::exp(-m) + (a.array() - m).exp().sum());
  }
  return out;
}

}  // namespace reachcast
