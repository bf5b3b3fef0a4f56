// One Galerkin solve of a refinement level in scalar S: assemble, impose the
// ends and the dropped functions, solve, measure the errors.
#pragma once

#include "solve/constraints.hpp"
#include "solve/linear_solve.hpp"
#include "solve/norms.hpp"
#include "solve/solve_spec.hpp"

#include <map>

namespace enrich::solve {

template <class S>
struct GalerkinResult {
  Vector<S> coeff;
  ErrorNorms<S> error;
  long nnz = 0;
  SolveInfo info;
  double assembly_seconds = 0, error_seconds = 0;
  SparseMatrix<S> A;  ///< the constrained matrix (kept only when asked)
};

/// The constrained system; `dropped` are DOFs fixed to zero.
template <class S>
LinearSystem<S> constrained_system(const SolveSpec& spec, const Problem<S>& pb, const EnrichedSpace& space,
                                   const std::vector<int>& dropped) {
  const Target<S> u(spec.target);
  const S kappa = ScalarTraits<S>::from_rational(spec.kappa), c = ScalarTraits<S>::from_rational(spec.c);
  LinearSystem<S> sys = assemble(pb, space, u, kappa, c, spec.quadrature);
  std::map<int, S> fixed;
  const int last = space.nodes - 1;
  if (spec.left == Boundary::dirichlet) fixed[0] = u(pb.mesh.a())[0];
  else add_neumann(sys, 0, S(-(kappa * u(pb.mesh.a())[1])));
  if (spec.right == Boundary::dirichlet) fixed[last] = u(pb.mesh.b())[0];
  else add_neumann(sys, last, S(kappa * u(pb.mesh.b())[1]));
  for (int d : dropped) fixed[d] = S(0);
  constrain(sys, fixed);
  return sys;
}

template <class S>
GalerkinResult<S> galerkin_solve(const SolveSpec& spec, const SceneSpec& level, const EnrichedSpace& space,
                                 const std::vector<int>& dropped, bool keep_matrix = false) {
  GalerkinResult<S> r;
  const Problem<S> pb = instantiate<S>(level);
  auto t0 = std::chrono::steady_clock::now();
  LinearSystem<S> sys = constrained_system(spec, pb, space, dropped);
  r.assembly_seconds = seconds_since(t0);
  r.nnz = sys.A.nonZeros();
  r.coeff = solve_system(sys, r.info);
  if constexpr (!is_exact_v<S>)
    for (Eigen::Index i = 0; i < r.coeff.size(); ++i)
      if (!ScalarTraits<S>::is_finite(r.coeff(i)))
        throw NumericalBreakdown("the " + ScalarTraits<S>::name() + " solution is not finite");
  t0 = std::chrono::steady_clock::now();
  const Target<S> u(spec.target);
  r.error = error_norms(pb, space, r.coeff, &u, spec.error_quadrature);
  r.error_seconds = seconds_since(t0);
  if (keep_matrix) r.A = std::move(sys.A);
  return r;
}

}  // namespace enrich::solve
