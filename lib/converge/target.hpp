// Target functions u for the interpolation studies of Section 3: the
// combined interpolant u^h + u^ρ of (2.1)–(2.3) is compared with u and its
// derivatives d^k u / dx^k.
//
//   poly-m      Σ_{n=0}^{m} x^n/(n+1): degree m, reproduced exactly by the
//               m-consistent interpolant (2.6), so in rationals the error is 0
//   poly-m+1    the same sum to degree m + 1: the first polynomial that is not
//               reproduced, |u|_{W^{m+1}_∞} = (m+1)!/(m+2)
//   poly:D      the same sum to a fixed degree D
//   sin         sin(2πx)
//   exp         exp(x)
//   atan50      atan(50(x − 1/2)): a steep layer of width ~1/50 at x = 1/2
//   expr:TEXT   a user expression in x, parsed by muparser (libmuparser-dev);
//               double engine only (muparser computes in double), value and
//               first derivative (muparser's Diff, a fourth-order central
//               difference: d/dx carries an error of about 1e-13·|u|)
//
// Polynomials are rational on rational points, so the exact engine takes
// them; the others need a floating engine (ScalarTraits<S>::is_exact false).
#pragma once

#include "arith/scalar.hpp"

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace mu {
class Parser;
}

namespace enrich::converge {

enum class TargetKind { polynomial, sine, exponential, steep_atan, expression };

class Target {
 public:
  /// Parses a target name; `m` resolves "poly-m" and "poly-m+1".
  /// Throws BadInput(field, name, why) for unknown names or bad expressions.
  static Target parse(const std::string& name, int m, const std::string& field);
  /// The names `parse` knows (for help texts).
  static std::string known_names();

  const std::string& name() const { return name_; }
  TargetKind kind() const { return kind_; }
  /// Polynomial degree (polynomial targets only).
  int degree() const { return degree_; }
  /// True when the exact engine can evaluate it (rational on rational x).
  bool is_rational() const { return kind_ == TargetKind::polynomial; }
  /// True when only the double engine can evaluate it (muparser expressions).
  bool double_only() const { return kind_ == TargetKind::expression; }
  /// Highest derivative order available.
  int max_derivative() const;

  /// d^k u/dx^k (x) for k = 0..K into out[0..K].
  template <class S>
  void derivatives(const S& x, int K, S* out) const;

 private:
  double expression_derivative(double x, int k) const;

  std::string name_;
  TargetKind kind_ = TargetKind::polynomial;
  int degree_ = 0;
  std::shared_ptr<mu::Parser> parser_;
  std::shared_ptr<double> variable_;
};

/// A target's derivatives at many points in one scalar (the sweeps' call).
/// A polynomial's derivatives are Horner sums on the coefficients of
/// d^k x^n/(n+1) = (n)_k x^(n−k)/(n+1), rounded into S once, not at every
/// point, and summed in place (no temporary per operation in MPFR or GMP);
/// Target::derivatives computes a polynomial through this class, the other
/// targets in Target::derivatives itself.
template <class S>
class TargetAt {
 public:
  TargetAt(const Target& u, int K) : u_(&u), K_(K) {
    if (K > u.max_derivative())
      throw std::logic_error("target " + u.name() + " has derivatives up to order " +
                             std::to_string(u.max_derivative()) + " only");
    if (u.kind() != TargetKind::polynomial) return;
    for (int k = 0; k <= K; ++k) {
      coefficients_.emplace_back();
      for (int n = k; n <= u.degree(); ++n) {
        long long falling = 1;
        for (int t = 0; t < k; ++t) falling *= n - t;
        coefficients_.back().push_back(S(falling) / S(n + 1));
      }
    }
  }
  /// d^k u/dx^k (x) for k = 0..K into out[0..K].
  void operator()(const S& x, S* out) const {
    if (coefficients_.empty()) return u_->derivatives(x, K_, out);
    for (int k = 0; k <= K_; ++k) {
      const std::vector<S>& c = coefficients_[static_cast<std::size_t>(k)];
      S& value = out[k];
      value = 0;
      for (std::size_t i = c.size(); i-- > 0;) {  // n = degree … k
        value *= x;
        value += c[i];
      }
    }
  }

 private:
  const Target* u_;
  int K_;
  std::vector<std::vector<S>> coefficients_;  ///< coefficients_[k][n − k] = (n)_k/(n+1)
};

template <class S>
void Target::derivatives(const S& x, int K, S* out) const {
  using std::atan;
  using std::cos;
  using std::exp;
  using std::sin;
  if (K > max_derivative())
    throw std::logic_error("target " + name_ + " has derivatives up to order " +
                           std::to_string(max_derivative()) + " only");
  switch (kind_) {
    case TargetKind::polynomial:  // Horner on (n)_k/(n+1), TargetAt's
      TargetAt<S>(*this, K)(x, out);
      return;
    case TargetKind::sine:
      if constexpr (!is_exact_v<S>) {
        // d^k sin(ωx) = ω^k sin(ωx + kπ/2): the cycle sin, cos, −sin, −cos.
        const S omega = S(8) * atan(S(1));
        const S s = sin(omega * x), c = cos(omega * x);
        S scale(1);
        for (int k = 0; k <= K; ++k) {
          const S base = (k % 4 == 0) ? s : (k % 4 == 1) ? c : (k % 4 == 2) ? S(-s) : S(-c);
          out[k] = scale * base;
          scale *= omega;
        }
        return;
      }
      break;
    case TargetKind::exponential:
      if constexpr (!is_exact_v<S>) {
        const S e = exp(x);
        for (int k = 0; k <= K; ++k) out[k] = e;
        return;
      }
      break;
    case TargetKind::steep_atan:
      if constexpr (!is_exact_v<S>) {
        // t = 50(x − 1/2): u = atan t, u' = 50/(1+t²), u'' = −2·50² t/(1+t²)²,
        // u''' = 50³ (6t² − 2)/(1+t²)³.
        const S a(50), t = a * (x - S(1) / S(2)), w = S(1) + t * t;
        out[0] = atan(t);
        if (K >= 1) out[1] = a / w;
        if (K >= 2) out[2] = -S(2) * a * a * t / (w * w);
        if (K >= 3) out[3] = a * a * a * (S(6) * t * t - S(2)) / (w * w * w);
        return;
      }
      break;
    case TargetKind::expression:
      if constexpr (std::is_same_v<S, double>) {
        for (int k = 0; k <= K; ++k) out[k] = expression_derivative(x, k);
        return;
      }
      break;
  }
  throw std::logic_error("target " + name_ + " cannot be evaluated in " + ScalarTraits<S>::name());
}

}  // namespace enrich::converge
