#include "audit/gram_figures.hpp"

#include "arith/engine_spec.hpp"
#include "core/gram_solver.hpp"
#include "model/matrix_norms.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>

namespace enrich::audit {

namespace {

// κ₂ = σ_max/σ_min by Jacobi SVD in MPFR, in the current precision.
double kappa2_mpfr(const Matrix<Mpfr>& M) {
  const Eigen::JacobiSVD<Matrix<Mpfr>> svd(M);
  const auto& s = svd.singularValues();
  const Mpfr lo = s(s.size() - 1);
  if (!(lo > 0)) return std::numeric_limits<double>::infinity();
  return to_double(Mpfr(s(0) / lo));
}

std::string reason(int card, int positive, int rank, int size) {
  if (card < size)
    return "card I_x^rho = " + std::to_string(card) + " < m + 1 = " + std::to_string(size) + " (Remark 2.3 (i))";
  if (positive < size)
    return "card I_x^rho = " + std::to_string(card) + " but only " + std::to_string(positive) +
           " particle(s) with |x - x_j| < rho, where phi > 0; m + 1 = " + std::to_string(size) +
           " needed (Remark 2.3 (i))";
  return "degenerate pattern: rank " + std::to_string(rank) + " < m + 1 = " + std::to_string(size) +
         " with " + std::to_string(positive) + " particles in the support (Remark 2.3 (ii))";
}

}  // namespace

template <class R>
GramFigures gram_figures(const Problem<R>& pb, const R& x, Basis basis) {
  GramFigures f;
  f.size = pb.m + 1;
  const Matrix<R> M = gram_matrix(pb, x, basis, &f.card, &f.positive);
  if constexpr (is_exact_v<R>) {
    f.rank = static_cast<int>(Eigen::FullPivLU<Matrix<R>>(M).rank());  // threshold 0: exact
  } else {
    // Distinct points in 1D: the weighted Vandermonde matrix of the
    // `positive` particles has full rank min(positive, m + 1) (Remark 2.3).
    f.rank = std::min(f.positive, f.size);
  }
  if (!f.regular()) {
    f.singular_reason = reason(f.card, f.positive, f.rank, f.size);
    return f;
  }
  const Matrix<R> inv = GramSolver<R>(M).inverse();
  const R ni = inf_norm(inv), n1 = one_norm(inv);
  f.inv_norm_inf = ScalarTraits<R>::to_rational(ni);
  f.kappa_inf = ScalarTraits<R>::to_rational(R(inf_norm(M) * ni));
  f.kappa_1 = ScalarTraits<R>::to_rational(R(one_norm(M) * n1));
  if constexpr (is_exact_v<R>) {
    // Twice double's 53 bits, plus the bits κ itself eats.
    const double k = to_double(*f.kappa_inf);
    const unsigned bits = 106u + static_cast<unsigned>(std::max(0.0, std::ceil(std::log2(std::max(k, 1.0)))));
    MpfrPrecisionScope scope(std::min(bits, mpfr_max_bits));
    Matrix<Mpfr> Mm(M.rows(), M.cols());
    for (Eigen::Index i = 0; i < M.size(); ++i) Mm.data()[i] = round_to_mpfr(M.data()[i]);
    f.kappa_2 = kappa2_mpfr(Mm);
  } else {
    f.kappa_2 = kappa2_mpfr(M);
  }
  return f;
}

template GramFigures gram_figures<Rational>(const Problem<Rational>&, const Rational&, Basis);
template GramFigures gram_figures<Mpfr>(const Problem<Mpfr>&, const Mpfr&, Basis);

}  // namespace enrich::audit
