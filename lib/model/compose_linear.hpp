// p(a + b t) for a polynomial p with rational coefficients, lowest degree
// first, by Horner's rule in the linear polynomial a + b t: the change of
// variable of a window piece (t = 1 − s, model/cloud_window.cpp) and of a
// Taylor expansion about a point (u = t − t_c, prove/cloud_regularity.cpp).
#pragma once

#include "arith/scalar.hpp"

#include <vector>

namespace enrich {

inline std::vector<Rational> compose_linear(const std::vector<Rational>& p, const Rational& a, const Rational& b) {
  std::vector<Rational> q;
  for (std::size_t n = p.size(); n-- > 0;) {
    std::vector<Rational> next(q.size() + 1, Rational(0));
    for (std::size_t i = 0; i < q.size(); ++i) {
      next[i] += q[i] * a;
      next[i + 1] += q[i] * b;
    }
    next[0] += p[n];
    q = std::move(next);
  }
  return q;
}

}  // namespace enrich
