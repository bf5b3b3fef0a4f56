// The refinement regimes of Remark 3.3 and the orders it predicts.
#pragma once

#include "arith/scalar.hpp"

#include <optional>
#include <string>

namespace enrich::converge {

/// both: h, particle spacing and ρ halved together; h: the mesh refined with
/// particles and ρ fixed; rho: particles and ρ refined (Hypothesis 2.1:
/// homothetic densification) with the mesh fixed.
enum class Regime { both, h, rho };

std::optional<Regime> parse_regime(const std::string& text);
std::string regime_name(Regime r);
/// "h" for both and h (the error is fitted against the element size), "rho"
/// for rho (against the dilation).
std::string fit_variable(Regime r);

/// The order of ‖d^k(u − u^h − u^ρ)‖_∞ that (3.25)/(3.29) and Remark 3.3
/// predict, and the rule that gives it. `restriction` says whether the mesh
/// restriction h/ρ ≤ Corollary 3.2's limit holds on the levels fitted; where
/// it fails, Theorem 3.3 / Corollary 3.3 give h^{p+1−k}[C₁h^q + C₂ρ]: with h
/// and ρ refined together that bounds the order below by p+1−k+min(q,1);
/// with h fixed and ρ ≪ h the bound tends to the floor C₁h^{m+1}, so the
/// error stagnates (order 0: Remark 3.3, "it is necessary to increase the
/// order of consistency").
struct Prediction {
  double order;
  std::string rule;
  bool at_least = false;  ///< the estimate only bounds the error: the order is ≥ this
};
Prediction predicted_order(Regime regime, int p, int m, int k, bool restriction);

/// Corollary 3.2's mesh restriction h/ρ ≤ min_{r=p+2..m} C(r,p+1)^(−1/(r−p−1))
/// and h/ρ ≤ 1 (the r = p + 1 term read as 1, as lemmas.hpp's
/// corollary32_limit does), decided exactly: (h/ρ)^(r−p−1) C(r,p+1) ≤ 1.
bool meets_corollary32(int p, int m, const Rational& h_over_rho);

}  // namespace enrich::converge
