// The dense sample on which L∞ norms are taken: n equispaced points per
// element, x_e + i h_e/n for i = 0..n−1, and b. Every element is sampled at
// the same relative positions at every refinement level, the element end
// points included (where derivatives of N_i^h jump; an interface point is
// evaluated in the element on its right, FeMesh::element_of). The points are
// exact rationals, rounded once into each engine's scalar (dense_sample_in
// rounds them without forming every rational where it can).
#pragma once

#include "arith/scalar.hpp"

#include <boost/multiprecision/gmp.hpp>

#include <limits>
#include <type_traits>
#include <vector>

namespace enrich::converge {

inline std::vector<Rational> dense_sample(const std::vector<Rational>& vertices, int per_element) {
  std::vector<Rational> x;
  x.reserve((vertices.size() - 1) * static_cast<std::size_t>(per_element) + 1);
  for (std::size_t e = 0; e + 1 < vertices.size(); ++e)
    for (int i = 0; i < per_element; ++i)
      x.push_back(vertices[e] + (vertices[e + 1] - vertices[e]) * Rational(i, per_element));
  x.push_back(vertices.back());
  return x;
}

/// Point i of dense_sample(vertices, per_element), alone.
inline Rational dense_sample_point(const std::vector<Rational>& vertices, int per_element, std::size_t i) {
  const std::size_t e = i / static_cast<std::size_t>(per_element);
  if (e + 1 >= vertices.size()) return vertices.back();
  const int j = static_cast<int>(i % static_cast<std::size_t>(per_element));
  return vertices[e] + (vertices[e + 1] - vertices[e]) * Rational(j, per_element);
}

/// dense_sample() rounded into S, each point correctly rounded, without
/// building the rationals where that is not needed: on an element with ends
/// A/D and B/D (one denominator), point i is (nA + i(B − A)) / (nD); when
/// n|A|, n|B|, n|B − A| and nD are integers exact in a hardware S, the
/// numerator is formed exactly in S and one IEEE division rounds the quotient
/// correctly. Elsewhere (and for MPFR and rationals) the rational is rounded.
template <class S>
std::vector<S> dense_sample_in(const std::vector<Rational>& vertices, int per_element) {
  std::vector<S> x;
  x.reserve((vertices.size() - 1) * static_cast<std::size_t>(per_element) + 1);
  using Integer = boost::multiprecision::mpz_int;
  for (std::size_t e = 0; e + 1 < vertices.size(); ++e) {
    bool exact_in_s = false;
    S nA(0), dBA(0), nD(1);
    if constexpr (std::is_floating_point_v<S>) {
      const Integer da = denominator(vertices[e]), db = denominator(vertices[e + 1]);
      const Integer D = lcm(da, db), n(per_element);
      const Integer A = numerator(vertices[e]) * (D / da), B = numerator(vertices[e + 1]) * (D / db);
      const Integer limit = Integer(1) << std::numeric_limits<S>::digits;
      exact_in_s = abs(n * A) < limit && abs(n * B) < limit && abs(n * (B - A)) < limit && n * D < limit;
      if (exact_in_s) {
        nA = static_cast<S>(n * A);
        dBA = static_cast<S>(B - A);
        nD = static_cast<S>(n * D);
      }
    }
    for (int i = 0; i < per_element; ++i) {
      if (exact_in_s) {
        x.push_back((nA + S(i) * dBA) / nD);  // exact numerator, one rounding
      } else {
        x.push_back(ScalarTraits<S>::from_rational(vertices[e] + (vertices[e + 1] - vertices[e]) * Rational(i, per_element)));
      }
    }
  }
  x.push_back(ScalarTraits<S>::from_rational(vertices.back()));
  return x;
}

}  // namespace enrich::converge
