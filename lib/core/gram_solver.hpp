// M(x)⁻¹ for the consumers that need it as a matrix — the round-off
// allowances of golden and of the hierarchy check, the conditioning figures
// of converge-engines — in the style of Eigen's decompositions: compute(M),
// info(), solve(b), inverse(), rcond(), determinant(). It is a
// partial-pivoting LU of M^(0) in the scalar S (exact in rationals), the
// factorisation the allowances' backward-error term Pᵀ|L̂||Û| (Higham,
// Accuracy and Stability of Numerical Algorithms, Thm 9.3) is stated for.
// The core's own α solve is the LDLᵀ of phases.hpp; the point evaluator
// (evaluator.hpp, update_inverse) computes this once per point for every
// consumer.
#pragma once

#include "model/lagrange.hpp"  // Matrix<S>, Vector<S>

#include <Eigen/LU>

namespace enrich {

template <class S>
class GramSolver {
 public:
  GramSolver() = default;
  explicit GramSolver(const Matrix<S>& M) { compute(M); }

  GramSolver& compute(const Matrix<S>& M) {
    lu_.compute(M);
    return *this;
  }

  /// Eigen::Success, or Eigen::NumericalIssue where a pivot of Û is exactly
  /// zero: M is singular in the arithmetic of S (always exactly so in
  /// rationals), and the inverse has no finite entries to give.
  Eigen::ComputationInfo info() const {
    const auto& LU = lu_.matrixLU();
    for (Eigen::Index i = 0; i < LU.rows(); ++i)
      if (LU(i, i) == S(0)) return Eigen::NumericalIssue;
    return Eigen::Success;
  }

  Vector<S> solve(const Vector<S>& b) const { return lu_.solve(b); }
  Matrix<S> inverse() const { return lu_.inverse(); }
  S determinant() const { return lu_.determinant(); }
  /// Eigen's estimate of 1/(‖M‖₁‖M⁻¹‖₁) from the factors (an estimate: it
  /// is not a bound; the audit's κ figures are computed exactly).
  S rcond() const { return lu_.rcond(); }

  /// Pᵀ |L̂||Û|: the componentwise scale of the LU's backward error, the
  /// computed factors satisfying L̂Û = P(M + ΔM) with |ΔM| ≤ γ_n Pᵀ|L̂||Û|.
  Matrix<S> backward_scale() const {
    const Matrix<S>& LU = lu_.matrixLU();
    const Matrix<S> L = Matrix<S>(LU.template triangularView<Eigen::UnitLower>()).cwiseAbs();
    const Matrix<S> U = Matrix<S>(LU.template triangularView<Eigen::Upper>()).cwiseAbs();
    return lu_.permutationP().transpose() * (L * U);
  }

 private:
  Eigen::PartialPivLU<Matrix<S>> lu_;
};

}  // namespace enrich
