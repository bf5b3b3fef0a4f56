// Check `identity-3.9`: Σ_{ℓ=k}^{r} (−1)^ℓ C(r,ℓ) ℓ!/(ℓ−k)! = 0 for 0 ≤ k < r ≤ R,
// and (−1)^r r! for k = r (Remark 3.2). Proved in exact integers whatever the
// engine; a floating engine also evaluates the sums in its own arithmetic and
// reports the error relative to the largest term (terms that overflow its
// range are skipped and counted).
#pragma once

#include "checks/context.hpp"
#include "core/lemmas.hpp"
#include "core/roundoff.hpp"

namespace enrich {

template <class S>
CheckResult check_identity39(const CheckContext<S>& ctx) {
  using std::abs;
  CheckResult out = ctx.start("identity-3.9");
  const int R = ctx.scene.R;
  long exact_failures = 0, overflowed = 0, float_failures = 0;
  double worst_relative = 0;
  std::string worst;
  Integer fact(1);
  for (int r = 0; r <= R; ++r) {
    if (r > 0) fact *= r;
    for (int k = 0; k <= r; ++k) {
      ++out.values;
      const auto exact = identity39_exact(r, k);
      const Integer expected = k < r ? Integer(0) : (r % 2 == 0 ? fact : Integer(-fact));
      if (exact.value != expected) {
        ++exact_failures;
        out.worst_at = at_rk(r, k);
      }
      if constexpr (!is_exact_v<S>) {
        const auto [sum, sum_abs] = identity39_float<S>(r, k);
        if (!ScalarTraits<S>::is_finite(sum) || !ScalarTraits<S>::is_finite(sum_abs)) {
          ++overflowed;
          continue;
        }
        const Rational err = abs(Rational(ScalarTraits<S>::to_rational(sum) - Rational(expected)));
        const double rel = to_double(Rational(err / Rational(exact.largest_term)));
        if (rel > worst_relative) {
          worst_relative = rel;
          worst = at_rk(r, k);
        }
        const Rational allowance = Rational(roundoff::identity39(r)) *
                                   ScalarTraits<S>::to_rational(ctx.epsilon()) *
                                   ScalarTraits<S>::to_rational(sum_abs);
        if (err > allowance) ++float_failures;
        out.allowance_ratio = std::max(out.allowance_ratio.value_or(0.0),
                                       allowance > 0 ? to_double(Rational(err / allowance)) : 0.0);
      }
    }
  }
  out.points = R + 1;
  out.details["R"] = R;
  out.details["exact_failures"] = exact_failures;
  if (exact_failures > 0) out.status = CheckStatus::fail;
  if constexpr (!is_exact_v<S>) {
    out.details["relative_error_max"] = worst_relative;
    out.details["relative_error_at"] = worst;
    out.residual = worst_relative;
    out.worst_at = worst;
    out.details["float_failures"] = float_failures;
    if (float_failures > 0) out.status = CheckStatus::fail;
    if (overflowed > 0) {
      // Those sums were not evaluated in this engine at all: not a pass.
      out.details["overflowed"] = overflowed;
      out.note = std::to_string(overflowed) + " of " + std::to_string(out.values) + " (r, k) sum(s) overflow " +
                 ctx.engine + ": proved in exact integers, not evaluated in " + ctx.engine;
      if (out.status == CheckStatus::pass) out.status = CheckStatus::partial;
    }
  }
  return out;
}

}  // namespace enrich
