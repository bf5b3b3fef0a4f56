// `enrich prove` on point clouds (lib/prove/cloud_regularity.hpp): the
// enclosure of M over a box holds at exact points inside it; a lattice with
// room is proved regular on its bounding box, and no exact point of a fine
// grid contradicts it; at ρ = h (a particle weighs alone) it is refuted at a
// singular point with the reason core/cloud_degeneracy gives. For a radial
// power window (lib/prove/cloud_radial.hpp): the Taylor polynomial of M_A is
// M_A exactly at exact points of a box, the enclosure holds there, M − M_A ⪰ 0
// (the Loewner bound), the same lattices are proved (counts asserted) and
// refuted; near-singular edges are left unproved, and said where; the
// windows that are not polynomials in ‖z‖² are not handled, and say why.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include "test_main.hpp"

#include "core/cloud_degeneracy.hpp"
#include "core/cloud_evaluator.hpp"
#include "prove/cloud_radial.hpp"
#include "prove/cloud_regularity.hpp"
#include "prove/exact_poly.hpp"

#include <cmath>

using namespace enrich;

namespace {

/// The 5 x 5 lattice of spacing 1/4, tensor cubic spline, m = 1, dilation ρ.
CloudSpec lattice(const std::string& rho) {
  std::string positions;
  for (int i = 0; i <= 4; ++i)
    for (int j = 0; j <= 4; ++j)
      positions += std::string(positions.empty() ? "" : ", ") + "[\"" + std::to_string(i) + "/4\", \"" +
                   std::to_string(j) + "/4\"]";
  return parse_cloud_scene("[cloud]\ndimension = 2\npositions = [" + positions + "]\ndilation = \"" + rho +
                               "\"\nwindow = \"cubic-spline\"\nform = \"tensor\"\n\n[enrichment]\nconsistency = 1\n",
                           "lattice.toml");
}

/// The same lattice with the radial window (1 − r²)^b and consistency m.
CloudSpec radial_lattice(const std::string& rho, int m, int b) {
  CloudSpec spec = lattice(rho);
  spec.m = m;
  spec.window = CloudWindow(Window::power(2, b), WindowForm::radial);
  return spec;
}

/// True when the symmetric A is positive semidefinite: LDLᵀ with the largest
/// remaining diagonal as pivot; a zero pivot must leave a zero block.
bool semidefinite(Matrix<Rational> A) {
  const Eigen::Index n = A.rows();
  for (Eigen::Index k = 0; k < n; ++k) {
    Eigen::Index p = k;
    for (Eigen::Index i = k + 1; i < n; ++i)
      if (A(i, i) > A(p, p)) p = i;
    if (A(p, p) < 0) return false;
    if (A(p, p) == 0) return A.bottomRightCorner(n - k, n - k).isZero();
    A.row(k).swap(A.row(p));
    A.col(k).swap(A.col(p));
    for (Eigen::Index i = k + 1; i < n; ++i) {
      const Rational f = A(i, k) / A(k, k);
      for (Eigen::Index j = k + 1; j < n; ++j) A(i, j) -= f * A(k, j);
    }
  }
  return true;
}

/// Σ_(j ∈ set) w_j(x) P(y_j) P(y_j)ᵀ with the window's own values and
/// y_j = (c − x_j)/ρ: the basis centred at c, or with c = x M's own.
Matrix<Rational> weighed(const Cloud<Rational>& cloud, const std::vector<int>& set, const Rational* x, const Rational* c) {
  const MultiIndices basis = cloud.basis();
  const int d = cloud.d, L = basis.size();
  Matrix<Rational> K = Matrix<Rational>::Zero(L, L);
  std::vector<Rational> P(static_cast<std::size_t>(L));
  for (const int j : set) {
    Rational z[3], y[3], w;
    for (int i = 0; i < d; ++i) {
      z[i] = (x[i] - cloud.point(j)[i]) / cloud.rho;
      y[i] = (c[i] - cloud.point(j)[i]) / cloud.rho;
    }
    CloudWindowTables<Rational>(cloud.window).values(z, d, 0, &w);
    basis.values(y, P.data());
    for (int a = 0; a < L; ++a)
      for (int b = 0; b < L; ++b) K(a, b) += w * P[static_cast<std::size_t>(a)] * P[static_cast<std::size_t>(b)];
  }
  return K;
}

/// A proof's claim held at points: M(x) of `spec` has rank `rank` at every
/// x of the exact 33 × 33 grid of [0, 1]².
void check_grid_rank(const CloudSpec& spec, int rank) {
  const Cloud<Rational> cloud = instantiate_cloud<Rational>(spec);
  const CloudSearch search = CloudSearch::of(cloud);
  for (int a = 0; a <= 32; ++a)
    for (int b = 0; b <= 32; ++b) {
      const Rational x[2] = {Rational(a, 32), Rational(b, 32)};
      CHECK(cloud_degeneracy(cloud, search, x).rank == rank);
    }
}

/// The proof of `spec` (depth 3, `threads`) refutes regularity at a 2D point
/// where the exact M is singular, with that point's reason; returns it.
prove::CloudRegularity check_refuted(const CloudSpec& spec, int threads) {
  const auto refuted = prove::prove_cloud_regularity(spec, 3, threads);
  CHECK(refuted.status == "refuted");
  REQUIRE(refuted.refuted_at.size() == 2);
  const Cloud<Rational> cloud = instantiate_cloud<Rational>(spec);
  const auto why = cloud_degeneracy(cloud, refuted.refuted_at.data());
  CHECK(why.rank < why.size);
  CHECK(refuted.reason == why.reason);
  return refuted;
}

}  // namespace
TEST_CASE("the cell-by-cell regularity proof: the enclosure holds, proved where regular, refuted where singular") {
  const CloudSpec roomy = lattice("3/8");
  const Cloud<Rational> cloud = instantiate_cloud<Rational>(roomy);
  const CloudSearch search = CloudSearch::of(cloud);
  // The cuts x_j ± ρ, x_j ± ρ/2, x_j are the multiples of 1/16: [7/16, 1/2] x [1/8, 3/16] is a cell.
  const prove::CellBox box{{Rational(15, 32), Rational(5, 32)}, {Rational(1, 32), Rational(1, 32)}};
  const auto g = prove::gram_enclosure(roomy, cloud, search, box);
  CloudEvaluator<Rational> ev(cloud, 0);
  for (int a = 0; a <= 4; ++a)
    for (int b = 0; b <= 4; ++b) {
      const Rational x[2] = {Rational(7, 16) + Rational(a, 4 * 16), Rational(1, 8) + Rational(b, 4 * 16)};
      REQUIRE(ev.reinit(x));
      const Rational u[2] = {x[0] - box.centre[0], x[1] - box.centre[1]};
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) {
          const Rational linear = g.centre(i, k) + g.gradient[0](i, k) * u[0] + g.gradient[1](i, k) * u[1];
          CHECK(abs(Rational(ev.gram(0)(i, k) - linear)) <= g.remainder(i, k));
        }
      if (a == 2 && b == 2) CHECK(ev.gram(0) == g.centre);  // the centre
    }
  CHECK(g.remainder.maxCoeff() > 0);
  // At the box's corners (|u| = h, where the remainder is largest) the bound
  // is reached to within a small factor: measured 0.30.
  double tightest = 0;
  for (int corner = 0; corner < 4; ++corner) {
    const Rational u[2] = {corner & 1 ? box.half[0] : Rational(-box.half[0]), corner & 2 ? box.half[1] : Rational(-box.half[1])};
    const Rational x[2] = {box.centre[0] + u[0], box.centre[1] + u[1]};
    REQUIRE(ev.reinit(x));
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) {
        const Rational r = abs(Rational(ev.gram(0)(i, k) - g.centre(i, k) - g.gradient[0](i, k) * u[0] - g.gradient[1](i, k) * u[1]));
        CHECK(r <= g.remainder(i, k));
        if (g.remainder(i, k) > 0) tightest = std::max(tightest, to_double(Rational(r / g.remainder(i, k))));
      }
  }
  MESSAGE("largest remainder / bound at the corners " << tightest);
  CHECK(tightest > 0.1);

  const auto proof = prove::prove_cloud_regularity(roomy, 8, 2);
  CHECK(proof.status == "proved");
  CHECK(proof.cells == 16 * 16);  // cuts at the multiples of 1/16 on each axis
  CHECK(proof.unproved == 0);
  check_grid_rank(roomy, 3);

  check_refuted(lattice("1/4"), 1);  // refuted at a vertex, before any depth

  CloudSpec radial = roomy;
  radial.window = CloudWindow(Window(WindowKind::cubic_spline), WindowForm::radial);
  const auto not_handled = prove::prove_cloud_regularity(radial);
  CHECK(not_handled.status == "not handled");
  CHECK(not_handled.reason.find("not a polynomial in the coordinates") != std::string::npos);
}

