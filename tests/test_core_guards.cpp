// Guards of the numeric core (issue 11, the mutation harness's tests): each
// phase of the engine recomputed another way and compared.
//
// Exact phases are compared in rationals, value for value, against a route
// that shares no formula with the engine: every function of x is an exact
// polynomial on the piece of the windows that holds the point (the splines
// from their r-forms, N_i^h as a product of linear factors), differentiated
// term by term, so M^(k) and T^(k) come without Lemma 3.2's Leibniz sums, the
// product form of S_{r,0} or the binomials of the engine; α^(k) must satisfy
// the differentiated system Σ_s C(k,s) M^(k−s) α^(s) = T^(k) with those M
// and T; N_j^ρ(k) is α^(s)ᵀ times the derivatives of the polynomial P(z_j)φ_j;
// and the shape functions reproduce x^r, r ≤ m, with every derivative
// (Lemma 3.1). The Gauss–Legendre rules of the solve are checked against
// exact integrals within an allowance counted in ε (the assembly's guard is
// tests/test_solve_guards.cpp: it needs the solve's headers, which compile
// slowly, and the harness rebuilds only the executable a mutation names).
// doctest's main is in guards_main.cpp, so that a mutation recompiles only
// this file.
#include "test_main.hpp"

#include "model/legendre_basis.hpp"
#include "model/polynomial_basis.hpp"
#include "solve/gauss_legendre.hpp"

#include <cmath>
#include <vector>

using namespace enrich;

