// The radial window's part of the cloud regularity proof
// (prove/cloud_regularity.hpp states the method): ψ on its pieces in s = ‖z‖²
// with its nonnegativity checked, the Loewner set A of a box and the Taylor
// polynomial of K = M_A in the basis centred at the box's centre, and the
// enclosure the criterion takes.
#pragma once

#include "core/cloud_search.hpp"
#include "prove/cloud_regularity.hpp"

#include <optional>
#include <string>
#include <vector>

namespace enrich::prove {

/// w(z) = ψ(s), s = ‖z‖², on the closed support: ψ_p on (lo, hi], consecutive
/// pieces that are one polynomial merged; `lo_closed`, `hi_closed` say
/// whether ψ_p also equals w at s = lo and s = hi.
struct RadialPiece {
  Rational lo, hi;
  std::vector<Rational> psi;  ///< in s, lowest degree first
  bool lo_closed = true, hi_closed = true;
};
struct RadialPieces {
  std::vector<RadialPiece> pieces;
  int degree = 0;  ///< the highest degree of a ψ_p in s
  bool edge_zero = true;  ///< w = 0 at s = 1 (an open support, or ψ(1) = 0)
  Integer alpha = 1;      ///< the least common denominator of every ψ_p's coefficients
  std::vector<std::vector<Integer>> integer_psi;  ///< α ψ_p, per piece
  /// The pieces of a window with in_squares(), or nullopt with `why` when the
  /// window is not a polynomial in s or its ψ is not shown ≥ 0 on a piece.
  static std::optional<RadialPieces> of(const CloudWindow& window, std::string& why);
  /// The piece whose polynomial is w on all of [smin, smax], or −1.
  int piece_holding(const Rational& smin, const Rational& smax) const;
};

/// True when p ≥ 0 on [lo, hi] is shown by its Bernstein coefficients there,
/// after at most `halvings` de Casteljau halvings (false: not shown).
bool bernstein_nonnegative(const std::vector<Rational>& p, const Rational& lo, const Rational& hi, int halvings = 10);

/// On a box: the particles of A (w_j = ψ_p(s_j) on the box), those dropped
/// (they weigh somewhere on the box and are not in A), and the moments
/// H_γ(u) = Σ_(j∈A) ψ_p(‖t_j + u‖²) t_j^γ, |γ| ≤ 2m, t_j = (c − x_j)/ρ,
/// u = (x − c)/ρ, in MultiIndices(d, 2m) order: K_ab = H_(α_a + α_b). They are
/// accumulated in integers: with Δ the least common denominator of the t_j,i
/// (T_j = Δ t_j) and α that of ψ's coefficients, Ψ_j(v) = α Δ^D ψ_p(‖T_j + v‖²/Δ²)
/// (D = 2 deg ψ) has integer coefficients and
///   [u^k] H_γ = S_γ,k / (α Δ^(D + |γ| − |k|)),   S_γ,k = Σ_(j∈A) [v^k] Ψ_j T_j^γ,
/// so each coefficient is canonicalised once, not once per particle.
struct RadialGram {
  std::vector<int> kept, dropped;
  int d = 0, D = 0;
  Integer delta, alpha;
  std::vector<std::vector<Integer>> sums;  ///< S_γ,k at k_1 + (D + 1)(k_2 + (D + 1) k_3)
  std::vector<int> orders;                 ///< |γ| per moment

  std::size_t index(const Exponent& k) const;
  /// [u^k] H_γ, exactly.
  Rational coefficient(int g, const Exponent& k) const;
  /// K(x) = Σ_(j∈A) w_j(x) P(t_j) P(t_j)ᵀ at an exact x (d entries), from the moments.
  Matrix<Rational> at(const CloudSpec& spec, const CellBox& box, const Rational* x) const;
};
RadialGram radial_gram(const CloudSpec& spec, const Cloud<Rational>& cloud, const CloudSearch& search,
                       const RadialPieces& pieces, const CellBox& box);

/// K(c), ∂_i K(c) (x-units) and E₂ (see cloud_regularity.hpp) from the moments.
GramEnclosure radial_enclosure(const CloudSpec& spec, const RadialGram& gram, const CellBox& box);

}  // namespace enrich::prove
