#include "converge/regime.hpp"

namespace enrich::converge {

std::optional<Regime> parse_regime(const std::string& text) {
  if (text == "both") return Regime::both;
  if (text == "h") return Regime::h;
  if (text == "rho") return Regime::rho;
  return std::nullopt;
}

std::string regime_name(Regime r) {
  switch (r) {
    case Regime::both: return "both";
    case Regime::h: return "h";
    case Regime::rho: return "rho";
  }
  return "?";
}

std::string fit_variable(Regime r) { return r == Regime::rho ? "rho" : "h"; }

// (3.25): ‖d^k e‖ ≤ h^{p+1−k} [C₁ h^q + C₂ ρ^q] |u|_{m+1}, q = m − p.
//  both (ρ ∝ h):       h^{m+1−k}
//  h (ρ fixed):        h^{p+1−k} once C₁h^q < C₂ρ^q (asymptotically)
//  rho (h fixed):      ρ^q while C₁h^q ≪ C₂ρ^q
// Theorem 3.3 / Corollary 3.3 (no mesh restriction): ρ^q becomes ρ¹, so
//  both: at least h^{p+1−k} · h^{min(q,1)} (an upper bound on the error),
//  rho with ρ < h: C₂ρ ≪ C₁h^q, the floor C₁h^{m+1}: order 0,  h: unchanged.
Prediction predicted_order(Regime regime, int p, int m, int k, bool restriction) {
  const int q = m - p;
  if (restriction) {
    switch (regime) {
      case Regime::both: return {double(m + 1 - k), "Remark 3.3, h and rho together: m+1-k"};
      case Regime::h: return {double(p + 1 - k), "Remark 3.3, rho fixed, C1 h^q < C2 rho^q: p+1-k"};
      case Regime::rho: return {double(q), "Remark 3.3, h fixed, C1 h^q << C2 rho^q: q (in rho)"};
    }
  }
  switch (regime) {
    case Regime::both:
      return {double(p + 1 - k + std::min(q, 1)), "Corollary 3.3 (h/rho large), together: at least p+1-k+min(q,1)",
              true};
    case Regime::h: return {double(p + 1 - k), "Theorem 3.3 (h/rho large), rho fixed: p+1-k"};
    case Regime::rho:
      return {0.0, "Theorem 3.3 (h/rho large), h fixed: floor C1 h^(m+1), order 0 (Remark 3.3: raise m)"};
  }
  return {0, "?"};
}

bool meets_corollary32(int p, int m, const Rational& h_over_rho) {
  if (h_over_rho > 1) return false;  // the r = p + 1 term, read as 1 (lemmas.hpp)
  for (int r = p + 2; r <= m; ++r) {
    Rational power(1);
    for (int t = 0; t < r - p - 1; ++t) power *= h_over_rho;
    Integer c(1);
    for (int i = 1; i <= p + 1; ++i) c = c * (r - p - 1 + i) / i;
    if (power * Rational(c) > 1) return false;
  }
  return true;
}

}  // namespace enrich::converge
