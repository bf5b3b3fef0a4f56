// Legendre polynomials L_0..L_m in z and their z-derivatives, the orthogonal
// basis of span{1, z, ..., z^m} on [−1, 1] (basis_kind.hpp, `legendre`).
#pragma once

#include "model/lagrange.hpp"

namespace enrich {

/// D(n, a) = d^a L_n / dz^a (z) for n = 0..m, a = 0..K, by Bonnet's
/// recursion (n + 1) L_{n+1} = (2n + 1) z L_n − n L_{n−1}, differentiated a
/// times: (n + 1) L_{n+1}^(a) = (2n + 1)(z L_n^(a) + a L_n^(a−1)) − n L_{n−1}^(a).
/// Exact in rationals (integer coefficients, one division by n + 1).
template <class S>
Matrix<S> legendre_derivatives(const S& z, int m, int K) {
  Matrix<S> D = Matrix<S>::Zero(m + 1, K + 1);
  D(0, 0) = S(1);
  if (m >= 1) {
    D(1, 0) = z;
    if (K >= 1) D(1, 1) = S(1);
  }
  for (int n = 1; n < m; ++n)
    for (int a = 0; a <= K; ++a) {
      S v = S(2 * n + 1) * z * D(n, a) - S(n) * D(n - 1, a);
      if (a >= 1) v += S(2 * n + 1) * S(a) * D(n, a - 1);
      D(n + 1, a) = v / S(n + 1);
    }
  return D;
}

}  // namespace enrich