TEST_CASE("prove on radial windows: ψ's pieces in s, their ends, and the nonnegativity check") {
  std::string why;
  // (1 − r²)³: the window holds it as two pieces split at r = 1/2; here one, (1 − s)³.
  const auto power = prove::RadialPieces::of(CloudWindow(Window::power(2, 3), WindowForm::radial), why);
  REQUIRE(power);
  REQUIRE(power->pieces.size() == 1);
  CHECK(power->pieces[0].psi == std::vector<Rational>{1, -3, 3, -1});
  CHECK(power->degree == 3);
  CHECK(power->edge_zero);
  CHECK(power->piece_holding(Rational(1, 2), Rational(1)) == 0);   // ψ(1) = 0 = w on the edge
  CHECK(power->piece_holding(Rational(1, 2), Rational(11, 10)) == -1);  // the support circle crosses
  // A step in r: 1 on r ≤ 1/2, 1/2 beyond; in s the join is 1/4, where w = 1 (the lower piece).
  const Window step = Window::piecewise({Rational(1, 2), Rational(1)}, {{Rational(1)}, {Rational(1, 2)}});
  const auto steps = prove::RadialPieces::of(CloudWindow(step, WindowForm::radial), why);
  REQUIRE(steps);
  REQUIRE(steps->pieces.size() == 2);
  CHECK(steps->pieces[1].lo == Rational(1, 4));
  CHECK(!steps->pieces[1].lo_closed);
  CHECK(!steps->edge_zero);  // w(1) = 1/2 on the closed support
  CHECK(steps->piece_holding(Rational(0), Rational(1, 4)) == 0);
  CHECK(steps->piece_holding(Rational(1, 4), Rational(1, 2)) == -1);  // s = 1/4 is in the first piece
  CHECK(steps->piece_holding(Rational(3, 10), Rational(1)) == 1);
  // Bernstein: (s − 1/2)² ≥ 0 (one halving), s − 1/2 and (s − 1/2)² − 10⁻⁶ are not.
  CHECK(prove::bernstein_nonnegative({Rational(1, 4), Rational(-1), Rational(1)}, Rational(0), Rational(1)));
  CHECK(!prove::bernstein_nonnegative({Rational(-1, 2), Rational(1)}, Rational(0), Rational(1)));
  CHECK(!prove::bernstein_nonnegative({Rational(1, 4) - Rational(1, 1000000), Rational(-1), Rational(1)}, Rational(0),
                                      Rational(1)));
  CHECK(prove::bernstein_nonnegative({Rational(1, 4) + Rational(1, 1000000), Rational(-1), Rational(1)}, Rational(0),
                                     Rational(1)));
  CHECK(!prove::bernstein_nonnegative({Rational(1, 4) + Rational(1, 1000000), Rational(-1), Rational(1)}, Rational(0),
                                      Rational(1), 0));  // without halvings it is not shown
}

