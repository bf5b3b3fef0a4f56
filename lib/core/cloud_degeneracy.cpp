#include "core/cloud_degeneracy.hpp"

#include "core/cloud_evaluator.hpp"  // cloud_neighbours

#include <algorithm>

#include <Eigen/LU>

namespace enrich {

namespace {

long choose(int n, int k) {
  long c = 1;
  for (int i = 1; i <= k; ++i) c = c * (n - k + i) / i;
  return c;
}

/// F(ξ) = Σ_a c_a ((x − ξ)/ρ)^a expanded in the monomials ξ^e, e in P's order.
std::vector<Rational> in_global(const MultiIndices& P, const std::vector<Rational>& c, const Rational* x,
                                const Rational& rho) {
  const int d = P.dimension(), L = P.size();
  std::vector<Rational> out(static_cast<std::size_t>(L), Rational(0));
  for (int a = 0; a < L; ++a) {
    if (c[static_cast<std::size_t>(a)] == 0) continue;
    // ∏_i Σ_k C(a_i, k) x_i^(a_i − k) (−ξ_i)^k / ρ^(a_i): one product of univariate factors.
    std::vector<std::pair<Exponent, Rational>> terms{{Exponent{}, c[static_cast<std::size_t>(a)]}};
    for (int i = 0; i < d; ++i) {
      const int p = P[a][static_cast<std::size_t>(i)];
      std::vector<std::pair<Exponent, Rational>> next;
      for (const auto& [e, v] : terms)
        for (int k = 0; k <= p; ++k) {
          Rational f = v * Rational(choose(p, k));
          for (int r = 0; r < p - k; ++r) f *= x[i];
          for (int r = 0; r < p; ++r) f /= rho;
          if (k % 2 == 1) f = -f;
          Exponent ek = e;
          ek[static_cast<std::size_t>(i)] += k;
          next.emplace_back(ek, f);
        }
      terms = std::move(next);
    }
    for (const auto& [e, v] : terms) out[static_cast<std::size_t>(P.index_of(e))] += v;
  }
  return out;
}

/// The monomials as an equation shows them: degree descending, then P's order
/// (x² before x y before y²).
std::vector<int> print_order(const MultiIndices& P) {
  std::vector<int> order(static_cast<std::size_t>(P.size()));
  for (int a = 0; a < P.size(); ++a) order[static_cast<std::size_t>(a)] = a;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return P.total_degree(a) > P.total_degree(b); });
  return order;
}

/// The coefficients scaled to coprime integers, the first one printed positive.
void make_primitive(const MultiIndices& P, std::vector<Rational>& c) {
  Integer l(1), g(0);
  for (const auto& v : c)
    if (v != 0) l = boost::multiprecision::lcm(l, Integer(denominator(v)));
  for (auto& v : c) {
    v *= Rational(l);
    if (v != 0) g = boost::multiprecision::gcd(g, Integer(numerator(v)));
  }
  if (g == 0) return;
  for (const int a : print_order(P))
    if (c[static_cast<std::size_t>(a)] != 0) {
      if (c[static_cast<std::size_t>(a)] < 0) g = -g;
      break;
    }
  for (auto& v : c) v /= Rational(g);
}

std::string equation(const MultiIndices& P, const std::vector<Rational>& c) {
  static const char* const names[] = {"x", "y", "z"};
  std::string s;
  for (const int a : print_order(P)) {
    const Rational& v = c[static_cast<std::size_t>(a)];
    if (v == 0) continue;
    const bool negative = v < 0;
    const Rational magnitude = negative ? Rational(-v) : v;
    s += s.empty() ? (negative ? "-" : "") : (negative ? " - " : " + ");
    const bool constant = P.total_degree(a) == 0;
    if (magnitude != 1 || constant) s += rational_string(magnitude) + (constant ? "" : " ");
    if (!constant) s += P.name(a, names);
  }
  return s + " = 0";
}

std::string curve_name(int d, int degree) {
  if (d == 1) return "set of at most " + std::to_string(degree) + " point" + (degree == 1 ? "" : "s");
  static const char* const plane[] = {"", "line", "conic", "cubic curve"};
  static const char* const space[] = {"", "plane", "quadric surface", "cubic surface"};
  if (degree <= 3) return d == 2 ? plane[degree] : space[degree];
  return std::string(d == 2 ? "curve" : "surface") + " of degree " + std::to_string(degree);
}

