// Check `diffuse-consistency`: the diffuse (GMLS) operator coefficients of
// plain MLS, c_j^(k)(x) = φ_j P(z_j)ᵀ M⁻¹ D^k P (core/right_hand_side.hpp),
// reproduce the derivatives of every polynomial of degree ≤ m at x. In the
// shifted form of `consistency`,
//   Σ_j (x_j − x)^r c_j^(k)(x) = r! δ_rk,  0 ≤ r ≤ m, 0 ≤ k ≤ sample.diffuse,
// the k-th derivative at y = x of (y − x)^r: (x_j − x)^r = (−ρ)^r z_j^r turns
// the sum into (−ρ)^r (M α)_r = (−ρ)^r T_r with T = (−1)^k k!/ρ^k e_k. Exact
// in rationals; in floating point the allowance is that of `consistency`
// (roundoff.hpp) on the terms' magnitudes |x_j − x|^r times the coefficients'
// running-error companions; with a twin (exact, or MPFR for a window that is
// not rational), also the forward error of c_j^(k) against it.
#pragma once

#include "checks/context.hpp"
#include "checks/shifted_moment.hpp"
#include "core/diffuse_operators.hpp"
#include "core/forward_error.hpp"
#include "core/roundoff.hpp"


namespace enrich {

template <class S>
CheckResult check_diffuse_consistency(const CheckContext<S>& ctx) {
  using std::abs;
  CheckResult out = ctx.start("diffuse-consistency");
  const auto& pb = ctx.problem;
  const int m = pb.m;
  IdentityTally<S> tally;
  core::DiffuseOperators<S> engine(pb, ctx.scene.diffuse);
  for (std::size_t pt = 0; pt < ctx.evaluations.size(); ++pt) {
    const S& x = ctx.evaluations[pt].x;
    const auto& ops = engine.reinit(x, ctx.x_text(pt));
    const auto* exact = ctx.diffuse_reference ? &(*ctx.diffuse_reference)[pt] : nullptr;
    for (int k = 0; k < engine.orders(); ++k) {
      const auto& ev = ops[static_cast<std::size_t>(k)];
      const int n = static_cast<int>(ev.N.rows());
      for (int r = 0; r <= m; ++r) {
        S sum(0), terms(0);
        add_particle_moment(pb, ev, r, 0, sum, terms);
        S expected(0);
        if (r == k) {
          expected = 1;
          for (int t = 2; t <= r; ++t) expected *= S(t);
        }
        const S allowance = S(roundoff::consistency(pb.p(), m, 0, n, r)) * ctx.epsilon() * (terms + abs(expected));
        tally.add(sum, expected, allowance, ctx.x_text(pt), at_rk(r, k));
      }
      if (exact) keep_forward_error(out, particle_error_eps(ev, (*exact)[static_cast<std::size_t>(k)], 0), ctx.x_text(pt));
    }
    ++out.points;
  }
  tally.fill(out);
  if (ctx.diffuse_reference) out.details["forward_error_quantity"] = "c_j^(k), normwise per point and k";
  return out;
}

}  // namespace enrich
