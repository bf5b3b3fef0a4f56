// T^(k) of (2.7) in product form (lib/core/right_hand_side.hpp) against the
// direct sum T^(k) = d^k b(x; x)/dx^k − Σ_i Σ_t C(k,t) ρ^(−t) b_i^(t) d^(k−t)N_i^h/dx^(k−t),
// which shares only lagrange() and the basis vectors with it:
//   * in rationals the two are equal, every basis, every k ≤ 3, p = 1..4,
//     m = 0..p + 4, at random points, the nodes and the element ends;
//   * in double the product form is within its stated allowance
//     rhs(p, m, K, basis)·ε·T_bound of the exact value (roundoff.hpp), and next to
//     an FE node, where the direct sum cancels, it keeps its relative
//     accuracy (T_bound ≈ |T|) in the scaled and Legendre bases.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include "test_main.hpp"

#include "core/right_hand_side.hpp"
#include "core/roundoff.hpp"
#include "model/basis_values.hpp"
#include "model/fe_mesh.hpp"

#include <random>

using namespace enrich;

namespace {

/// The direct sum of (2.7), the definition, for the element e of mesh, and
/// the sum of the absolute values of its terms.
template <class S>
std::pair<std::vector<Vector<S>>, std::vector<Vector<S>>> direct_sum(const FeMesh<S>& mesh, int e, const S& x,
                                                                     const S& rho, int m, int K, Basis basis) {
  using std::abs;
  const LagrangeValues<S> fe = lagrange(mesh, e, x, K);
  Matrix<S> self = Matrix<S>::Zero(m + 1, K + 1);
  switch (basis) {
    case Basis::scaled: self(0, 0) = S(1); break;
    case Basis::legendre: self.col(0) = legendre_derivatives(S(0), m, 0).col(0); break;
    case Basis::global: self = monomial_derivatives(x, m, K); break;
  }
  std::vector<Vector<S>> T(K + 1), bound(K + 1);
  for (int k = 0; k <= K; ++k) {
    T[k] = self.col(k);
    bound[k] = self.col(k).cwiseAbs();
  }
  for (int i = 0; i <= mesh.order(); ++i) {
    const Matrix<S> Pi = basis_at(basis, mesh.node(fe.first_node + i), x, rho, m, K);
    for (int k = 0; k <= K; ++k) {
      S rho_t(1);
      for (int t = 0; t <= k; ++t) {
        const S c = S(binom(k, t)) / rho_t * fe.d(i, k - t);
        T[k] -= c * Pi.col(t);
        bound[k] += abs(c) * Pi.col(t).cwiseAbs();
        rho_t *= rho;
      }
    }
  }
  return {T, bound};
}

template <class S>
struct Product {
  std::vector<S> T, bound;
};
template <class S>
Product<S> product_form(const FeMesh<S>& mesh, int e, const S& x, const S& rho, int m, int K, Basis basis) {
  Product<S> out{std::vector<S>(static_cast<std::size_t>((K + 1) * (m + 1))), {}};
  out.bound = out.T;
  RightHandSide<S> rhs(mesh.order(), m, K, basis);
  rhs.template operator()<true>(&mesh.nodes()[static_cast<std::size_t>(mesh.first_node(e))], x, rho, out.T.data(),
                                out.bound.data(), m + 1);
  return out;
}

/// A mesh of three elements on [a, a + 3/2] with vertices 0, 1/2, 4/5, 3/2
/// shifted by a (non-uniform; a shift makes the global basis's nodes large).
template <class S>
FeMesh<S> mesh_of(int p, const Rational& a) {
  std::vector<S> v;
  for (const Rational& t : {Rational(0), Rational(1, 2), Rational(4, 5), Rational(3, 2)})
    v.push_back(ScalarTraits<S>::from_rational(a + t));
  return FeMesh<S>(v, p);
}

std::vector<Rational> points_in(const FeMesh<Rational>& mesh, int e, std::mt19937& gen) {
  std::vector<Rational> xs;
  for (int l = 0; l <= mesh.order(); ++l) xs.push_back(mesh.node(mesh.first_node(e) + l));
  std::uniform_int_distribution<int> num(1, 996);
  const Rational lo = mesh.vertices()[e], hi = mesh.vertices()[e + 1];
  for (int i = 0; i < 4; ++i) xs.push_back(lo + (hi - lo) * Rational(num(gen), 997));
  // Next to the element's left end, where the direct sum cancels. (Next to
  // an interior node T_{p+2} has a second zero, h_1(y) = Σ_i (x_i − x) = 0
  // at the centroid of the nodes, which no form of T escapes: x itself
  // carries an error of ε|x|.)
  xs.push_back(lo + Rational(1, 1 << 20));
  return xs;
}

}  // namespace

