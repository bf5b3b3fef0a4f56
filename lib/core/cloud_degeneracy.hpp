// Why M(x) of a point cloud is singular, exactly (Remark 2.3): M(x) =
// Σ_j w_j P_j P_jᵀ is singular iff some F ≠ 0 of span P vanishes at every
// particle with w_j > 0 (cᵀMc = Σ_j w_j (P_jᵀc)²), whatever the weights'
// values. So the kernel is that of Σ_(w_j > 0) P_j P_jᵀ, found by the exact
// rank-revealing LU in rationals (Eigen's FullPivLU, threshold 0) for every
// window, rational or not. Each kernel vector is read back as a polynomial in
// the global coordinates x, y, z and named: the particles lie on a line, a
// conic, a plane, a quadric, … of that degree, or there are fewer of them
// than P has entries (Remark 2.3 (i)).
#pragma once

#include "arith/scalar.hpp"
#include "core/cloud_search.hpp"
#include "model/cloud.hpp"

#include <string>
#include <vector>

namespace enrich {

/// One polynomial F of total degree ≤ m that vanishes at the active
/// particles: coprime integer coefficients, the first printed positive.
struct VanishingPolynomial {
  int degree = 0;
  std::string equation;  ///< "x - y = 0", "x^2 + y^2 - 1 = 0"
  std::string curve;     ///< "line", "conic", "plane", "quadric", "cubic curve", …
  std::vector<Rational> coefficients;  ///< in the graded monomials of x (MultiIndices order)
};

struct CloudDegeneracy {
  int active = 0;  ///< particles with w_j > 0
  int size = 0;    ///< C(m + d, d)
  int rank = 0;    ///< exact rank of M(x)
  /// A basis of the kernel, reduced so that the lowest degrees come first.
  std::vector<VanishingPolynomial> kernel;
  /// Empty when M(x) is regular; else the reason in Remark 2.3's terms.
  std::string reason;
  bool regular() const { return rank == size; }
};

/// The exact rank of M(x) at x and, where it is short, why; `search` is the
/// cloud's k-d tree (CloudSearch::of(cloud)), built once for many points.
CloudDegeneracy cloud_degeneracy(const Cloud<Rational>& cloud, const CloudSearch& search, const Rational* x);
inline CloudDegeneracy cloud_degeneracy(const Cloud<Rational>& cloud, const Rational* x) {
  return cloud_degeneracy(cloud, CloudSearch::of(cloud), x);
}

}  // namespace enrich
