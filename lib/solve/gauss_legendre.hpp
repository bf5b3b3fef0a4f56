// Gauss–Legendre rules on [−1, 1] in scalar S, by Newton's method on the
// three-term recurrence of the Legendre polynomials, started from the
// Tricomi approximation cos(π(i − 1/4)/(n + 1/2)) of the i-th root.
//
// Exact rationals have no Gauss points (they are irrational for n ≥ 2): the
// exact engine takes the 64-bit MPFR nodes and weights (the long double
// rule's precision) as exact rationals, so it solves exactly the discrete
// problem with those rational nodes. That rule integrates degree 2n − 1 to a
// relative 2⁻⁶⁴, far below the quadrature error that the solve estimates,
// and keeps the rationals short (wider nodes make the exact twin's
// rationals, and its run time, grow several-fold).
#pragma once

#include "arith/scalar.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

namespace enrich::solve {

template <class S>
struct QuadratureRule {
  std::vector<S> nodes, weights;  ///< on [−1, 1], ascending nodes
};

template <class S>
QuadratureRule<S> gauss_legendre(int n) {
  if (n < 1) throw std::logic_error("gauss_legendre needs n ≥ 1");
  if constexpr (is_exact_v<S>) {
    MpfrPrecisionScope scope(64);
    const auto r = gauss_legendre<Mpfr>(n);
    QuadratureRule<S> out;
    for (int i = 0; i < n; ++i) {
      out.nodes.push_back(ScalarTraits<Mpfr>::to_rational(r.nodes[i]));
      out.weights.push_back(ScalarTraits<Mpfr>::to_rational(r.weights[i]));
    }
    return out;
  } else {
    using std::abs;
    using std::acos;
    using std::cos;
    const S pi = acos(S(-1));
    QuadratureRule<S> out{std::vector<S>(n), std::vector<S>(n)};
    // Legendre P_n(x) and P_n′(x) by (k+1)P_{k+1} = (2k+1)xP_k − kP_{k−1}.
    auto legendre = [n](const S& x) {
      S p0(1), p1 = x;
      for (int k = 1; k < n; ++k) {
        S p2 = (S(2 * k + 1) * x * p1 - S(k) * p0) / S(k + 1);
        p0 = p1;
        p1 = p2;
      }
      if (n == 0) p1 = S(1);
      // P_n′ = n (x P_n − P_{n−1}) / (x² − 1)
      const S dp = S(n) * (x * p1 - p0) / (x * x - S(1));
      return std::pair<S, S>{p1, dp};
    };
    for (int i = 0; i < (n + 1) / 2; ++i) {
      S x = cos(pi * (S(i) + S(3) / S(4)) / (S(n) + S(1) / S(2)));
      // Newton converges quadratically from this start; stop when the step
      // no longer shrinks the iterate (a few ε of x) or after 100 steps.
      for (int it = 0; it < 100; ++it) {
        const auto [p, dp] = legendre(x);
        const S dx = p / dp;
        x -= dx;
        if (abs(dx) <= S(4) * ScalarTraits<S>::epsilon()) break;
      }
      const auto [p, dp] = legendre(x);
      (void)p;
      const S w = S(2) / ((S(1) - x * x) * dp * dp);
      out.nodes[n - 1 - i] = x;
      out.nodes[i] = -x;
      out.weights[i] = out.weights[n - 1 - i] = w;
    }
    if (n % 2 == 1) out.nodes[n / 2] = S(0);
    return out;
  }
}

}  // namespace enrich::solve