TEST_CASE("T^(k) in product form equals the direct sum of (2.7) exactly in rationals, every basis") {
  std::mt19937 gen(7);
  int compared = 0;
  for (int p = 1; p <= 4; ++p)
    for (int m = 0; m <= p + 4; ++m)
      for (Basis basis : all_bases()) {
        const FeMesh<Rational> mesh = mesh_of<Rational>(p, Rational(-3, 7));
        const Rational rho(7, 10);
        const int K = 3;
        for (int e = 0; e < mesh.elements(); ++e)
          for (const Rational& x : points_in(mesh, e, gen)) {
            const auto direct = direct_sum(mesh, e, x, rho, m, K, basis).first;
            const auto product = product_form(mesh, e, x, rho, m, K, basis);
            for (int k = 0; k <= K; ++k)
              for (int r = 0; r <= m; ++r) {
                INFO("p = " << p << ", m = " << m << ", basis " << basis_name(basis) << ", k = " << k << ", r = " << r
                            << ", x = " << rational_string(x));
                REQUIRE(product.T[static_cast<std::size_t>(k * (m + 1) + r)] == direct[k](r));
                ++compared;
              }
          }
      }
  CHECK(compared > 10000);
}

TEST_CASE("double T^(k) in product form is within rhs(p, m, K, basis)·ε·T_bound, and does not cancel as the direct sum does") {
  const double eps = std::numeric_limits<double>::epsilon();
  std::mt19937 gen(3);
  double worst_used = 0;  // max |T̂ − T| / (ε T_bound)
  // Per basis, normwise at k = 0, ‖T_bound‖∞/‖T‖∞: the product form's
  // largest and the direct sum's smallest over the points.
  double product_ratio[3] = {0, 0, 0}, direct_ratio[3];
  std::fill(std::begin(direct_ratio), std::end(direct_ratio), std::numeric_limits<double>::infinity());
  for (int p = 1; p <= 4; ++p)
    for (int m = p + 1; m <= p + 4; ++m)
      for (Basis basis : all_bases()) {
        const int b = static_cast<int>(basis);
        const Rational a = basis == Basis::global ? Rational(1000) : Rational(-3, 7);
        const FeMesh<Rational> exact_mesh = mesh_of<Rational>(p, a);
        // The double engine's own rounded nodes, converted exactly: the
        // comparison measures the arithmetic of the product form alone.
        const FeMesh<double> mesh = mesh_of<double>(p, a);
        std::vector<Rational> nodes;
        for (double v : mesh.nodes()) nodes.push_back(Rational(v));
        std::vector<Rational> vertices;
        for (double v : mesh.vertices()) vertices.push_back(Rational(v));
        const FeMesh<Rational> twin(vertices, p, nodes);
        const double rho = 5.5;  // ρ ≫ h, as in the scenes
        const int K = 2;
        for (int e = 0; e < mesh.elements(); ++e) {
          const auto xs = points_in(exact_mesh, e, gen);
          for (std::size_t i = 0; i < xs.size(); ++i) {
            const double x = static_cast<double>(xs[i]);
            const auto got = product_form(mesh, e, x, rho, m, K, basis);
            const auto want = product_form(twin, e, Rational(x), Rational(rho), m, K, basis);
            for (std::size_t v = 0; v < got.T.size(); ++v) {
              const int k = static_cast<int>(v) / (m + 1);
              const Rational err = abs(Rational(got.T[v]) - want.T[v]);
              const double allowed = roundoff::rhs(p, m, k, basis) * eps * got.bound[v];
              INFO("p = " << p << ", m = " << m << ", " << basis_name(basis) << ", x = " << x << ", entry " << v);
              CHECK(static_cast<double>(err) <= allowed);
              if (got.bound[v] > 0) worst_used = std::max(worst_used, static_cast<double>(err) / (eps * got.bound[v]));
            }
            const auto [T, bound] = direct_sum(mesh, e, x, rho, m, K, basis);
            double t_max = 0, bound_max = 0;
            for (int r = 0; r <= m; ++r) {
              t_max = std::max(t_max, std::abs(got.T[static_cast<std::size_t>(r)]));
              bound_max = std::max(bound_max, got.bound[static_cast<std::size_t>(r)]);
            }
            if (t_max == 0) continue;  // x is a node: T = 0 exactly
            product_ratio[b] = std::max(product_ratio[b], bound_max / t_max);
            direct_ratio[b] = std::min(direct_ratio[b], bound[0].lpNorm<Eigen::Infinity>() / T[0].lpNorm<Eigen::Infinity>());
          }
        }
      }
  MESSAGE("max error / (ε T_bound) = " << worst_used);
  for (Basis basis : all_bases())
    MESSAGE(basis_name(basis) << ": T_bound/|T| of the product form ≤ " << product_ratio[static_cast<int>(basis)]
                              << ", of the direct sum ≥ " << direct_ratio[static_cast<int>(basis)]);
  // Measured 2.85: the computed error stays well inside the count c ≥ 18.
  CHECK(worst_used > 0);
  CHECK(worst_used <= 4);
  // Measured: the product form 1 (scaled, global) and 1.08 (Legendre); the
  // direct sum ≥ 496, 1.6e6 and 132.
  const int scaled = static_cast<int>(Basis::scaled), global = static_cast<int>(Basis::global),
            legendre = static_cast<int>(Basis::legendre);
  CHECK(product_ratio[scaled] <= 1.0 + 1e-9);
  CHECK(product_ratio[global] <= 1.0 + 1e-9);
  CHECK(product_ratio[legendre] <= 1.2);
  CHECK(direct_ratio[scaled] >= 400);
  CHECK(direct_ratio[global] >= 1e6);
  CHECK(direct_ratio[legendre] >= 100);
}

