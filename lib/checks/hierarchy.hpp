// Check `hierarchy`: the particle shape functions vanish at every FE node,
// N_j^ρ(x_k) = 0 for all j and every global node x_k (Remark 2.4).
#pragma once

#include "checks/context.hpp"
#include "core/roundoff.hpp"
#include "model/polynomial_basis.hpp"

namespace enrich {

template <class S>
CheckResult check_hierarchy(const CheckContext<S>& ctx) {
  using std::abs;
  CheckResult out = ctx.start("hierarchy");
  const auto& pb = ctx.problem;
  IdentityTally<S> tally;
  Evaluator<S> point(pb, 0, is_exact_v<S> ? core::update_default : core::update_default | core::update_inverse);
  for (int node = 0; node < pb.mesh.node_count(); ++node) {
    const S& x = pb.mesh.node(node);
    const std::string label = "node " + std::to_string(node) + " (x = " +
                              rational_string(ScalarTraits<S>::to_rational(x)) + ")";
    const auto& ev = point.reinit(x, label);
    // Allowance: φ_j |P(z_j)|ᵀ |M⁻¹| · c ε T_bound (roundoff::hierarchy).
    Vector<S> propagated = Vector<S>::Zero(pb.m + 1);
    if (!is_exact_v<S>) {
      const Matrix<S> Minv = point.gram_solver().inverse();
      propagated = Minv.cwiseAbs() * ev.T_bound[0];
      // Where M(x) is singular once rounded to S, M⁻¹ is not finite and there
      // is no first-order allowance: the evaluator redid the point wider, and
      // the value must then be exactly 0 (it is: α = M⁻¹·0 there).
      if (!propagated.allFinite()) propagated.setZero();
    }
    for (int j = 0; j < ev.N.rows(); ++j) {
      S allowance(0);
      if (!is_exact_v<S>) {
        const S d = x - pb.particles.position(ev.first_particle + j), z = d / pb.particles.rho();
        S phi;
        pb.window.derivatives(S(d / pb.particles.dilation(ev.first_particle + j)), 0, &phi);  // φ((x − x_j)/ρ_j)
        const Matrix<S> P = monomial_derivatives(z, pb.m, 0);
        allowance = S(roundoff::hierarchy(pb.p(), pb.m)) * ctx.epsilon() * abs(phi) * P.col(0).cwiseAbs().dot(propagated);
      }
      tally.add(ev.N(j, 0), S(0), allowance, label, "j=" + std::to_string(ev.first_particle + j));
    }
    ++out.points;
  }
  tally.fill(out);
  return out;
}

}  // namespace enrich
