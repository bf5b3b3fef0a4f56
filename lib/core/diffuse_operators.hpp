// The diffuse (GMLS) operator coefficients of plain MLS at one point,
//   c_j^(k)(x) = φ_j P(z_j)ᵀ M⁻¹ D^k P,  k = 0..D,
// one point evaluator per order (EvalOptions::diffuse = k changes only the
// right-hand side, right_hand_side.hpp), all set up once and reinit at the
// same x. The one loop over the orders that eval, golden, Python and the
// `diffuse-consistency` check go through.
#pragma once

#include "core/evaluation_convert.hpp"
#include "core/evaluator.hpp"

#include <string>
#include <vector>

namespace enrich::core {

template <class S>
class DiffuseOperators {
 public:
  /// Orders 0..D; none for D < 0. BadInput from the evaluators outside the
  /// limits (enriched mode, D > m: BatchEvaluatorOf::check_limits).
  DiffuseOperators(const Problem<S>& pb, int D, UpdateFlags flags = update_default) {
    for (int k = 0; k <= D; ++k) {
      EvalOptions options;
      options.diffuse = k;
      orders_.emplace_back(pb, 0, flags, options);
    }
  }
  /// c^(k) at x for every order (N(j, 0) of entry k), each checked finite.
  const std::vector<PointEvaluation<S>>& reinit(const S& x, const std::string& x_text) {
    values_.clear();
    for (auto& op : orders_) {
      values_.push_back(op.reinit(x, x_text));
      require_finite(values_.back(), ScalarTraits<S>::name(), x_text);
    }
    return values_;
  }
  int orders() const { return static_cast<int>(orders_.size()); }
  /// The evaluator of order k at the last point (its problem() for allowances).
  const Evaluator<S>& order(int k) const { return orders_[static_cast<std::size_t>(k)]; }

 private:
  std::vector<Evaluator<S>> orders_;
  std::vector<PointEvaluation<S>> values_;
};

}  // namespace enrich::core