// The diffuse operator's right-hand side T = D^k b(y; x) at y = x (EvalOptions::diffuse):
// closed forms written here, d^k/dy^k of ((x − y)/ρ)^n, of y^n and of L_n((x − y)/ρ),
// with L_n's coefficients from the explicit sum 2^(−n) Σ_j (−1)^j C(n,j) C(2n−2j, n) z^(n−2j).
TEST_CASE("the diffuse right-hand side is D^k of the basis at the point, every basis, k ≤ m, exactly") {
  const Rational rho(3, 8), x(5, 7);
  auto factorial = [](int n) {
    Rational f(1);
    for (int t = 2; t <= n; ++t) f *= t;
    return f;
  };
  for (int m = 1; m <= 6; ++m)
    for (int k = 0; k <= m; ++k)
      for (Basis basis : {Basis::scaled, Basis::global, Basis::legendre}) {
        CAPTURE(m);
        CAPTURE(k);
        CAPTURE(static_cast<int>(basis));
        RightHandSide<Rational> rhs(1, m, 0, basis, Mode::mls, k);
        std::vector<Rational> T(static_cast<std::size_t>(m + 1)), bound(T.size());
        const Rational nodes[2] = {Rational(0), Rational(1)};
        rhs.operator()<true>(nodes, x, rho, T.data(), bound.data(), m + 1);
        Rational rho_k(1);
        for (int t = 0; t < k; ++t) rho_k *= rho;
        const Rational sign = k % 2 == 0 ? Rational(1) : Rational(-1);
        for (int n = 0; n <= m; ++n) {
          CAPTURE(n);
          Rational want(0);
          if (basis == Basis::scaled && n == k) want = sign * factorial(k) / rho_k;
          if (basis == Basis::global && n >= k) {
            want = factorial(n) / factorial(n - k);
            for (int t = 0; t < n - k; ++t) want *= x;
          }
          if (basis == Basis::legendre && n >= k && (n - k) % 2 == 0) {
            const int j = (n - k) / 2;
            Rational c = Rational(binom(n, j) * binom(2 * n - 2 * j, n)) / Rational(Integer(1) << n);
            if (j % 2 == 1) c = -c;
            want = sign * c * factorial(k) / rho_k;  // L_n^(k)(0) = k! × the coefficient of z^k
          }
          CHECK(T[static_cast<std::size_t>(n)] == want);
          // The companion covers the value (the global basis's T_0 = 1 takes no rounding).
          if (basis != Basis::global || n > 0) CHECK(bound[static_cast<std::size_t>(n)] >= abs(want));
        }
      }
}
