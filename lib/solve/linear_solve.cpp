#include "solve/linear_solve.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/SPQRSupport>
#include <Eigen/UmfPackSupport>

namespace enrich::solve {

Vector<double> solve_double(const SparseMatrix<double>& A, const Vector<double>& F, SolveInfo& info) {
  auto t0 = std::chrono::steady_clock::now();
  Eigen::CholmodDecomposition<SparseMatrix<double>, Eigen::Lower> chol;
  chol.compute(A);
  if (chol.info() == Eigen::Success) {
    info.solver = "CHOLMOD";
    info.factor_seconds = seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    Vector<double> x = chol.solve(F);
    info.solve_seconds = seconds_since(t0);
    return x;
  }
  Eigen::UmfPackLU<SparseMatrix<double>> lu;
  lu.compute(A);
  info.solver = "UMFPACK (CHOLMOD: not positive definite in double)";
  info.factor_seconds = seconds_since(t0);
  if (lu.info() != Eigen::Success)
    throw NumericalBreakdown("UMFPACK failed: the constrained system is numerically singular in double");
  t0 = std::chrono::steady_clock::now();
  Vector<double> x = lu.solve(F);
  info.solve_seconds = seconds_since(t0);
  return x;
}

namespace {
// Eigen's estimator wants a dense-style decomposition: MatrixType for its
// vector types, solve(), and adjoint().solve() (A is symmetric: itself).
struct CholmodForEstimate {
  using MatrixType = Eigen::MatrixXd;
  using Scalar = double;
  using RealScalar = double;
  const Eigen::CholmodDecomposition<SparseMatrix<double>, Eigen::Lower>& chol;
  Eigen::Index rows() const { return chol.rows(); }
  Eigen::Index cols() const { return chol.cols(); }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const { return chol.solve(b); }
  const CholmodForEstimate& adjoint() const { return *this; }
};
}  // namespace

double cond1_estimate(const SparseMatrix<double>& A) {
  Eigen::CholmodDecomposition<SparseMatrix<double>, Eigen::Lower> chol;
  chol.compute(A);
  if (chol.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  double norm1 = 0;
  for (int k = 0; k < A.outerSize(); ++k) {
    double s = 0;
    for (SparseMatrix<double>::InnerIterator it(A, k); it; ++it) s += std::abs(it.value());
    norm1 = std::max(norm1, s);
  }
  const double inv = Eigen::internal::rcond_invmatrix_L1_norm_estimate(CholmodForEstimate{chol});
  return norm1 * inv;
}

long spqr_rank(const SparseMatrix<double>& A, double& tolerance) {
  // SPQR's own default (SPQR_DEFAULT_TOL), set explicitly so the report can
  // name it: 20 (m + n) ε max_j ‖A_{:,j}‖₂.
  double max_col = 0;
  for (int k = 0; k < A.outerSize(); ++k) max_col = std::max(max_col, A.col(k).norm());
  tolerance = 20.0 * static_cast<double>(A.rows() + A.cols()) * std::numeric_limits<double>::epsilon() * max_col;
  Eigen::SPQR<SparseMatrix<double>> qr;
  qr.setPivotThreshold(tolerance);
  qr.compute(A);
  return qr.rank();
}

}  // namespace enrich::solve
