// Where M(x) is regular, exactly (Remark 2.3 (i)): in 1D, with distinct
// particles, M(x) is regular iff more than m particles have |x − x_j| < ρ
// (φ > 0 exactly there; 1D patterns of distinct particles are never
// degenerate). The checks a scene reader runs on all of [a, b], and a locally
// enriched solve on its enriched elements, with the dilation that would cure
// a refusal.
#pragma once

#include "scene/scene.hpp"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace enrich {

/// The smallest x of the closed intervals `where` (ascending, disjoint) at
/// which fewer than m + 1 of the ascending particles xs have |x − x_j| < ρ,
/// or none when M(x) is regular on all of them. Exact and O(particles +
/// intervals).
std::optional<Rational> first_singular_point(const std::vector<Rational>& xs, int m, const Rational& rho,
                                             const std::vector<std::pair<Rational, Rational>>& where);

/// The same with per-particle dilations ρ_j = radii[j]: the first x of
/// `where` with at most m particles having |x − x_j| < ρ_j. Exact, O(n log n).
std::optional<Rational> first_singular_point(const std::vector<Rational>& xs, const std::vector<Rational>& radii, int m,
                                             const std::vector<std::pair<Rational, Rational>>& where);

/// Throws BadInput (field `origin: particles`, naming the first such x)
/// unless M(x) is regular at every x of [a, b].
void require_regular_gram(const SceneSpec& s, const std::string& origin);
/// The same on the elements e with on_elements[e] ≠ 0 only (a locally
/// enriched solve); the error says "on an enriched element".
void require_regular_gram_on(const SceneSpec& s, const std::vector<char>& on_elements, const std::string& where);

/// Remark 2.3 (i) for ascending particles xs (more than m of them): M(x) is
/// regular at every x of [lo, hi] iff ρ > ρ₀ = sup_x d_{m+1}(x), the distance
/// from x to its (m+1)-th nearest particle. Returns ρ₀, exactly.
Rational smallest_regular_dilation(const std::vector<Rational>& xs, int m, const Rational& lo, const Rational& hi);
/// The cure a refused regularity names: "every dilation ρ > ρ₀ makes it
/// regular …", or that there are too few particles for any ρ.
std::string regular_dilation_advice(const std::vector<Rational>& xs, int m, const Rational& lo, const Rational& hi);

}  // namespace enrich
