// Check `lemma-3.4`: the components t_r of the right-hand side of (2.7),
// t_r = q_r(0) − Σ_i q_r((x − x_i)/ρ) N_i^h(x) (3.17), and their derivatives:
//   (3.14)  d^k t_r = 0 for 0 ≤ r ≤ p;
//   (3.15)  |d^k t_r| ≤ λ_{k,r} h^{r−k} / ρ^r for p + 1 ≤ r ≤ m + 2, with sharpness;
// and, as a cross-check of two independent routes, the engine's T^(k)
// (built from P^(t)(z_i)) equals d^k t_r computed from the sums S_{r,k}.
#pragma once

#include "checks/context.hpp"
#include "core/lemmas.hpp"
#include "core/roundoff.hpp"

namespace enrich {

template <class S>
CheckResult check_lemma34(const CheckContext<S>& ctx) {
  using std::abs;
  CheckResult out = ctx.start("lemma-3.4");
  const auto& pb = ctx.problem;
  const int p = pb.p(), m = pb.m, rmax = m + 2;
  const S& rho = pb.particles.rho();
  IdentityTally<S> identities;
  BoundTally<S> bounds;
  for (std::size_t pt = 0; pt < ctx.evaluations.size(); ++pt) {
    const auto& ev = ctx.evaluations[pt];
    const auto t = t_derivatives(fe_moment_sums(pb.mesh, ev.fe, ev.x, rmax), rho, rmax);
    const S h = pb.mesh.h(ev.fe.element);
    for (int k = 0; k <= ev.K; ++k) {
      for (int r = 0; r <= p; ++r)
        identities.add(t.value(r, k), S(0),
                       S(roundoff::t_from_sums(p, r, ev.K)) * ctx.epsilon() * t.bound(r, k),
                       ctx.x_text(pt), "(3.14) " + at_rk(r, k));
      for (int r = 0; r <= m; ++r)
        identities.add(ev.T[k](r), t.value(r, k),
                       ctx.epsilon() * (S(roundoff::rhs(p, m, ev.K)) * ev.T_bound[k](r) +
                                        S(roundoff::t_from_sums(p, r, ev.K)) * t.bound(r, k)),
                       ctx.x_text(pt), "T=t " + at_rk(r, k));
      for (int r = p + 1; r <= rmax; ++r) {
        S scale(1);  // h^(r−k) / ρ^r
        for (int s = 0; s < r - k; ++s) scale *= h;
        for (int s = 0; s < r; ++s) scale /= rho;
        const S bound = ScalarTraits<S>::from_rational(Rational(lambda(p, k, r))) * scale;
        const S allowance = ctx.epsilon() * (S(roundoff::t_from_sums(p, r, ev.K)) * t.bound(r, k) +
                                             S(roundoff::bound_value(2 * r)) * bound);
        bounds.add(t.value(r, k), bound, allowance, ctx.x_text(pt), "(3.15) " + at_rk(r, k));
      }
      if (ctx.reference) {
        const auto& rev = (*ctx.reference)[pt];
        const auto rt = t_derivatives(fe_moment_sums(ctx.ref_problem->mesh, rev.fe, rev.x, rmax),
                                      ctx.ref_problem->particles.rho(), rmax);
        keep_forward_error(out, normwise_error_eps<S>(t.value.col(k), rt.value.col(k), t.bound.col(k)),
                           ctx.x_text(pt));
      }
    }
    ++out.points;
  }
  identities.fill(out);
  bounds.fill(out);
  if (ctx.reference)
    out.details["forward_error_quantity"] =
        "d^k t_r, normwise over r per point and k, relative to the larger of |d^k t_r| and the sum of the absolute "
        "values of its terms (d^k t_r cancels to almost 0 next to an FE node)";
  return out;
}

}  // namespace enrich
