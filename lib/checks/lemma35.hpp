// Check `lemma-3.5`: where h ≤ Q_k ρ (Q_k of (3.18)), the right-hand side of
// (2.7) obeys (3.19): ‖T^(k)(x)‖∞ ≤ λ_{k,p+1} h^{p+1−k} / ρ^{p+1}. The
// hypothesis is decided exactly in rationals on the scene's own h and ρ
// (meets_Q_hypothesis); points and orders k where it fails are counted and
// reported, not judged. The report also gives Q_k and the h/ρ limit of
// Corollary 3.2.
#pragma once

#include "checks/context.hpp"
#include "core/lemmas.hpp"
#include "core/roundoff.hpp"

namespace enrich {

template <class S>
CheckResult check_lemma35(const CheckContext<S>& ctx) {
  using std::abs;
  CheckResult out = ctx.start("lemma-3.5");
  const auto& pb = ctx.problem;
  const int p = pb.p(), m = pb.m;
  const S& rho = pb.particles.rho();
  BoundTally<S> bounds;
  long outside = 0;
  double worst_h_over_rho = 0;
  for (std::size_t pt = 0; pt < ctx.evaluations.size(); ++pt) {
    const auto& ev = ctx.evaluations[pt];
    const int e = ev.fe.element;
    const Rational h_over_rho = (ctx.scene.vertices[e + 1] - ctx.scene.vertices[e]) / ctx.scene.rho;
    const S h = pb.mesh.h(e);
    bool judged = false;
    for (int k = 0; k <= ev.K; ++k) {
      if (!meets_Q_hypothesis(p, m, k, h_over_rho)) {
        ++outside;
        worst_h_over_rho = std::max(worst_h_over_rho, to_double(h_over_rho));
        continue;
      }
      judged = true;
      S scale(1);  // h^(p+1−k) / ρ^(p+1)
      for (int s = 0; s < p + 1 - k; ++s) scale *= h;
      for (int s = 0; s <= p; ++s) scale /= rho;
      const S bound = ScalarTraits<S>::from_rational(Rational(lambda(p, k, p + 1))) * scale;
      for (int r = 0; r <= m; ++r) {
        const S allowance = ctx.epsilon() * (S(roundoff::rhs(p, m, ev.K)) * ev.T_bound[k](r) +
                                             S(roundoff::bound_value(2 * p + 2)) * bound);
        bounds.add(ev.T[k](r), bound, allowance, ctx.x_text(pt), "(3.19) " + at_rk(r, k));
      }
      if (ctx.reference)
        keep_forward_error(out, normwise_error_eps<S>(ev.T[k], (*ctx.reference)[pt].T[k]), ctx.x_text(pt));
    }
    if (judged) ++out.points;
  }
  bounds.fill(out);
  nlohmann::json q = nlohmann::json::array();
  for (int k = 0; k <= ctx.scene.K; ++k) q.push_back(Q(p, m, k));
  out.details["Q_k"] = q;
  out.details["corollary_3_2_limit"] = corollary32_limit(p, m);
  out.details["h_over_rho_max"] = to_double(Rational(
      [&] {
        Rational hmax(0);
        for (std::size_t e = 0; e + 1 < ctx.scene.vertices.size(); ++e)
          hmax = std::max(hmax, Rational(ctx.scene.vertices[e + 1] - ctx.scene.vertices[e]));
        return hmax;
      }() / ctx.scene.rho));
  if (outside > 0) {
    // The bound was not judged at those pairs: not a pass.
    out.details["hypothesis_not_met"] = outside;
    out.note = std::to_string(outside) + " (point, k) pair(s) with h > Q_k ρ (h/ρ up to " +
               std::to_string(worst_h_over_rho) + "): Lemma 3.5 does not apply there";
    if (out.status == CheckStatus::pass) out.status = CheckStatus::partial;
  }
  if (out.values == 0) {
    out.status = CheckStatus::not_applicable;
    out.note = "h > Q_k ρ at every sample point: the hypothesis of Lemma 3.5 is not met (h/ρ up to " +
               std::to_string(worst_h_over_rho) + ", Q_0 = " + std::to_string(Q(p, m, 0)) + ")";
  }
  if (ctx.reference) out.details["forward_error_quantity"] = "T^(k), normwise per point and k";
  return out;
}

}  // namespace enrich