namespace {

// ---- exact polynomials in one variable -------------------------------------

struct Poly {
  std::vector<Rational> c;  // Σ_n c[n] x^n
  Poly(Rational v = Rational(0)) : c{std::move(v)} {}  // NOLINT: constants convert
  static Poly line(const Rational& a, const Rational& b) {  // a + b x
    Poly p(a);
    p.c.push_back(b);
    return p;
  }
};
Poly operator+(Poly a, const Poly& b) {
  if (a.c.size() < b.c.size()) a.c.resize(b.c.size(), Rational(0));
  for (std::size_t n = 0; n < b.c.size(); ++n) a.c[n] += b.c[n];
  return a;
}
Poly operator*(const Rational& s, Poly a) {
  for (auto& v : a.c) v *= s;
  return a;
}
Poly operator-(const Poly& a, const Poly& b) { return a + Rational(-1) * b; }
Poly operator*(const Poly& a, const Poly& b) {
  Poly r;
  r.c.assign(a.c.size() + b.c.size() - 1, Rational(0));
  for (std::size_t i = 0; i < a.c.size(); ++i)
    for (std::size_t j = 0; j < b.c.size(); ++j) r.c[i + j] += a.c[i] * b.c[j];
  return r;
}
Poly power(const Poly& a, int n) {
  Poly r(Rational(1));
  for (int i = 0; i < n; ++i) r = r * a;
  return r;
}
/// d^k f/dx^k at x: the coefficients differentiated k times, then Horner.
Rational derivative(Poly f, int k, const Rational& x) {
  for (int t = 0; t < k; ++t) {
    if (f.c.size() == 1) return Rational(0);
    for (std::size_t n = 1; n < f.c.size(); ++n) f.c[n - 1] = Rational(static_cast<long>(n)) * f.c[n];
    f.c.pop_back();
  }
  Rational v(0);
  for (std::size_t n = f.c.size(); n-- > 0;) v = v * x + f.c[n];
  return v;
}

// φ((x − x_j)/ρ) on the piece that holds x0, as a polynomial in x, from the
// splines written in r = |z| (window.hpp's header): cubic 2/3 − 4r² + 4r³ for
// r ≤ 1/2, 4/3 − 4r + 4r² − (4/3)r³ for 1/2 < r ≤ 1; quartic 1 − 6r² + 8r³ − 3r⁴.
// Both are C² at their joins and at r = 1 (and even at 0 up to the second
// derivative), so either side of a join gives the same derivatives k ≤ 2.
Poly window_poly(WindowKind kind, const Rational& xj, const Rational& rho, const Rational& x0) {
  const Rational z0 = (x0 - xj) / rho;
  const Rational r0 = z0 < 0 ? Rational(-z0) : z0;
  if (r0 > 1) return Poly(Rational(0));
  std::vector<Rational> c;
  if (kind == WindowKind::quartic_spline) c = {1, 0, -6, 8, -3};
  else if (r0 * 2 <= 1) c = {Rational(2, 3), 0, -4, 4};
  else c = {Rational(4, 3), -4, 4, Rational(-4, 3)};
  const Rational sign = z0 < 0 ? Rational(-1) : Rational(1);
  const Poly r = Poly::line(-sign * xj / rho, sign / rho);  // ±(x − x_j)/ρ
  Poly v(c.back());
  for (std::size_t n = c.size() - 1; n-- > 0;) v = v * r + Poly(c[n]);
  return v;
}

Rational ipow(const Rational& x, int n) {
  Rational v(1);
  for (int i = 0; i < n; ++i) v *= x;
  return v;
}

/// n (n − 1) ··· (n − k + 1)
Rational falling_exact(int n, int k) {
  Rational f(1);
  for (int i = 0; i < k; ++i) f *= n - i;
  return f;
}

Rational choose(int n, int k) {
  Rational c(1);
  for (int i = 1; i <= k; ++i) c = c * (n - k + i) / i;
  return c;
}

// ---- the independent route at one point --------------------------------------

struct Reference {
  std::vector<Matrix<Rational>> M;            // M^(k)(x0)
  std::vector<Vector<Rational>> T;            // T^(k)(x0)
  std::vector<std::vector<Poly>> Pphi;        // neighbour j of I_x^ρ, entry a: z_j^a φ_j as a polynomial in x
  std::vector<Rational> nodes;                // the element's nodes ξ_l
  std::vector<Poly> fe;                       // N_l^h
};

Reference reference(const Problem<Rational>& pb, const Rational& x0, int K) {
  const int m = pb.m;
  const Rational& rho = pb.particles.rho();
  Reference ref;
  // Every particle: those outside the support have φ ≡ 0 near x0.
  std::vector<Poly> moment(2 * m + 1, Poly(Rational(0)));  // Σ_j z_j^n φ_j
  for (int j = 0; j < pb.particles.count(); ++j) {
    const Rational& xj = pb.particles.position(j);
    const Poly phi = window_poly(pb.window.kind(), xj, rho, x0);
    const Poly z = Poly::line(-xj / rho, Rational(1) / rho);
    for (int n = 0; n <= 2 * m; ++n) moment[n] = moment[n] + power(z, n) * phi;
  }
  const auto [first, last] = pb.particles.neighbours(x0);
  for (int j = first; j < last; ++j) {
    const Rational& xj = pb.particles.position(j);
    const Poly phi = window_poly(pb.window.kind(), xj, rho, x0);
    const Poly z = Poly::line(-xj / rho, Rational(1) / rho);
    std::vector<Poly> row;
    for (int a = 0; a <= m; ++a) row.push_back(power(z, a) * phi);
    ref.Pphi.push_back(row);
  }
  const int e = pb.mesh.element_of(x0), p = pb.p();
  for (int l = 0; l <= p; ++l) ref.nodes.push_back(pb.mesh.node(pb.mesh.first_node(e) + l));
  for (int l = 0; l <= p; ++l) {
    Poly N(Rational(1));
    for (int n = 0; n <= p; ++n)
      if (n != l) N = (Rational(1) / (ref.nodes[l] - ref.nodes[n])) * (N * Poly::line(-ref.nodes[n], Rational(1)));
    ref.fe.push_back(N);
  }
  for (int k = 0; k <= K; ++k) {
    Matrix<Rational> Mk(m + 1, m + 1);
    for (int a = 0; a <= m; ++a)
      for (int b = 0; b <= m; ++b) Mk(a, b) = derivative(moment[a + b], k, x0);
    ref.M.push_back(Mk);
    // T_a = δ_a0 − Σ_l ((x − ξ_l)/ρ)^a N_l^h  (2.7); plain MLS: T = P(0) = e_0
    Vector<Rational> Tk(m + 1);
    for (int a = 0; a <= m; ++a) {
      Poly t(Rational(a == 0 ? 1 : 0));
      for (int l = 0; !pb.mls() && l <= p; ++l) t = t - power(Poly::line(-ref.nodes[l] / rho, Rational(1) / rho), a) * ref.fe[l];
      Tk(a) = derivative(t, k, x0);
    }
    ref.T.push_back(Tk);
  }
  return ref;
}

struct GuardScene {
  int p, m, K;
  WindowKind window;
  Mode mode = Mode::enriched;
};

// Non-uniform vertices and particles (jittered by ±1/200 on a 1/12 grid, a few
// outside [0, 1]); ρ = (m + 2)/20 keeps ≥ m + 1 particles with φ > 0 everywhere.
Problem<Rational> guard_problem(const GuardScene& g) {
  const std::vector<Rational> vertices{0, Rational(2, 7), Rational(1, 2), Rational(4, 5), 1};
  std::vector<Rational> x;
  for (int j = -4; j <= 16; ++j) x.push_back(Rational(j, 12) + Rational(j % 2 == 0 ? 1 : -1, 200));
  return Problem<Rational>{FeMesh<Rational>(vertices, g.p), Particles<Rational>(x, Rational(g.m + 2, 20)),
                           Window(g.window), g.m, g.mode};
}

const std::vector<GuardScene>& guard_scenes() {
  static const std::vector<GuardScene> s{
      {1, 2, 1, WindowKind::cubic_spline},   {1, 4, 1, WindowKind::quartic_spline},
      {2, 3, 2, WindowKind::cubic_spline},   {2, 5, 2, WindowKind::quartic_spline},
      {3, 5, 2, WindowKind::cubic_spline},   {3, 6, 2, WindowKind::quartic_spline},
      {4, 6, 2, WindowKind::cubic_spline},
      // Plain MLS (issue 15): no FE part, T = P(0); m = 1 < K = 2 reaches the
      // (3.24) terms q_s^(t) with t > m, which vanish.
      {1, 1, 2, WindowKind::cubic_spline, Mode::mls}, {1, 2, 2, WindowKind::quartic_spline, Mode::mls},
      {2, 4, 2, WindowKind::cubic_spline, Mode::mls}};
  return s;
}

// Random points, FE nodes (T = 0 there), an interface, and points where a
// particle sits at a cubic breakpoint (z = ±1/2) or at the edge of the support.
std::vector<Rational> guard_points(const Problem<Rational>& pb, unsigned seed) {
  std::mt19937 gen(seed);
  std::vector<Rational> x{Rational(0), Rational(1), Rational(1, 2)};
  for (int i = 0; i < 5; ++i) x.push_back(test::random_rational(gen, Rational(0), Rational(1)));
  x.push_back(pb.mesh.node(pb.mesh.first_node(1) + (pb.p() > 1 ? 1 : 0)));  // an interior node (p > 1)
  const Rational& rho = pb.particles.rho();
  for (const Rational& offset : {Rational(1, 2) * rho, Rational(-1, 2) * rho, rho})
    x.push_back(pb.particles.position(8) + offset);
  return x;
}

std::string text(const Rational& x) { return rational_string(x); }

}  // namespace

