// Conversions of point evaluations between scalars, for twins and reports.
#pragma once

#include "arith/errors.hpp"
#include "core/evaluator.hpp"

namespace enrich {

template <class S, class F>
void for_each_value(const PointEvaluation<S>& ev, F&& f) {
  auto all = [&](const auto& mat) {
    for (Eigen::Index i = 0; i < mat.size(); ++i) f(mat.data()[i]);
  };
  all(ev.fe.d);
  for (const auto& g : ev.gram) all(g);
  for (const auto& t : ev.T) all(t);
  for (const auto& a : ev.alpha) all(a);
  all(ev.N);
}

/// Throws NumericalBreakdown when a floating engine produced NaN or ±inf:
/// such values are never printed or compared.
template <class S>
void require_finite(const PointEvaluation<S>& ev, const std::string& engine, const std::string& x) {
  if constexpr (!is_exact_v<S>) {
    bool finite = true;
    for_each_value(ev, [&](const S& v) { finite = finite && ScalarTraits<S>::is_finite(v); });
    if (!finite)
      throw NumericalBreakdown("the " + engine + " engine produced a non-finite value at x = " + x +
                               " (overflow or a numerically singular M(x)); try a higher precision");
  }
}

template <class S>
Matrix<Rational> to_rational_matrix(const Matrix<S>& m) {
  Matrix<Rational> out(m.rows(), m.cols());
  for (Eigen::Index i = 0; i < m.size(); ++i) out.data()[i] = ScalarTraits<S>::to_rational(m.data()[i]);
  return out;
}
template <class S>
Vector<Rational> to_rational_vector(const Vector<S>& v) {
  Vector<Rational> out(v.size());
  for (Eigen::Index i = 0; i < v.size(); ++i) out(i) = ScalarTraits<S>::to_rational(v(i));
  return out;
}

/// The same evaluation with every value converted exactly to a rational.
template <class S>
PointEvaluation<Rational> to_rational_evaluation(const PointEvaluation<S>& ev) {
  PointEvaluation<Rational> out;
  out.x = ScalarTraits<S>::to_rational(ev.x);
  out.K = ev.K;
  out.fe = {ev.fe.element, ev.fe.first_node, to_rational_matrix(ev.fe.d), to_rational_matrix(ev.fe.bound), {}};
  for (const auto& g : ev.gram) out.gram.push_back(to_rational_matrix(g));
  for (const auto& t : ev.T) out.T.push_back(to_rational_vector(t));
  for (const auto& t : ev.T_bound) out.T_bound.push_back(to_rational_vector(t));
  for (const auto& a : ev.alpha) out.alpha.push_back(to_rational_vector(a));
  out.first_particle = ev.first_particle;
  out.N = to_rational_matrix(ev.N);
  out.N_bound = to_rational_matrix(ev.N_bound);
  out.positive_window = ev.positive_window;
  return out;
}

}  // namespace enrich
