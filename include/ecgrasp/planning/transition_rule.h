#pragma once

#include <string>

#include "ecgrasp/core/wrench.h"
#include "ecgrasp/ece/ece.h"

namespace ecgrasp::planning {

/// The five terms of the paper's sequencing operator X_i ↦ X_j (Section III).
struct TransitionTerms {
  bool obb_overlap = false;          ///< obb_i ∩ obb_j ≠ ∅
  bool orientation_overlap = false;  ///< R_i ∩ R_j ≠ ∅
  bool wrench_changes = false;       ///< w_j − w_i ≠ 0
  bool modes_shared = false;         ///< C_i ∩ C_j ≠ ∅
  bool not_retraction = false;       ///< C_j \ C_i ≠ {away}

  bool holds() const {
    return obb_overlap && orientation_overlap && wrench_changes && modes_shared && not_retraction;
  }
  /// The failing terms, comma-separated ("" when the transition holds), e.g.
  /// "obb_i ∩ obb_j = ∅, w_j − w_i = 0".
  std::string DescribeFailures() const;
};

/// X_i ↦ X_j iff obb_i ∩ obb_j ≠ ∅ ∧ R_i ∩ R_j ≠ ∅ ∧ (w_j − w_i) ≠ 0 ∧ C_i ∩ C_j ≠ ∅ ∧
/// C_j \ C_i ≠ {away}, all five terms, exactly as the paper writes them. The last term makes
/// the operator asymmetric: a retraction (caged → away) is never an edge, so every plan runs
/// away → caged → grasped.
class TransitionRule {
 public:
  struct Options {
    /// Tolerance for w_j − w_i ≠ 0 (N and N·m per component).
    double wrench_tolerance = core::kWrenchTolerance;
  };

  TransitionRule() = default;
  explicit TransitionRule(const Options& options) : options_(options) {}

  const Options& options() const { return options_; }

  /// True iff from ↦ to. Evaluates the cheap terms first and stops at the first failure.
  bool Holds(const ece::Ece& from, const ece::Ece& to) const;

  /// All five terms, each evaluated (for --explain).
  TransitionTerms Explain(const ece::Ece& from, const ece::Ece& to) const;

  /// The two mode terms alone, C_i ∩ C_j ≠ ∅ ∧ C_j \ C_i ≠ {away}.
  static bool ModesAllow(core::ContactModes from, core::ContactModes to);

 private:
  Options options_;
};

}  // namespace ecgrasp::planning
