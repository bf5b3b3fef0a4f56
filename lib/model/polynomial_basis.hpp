// The polynomial basis P(z) = (1, z, ..., z^m)^T of (2.4), in the scaled
// variable z = (x − x_j)/ρ, and its derivatives in z.
#pragma once

#include "model/lagrange.hpp"

namespace enrich {

/// D(n, a) = d^a z^n / dz^a = n!/(n−a)! z^(n−a) for n = 0..m, a = 0..K.
template <class S>
Matrix<S> monomial_derivatives(const S& z, int m, int K) {
  Matrix<S> D = Matrix<S>::Zero(m + 1, K + 1);
  std::vector<S> power(m + 1);
  power[0] = S(1);
  for (int n = 1; n <= m; ++n) power[n] = power[n - 1] * z;
  for (int n = 0; n <= m; ++n) {
    long long falling = 1;
    for (int a = 0; a <= K && a <= n; ++a) {
      D(n, a) = S(falling) * power[n - a];
      falling *= n - a;
    }
  }
  return D;
}

}  // namespace enrich
