#pragma once
/// The IOC objectives of Goalset-PIIRL: how well a weight vector w ranks each demonstration ξ_d
/// below (cheaper than) the trajectories sampled around it.
///
/// With cost C(ξ) = w·Φ(ξ) and ΔΦ_{d,s} = Φ_{d,s} − Φ_d (sample minus demonstration):
///  - paper (T-RO 2016, eq. "loss", with the demonstration included in the partition so that
///    L ≥ 0 and the loss of a demonstration is 0 only when every sample is infinitely worse):
///      L(w) = −Σ_d log( e^{−w·Φ_d} / (e^{−w·Φ_d} + Σ_s e^{−w·Φ_{d,s}}) )
///           =  Σ_d log( 1 + Σ_s e^{−w·ΔΦ_{d,s}} ),
///      ∂L/∂w = Σ_d (Φ_d − E_p[Φ]) = −Σ_d Σ_s p_{d,s} ΔΦ_{d,s},
///    p_d the softmax of −w·Φ over {demonstration, samples}; evaluated with log-sum-exp, finite
///    for any finite w;
///  - original (what the authors' MATLAB code minimised with CMA-ES, reference §4.5):
///      L(w) = Σ_d Σ_s e^{−w·ΔΦ_{d,s}},   ∂L/∂w = −Σ_d Σ_s e^{−w·ΔΦ_{d,s}} ΔΦ_{d,s};
///    exponents above kMaxExponent are clamped (the value and gradient are then those of the
///    clamped function) and the evaluation reports an overflow;
///  - both plus θ‖w‖₁ (θ = regulariser), which is θ·Σ_k w_k for w ≥ 0 and smooth there.
///
/// Only differences ΔΦ enter, so a constant offset of a feature changes nothing.

#include <string>
#include <vector>

#include "reachcast/core/enum_names.hpp"
#include "reachcast/core/types.hpp"

namespace reachcast {

/// Which IOC loss to minimise.
enum class Objective {
  paper,    ///< negative log-likelihood (T-RO 2016)
  original  ///< Σ exp(−Δcost) of the authors' MATLAB code
};

template <>
struct EnumNames<Objective> {
  static constexpr std::array<std::pair<Objective, std::string_view>, 2> values{
      {{Objective::paper, "paper"}, {Objective::original, "original"}}};
};

/// Largest exponent of the original objective before clamping: e^600 ≈ 4e260, so sums over
/// millions of samples stay finite.
inline constexpr double kMaxExponent = 600.0;

/// Raw features of demonstrations and of their samples: one F × (D + Σ_d S_d) matrix, demo d
/// owning columns [offsets[d], offsets[d + 1]): first its demonstration, then its S_d samples.
struct FeatureData {
  std::vector<std::string> names;  ///< F feature names (rows of phi)
  Matrix phi;                      ///< F × columns
  std::vector<Index> offsets{0};   ///< D + 1 column offsets
  /// Group of each demonstration (the recording it comes from), for cross-validation folds;
  /// empty = every demonstration its own group.
  std::vector<int> groups;

  int num_features() const { return int(phi.rows()); }
  int num_demonstrations() const { return int(offsets.size()) - 1; }
  Index num_samples(int d) const { return offsets[d + 1] - offsets[d] - 1; }
  Index total_samples() const { return phi.cols() - num_demonstrations(); }
  int group(int d) const { return groups.empty() ? d : groups[d]; }
  auto demonstration(int d) const { return phi.col(offsets[d]); }
  auto samples(int d) const { return phi.middleCols(offsets[d] + 1, num_samples(d)); }

  /// Appends a demonstration (F) and its samples (F × S, S ≥ 0); the first call fixes F.
  /// @throws std::invalid_argument if the sizes do not match.
  void add(const Eigen::Ref<const Vector>& demonstration,
           const Eigen::Ref<const Matrix>& samples,
           int group);
  /// The demonstrations `demos` (indices, in that order) with their samples and groups.
  FeatureData subset(const std::vector<int>& demos) const;
  /// @throws InputError naming the field: offsets not increasing from 0 to phi.cols(), names or
  /// groups of the wrong size, a non-finite value (naming demonstration and column).
  void validate() const;
};

/// The objective on prepared data: ΔΦ of the learned features, already normalised, and an
/// optional per-sample constant (the cost difference of the features that are not learned).
class IocObjective {
 public:
  /// @param differences L × columns, ΔΦ_{d,s} of demo d in columns [offsets[d], offsets[d+1]).
  /// @param offsets D + 1 increasing offsets from 0 to differences.cols() (a demo may have 0).
  /// @param base per-column constant b_{d,s} added to w·ΔΦ_{d,s} (empty = 0).
  /// @param regularizer θ ≥ 0.
  /// @throws std::invalid_argument for inconsistent sizes or a negative θ.
  IocObjective(Objective kind,
               Matrix differences,
               std::vector<Index> offsets,
               Vector base = {},
               double regularizer = 0.0);

  /// Prepares the objective from raw data: rows `learned` of data.phi, multiplied by `scale`
  /// (one per learned row), and b = Σ_k fixed_k · ΔΦ_k over all rows (`fixed` has F entries,
  /// zero for learned rows, or is empty).
  static IocObjective from_data(Objective kind,
                                const FeatureData& data,
                                const std::vector<int>& learned,
                                const Vector& scale,
                                const Vector& fixed,
                                double regularizer);

  Objective kind() const { return kind_; }
  int dimension() const { return int(differences_.rows()); }
  int num_demonstrations() const { return int(offsets_.size()) - 1; }
  Index num_samples() const { return differences_.cols(); }
  double regularizer() const { return regularizer_; }

  /// L(w) without the regulariser; `gradient` (optional) receives ∂L/∂w; `overflow` (optional)
  /// is set if an exponent of the original objective was clamped.
  double loss(const Vector& w, Vector* gradient = nullptr, bool* overflow = nullptr) const;
  /// L(w) + θ‖w‖₁; the gradient adds θ·sign(w_k) (0 at w_k = 0: use w ≥ 0 bounds or OWL-QN).
  double value(const Vector& w, Vector* gradient = nullptr, bool* overflow = nullptr) const;
  /// Loss of each demonstration (D entries; 0 for a demonstration without samples).
  Vector demonstration_losses(const Vector& w) const;

 private:
  Objective kind_;
  Matrix differences_;
  std::vector<Index> offsets_;
  Vector base_;
  double regularizer_;
};

/// Paper loss of every demonstration of raw data under effective weights (F, acting on raw Φ):
/// log(1 + Σ_s e^{−w·ΔΦ_{d,s}}), 0 for a demonstration without samples. This is the
/// cross-validation criterion.
Vector paper_demonstration_losses(const FeatureData& data, const Vector& effective_weights);

}  // namespace reachcast