TEST_CASE("prove on radial windows: the Taylor polynomial is M_A exactly, the enclosure holds, and M − M_A ⪰ 0") {
  const CloudSpec spec = radial_lattice("5/8", 2, 3);
  const Cloud<Rational> cloud = instantiate_cloud<Rational>(spec);
  const CloudSearch search = CloudSearch::of(cloud);
  std::string why;
  const auto pieces = prove::RadialPieces::of(spec.window, why);
  REQUIRE(pieces);
  // The support circle of (1, 0) crosses this box (distance 0.48 to 0.63 > ρ).
  const prove::CellBox box{{Rational(15, 32), Rational(5, 32)}, {Rational(1, 16), Rational(1, 16)}};
  const auto gram = prove::radial_gram(spec, cloud, search, *pieces, box);
  REQUIRE(!gram.kept.empty());
  REQUIRE(!gram.dropped.empty());
  const auto g = prove::radial_enclosure(spec, gram, box);
  CHECK(g.dropped == static_cast<int>(gram.dropped.size()));
  CloudEvaluator<Rational> ev(cloud, 0);
  const int L = cloud.basis().size();
  double tightest = 0;
  bool lowered = false;
  for (int a = 0; a <= 4; ++a)
    for (int b = 0; b <= 4; ++b) {
      const Rational u[2] = {box.half[0] * Rational(a - 2, 2), box.half[1] * Rational(b - 2, 2)};
      const Rational x[2] = {box.centre[0] + u[0], box.centre[1] + u[1]};
      CAPTURE(to_double(x[0]));
      CAPTURE(to_double(x[1]));
      // K = M_A in the basis centred at c, with the window's own w_j: the
      // moments' polynomial is it exactly (w_j = ψ(s_j) on the box for j ∈ A).
      const Matrix<Rational> K = weighed(cloud, gram.kept, x, box.centre.data());
      CHECK(gram.at(spec, box, x) == K);
      if (a == 2 && b == 2) CHECK(K == g.centre);
      for (int i = 0; i < L; ++i)
        for (int k = 0; k < L; ++k) {
          const Rational r = abs(Rational(K(i, k) - g.centre(i, k) - g.gradient[0](i, k) * u[0] - g.gradient[1](i, k) * u[1]));
          CHECK(r <= g.remainder(i, k));
          if ((a == 0 || a == 4) && (b == 0 || b == 4) && g.remainder(i, k) > 0)
            tightest = std::max(tightest, to_double(Rational(r / g.remainder(i, k))));
        }
      // The Loewner bound in M's own basis: M(x) = M_A(x) + Σ_dropped w_j P_j P_jᵀ ⪰ M_A(x)
      // (A and the dropped hold every particle that weighs on the box), and
      // M_A = T(u) K T(u)ᵀ with T unit triangular: the same determinant.
      REQUIRE(ev.reinit(x));
      const Matrix<Rational> MA = weighed(cloud, gram.kept, x, x);
      CHECK(semidefinite(ev.gram(0) - MA));
      CHECK(ev.gram(0) - MA == weighed(cloud, gram.dropped, x, x));
      CHECK(prove::determinant(MA) == prove::determinant(K));
      lowered = lowered || ev.gram(0) != MA;
    }
  CHECK(lowered);  // a dropped particle weighs somewhere on the box
  CHECK(g.remainder.maxCoeff() > 0);
  MESSAGE("largest remainder / bound at the corners " << tightest);
  CHECK(tightest > 0.1);
}