TEST_CASE("core: P(z) and the Legendre basis with their derivatives equal the explicit polynomials, exactly") {
  const std::vector<Rational> zs{-1, Rational(-3, 7), 0, Rational(2, 5), 1, Rational(5, 3)};
  for (const Rational& z0 : zs)
    for (int m = 0; m <= 9; ++m) {
      const int K = 3;
      const Matrix<Rational> D = monomial_derivatives(z0, m, K);
      const Matrix<Rational> L = legendre_derivatives(z0, m, K);
      for (int n = 0; n <= m; ++n) {
        // L_n(z) = 2^(−n) Σ_i (−1)^i C(n,i) C(2n−2i, n) z^(n−2i)
        Poly legendre(Rational(0));
        for (int i = 0; 2 * i <= n; ++i) {
          Poly term(Rational(i % 2 == 0 ? 1 : -1) * choose(n, i) * choose(2 * n - 2 * i, n) / ipow(Rational(2), n));
          legendre = legendre + term * power(Poly::line(0, 1), n - 2 * i);
        }
        for (int a = 0; a <= K; ++a) {
          INFO("z = " << text(z0) << ", m = " << m << ", n = " << n << ", a = " << a);
          CHECK(D(n, a) == derivative(power(Poly::line(0, 1), n), a, z0));
          CHECK(L(n, a) == derivative(legendre, a, z0));
        }
      }
    }
}