/// w_j > 0, decided without evaluating w: φ > 0 on |z| < 1 for every window
/// (window.hpp decides it exactly when it is built), and φ(1) > 0 only for a
/// window that weighs its edge. Radial: ‖z‖² against 1; tensor: each |z_i|.
bool weighs(const CloudWindow& w, const std::vector<Rational>& z) {
  const bool edge = w.window().weighs_edge();
  auto below = [edge](const Rational& t) { return edge ? t <= 1 : t < 1; };
  if (w.form() == WindowForm::tensor)
    return std::all_of(z.begin(), z.end(), [&](const Rational& t) { return below(abs(t)); });
  Rational s(0);
  for (const auto& t : z) s += t * t;
  return below(s);
}

}  // namespace

CloudDegeneracy cloud_degeneracy(const Cloud<Rational>& cloud, const CloudSearch& search, const Rational* x) {
  // M(x) = Σ_j w_j P_j P_jᵀ has the kernel of Σ_(w_j > 0) P_j P_jᵀ (the
  // polynomials of span P that vanish at those particles): the weights'
  // values do not matter, so any window, rational or not, is decided exactly.
  const MultiIndices P = cloud.basis();
  const int L = P.size(), d = cloud.d;
  CloudDegeneracy out;
  out.size = L;
  Matrix<Rational> G = Matrix<Rational>::Zero(L, L);
  std::vector<Rational> z(static_cast<std::size_t>(d)), p(static_cast<std::size_t>(L));
  for (const int j : cloud_neighbours(cloud, search, x)) {
    for (int i = 0; i < d; ++i) z[static_cast<std::size_t>(i)] = (x[i] - cloud.point(j)[i]) / cloud.rho;
    if (!weighs(cloud.window, z)) continue;
    ++out.active;
    P.values(z.data(), p.data());
    for (int a = 0; a < L; ++a)
      for (int b = 0; b < L; ++b) G(a, b) += p[static_cast<std::size_t>(a)] * p[static_cast<std::size_t>(b)];
  }
  Eigen::FullPivLU<Matrix<Rational>> lu(G);
  lu.setThreshold(Rational(0));
  out.rank = static_cast<int>(lu.rank());
  if (out.regular()) return out;
  if (out.active == 0) {
    out.reason = "no particle has w > 0 at x: M(x) = 0";
    return out;
  }
  // The kernel reduced in the order an equation prints its monomials (degree
  // descending, x before y), so that each vector has its own leading
  // monomial; then the lowest degrees first.
  const Matrix<Rational> basis = lu.kernel();
  std::vector<std::vector<Rational>> rows;
  for (Eigen::Index k = 0; k < basis.cols(); ++k) {
    std::vector<Rational> r(static_cast<std::size_t>(L));
    for (int a = 0; a < L; ++a) r[static_cast<std::size_t>(a)] = basis(a, k);
    rows.push_back(std::move(r));
  }
  std::size_t lead = 0;
  for (const int col : print_order(P)) {
    if (lead == rows.size()) break;
    std::size_t pivot = lead;
    while (pivot < rows.size() && rows[pivot][static_cast<std::size_t>(col)] == 0) ++pivot;
    if (pivot == rows.size()) continue;
    std::swap(rows[lead], rows[pivot]);
    const Rational inv = 1 / rows[lead][static_cast<std::size_t>(col)];
    for (auto& v : rows[lead]) v *= inv;
    for (std::size_t r = 0; r < rows.size(); ++r) {
      if (r == lead || rows[r][static_cast<std::size_t>(col)] == 0) continue;
      const Rational f = rows[r][static_cast<std::size_t>(col)];
      for (int a = 0; a < L; ++a) rows[r][static_cast<std::size_t>(a)] -= f * rows[lead][static_cast<std::size_t>(a)];
    }
    ++lead;
  }
  for (const auto& r : rows) {
    VanishingPolynomial f;
    f.coefficients = in_global(P, r, x, cloud.rho);
    make_primitive(P, f.coefficients);
    for (int a = 0; a < L; ++a)
      if (f.coefficients[static_cast<std::size_t>(a)] != 0) f.degree = std::max(f.degree, P.total_degree(a));
    f.equation = equation(P, f.coefficients);
    f.curve = curve_name(cloud.d, f.degree);
    out.kernel.push_back(std::move(f));
  }
  std::stable_sort(out.kernel.begin(), out.kernel.end(),
                   [](const VanishingPolynomial& a, const VanishingPolynomial& b) { return a.degree < b.degree; });
  const VanishingPolynomial& low = out.kernel.front();
  const std::string where = "the " + low.curve + " " + low.equation;
  if (out.active < L)
    out.reason = "only " + std::to_string(out.active) + (out.active == 1 ? " particle has" : " particles have") +
                 " w > 0, fewer than the " + std::to_string(L) +
                 " entries of P (Remark 2.3 (i)); they lie on " + where;
  else
    out.reason = "the " + std::to_string(out.active) + " particles with w > 0 lie on " + where +
                 ", a polynomial of degree ≤ m (Remark 2.3 (ii))";
  return out;
}

}  // namespace enrich