TEST_CASE("prove on radial windows: proved, refuted, unproved where nearly singular, not handled where not polynomial") {
  // 5 x 5 lattice of spacing 1/4, linear MLS, (1 − r²)³, ρ = 3/8: ⌈1/ρ⌉ = 3 grid cells per axis.
  const CloudSpec roomy = radial_lattice("3/8", 1, 3);
  const auto proof = prove::prove_cloud_regularity(roomy, 8, 2);
  CHECK(proof.status == "proved");
  CHECK(proof.grid);
  CHECK(proof.axis_cells[0] == 3);
  CHECK(proof.cells == 3 * 3);
  CHECK(proof.unproved == 0);
  CHECK(proof.proved == 636);
  CHECK(proof.lowered == 448);  // proved with particles dropped (the Loewner bound at work)
  CHECK(proof.splits == 209);
  CHECK(proof.deepest == 4);
  const auto one_thread = prove::prove_cloud_regularity(roomy, 8, 1);
  CHECK(one_thread.proved == proof.proved);
  CHECK(one_thread.lowered == proof.lowered);
  CHECK(one_thread.splits == proof.splits);
  check_grid_rank(roomy, 3);

  // ρ = h, linear MLS: at a particle its neighbours sit on the support's edge, where w = 0.
  const auto refuted = check_refuted(radial_lattice("1/4", 1, 3), 2);
  CHECK(refuted.refuted_at == std::vector<Rational>{Rational(0), Rational(0)});  // the first cell's corner

  // Linear MLS with ρ = 7/25 just above √5/8: on the boundary's edge midpoints
  // (1/8, 0), … M is regular only through two particles at s = 0.9965, w ≈ 4·10⁻⁸.
  const CloudSpec thin = radial_lattice("7/25", 1, 3);
  const auto unproved = prove::prove_cloud_regularity(thin, 6, 2);
  CHECK(unproved.status == "unproved");
  CHECK(unproved.refuted_at.empty());
  CHECK(unproved.unproved > 0);
  REQUIRE(!unproved.unproved_boxes.empty());
  CHECK(unproved.reason.find("left at bisection depth 6") != std::string::npos);
  const Cloud<Rational> thin_cloud = instantiate_cloud<Rational>(thin);
  for (const auto& b : unproved.unproved_boxes) {
    CAPTURE(to_double(b.box.centre[0]));
    CAPTURE(to_double(b.box.centre[1]));
    CHECK(cloud_degeneracy(thin_cloud, b.box.centre.data()).regular());  // M is regular there: not refuted
    // Near a boundary edge's midpoint: one coordinate near 0 or 1, the other near an odd multiple of 1/8.
    const double x = to_double(b.box.centre[0]), y = to_double(b.box.centre[1]);
    const auto near_mid = [](double t) { return std::abs(std::fmod(t, 0.25) - 0.125) < 1.0 / 32; };
    const bool on_edge = ((std::min(y, 1 - y) < 1.0 / 32) && near_mid(x)) || ((std::min(x, 1 - x) < 1.0 / 32) && near_mid(y));
    CHECK(on_edge);
  }
  MESSAGE("unproved: " << unproved.reason);

  // Radial windows that are not polynomials in s = ‖z‖².
  for (const Window& w : {Window(WindowKind::cubic_spline), Window(WindowKind::wendland_c2),
                          Window::gaussian_shape(Rational(2, 5), true)}) {
    CloudSpec other = roomy;
    other.window = CloudWindow(w, WindowForm::radial);
    const auto not_handled = prove::prove_cloud_regularity(other);
    CAPTURE(w.name());
    CHECK(not_handled.status == "not handled");
    CHECK(not_handled.reason.find("not a polynomial in the coordinates") != std::string::npos);
  }
}
