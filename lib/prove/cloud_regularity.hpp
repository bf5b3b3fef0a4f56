// `enrich prove` on a point cloud: M(x) is proved positive definite, hence
// regular (Remark 2.3), at every x of the particles' bounding box, box by box,
// in exact rational arithmetic, for a tensor-product window and for a radial
// window that is a polynomial in s = ‖z‖² on its pieces.
//
// The criterion (both windows). On a closed box B with centre c and half
// widths h_i, let K(x) be a symmetric matrix polynomial with
// M(x) ⪰ T(x) K(x) T(x)ᵀ on B for a regular T(x) (K = M, T = I for a tensor
// window; below for a radial one), and write K(x) = K(c) + Σ_i ∂_i K(c)(x_i −
// c_i) + r(x) with |r(x)| ≤ E₂ entrywise on B. With K(c) positive definite (an
// exact LDLᵀ) and
//   η = Σ_i h_i ‖K(c)⁻¹ ∂_i K(c)‖∞ + ‖|K(c)⁻¹| E₂‖∞ < 1,
// K(x) = K(c)(I + K(c)⁻¹(K(x) − K(c))) is regular on all of B, hence positive
// definite there (it is at c, B is connected and the eigenvalues are
// continuous), and so is M(x) ⪰ T K Tᵀ ≻ 0. The norms are those of S⁻¹K(c)⁻¹ΔS with S the
// diagonal of powers of two nearest 1/√K(c)_aa (equilibration: a similarity,
// so the bound is the same statement, and far smaller where K's diagonal spans
// powers of the scaled distances). The signed first-order products keep their
// cancellation. Where η ≥ 1 the box is bisected along every axis (up to
// `max_depth` times); a centre where K(c) is singular and the exact M(c) is
// too, or a corner of a first-level box where M is singular, refutes
// regularity there, with the reason of core/cloud_degeneracy.
//
// Tensor-product windows: K = M. Along each axis i the window of particle j
// changes its polynomial piece only at x_j,i + ρ e, e ∈ {0, ±(the ends of φ's
// pieces)}; these coordinates cut the box into cells (the first-level boxes)
// on which every w_j is one polynomial, the product over i of a polynomial in
// z_i = (x_i − x_j,i)/ρ. On a cell each entry of M is
//   M_ab(x) = Σ_j Π_i q_(j,i)(z_i),   q_(j,i)(t) = φ_piece(t) t^(a_i + b_i),
// and expanding each q about the centre, q(t_c + u) = v + l u + r(u) with
// |r| ≤ R = Σ_(k ≥ 2) |c_k| (h/ρ)^k, bounds the remainder entrywise by
//   E₂ = Σ_j (Π_i (|v| + |l| h_i/ρ + R) − Π_i |v| − Σ_i |l| (h_i/ρ) Π_(k≠i) |v|).
//
// Radial windows w(z) = ψ(‖z‖²), ψ a polynomial ψ_p in s on each piece
// (s_(p−1), s_p] (CloudWindow::in_squares(): the power windows (1 − r^a)^b with
// a even, a user's pieces in even powers of r). Consecutive pieces that are one
// polynomial are merged (the window keeps (1 − r²)^b as two, split at r = 1/2).
//   * Nonnegativity. w ≥ 0 everywhere is checked here, not assumed: every
//     Bernstein coefficient of ψ_p on [s_(p−1), s_p] is ≥ 0, after at most 10
//     de Casteljau halvings (a window that fails is "not handled").
//   * Loewner bound. On a box B, s_j(x) = ‖x − x_j‖²/ρ² has its exact minimum
//     and maximum over B from the per-axis distances of x_j to B. A is the set
//     of particles whose range [min, max] lies in one piece, with its ends
//     where ψ_p equals w there (a join where ψ is continuous, the edge s = 1
//     of a closed support, or of an open one where ψ_p(1) = 0): on B,
//     w_j(x) = ψ_p(s_j(x)), a polynomial in x. Particles with min s_j ≥ 1 weigh
//     nothing on B but on its boundary, and every other particle (its support
//     circle, or a join circle, crosses B) is dropped: each contributes
//     w_j P_j P_jᵀ ⪰ 0, so M(x) ⪰ M_A(x) = Σ_(j∈A) w_j(x) P_j P_jᵀ on B.
//   * Frame. With t_j = (c − x_j)/ρ and u = (x − c)/ρ, P((x − x_j)/ρ) =
//     T(u) P(t_j), T(u)_αβ = C(α, β) u^(α−β) (β ≤ α) unit lower triangular in
//     the graded order, independent of j. So M_A(x) = T(u) K(x) T(u)ᵀ with
//     K(x) = Σ_(j∈A) ψ_p(‖t_j + u‖²) P(t_j) P(t_j)ᵀ (M_A in the basis centred
//     at c), and K ≻ 0 ⇔ M_A ≻ 0 on B. K's entries are the moments
//     H_γ(u) = Σ_(j∈A) ψ_p(‖t_j + u‖²) t_j^γ, |γ| ≤ 2m, polynomials in u of
//     degree 2 deg ψ (not 2 deg ψ + 2m as in the moving basis): K(c) = H_γ(0),
//     ∂_i K(c) = ρ⁻¹ [u_i] H_γ, and E₂ = Σ_(|k| ≥ 2) |[u^k] H_γ| (h/ρ)^k, the
//     coefficients summed over the particles before their absolute values.
//   * What is lost. A dropped particle's circle crosses B, so its r_j = √s_j
//     spans [r_min, r_max] ∋ 1 with r_max − r_min ≤ diam B/ρ, and it weighs at
//     most ψ(s_min) ≤ (1 − s_min)^b ≤ (2 diam B/ρ)^b on B for a window
//     vanishing at the edge like (1 − s)^b. For such a window in one piece (the
//     power windows) the method is complete: if M ≻ 0 on the closed bounding
//     box, some finite depth proves it. A box small enough around x drops only
//     particles with s_j(x) = 1, where w_j(x) = 0, so K(c) → M(x) and η → 0
//     as the box shrinks to x, and compactness gives one depth for all x. What
//     limits it is max_depth: near a point where M is nearly singular (regular
//     only through particles near their support's edge, just above the
//     minimum neighbour count) boxes are left at max_depth; they are counted
//     as unproved with where they are (the first ones and their hull) and the
//     status is "unproved". A window with ψ(1) > 0 on a closed support, or a
//     join where ψ does not vanish, loses a finite weight on every box that
//     circle crosses and may leave K singular there however small the box:
//     such boxes are unproved too, never wrongly proved.
//   * Grid. The first-level boxes are a grid of the bounding box with
//     ⌈L_i/ρ⌉ cells on axis i (side ≤ ρ). Bisection finds the scale the bound
//     needs, region by region, and a first level one step too coarse costs
//     at most 1/(2^d − 1) more boxes (each level has 2^d times as many),
//     while one too fine forces its side where larger boxes would do: on the
//     shipped 100-particle scene the proof takes 11.9, 15.0, 16.6, 16.4 and
//     15.8 thousand boxes from sides ρ, ρ/2, ρ/4, ρ/8, ρ/16, and sides ρ and
//     ρ/2 were the cheapest on three lattices too. Coarser than ρ is not
//     worth trying: such a box is crossed by most of the support circles of
//     the particles that weigh on it. The grid's nodes are the refutation
//     probes (the bounding box's corners among them).
//
// Radial windows that are not polynomials in s (splines and Wendland's in r,
// the Gaussian) make M(x) no polynomial in the coordinates on any box: they
// are "not handled", with that reason, as is the tensor Gaussian.
#pragma once

