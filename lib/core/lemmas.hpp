// The finite element sums and constants of Section 3:
//   S_{r,k}(x) = Σ_i (x − x_i)^r d^kN_i^h/dx^k(x)           Lemma 3.3, (3.4), (3.5)
//   t_r^(k)(x), t_r = q_r(0) − Σ_i q_r((x − x_i)/ρ) N_i^h   (3.17), Lemma 3.4
//   μ_{r,k} (after (3.5)), λ_{k,r} (3.16), Q_k (3.18), the h/ρ limit of Corollary 3.2,
//   and the binomial identity (3.9).
#pragma once

#include "arith/numeric_types.hpp"
#include "core/evaluator.hpp"

#include <cmath>
#include <vector>

namespace enrich {

/// S_{r,k} for r = 0..rmax, k = 0..K on the element of `fe`, with its
/// running-error companion Σ_i |x − x_i|^r |bound of N_i^(k)|.
template <class S>
struct FeMomentSums {
  Matrix<S> value;  ///< value(r, k) = S_{r,k}(x)
  Matrix<S> bound;
};

template <class S>
FeMomentSums<S> fe_moment_sums(const FeMesh<S>& mesh, const LagrangeValues<S>& fe, const S& x,
                               int rmax) {
  using std::abs;
  const int K = static_cast<int>(fe.d.cols()) - 1;
  FeMomentSums<S> out{Matrix<S>::Zero(rmax + 1, K + 1), Matrix<S>::Zero(rmax + 1, K + 1)};
  for (int i = 0; i < fe.d.rows(); ++i) {
    const S dx = x - mesh.node(fe.first_node + i), adx = abs(dx);
    S power(1), apower(1);
    for (int r = 0; r <= rmax; ++r) {
      for (int k = 0; k <= K; ++k) {
        out.value(r, k) += power * fe.d(i, k);
        out.bound(r, k) += apower * fe.bound(i, k);
      }
      power *= dx;
      apower *= adx;
    }
  }
  return out;
}

/// d^k t_r / dx^k for r = 0..rmax − K, k = 0..K, from the sums S_{r,k}:
///   t_0 = 1 − S_{0,0}, and for r ≥ 1 (proof of Lemma 3.4)
///   d^k t_r = −ρ^(−r) Σ_{ℓ=0}^{k} C(k,ℓ) r!/(r−k+ℓ)! S_{r−k+ℓ, ℓ}   (terms with r−k+ℓ < 0 vanish).
/// This route is independent of the engine's T^(k), which builds the same
/// numbers from P^(t)(z_i); the lemma-3.4 check compares the two.
template <class S>
FeMomentSums<S> t_derivatives(const FeMomentSums<S>& sums, const S& rho, int rmax) {
  using std::abs;
  const int K = static_cast<int>(sums.value.cols()) - 1;
  FeMomentSums<S> t{Matrix<S>::Zero(rmax + 1, K + 1), Matrix<S>::Zero(rmax + 1, K + 1)};
  for (int k = 0; k <= K; ++k) {
    t.value(0, k) = (k == 0 ? S(1) : S(0)) - sums.value(0, k);
    t.bound(0, k) = (k == 0 ? S(1) : S(0)) + sums.bound(0, k);
  }
  S rho_r(1);
  for (int r = 1; r <= rmax; ++r) {
    rho_r *= rho;
    for (int k = 0; k <= K; ++k) {
      S v(0), b(0);
      for (int l = 0; l <= k; ++l) {
        const int rr = r - k + l;
        if (rr < 0) continue;
        long long falling = 1;  // r!/(r−k+ℓ)!
        for (int f = rr + 1; f <= r; ++f) falling *= f;
        const S c = binomial<S>(k, l) * S(falling);
        v += c * sums.value(rr, l);
        b += c * sums.bound(rr, l);
      }
      t.value(r, k) = -v / rho_r;
      t.bound(r, k) = b / rho_r;
    }
  }
  return t;
}

/// μ_{r,k} = r! / ((r − (p+1))! (p+1−k)!) for r ≥ p+1 > k  (after (3.5)).
Integer mu(int p, int r, int k);
/// λ_{k,r} = r!/(r−k)! Σ_{ℓ=max(k−r+p+1,0)}^{k} C(k,ℓ) C(r−k, p+1−ℓ)  (3.16).
Integer lambda(int p, int k, int r);
/// Q_k of (3.18) (irrational in general: reported, never used in a test).
double Q(int p, int m, int k);
/// Lemma 3.5's hypothesis h ≤ Q_k ρ, decided exactly: it holds iff
/// λ_{k,r} (h/ρ)^(r−p−1) ≤ λ_{k,p+1} for r = p+2..m (always for m = p+1:
/// Q_k = 1 then and the condition is h ≤ ρ).
bool meets_Q_hypothesis(int p, int m, int k, const Rational& h_over_rho);
/// Corollary 3.2's limit min_{r=p+1..m} C(r,p+1)^(−1/(r−(p+1))), the r = p+1
/// term read as 1 (its exponent is −1/0); it equals Q_0 since λ_{0,r} = C(r,p+1).
double corollary32_limit(int p, int m);

/// Identity (3.9): Σ_{ℓ=k}^{r} (−1)^ℓ C(r,ℓ) ℓ!/(ℓ−k)! = 0 for r > k and
/// (−1)^r r! for k = r. Exact integer value and largest |term|.
struct Identity39 {
  Integer value;
  Integer largest_term;
};
Identity39 identity39_exact(int r, int k);

/// The same sum in a floating scalar, terms by the recurrence
/// term_{ℓ+1} = term_ℓ (r−ℓ)/(ℓ+1−k), term_k = r!/(r−k)!. Returns the sum
/// and Σ|terms|; a term that overflows gives a non-finite result.
template <class S>
std::pair<S, S> identity39_float(int r, int k) {
  using std::abs;
  S term(1);
  for (int f = r - k + 1; f <= r; ++f) term *= S(f);
  S sum(0), sum_abs(0);
  for (int l = k; l <= r; ++l) {
    sum += (l % 2 == 0) ? term : S(-term);
    sum_abs += abs(term);
    if (l < r) term = term * S(r - l) / S(l + 1 - k);
  }
  return {sum, sum_abs};
}

}  // namespace enrich
