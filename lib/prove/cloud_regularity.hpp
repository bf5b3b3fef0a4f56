// `enrich prove` on a point cloud with a tensor-product window: M(x) is
// proved positive definite, hence regular (Remark 2.3), at every x of the
// particles' bounding box, cell by cell, in exact rational arithmetic.
//
// Cells. Along each axis i the window of particle j changes its polynomial
// piece only at x_j,i + ρ e, e ∈ {0, ±(the ends of φ's pieces)}; these
// coordinates cut the box into cells on which every w_j is one polynomial,
// the product over i of a polynomial in z_i = (x_i − x_j,i)/ρ, and the set of
// weighing particles is fixed. On a closed cell B with centre c and half
// widths h_i each entry of M is
//   M_ab(x) = Σ_j Π_i q_(j,i)(z_i),   q_(j,i)(t) = φ_piece(t) t^(a_i + b_i),
// a sum of products of polynomials in one variable. Expanding each q about
// the centre, q(t_c + u) = v + l u + r(u) with |r| ≤ R = Σ_(k ≥ 2) |c_k| (h/ρ)^k,
// gives M(x) = M(c) + Σ_i ∂_i M(c)(x_i − c_i) + r(x), the remainder bounded
// entrywise by
//   E₂ = Σ_j (Π_i (|v| + |l| h_i/ρ + R) − Π_i |v| − Σ_i |l| (h_i/ρ) Π_(k≠i) |v|).
// With M(c) positive definite (an exact LDLᵀ) and
//   η = Σ_i h_i ‖M(c)⁻¹ ∂_i M(c)‖∞ + ‖|M(c)⁻¹| E₂‖∞ < 1,
// M(x) = M(c)(I + M(c)⁻¹(M(x) − M(c))) is regular on all of B, hence positive
// definite there (it is at c, and B is connected). The signed first-order
// products keep their cancellation. Where η ≥ 1 the box is bisected along
// every axis (up to `max_depth` times); a centre or a cell's corner where M
// itself is singular refutes regularity there, with the reason of
// core/cloud_degeneracy.
//
// A radial window's active sets change on circles (spheres) and its pieces
// are not polynomials in each coordinate: that arrangement is not handled,
// and the proof says so (status "not handled"), as it does for the Gaussian.
#pragma once

#include "core/cloud_search.hpp"
#include "model/lagrange.hpp"  // Matrix<S>
#include "scene/cloud_scene.hpp"

#include <nlohmann/json.hpp>

#include <ostream>
#include <string>
#include <vector>

namespace enrich::prove {

struct CloudRegularity {
  std::string status;  ///< "proved", "refuted", "unproved" or "not handled"
  std::string reason;  ///< for "refuted" (the degeneracy), "unproved" and "not handled"
  std::vector<Rational> lower, upper;  ///< the box: the particles' bounding box
  long axis_cells[3] = {0, 0, 0};      ///< intervals per axis
  long cells = 0;                      ///< cells of the arrangement
  long proved = 0;                     ///< boxes proved (cells and their parts)
  long splits = 0;                     ///< boxes bisected
  long unproved = 0;                   ///< boxes left at max_depth
  int deepest = 0;                     ///< the deepest bisection used
  std::vector<Rational> refuted_at;    ///< a point where M is singular (a centre or a corner)
  double seconds = 0;
};

/// A box of the arrangement (or a part of one): its centre and half widths.
struct CellBox {
  std::vector<Rational> centre, half;
};

/// M at the box's centre c, its gradient ∂_i M(c) (x-units) and the
/// entrywise bound E₂ on |M(x) − M(c) − Σ_i ∂_i M(c)(x_i − c_i)| for every x
/// of the closed box (see above). The box must lie in one cell.
struct GramEnclosure {
  Matrix<Rational> centre;
  std::vector<Matrix<Rational>> gradient;
  Matrix<Rational> remainder;
};
GramEnclosure gram_enclosure(const CloudSpec& spec, const Cloud<Rational>& cloud, const CloudSearch& search,
                             const CellBox& box);

/// Proves M(x) regular on the particles' bounding box (see above), with
/// `threads` threads over the cells (the result does not depend on it).
CloudRegularity prove_cloud_regularity(const CloudSpec& spec, int max_depth = 8, int threads = 1);

/// `enrich prove`'s lines for a cloud: the box, the cells, the status and,
/// with `times`, the time and the time per cell (which plans larger clouds).
void print_cloud_regularity(std::ostream& out, const CloudSpec& spec, const CloudRegularity& r, bool times);
nlohmann::json cloud_regularity_json(const CloudSpec& spec, const CloudRegularity& r, bool times);

}  // namespace enrich::prove
