// `enrich eval` in the exact engine against an independent exact computation.
//
// The independent route shares no numerical code with the engine: every
// quantity is a truncated Taylor series in t = x − x0 ("jet") over GMP
// rationals, so derivatives come from series arithmetic (products,
// quotients, Gaussian elimination on jets) instead of the engine's Leibniz
// sums and the recursion of Lemma 3.6's proof. Agreement is string equality
// of reduced fractions.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include "test_main.hpp"

#include "eval/eval_json.hpp"
#include "scene_builder.hpp"

using namespace enrich;

namespace {

/// f(x0 + t) = Σ_k c[k] t^k + O(t^(K+1)).
struct Jet {
  std::vector<Rational> c;
  explicit Jet(int K, const Rational& v = Rational(0)) : c(K + 1, Rational(0)) { c[0] = v; }
  int K() const { return static_cast<int>(c.size()) - 1; }
  Rational derivative(int k) const {
    Rational f(1);
    for (int i = 2; i <= k; ++i) f *= i;
    return c[k] * f;
  }
};
Jet operator+(Jet a, const Jet& b) {
  for (int k = 0; k <= a.K(); ++k) a.c[k] += b.c[k];
  return a;
}
Jet operator-(Jet a, const Jet& b) {
  for (int k = 0; k <= a.K(); ++k) a.c[k] -= b.c[k];
  return a;
}
Jet operator*(const Jet& a, const Jet& b) {
  Jet r(a.K());
  for (int i = 0; i <= a.K(); ++i)
    for (int j = 0; i + j <= a.K(); ++j) r.c[i + j] += a.c[i] * b.c[j];
  return r;
}
Jet operator*(const Rational& s, Jet a) {
  for (auto& v : a.c) v *= s;
  return a;
}
Jet operator/(const Jet& a, const Jet& b) {  // series division, b.c[0] ≠ 0
  Jet q(a.K());
  for (int k = 0; k <= a.K(); ++k) {
    Rational v = a.c[k];
    for (int i = 1; i <= k; ++i) v -= b.c[i] * q.c[k - i];
    q.c[k] = v / b.c[0];
  }
  return q;
}

// φ on the piece that holds z0, as a polynomial in r = ±z (C² joins: for
// K ≤ 2 either side of a join gives the same derivatives).
Jet window(const std::string& name, const Jet& z) {
  const Rational z0 = z.c[0];
  const Rational r0 = z0 < 0 ? Rational(-z0) : z0;
  if (r0 > 1) return Jet(z.K());
  const Jet r = z0 < 0 ? Rational(-1) * z : z;
  std::vector<Rational> coef;
  if (name == "quartic-spline") coef = {1, 0, -6, 8, -3};
  else if (r0 * 2 <= 1) coef = {Rational(2, 3), 0, -4, 4};
  else coef = {Rational(4, 3), -4, 4, Rational(-4, 3)};
  Jet v(z.K(), coef.back());
  for (int n = static_cast<int>(coef.size()) - 2; n >= 0; --n) v = v * r + Jet(z.K(), coef[n]);
  return v;
}

struct Independent {
  int element;
  std::vector<Rational> node_x;          // the element's p + 1 nodes
  std::vector<Jet> fe;                   // N_l^h
  std::vector<std::vector<Rational>> gram;
  std::vector<Jet> T, alpha;
  std::vector<int> particles;
  std::vector<Jet> N;
};

Independent compute(const SceneSpec& s, const Rational& x0, int K) {
  const int p = s.order, m = s.m;
  Independent out;
  const int E = static_cast<int>(s.vertices.size()) - 1;
  out.element = E - 1;
  for (int e = 0; e < E; ++e)
    if (s.vertices[e] <= x0 && x0 < s.vertices[e + 1]) out.element = e;
  const Rational xa = s.vertices[out.element], h = s.vertices[out.element + 1] - xa;
  for (int l = 0; l <= p; ++l) out.node_x.push_back(xa + h * Rational(l, p));
  Jet x(K, x0);
  if (K > 0) x.c[1] = 1;
  for (int l = 0; l <= p; ++l) {
    Jet N(K, Rational(1));
    for (int n = 0; n <= p; ++n)
      if (n != l) N = (Rational(1) / (out.node_x[l] - out.node_x[n])) * N * (x - Jet(K, out.node_x[n]));
    out.fe.push_back(N);
  }
  auto P = [&](const Jet& z) {
    std::vector<Jet> v{Jet(K, Rational(1))};
    for (int n = 1; n <= m; ++n) v.push_back(v.back() * z);
    return v;
  };
  // M(x) (2.8) as a matrix of jets, T(x) (2.7).
  std::vector<std::vector<Jet>> M(m + 1, std::vector<Jet>(m + 1, Jet(K)));
  std::vector<std::vector<Jet>> Pj;
  std::vector<Jet> phij;
  for (int j = 0; j < static_cast<int>(s.particles.size()); ++j) {
    const Rational d = x0 - s.particles[j];
    if (d > s.rho || -d > s.rho) continue;
    out.particles.push_back(j);
    const Jet z = (Rational(1) / s.rho) * (x - Jet(K, s.particles[j]));
    Pj.push_back(P(z));
    phij.push_back(window(s.window.name(), z));
    for (int a = 0; a <= m; ++a)
      for (int b = 0; b <= m; ++b) M[a][b] = M[a][b] + Pj.back()[a] * Pj.back()[b] * phij.back();
  }
  std::vector<Jet> T(m + 1, Jet(K));
  T[0] = Jet(K, Rational(1));
  for (int l = 0; l <= p; ++l) {
    const auto Pi = P((Rational(1) / s.rho) * (x - Jet(K, out.node_x[l])));
    for (int a = 0; a <= m; ++a) T[a] = T[a] - Pi[a] * out.fe[l];
  }
  for (int a = 0; a <= m; ++a) {
    out.gram.emplace_back();
    for (int b = 0; b <= m; ++b) out.gram.back().push_back(M[a][b].c[0]);
  }
  out.T = T;
  // Gaussian elimination on jets with pivots of nonzero constant term.
  auto A = M;
  auto rhs = T;
  for (int col = 0; col <= m; ++col) {
    int piv = col;
    while (A[piv][col].c[0] == 0) ++piv;
    std::swap(A[piv], A[col]);
    std::swap(rhs[piv], rhs[col]);
    for (int row = col + 1; row <= m; ++row) {
      const Jet f = A[row][col] / A[col][col];
      for (int c2 = col; c2 <= m; ++c2) A[row][c2] = A[row][c2] - f * A[col][c2];
      rhs[row] = rhs[row] - f * rhs[col];
    }
  }
  out.alpha.assign(m + 1, Jet(K));
  for (int row = m; row >= 0; --row) {
    Jet v = rhs[row];
    for (int c2 = row + 1; c2 <= m; ++c2) v = v - A[row][c2] * out.alpha[c2];
    out.alpha[row] = v / A[row][row];
  }
  // N_j^ρ (2.4).
  for (std::size_t j = 0; j < Pj.size(); ++j) {
    Jet v(K);
    for (int a = 0; a <= m; ++a) v = v + Pj[j][a] * out.alpha[a];
    out.N.push_back(v * phij[j]);
  }
  return out;
}

void compare(const SceneSpec& s, const Rational& x0) {
  const int K = s.K;
  const auto json = evaluate_to_json(s, {{x0, rational_string(x0)}}, EngineSpec{EngineSpec::Kind::exact, 0}, K);
  const auto& pt = json["points"][0];
  const Independent ind = compute(s, x0, K);
  auto str = [](const Rational& q) { return rational_string(q); };
  INFO("x = " << str(x0));
  CHECK(pt["x"] == str(x0));
  CHECK(pt["element"] == ind.element);
  for (int l = 0; l <= s.order; ++l) {
    CHECK(pt["fe"][l]["x"] == str(ind.node_x[l]));
    for (int k = 0; k <= K; ++k) CHECK(pt["fe"][l]["d"][k] == str(ind.fe[l].derivative(k)));
  }
  for (int a = 0; a <= s.m; ++a)
    for (int b = 0; b <= s.m; ++b) CHECK(pt["gram"][a][b] == str(ind.gram[a][b]));
  for (int k = 0; k <= K; ++k)
    for (int a = 0; a <= s.m; ++a) {
      CHECK(pt["T"][k][a] == str(ind.T[a].derivative(k)));
      CHECK(pt["alpha"][k][a] == str(ind.alpha[a].derivative(k)));
    }
  REQUIRE(pt["particles"].size() == ind.particles.size());
  for (std::size_t j = 0; j < ind.particles.size(); ++j) {
    CHECK(pt["particles"][j]["index"] == ind.particles[j]);
    for (int k = 0; k <= K; ++k) CHECK(pt["particles"][j]["d"][k] == str(ind.N[j].derivative(k)));
  }
  for (const auto& entry : pt["lemma33"]) {
    const int r = entry["r"], k = entry["k"];
    Rational S(0);
    for (int l = 0; l <= s.order; ++l) {
      Rational w(1);
      for (int t = 0; t < r; ++t) w *= x0 - ind.node_x[l];
      S += w * ind.fe[l].derivative(k);
    }
    CHECK(entry["value"] == str(S));
  }
}

}  // namespace

TEST_CASE("exact eval equals the independent jet computation at random and special points") {
  std::mt19937 gen(5);
  for (const auto& params : test::property_scenes()) {
    const SceneSpec s = test::make_scene(params);
    INFO("p = " << params.p << ", m = " << params.m << ", " << params.window);
    std::vector<Rational> xs{s.a(), s.b(), s.vertices[1],          // ends, an interface
                             s.particles[3] + s.rho,               // x_j + ρ: φ = 0 there
                             s.particles[2] + s.rho / 2};          // a window breakpoint
    for (int i = 0; i < 3; ++i) xs.push_back(test::random_rational(gen, s.a(), s.b()));
    for (const auto& x : xs)
      if (x >= s.a() && x <= s.b()) compare(s, x);
  }
}

TEST_CASE("exact eval equals the independent computation on non-uniform shipped scenes") {
  for (const char* path : {"data/scenes/p2_m4_quartic_graded_mesh.toml", "data/scenes/p3_m5_cubic_scattered_particles.toml"}) {
    const SceneSpec s = read_scene(path);
    INFO(path);
    for (const auto& pt : s.points) compare(s, pt.x);
  }
}