TEST_CASE("core: M^(k), T^(k), α^(k) and N_j^ρ(k) equal an independent exact construction") {
  unsigned seed = 3;
  long compared = 0;
  for (const GuardScene& g : guard_scenes()) {
    const Problem<Rational> pb = guard_problem(g);
    for (const Rational& x0 : guard_points(pb, seed++)) {
      INFO("p = " << g.p << ", m = " << g.m << ", K = " << g.K << ", window " << pb.window.name() << ", x = " << text(x0));
      const auto ev = evaluate(pb, x0, g.K, text(x0), EvalOptions{Basis::scaled, core::Factorisation::lu});
      const Reference ref = reference(pb, x0, g.K);
      REQUIRE(static_cast<std::size_t>(ev.N.rows()) == ref.Pphi.size());
      for (int k = 0; k <= g.K; ++k) {
        INFO("k = " << k);
        CHECK(ev.gram[k] == ref.M[k]);  // (2.8), Lemma 3.2
        CHECK(ev.T[k] == ref.T[k]);     // (2.7)
        // The differentiated system of the proof of Lemma 3.6.
        Vector<Rational> lhs = Vector<Rational>::Zero(g.m + 1);
        for (int s = 0; s <= k; ++s) lhs += choose(k, s) * (ref.M[k - s] * ev.alpha[s]);
        CHECK(lhs == ref.T[k]);
        // (3.24) as the derivative of the product α(x)ᵀ P(z_j) φ_j(x).
        for (int j = 0; j < ev.N.rows(); ++j) {
          Rational N(0);
          for (int s = 0; s <= k; ++s)
            for (int a = 0; a <= g.m; ++a) N += choose(k, s) * ev.alpha[s](a) * derivative(ref.Pphi[j][a], k - s, x0);
          CHECK(ev.N(j, k) == N);
          ++compared;
        }
      }
    }
  }
  CHECK(compared > 1000);
}

TEST_CASE("core: the shape functions reproduce x^r, r ≤ m, with every derivative (Lemma 3.1), exactly") {
  unsigned seed = 5;
  for (const GuardScene& g : guard_scenes()) {
    const Problem<Rational> pb = guard_problem(g);
    for (const Rational& x0 : guard_points(pb, seed++)) {
      INFO("p = " << g.p << ", m = " << g.m << ", x = " << text(x0));
      const auto ev = evaluate(pb, x0, g.K, text(x0), EvalOptions{Basis::scaled, core::Factorisation::lu});
      for (int r = 0; r <= g.m; ++r)
        for (int k = 0; k <= g.K; ++k) {
          Rational sum(0);
          for (int i = 0; !pb.mls() && i < ev.fe.d.rows(); ++i) sum += ipow(pb.mesh.node(ev.fe.first_node + i), r) * ev.fe.d(i, k);
          for (int j = 0; j < ev.N.rows(); ++j) sum += ipow(pb.particles.position(ev.first_particle + j), r) * ev.N(j, k);
          INFO("r = " << r << ", k = " << k);
          CHECK(sum == (k > r ? Rational(0) : Rational(falling_exact(r, k) * ipow(x0, r - k))));
        }
    }
  }
}

TEST_CASE("core: N_j^ρ does not depend on the basis: scaled, Legendre and global give the same values, exactly") {
  unsigned seed = 7;
  for (const GuardScene& g : guard_scenes()) {
    const Problem<Rational> pb = guard_problem(g);
    for (const Rational& x0 : guard_points(pb, seed++)) {
      INFO("p = " << g.p << ", m = " << g.m << ", x = " << text(x0));
      const auto scaled = evaluate(pb, x0, g.K, text(x0), EvalOptions{Basis::scaled, core::Factorisation::lu});
      for (const Basis b : {Basis::legendre, Basis::global}) {
        const auto other = evaluate(pb, x0, g.K, text(x0), EvalOptions{b, core::Factorisation::lu});
        CHECK(other.N == scaled.N);
      }
    }
  }
}

