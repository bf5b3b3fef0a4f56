// Check `lemma-3.3`: the FE moment sums S_{r,k} = Σ_i (x − x_i)^r d^kN_i^h/dx^k
//   (3.4)        S_{r,k} = 0 for 1 ≤ r ≤ p, r > k, with r = 0 (partition of
//                unity and its derivatives) and r < k included;
//   Remark 3.2   S_{k,k} = (−1)^k k!;
//   (3.5)        |S_{r,k}| ≤ μ_{r,k} h^{r−k} for p + 1 ≤ r ≤ m + 2, with the
//                sharpness |S_{r,k}| / (μ_{r,k} h^{r−k}).
// h is the size of the element that holds x.
#pragma once

#include "checks/context.hpp"
#include "core/lemmas.hpp"
#include "core/roundoff.hpp"

namespace enrich {

template <class S>
CheckResult check_lemma33(const CheckContext<S>& ctx) {
  using std::abs;
  CheckResult out = ctx.start("lemma-3.3");
  const auto& pb = ctx.problem;
  const int p = pb.p(), rmax = pb.m + 2;
  IdentityTally<S> identities;
  BoundTally<S> bounds;
  for (std::size_t pt = 0; pt < ctx.evaluations.size(); ++pt) {
    const auto& ev = ctx.evaluations[pt];
    const auto sums = fe_moment_sums(pb.mesh, ev.fe, ev.x, rmax);
    const S h = pb.mesh.h(ev.fe.element);
    for (int k = 0; k <= ev.K; ++k) {
      for (int r = 0; r <= p; ++r) {
        long long fact = 1;
        for (int t = 2; t <= k; ++t) fact *= t;
        const S expected = r == k ? S(k % 2 == 0 ? fact : -fact) : S(0);
        const S allowance = S(roundoff::moment_sum(p, r)) * ctx.epsilon() * sums.bound(r, k);
        identities.add(sums.value(r, k), expected, allowance, ctx.x_text(pt), at_rk(r, k));
      }
      for (int r = p + 1; r <= rmax; ++r) {
        S hp(1);
        for (int t = 0; t < r - k; ++t) hp *= h;
        const S bound = ScalarTraits<S>::from_rational(Rational(mu(p, r, k))) * hp;
        const S allowance = ctx.epsilon() * (S(roundoff::moment_sum(p, r)) * sums.bound(r, k) +
                                             S(roundoff::bound_value(r)) * bound);
        bounds.add(sums.value(r, k), bound, allowance, ctx.x_text(pt), at_rk(r, k));
      }
      if (ctx.reference) {
        const auto& rev = (*ctx.reference)[pt];
        const auto rsums = fe_moment_sums(ctx.ref_problem->mesh, rev.fe, rev.x, rmax);
        keep_forward_error(out, normwise_error_eps<S>(sums.value.col(k), rsums.value.col(k)), ctx.x_text(pt));
      }
    }
    ++out.points;
  }
  identities.fill(out);
  bounds.fill(out);
  if (ctx.reference) out.details["forward_error_quantity"] = "S_{r,k}, normwise over r per point and k";
  return out;
}

}  // namespace enrich
