// The Galerkin assembly of the enriched solve (lib/solve/assembly.hpp)
// against a dense assembly written out directly (issue 11, a guard for the
// mutation harness; the other guards of the numeric core are in
// test_core_guards.cpp, doctest's main in guards_main.cpp).
#include <doctest/doctest.h>

#include "scene_builder.hpp"
#include "solve/assembly.hpp"
#include "solve/enriched_space.hpp"

#include <cmath>
#include <limits>
#include <tuple>
#include <vector>

using namespace enrich;

namespace {
// An assembly written out directly: cells from CellSplitter, the affine map
// of the Gauss rule onto each cell, and a dense accumulation of
// κ N_a′ N_b′ + c N_a N_b and f N_a, with Σ|term| beside each entry.
struct DenseSystem {
  Matrix<double> A, A_abs;
  Vector<double> F, F_abs;
  Matrix<int> A_terms;  // how many terms each entry sums
  Vector<int> F_terms;
};
DenseSystem dense_assembly(const Problem<double>& pb, const solve::EnrichedSpace& space,
                           const model::TargetAt<double>& u, double kappa, double c, int q) {
  const int n = space.dofs();
  DenseSystem out{Matrix<double>::Zero(n, n), Matrix<double>::Zero(n, n), Vector<double>::Zero(n),
                  Vector<double>::Zero(n), Matrix<int>::Zero(n, n), Vector<int>::Zero(n)};
  const auto rule = solve::gauss_legendre<double>(q);
  solve::CellSplitter<double> cells(pb);
  solve::ShapeEvaluator<double> shapes(pb);
  solve::ShapeValues<double> sv;
  for (int e = 0; e < space.elements; ++e) {
    const std::vector<double> ends = cells(space, e);
    for (std::size_t k = 0; k + 1 < ends.size(); ++k) {
      // x = mid + half·ξ_i as in assemble(), so that the shape values are the
      // same bit for bit and only the sums differ; the weight is half·w_i.
      const double half = (ends[k + 1] - ends[k]) / 2, mid = (ends[k + 1] + ends[k]) / 2;
      for (int i = 0; i < q; ++i) {
        const double x = mid + half * rule.nodes[i], w = half * rule.weights[i];
        shapes(e, x, space.enriched[e] != 0, sv);
        std::vector<std::pair<int, std::pair<double, double>>> f;  // dof, (N, N′)
        for (int l = 0; l <= space.order; ++l) f.push_back({e * space.order + l, {sv.fe0[l], sv.fe1[l]}});
        for (std::size_t t = 0; t < sv.pa0.size(); ++t) {
          const int j = sv.first_particle + static_cast<int>(t);
          if (space.enriched[e] && j >= space.first[e] && j < space.last[e])
            f.push_back({space.dof_of_particle[j], {sv.pa0[t], sv.pa1[t]}});
        }
        const auto uu = u.up_to_second(x);
        const double rhs = c * uu[0] - kappa * uu[2];
        for (const auto& [a, va] : f) {
          out.F(a) += w * rhs * va.first;
          out.F_abs(a) += std::abs(w * rhs * va.first);
          ++out.F_terms(a);
          for (const auto& [b, vb] : f) {
            const double term = w * (kappa * va.second * vb.second + c * va.first * vb.first);
            out.A(a, b) += term;
            out.A_abs(a, b) += std::abs(w * kappa * va.second * vb.second) + std::abs(w * c * va.first * vb.first);
            ++out.A_terms(a, b);
          }
        }
      }
    }
  }
  return out;
}
}  // namespace

TEST_CASE("core: the Galerkin assembly equals a dense assembly written out directly, to a few ε per term") {
  for (const auto& case_ : {std::tuple{1, 2, "cubic-spline"}, std::tuple{2, 3, "quartic-spline"}}) {
    // Not a structured binding: INFO's lambda cannot capture one in clang 14 (the sanitizer build).
    const int p = std::get<0>(case_), m = std::get<1>(case_);
    const char* const window = std::get<2>(case_);
    test::SceneParams params;
    params.p = p;
    params.m = m;
    params.window = window;
    params.elements = 5;
    params.spacing = "1/10";
    params.rho = "0.35";
    const SceneSpec scene = test::make_scene(params);
    const Problem<double> pb = instantiate<double>(scene);
    std::vector<char> enriched(static_cast<std::size_t>(scene.vertices.size() - 1), 1);
    enriched[0] = 0;  // one plain FE element: both kinds of element are assembled
    const solve::EnrichedSpace space = solve::build_space(scene, enriched);
    // u = x³ − x + 1/3: f = c u − 6κx
    const model::Target target = model::Target::polynomial("polynomial", {Rational(1, 3), -1, 0, 1});
    const model::TargetAt<double> u(target, 2);
    const double kappa = 1.5, c = 2;
    const int q = 4;
    const auto sys = solve::assemble<double>(pb, space, u, kappa, c, q);
    const DenseSystem ref = dense_assembly(pb, space, u, kappa, c, q);
    // Both sum the same products (at most 5 roundings each: w, κ or c, two
    // shape values, the sum of the two parts) over the same n quadrature
    // points in different orders: γ_{n + 5} Σ|term| each, so the difference
    // is within 2 (n + 5) ε Σ|term| (first order, ε = 2u leaves the factor 2).
    const double eps = std::numeric_limits<double>::epsilon();
    const Matrix<double> A = Matrix<double>(sys.A);
    INFO("p = " << p << ", m = " << m);
    REQUIRE(A.rows() == ref.A.rows());
    CHECK(ref.A_abs.maxCoeff() > 0);
    for (Eigen::Index a = 0; a < A.rows(); ++a) {
      INFO("a = " << a);
      CHECK(std::abs(sys.F(a) - ref.F(a)) <= 2.0 * (ref.F_terms(a) + 5) * eps * ref.F_abs(a));
      for (Eigen::Index b = 0; b < A.cols(); ++b)
        CHECK(std::abs(A(a, b) - ref.A(a, b)) <= 2.0 * (ref.A_terms(a, b) + 5) * eps * ref.A_abs(a, b));
    }
  }
}
