// ‖A‖∞ (the largest absolute row sum) and ‖A‖₁ = ‖Aᵀ‖∞, summed left to right
// in S's arithmetic: the audits' κ∞ = ‖M‖∞‖M⁻¹‖∞ and κ₁, and the cloud
// plot's condition map.
#pragma once

#include "model/lagrange.hpp"  // Matrix<S>

namespace enrich {

template <class S>
S inf_norm(const Matrix<S>& A) {
  using std::abs;
  S best(0);
  for (Eigen::Index i = 0; i < A.rows(); ++i) {
    S row(0);
    for (Eigen::Index j = 0; j < A.cols(); ++j) row += abs(A(i, j));
    if (row > best) best = row;
  }
  return best;
}

template <class S>
S one_norm(const Matrix<S>& A) {
  return inf_norm<S>(A.transpose());
}

}  // namespace enrich
