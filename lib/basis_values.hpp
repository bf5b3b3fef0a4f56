// The basis vectors of (2.4)–(2.8) in each Basis (basis_kind.hpp), with their
// derivatives, in the units the engine uses: ρ^t d^t/dx^t (derivatives in
// z = (x − y)/ρ) for the vectors attached to a particle or FE node y, and
// plain d^t/dx^t for the vector of the point itself (the P(0) of (2.7)).
#pragma once

#include "basis_kind.hpp"
#include "legendre_basis.hpp"
#include "polynomial_basis.hpp"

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

/// D(n, k) = d^k/dx^k of the basis at the point itself: P(0) and L(0) are
/// constants, P(x) of the global basis is not.
template <class S>
Matrix<S> basis_at_self(Basis basis, const S& x, int m, int K) {
  Matrix<S> D = Matrix<S>::Zero(m + 1, K + 1);
  switch (basis) {
    case Basis::scaled: D(0, 0) = S(1); break;
    case Basis::legendre: D.col(0) = legendre_derivatives(S(0), m, 0).col(0); break;
    case Basis::global: D = monomial_derivatives(x, m, K); break;
  }
  return D;
}

}  // namespace enrich
