// Essential conditions and dropped functions, imposed symmetrically.
//
// A constrained DOF d gets the value g_d: Dirichlet ends take u(a), u(b) at
// the end FE nodes (every N_j^ρ vanishes there, Remark 2.4, so no particle
// DOF enters the boundary value), and a dropped particle function takes 0.
// The columns of constrained DOFs move to the right-hand side, their rows and
// columns are removed and their diagonal set to 1: the matrix stays
// symmetric, and positive definite when the kept functions are independent.
//
// Neumann ends are natural: the boundary term of the weak form adds
// κu′(b)·v(b) at b and −κu′(a)·v(a) at a, on the end FE node only.
#pragma once

#include "solve/assembly.hpp"

#include <map>

namespace enrich::solve {

template <class S>
void add_neumann(LinearSystem<S>& sys, int node, const S& flux) {
  sys.F(node) += flux;
}

template <class S>
void constrain(LinearSystem<S>& sys, const std::map<int, S>& fixed) {
  if (fixed.empty()) return;
  const int n = static_cast<int>(sys.A.rows());
  std::vector<char> is_fixed(n, 0);
  Vector<S> g = Vector<S>::Zero(n);
  for (const auto& [d, v] : fixed) {
    is_fixed[d] = 1;
    g(d) = v;
  }
  // F ← F − A g on the free rows.
  for (int col = 0; col < n; ++col) {
    if (!is_fixed[col] || g(col) == S(0)) continue;
    for (typename SparseMatrix<S>::InnerIterator it(sys.A, col); it; ++it)
      if (!is_fixed[it.row()]) sys.F(it.row()) -= it.value() * g(col);
  }
  sys.A.prune([&](const int& row, const int& col, const S&) { return !is_fixed[row] && !is_fixed[col]; });
  for (const auto& [d, v] : fixed) {
    sys.A.coeffRef(d, d) = S(1);
    sys.F(d) = v;
  }
  sys.A.makeCompressed();
}

}  // namespace enrich::solve