#include "core/cloud_search.hpp"
#include "model/lagrange.hpp"  // Matrix<S>
#include "scene/cloud_scene.hpp"

#include <nlohmann/json.hpp>

#include <ostream>
#include <string>
#include <vector>

namespace enrich::prove {

/// A box of the arrangement or the grid (or a part of one): its centre and half widths.
struct CellBox {
  std::vector<Rational> centre, half;
};

/// A box left at max_depth: where, and what failed there.
struct UnprovedBox {
  CellBox box;
  std::string cause;
};

struct CloudRegularity {
  std::string status;  ///< "proved", "refuted", "unproved" or "not handled"
  std::string reason;  ///< for "refuted" (the degeneracy), "unproved" and "not handled"
  std::vector<Rational> lower, upper;  ///< the box: the particles' bounding box
  bool grid = false;                   ///< first-level boxes from a grid (radial), not the arrangement
  long axis_cells[3] = {0, 0, 0};      ///< intervals per axis
  long cells = 0;                      ///< first-level boxes
  long proved = 0;                     ///< boxes proved (cells and their parts)
  long lowered = 0;                    ///< of those, proved with particles dropped (radial)
  long splits = 0;                     ///< boxes bisected
  long unproved = 0;                   ///< boxes left at max_depth
  int deepest = 0;                     ///< the deepest bisection used
  std::vector<Rational> refuted_at;    ///< a point where M is singular (a centre or a corner)
  std::vector<UnprovedBox> unproved_boxes;         ///< the first ones, in cell order (at most 10)
  std::vector<Rational> unproved_lower, unproved_upper;  ///< the hull of every unproved box
  double seconds = 0;
};

/// K at the box's centre c, its gradient ∂_i K(c) (x-units) and the entrywise
/// bound E₂ on |K(x) − K(c) − Σ_i ∂_i K(c)(x_i − c_i)| for every x of the
/// closed box (see above); `dropped` counts the particles left out (radial).
struct GramEnclosure {
  Matrix<Rational> centre;
  std::vector<Matrix<Rational>> gradient;
  Matrix<Rational> remainder;
  int dropped = 0;
};

/// The tensor-product window's enclosure of M; the box must lie in one cell.
GramEnclosure gram_enclosure(const CloudSpec& spec, const Cloud<Rational>& cloud, const CloudSearch& search,
                             const CellBox& box);

/// Proves M(x) regular on the particles' bounding box (see above), with
/// `threads` threads over the first-level boxes (the result does not depend on it).
CloudRegularity prove_cloud_regularity(const CloudSpec& spec, int max_depth = 8, int threads = 1);

/// `enrich prove`'s lines for a cloud: the box, the cells, the status and,
/// with `times`, the time and the time per cell (which plans larger clouds).
void print_cloud_regularity(std::ostream& out, const CloudSpec& spec, const CloudRegularity& r, bool times);
nlohmann::json cloud_regularity_json(const CloudSpec& spec, const CloudRegularity& r, bool times);

}  // namespace enrich::prove
