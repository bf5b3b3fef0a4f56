// A problem instantiated in one scalar: the mesh, the particles, the window
// and the consistency order m. Everything below is built from it.
#pragma once

#include "fe_mesh.hpp"
#include "particles.hpp"
#include "window.hpp"

namespace enrich {

template <class S>
struct Problem {
  FeMesh<S> mesh;
  Particles<S> particles;
  Window window;
  int m;  ///< order of consistency, m > p; P(z) has m + 1 entries
  int p() const { return mesh.order(); }
};

/// Binomial coefficient C(n, k) as a scalar (exact in every scalar for the
/// small n used here).
template <class S>
S binomial(int n, int k) {
  if (k < 0 || k > n) return S(0);
  long long c = 1;
  for (int i = 1; i <= k; ++i) c = c * (n - k + i) / i;
  return S(c);
}

}  // namespace enrich
