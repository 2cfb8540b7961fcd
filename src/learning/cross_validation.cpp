#include "reachcast/learning/cross_validation.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "reachcast/core/error.hpp"
#include "reachcast/core/parallel.hpp"

namespace reachcast {

const OptionTable<CrossValidationOptions>& CrossValidationOptions::fields() {
  static const OptionTable<CrossValidationOptions> table = [] {
    using S = CrossValidationOptions;
    OptionTable<S> t;
    t.field("regularizers", &S::regularizers, "candidate regularisers theta")
        .field("folds", &S::folds, "folds (whole recordings held out)")
        .nested("ioc", &S::ioc)
        .field("threads", &S::threads, "parallel jobs (0 = all cores)");
    return t;
  }();
  return table;
}

void CrossValidationOptions::validate() const {
  check_option(!regularizers.empty(),
               "CrossValidationOptions::regularizers: empty (expected at least one value)");
  for (double r : regularizers) {
    check_option(std::isfinite(r) && r >= 0, "CrossValidationOptions::regularizers: found ", r,
                 " (expected finite values ≥ 0)");
  }
  check_option(folds >= 2, "CrossValidationOptions::folds = ", folds, ": must be ≥ 2");
  check_option(threads >= 0 && threads <= kMaxThreads,
               "CrossValidationOptions::threads = ", threads, ": must be in [0, ", kMaxThreads,
               "]");
  ioc.validate();
}

const char* to_string(CrossValidationResult::Status status) {
  switch (status) {
    case CrossValidationResult::Status::ok:
      return "ok";
    case CrossValidationResult::Status::too_few_groups:
      return "too_few_groups";
  }
  return "unknown";
}

std::string CrossValidationResult::brief_report() const {
  std::ostringstream out;
  out.precision(6);
  out << "cross-validation: " << to_string(status) << ", " << folds << " folds";
  if (best_index >= 0) out << ", best regulariser " << best_regularizer;
  out << "; curve:";
  for (const auto& p : curve) {
    out << " " << p.regularizer << "→" << p.mean_loss;
    if (p.unusable_folds > 0) out << " (" << p.unusable_folds << " unusable folds)";
  }
  if (!message.empty()) out << " — " << message;
  return out.str();
}

std::vector<int> cross_validation_folds(const FeatureData& data, int folds) {
  check_argument(folds >= 1, "cross_validation_folds: folds = ", folds, ": must be ≥ 1");
  std::map<int, int> rank;
  for (int d = 0; d < data.num_demonstrations(); ++d) rank.emplace(data.group(d), 0);
  int r = 0;
  for (auto& [group, value] : rank) value = r++;
  const int k = std::min<int>(folds, std::max<int>(1, int(rank.size())));
  std::vector<int> out(data.num_demonstrations());
  for (int d = 0; d < data.num_demonstrations(); ++d) out[d] = rank[data.group(d)] % k;
  return out;
}

CrossValidationResult cross_validate(const FeatureData& data,
                                     const CrossValidationOptions& options) {
  options.validate();
  data.validate();
  CrossValidationResult result;
  for (double r : options.regularizers) {
    CrossValidationPoint p;
    p.regularizer = r;
    result.curve.push_back(p);
  }

  // Only groups with samples can be held out meaningfully.
  std::vector<int> usable;
  for (int d = 0; d < data.num_demonstrations(); ++d) {
    if (data.num_samples(d) > 0) usable.push_back(d);
  }
  const FeatureData pool = data.subset(usable);
  const std::vector<int> fold_of = cross_validation_folds(pool, options.folds);
  const int k = fold_of.empty() ? 0 : *std::max_element(fold_of.begin(), fold_of.end()) + 1;
  result.folds = k;
  if (k < 2) {
    result.status = CrossValidationResult::Status::too_few_groups;
    result.message = "fewer than 2 groups of demonstrations with samples";
    return result;
  }

  std::vector<FeatureData> train(k), test(k);
  for (int f = 0; f < k; ++f) {
    std::vector<int> in, out;
    for (int d = 0; d < pool.num_demonstrations(); ++d) (fold_of[d] == f ? out : in).push_back(d);
    train[f] = pool.subset(in);
    test[f] = pool.subset(out);
  }

  const int num_reg = int(options.regularizers.size());
  std::vector<double> fold_total(std::size_t(num_reg) * k, 0.0);
  std::vector<IocResult::Status> fold_status(std::size_t(num_reg) * k);
  parallel_for(num_reg * k, options.threads, [&](int job, int) {
    const int r = job / k, f = job % k;
    IocOptions ioc = options.ioc;
    ioc.regularizer = options.regularizers[r];
    const IocResult learned = learn_weights(train[f], ioc);
    fold_status[job] = learned.status;
    fold_total[job] = paper_demonstration_losses(test[f], learned.effective_weights()).sum();
  });

  for (int r = 0; r < num_reg; ++r) {
    CrossValidationPoint& p = result.curve[r];
    double total = 0.0;
    for (int f = 0; f < k; ++f) {
      const std::size_t job = std::size_t(r) * k + f;
      total += fold_total[job];
      p.fold_losses.push_back(fold_total[job] / test[f].num_demonstrations());
      p.fold_status.push_back(fold_status[job]);
      const bool ok = fold_status[job] == IocResult::Status::converged ||
                      fold_status[job] == IocResult::Status::iteration_limit;
      if (!ok) ++p.unusable_folds;
    }
    p.mean_loss = total / pool.num_demonstrations();
  }

  double best = result.curve[0].mean_loss;
  for (const auto& p : result.curve) best = std::min(best, p.mean_loss);
  const double tie = best + 1e-9 * std::max(1.0, std::abs(best));
  for (int r = 0; r < num_reg; ++r) {
    const auto& p = result.curve[r];
    if (p.mean_loss <= tie && (result.best_index < 0 || p.regularizer > result.best_regularizer)) {
      result.best_index = r;
      result.best_regularizer = p.regularizer;
    }
  }
  result.status = CrossValidationResult::Status::ok;
  return result;
}

}  // namespace reachcast