// Plain MLS in double and long double against the exact values: the
// engine's normwise error per derivative order, in units of its ε: measured
// at most 7.8 ε in double on these scenes, asserted ≤ 64 ε (the audit's goal
// is 1e3 ε). An uninitialised or misplaced term of (3.24) (as t > m once read
// α^(s) before its start) gives errors of order 1 or more.
TEST_CASE("core: plain MLS in double and long double agrees with the exact values to the engine's goal") {
  unsigned seed = 11;
  long compared = 0;
  auto check_engine = [&](auto tag, const Problem<Rational>& exact_pb, const GuardScene& g, const Rational& x_exact) {
    using S = decltype(tag);
    // The engine's inputs rounded into S, and the exact problem of exactly
    // those inputs: the difference is the engine's arithmetic alone.
    auto round = [](const std::vector<Rational>& v) {
      std::vector<S> out;
      for (const auto& q : v) out.push_back(ScalarTraits<S>::from_rational(q));
      return out;
    };
    auto back = [](const std::vector<S>& v) {
      std::vector<Rational> out;
      for (const auto& q : v) out.push_back(ScalarTraits<S>::to_rational(q));
      return out;
    };
    const std::vector<S> vertices = round(exact_pb.mesh.vertices()), particles = round(exact_pb.particles.positions());
    const S rho = ScalarTraits<S>::from_rational(exact_pb.particles.rho()), xf = ScalarTraits<S>::from_rational(x_exact);
    const Problem<S> pf{FeMesh<S>(vertices, g.p), Particles<S>(particles, rho), exact_pb.window, g.m, g.mode};
    const Problem<Rational> pb{FeMesh<Rational>(back(vertices), g.p),
                               Particles<Rational>(back(particles), ScalarTraits<S>::to_rational(rho)), exact_pb.window,
                               g.m, g.mode};
    const Rational x0 = ScalarTraits<S>::to_rational(xf);
    const auto exact = evaluate(pb, x0, g.K, text(x0));
    const auto ev = evaluate(pf, xf, g.K, text(x0));
    REQUIRE(ev.N.rows() == exact.N.rows());
    for (int k = 0; k <= g.K; ++k) {
      Rational scale(0), worst(0);
      for (int j = 0; j < ev.N.rows(); ++j) {
        scale = std::max(scale, Rational(abs(exact.N(j, k))));
        worst = std::max(worst, Rational(abs(ScalarTraits<S>::to_rational(ev.N(j, k)) - exact.N(j, k))));
      }
      INFO("k = " << k << ", error " << (worst / scale).template convert_to<double>() << " of max |N|");
      CHECK(worst <= Rational(64) * ScalarTraits<S>::to_rational(ScalarTraits<S>::epsilon()) * scale);
      ++compared;
    }
  };
  for (const GuardScene& g : guard_scenes()) {
    if (g.mode != Mode::mls) continue;
    const Problem<Rational> pb = guard_problem(g);
    for (const Rational& x0 : guard_points(pb, seed++)) {
      INFO("m = " << g.m << ", K = " << g.K << ", x = " << text(x0));
      check_engine(double{}, pb, g, x0);
      check_engine((long double){}, pb, g, x0);
    }
  }
  CHECK(compared > 30);
}

TEST_CASE("core: Gauss–Legendre with n points integrates z^d, d ≤ 2n − 1, to a few ε") {
  // Newton stops within 4ε of each node and refines once more, so a node
  // is off by ≤ ε; P_n′ there is off by ≤ 4nε relative (the recurrence, n
  // steps of 3 roundings plus the quotient), so w by ≤ (8n + 4)ε. The sum
  // Σ w_i z_i^d adds d ε for the power, d ε for the node error and n ε for
  // the summation: |Q − I| ≤ (9n + 2d + 4) ε Σ w_i |z_i|^d, with Σ w|z|^d ≤ 2.
  using S = double;
  using std::abs;
  const S eps = ScalarTraits<S>::epsilon();
  for (int n = 1; n <= 24; ++n) {
    const auto rule = solve::gauss_legendre<S>(n);
    REQUIRE(static_cast<int>(rule.nodes.size()) == n);
    for (int i = 0; i + 1 < n; ++i) CHECK(rule.nodes[i] < rule.nodes[i + 1]);
    for (int d = 0; d <= 2 * n - 1; ++d) {
      S sum(0), sum_abs(0);
      for (int i = 0; i < n; ++i) {
        S zd(1);
        for (int t = 0; t < d; ++t) zd *= rule.nodes[i];
        sum += rule.weights[i] * zd;
        sum_abs += abs(rule.weights[i] * zd);
      }
      const S exact = d % 2 == 1 ? S(0) : S(2) / S(d + 1);
      INFO("n = " << n << ", d = " << d);
      CHECK(abs(S(sum - exact)) <= S(9 * n + 2 * d + 4) * eps * sum_abs);
    }
  }
}

