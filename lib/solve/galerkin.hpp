// One Galerkin solve of a refinement level in scalar S with one quadrature
// rule: assemble, impose the ends and the dropped functions, solve. Which
// rule, and what its error is, is quadrature_choice.hpp's business.
#pragma once

#include "solve/constraints.hpp"
#include "solve/linear_solve.hpp"
#include "solve/norms.hpp"
#include "solve/solve_spec.hpp"

#include <map>

namespace enrich::solve {

/// The constrained system assembled with `points` Gauss points per cell;
/// `dropped` are DOFs fixed to zero.
template <class S>
LinearSystem<S> constrained_system(const SolveSpec& spec, const Problem<S>& pb, const EnrichedSpace& space,
                                   const std::vector<int>& dropped, int points) {
  const model::TargetAt<S> u(spec.target, 2);
  const S kappa = ScalarTraits<S>::from_rational(spec.kappa), c = ScalarTraits<S>::from_rational(spec.c);
  LinearSystem<S> sys = assemble(pb, space, u, kappa, c, points);
  std::map<int, S> fixed;
  const int last = space.nodes - 1;
  if (spec.left == Boundary::dirichlet) fixed[0] = u.up_to_second(pb.mesh.a())[0];
  else add_neumann(sys, 0, S(-(kappa * u.up_to_second(pb.mesh.a())[1])));
  if (spec.right == Boundary::dirichlet) fixed[last] = u.up_to_second(pb.mesh.b())[0];
  else add_neumann(sys, last, S(kappa * u.up_to_second(pb.mesh.b())[1]));
  for (int d : dropped) fixed[d] = S(0);
  constrain(sys, fixed);
  return sys;
}

/// The discrete solution of one rule, and what it cost.
template <class S>
struct RuleSolution {
  Vector<S> coeff;
  long nnz = 0;
  SolveInfo info;
  double assembly_seconds = 0;
};

template <class S>
RuleSolution<S> solve_with_rule(const SolveSpec& spec, const Problem<S>& pb, const EnrichedSpace& space,
                                const std::vector<int>& dropped, int points) {
  RuleSolution<S> r;
  auto t0 = std::chrono::steady_clock::now();
  const LinearSystem<S> sys = constrained_system(spec, pb, space, dropped, points);
  r.assembly_seconds = seconds_since(t0);
  r.nnz = sys.A.nonZeros();
  r.coeff = solve_system(sys, r.info);
  if constexpr (!is_exact_v<S>)
    for (Eigen::Index i = 0; i < r.coeff.size(); ++i)
      if (!ScalarTraits<S>::is_finite(r.coeff(i)))
        throw NumericalBreakdown("the " + ScalarTraits<S>::name() + " solution is not finite");
  return r;
}

}  // namespace enrich::solve
