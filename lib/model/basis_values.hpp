// The basis vectors of (2.4)–(2.8) in each Basis (basis_kind.hpp), with their
// derivatives, in the units the engine uses: ρ^t d^t/dx^t (derivatives in
// z = (x − y)/ρ) for the vectors attached to a particle or FE node y (the
// vector of the point itself enters only T, right_hand_side.hpp).
#pragma once

#include "model/basis_kind.hpp"
#include "model/legendre_basis.hpp"
#include "model/polynomial_basis.hpp"

namespace enrich {

/// D(n, t) = ρ^t d^t/dx^t b_n(y; x) for the basis vector b(y; x) attached to
/// the position y: P((x − y)/ρ), L((x − y)/ρ) or P(y) (constant in x).
template <class S>
Matrix<S> basis_at(Basis basis, const S& y, const S& x, const S& rho, int m, int K) {
  switch (basis) {
    case Basis::legendre: return legendre_derivatives(S((x - y) / rho), m, K);
    case Basis::global: {
      Matrix<S> D = Matrix<S>::Zero(m + 1, K + 1);
      D.col(0) = monomial_derivatives(y, m, 0).col(0);
      return D;
    }
    case Basis::scaled: break;
  }
  return monomial_derivatives(S((x - y) / rho), m, K);
}

}  // namespace enrich
