#include "core/lemmas.hpp"

#include <algorithm>
#include <limits>

namespace enrich {

namespace {
Integer factorial(int n) {
  Integer f(1);
  for (int i = 2; i <= n; ++i) f *= i;
  return f;
}
Integer choose(int n, int k) {
  if (k < 0 || k > n) return Integer(0);
  Integer c;
  mpz_bin_uiui(c.backend().data(), static_cast<unsigned long>(n), static_cast<unsigned long>(k));
  return c;
}
}  // namespace

Integer mu(int p, int r, int k) {
  return factorial(r) / (factorial(r - (p + 1)) * factorial(p + 1 - k));
}

Integer lambda(int p, int k, int r) {
  Integer sum(0);
  for (int l = std::max(k - r + p + 1, 0); l <= k; ++l) sum += choose(k, l) * choose(r - k, p + 1 - l);
  return factorial(r) / factorial(r - k) * sum;
}

double Q(int p, int m, int k) {
  if (m == p + 1) return 1.0;
  double q = std::numeric_limits<double>::infinity();
  const double top = lambda(p, k, p + 1).convert_to<double>();
  for (int r = p + 2; r <= m; ++r)
    q = std::min(q, std::pow(top / lambda(p, k, r).convert_to<double>(), 1.0 / (r - (p + 1))));
  return q;
}

bool meets_Q_hypothesis(int p, int m, int k, const Rational& h_over_rho) {
  if (m == p + 1) return h_over_rho <= 1;
  const Rational top(lambda(p, k, p + 1));
  Rational power = h_over_rho;  // (h/ρ)^(r−p−1)
  for (int r = p + 2; r <= m; ++r, power *= h_over_rho)
    if (Rational(lambda(p, k, r)) * power > top) return false;
  return true;
}

double corollary32_limit(int p, int m) {
  double q = 1.0;
  for (int r = p + 2; r <= m; ++r)
    q = std::min(q, std::pow(choose(r, p + 1).convert_to<double>(), -1.0 / (r - (p + 1))));
  return q;
}

Identity39 identity39_exact(int r, int k) {
  // term_ℓ = (−1)^ℓ r! / ((r−ℓ)! (ℓ−k)!), built by the exact recurrence.
  Integer term = factorial(r) / factorial(r - k);
  Identity39 out{Integer(0), Integer(0)};
  for (int l = k; l <= r; ++l) {
    out.value += (l % 2 == 0) ? term : Integer(-term);
    if (term > out.largest_term) out.largest_term = term;
    if (l < r) term = term * (r - l) / (l + 1 - k);
  }
  return out;
}

}  // namespace enrich
