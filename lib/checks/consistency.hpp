// Check `consistency`: Lemma 3.1 for the combined basis {N_i^h} ∪ {N_j^ρ},
//   Σ_{i ∈ I^h ∪ I^ρ} (x_i − x)^r d^kN_i/dx^k (x) = r! δ_rk,  0 ≤ r ≤ m, 0 ≤ k ≤ K;
// k = 0 is the reproducing condition (2.6) in the shifted form (2.5). In MLS
// mode (Problem::mode) the sum runs over the particles alone: the standard
// MLS reproduction of degree ≤ m and of its derivatives.
#pragma once

#include "checks/context.hpp"
#include "checks/shifted_moment.hpp"
#include "core/roundoff.hpp"

namespace enrich {

template <class S>
CheckResult check_consistency(const CheckContext<S>& ctx) {
  using std::abs;
  CheckResult out = ctx.start("consistency");
  const auto& pb = ctx.problem;
  const int m = pb.m, p = pb.p();
  IdentityTally<S> tally;
  for (std::size_t pt = 0; pt < ctx.evaluations.size(); ++pt) {
    const auto& ev = ctx.evaluations[pt];
    const int n = static_cast<int>(ev.N.rows());
    for (int k = 0; k <= ev.K; ++k) {
      for (int r = 0; r <= m; ++r) {
        S sum(0), terms(0);
        for (int i = 0; !pb.mls() && i < ev.fe.d.rows(); ++i) {
          const S d = pb.mesh.node(ev.fe.first_node + i) - ev.x;
          S w(1);
          for (int t = 0; t < r; ++t) w *= d;
          sum += w * ev.fe.d(i, k);
          terms += abs(w) * ev.fe.bound(i, k);
        }
        add_particle_moment(pb, ev, r, k, sum, terms);
        long long fact = 1;
        for (int t = 2; t <= r; ++t) fact *= t;
        const S expected = r == k ? S(fact) : S(0);
        const S allowance = S(roundoff::consistency(p, m, ev.K, n, r)) * ctx.epsilon() * (terms + abs(expected));
        tally.add(sum, expected, allowance, ctx.x_text(pt), at_rk(r, k));
      }
      if (ctx.reference) keep_forward_error(out, particle_error_eps(ev, (*ctx.reference)[pt], k), ctx.x_text(pt));
    }
    ++out.points;
  }
  tally.fill(out);
  if (ctx.reference) out.details["forward_error_quantity"] = "N_j^rho(k), normwise per point and k";
  return out;
}

}  // namespace enrich
