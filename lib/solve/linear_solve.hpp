// The sparse solvers.
//
// double: CHOLMOD (Eigen CholmodSupport) for the symmetric positive definite
// system; if CHOLMOD finds it not positive definite in double, UMFPACK (LU).
// Twins: the same assembly in MPFR or long double is solved by Eigen's
// SimplicialLDLT, and in exact rationals by Eigen's SparseLU (SimplicialLDLT
// instantiates sqrt, which rationals lack; DEPENDENCY-NOTES.md).
#pragma once

#include "solve/assembly.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>

#include <chrono>
#include <string>
#include <type_traits>

namespace enrich::solve {

struct SolveInfo {
  std::string solver;
  double factor_seconds = 0, solve_seconds = 0;
};

/// CHOLMOD, falling back to UMFPACK (linear_solve.cpp).
Vector<double> solve_double(const SparseMatrix<double>& A, const Vector<double>& F, SolveInfo& info);

/// κ₁(A) = ‖A‖₁ ‖A⁻¹‖₁ with ‖A⁻¹‖₁ by Hager–Higham's estimator (Eigen's
/// internal rcond_invmatrix_L1_norm_estimate) on a CHOLMOD factorisation:
/// a lower bound within a small factor, never a bound from above. Not the
/// crude cholmod_rcond (a ratio of diagonal entries).
double cond1_estimate(const SparseMatrix<double>& A);

/// The numerical rank SuiteSparseQR reports for A with its default
/// tolerance (returned in `tolerance`: 20 (m + n) ε max_j ‖A_{:,j}‖₂).
long spqr_rank(const SparseMatrix<double>& A, double& tolerance);

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <class S>
Vector<S> solve_system(const LinearSystem<S>& sys, SolveInfo& info) {
  if constexpr (std::is_same_v<S, double>) {
    return solve_double(sys.A, sys.F, info);
  } else {
    auto run = [&](auto& solver, const char* name) {
      info.solver = name;
      auto t0 = std::chrono::steady_clock::now();
      solver.compute(sys.A);
      info.factor_seconds = seconds_since(t0);
      if (solver.info() != Eigen::Success)
        throw NumericalBreakdown(std::string(name) + " failed: the constrained system is singular");
      t0 = std::chrono::steady_clock::now();
      Vector<S> x = solver.solve(sys.F);
      info.solve_seconds = seconds_since(t0);
      return x;
    };
    if constexpr (is_exact_v<S>) {
      Eigen::SparseLU<SparseMatrix<S>, Eigen::COLAMDOrdering<int>> lu;
      return run(lu, "Eigen SparseLU (exact)");
    } else {
      Eigen::SimplicialLDLT<SparseMatrix<S>> ldlt;
      return run(ldlt, "Eigen SimplicialLDLT");
    }
  }
}

}  // namespace enrich::solve
