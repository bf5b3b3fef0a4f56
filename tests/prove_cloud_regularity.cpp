// `enrich prove` on point clouds (lib/prove/cloud_regularity.hpp): the
// enclosure of M over a box holds at exact points inside it; a lattice with
// room is proved regular on its bounding box, and no exact point of a fine
// grid contradicts it; at ρ = h (a particle weighs alone) it is refuted at a
// singular point with the reason core/cloud_degeneracy gives; a radial window
// is not handled, and says so.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include "test_main.hpp"

#include "core/cloud_degeneracy.hpp"
#include "core/cloud_evaluator.hpp"
#include "prove/cloud_regularity.hpp"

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
  for (int a = 0; a <= 32; ++a)
    for (int b = 0; b <= 32; ++b) {
      const Rational x[2] = {Rational(a, 32), Rational(b, 32)};
      CHECK(cloud_degeneracy(cloud, search, x).rank == 3);
    }

  const CloudSpec tight = lattice("1/4");
  const auto refuted = prove::prove_cloud_regularity(tight, 3, 1);  // refuted at a vertex, before any depth
  CHECK(refuted.status == "refuted");
  REQUIRE(refuted.refuted_at.size() == 2);
  const Cloud<Rational> tight_cloud = instantiate_cloud<Rational>(tight);
  const auto why = cloud_degeneracy(tight_cloud, refuted.refuted_at.data());
  CHECK(why.rank < why.size);
  CHECK(refuted.reason == why.reason);

  CloudSpec radial = roomy;
  radial.window = CloudWindow(Window(WindowKind::cubic_spline), WindowForm::radial);
  const auto not_handled = prove::prove_cloud_regularity(radial);
  CHECK(not_handled.status == "not handled");
  CHECK(not_handled.reason.find("radial") != std::string::npos);
}
