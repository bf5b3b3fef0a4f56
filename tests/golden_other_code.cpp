// "Another code": a stand-alone EFG-enriched FE evaluator that shares no line
// with enrich (plain double, the formulas of the paper written out again,
// nlohmann-json only to read the golden file's problem and points). It writes
// its values in the golden CSV layout, scene,x,quantity,indices,exact,double,
// for `enrich golden compare` to judge. Values: N_h, S_{r,k}, M, T, alpha
// and N_rho with their derivatives up to the golden file's order. The
// derivatives of M, T, alpha and N_rho come from truncated Taylor series in
// the offset d = x' − x ("jets": c[k] = f^(k)(x)/k!), Gaussian elimination
// carried out in jet arithmetic, not from the recursion of Lemma 3.6 that
// enrich uses: the two routes share nothing but the definitions (2.4)–(2.8).
//
//   golden_other_code GOLDEN.json [--perturb] > THEIRS.csv
// A problem with "mode": "mls" is plain MLS/EFG, the straightforward
// implementation another MLS code would have: no FE part (no N_h, no S rows),
// T = P(0) = (1, 0, ..., 0), the same M, α = M⁻¹ T and N_j = P(z_j)ᵀ α φ(z_j).
// With "diffuse": D (MLS) it also writes the diffuse (GMLS) operator
// coefficients c_j^(k), k ≤ D, as a GMLS code computes them (Compadre's
// convention): the Taylor basis Q_a(y) = ((y − x)/ρ)^a / a!, the weighted
// Gram matrix G = Σ_j φ_j Q(x_j) Q(x_j)ᵀ in that basis, and c_j^(k) =
// φ_j Q(x_j)ᵀ G⁻¹ e_k / ρ^k, the k-th derivative at x of the local fit.
// --perturb adds 1e-6 to N_rho of the second particle at the second point:
// a bug that `golden compare` must name.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

double number(const std::string& s) {  // "n" or "n/d"
  const auto slash = s.find('/');
  if (slash == std::string::npos) return std::stod(s);
  return std::stod(s.substr(0, slash)) / std::stod(s.substr(slash + 1));
}

// A truncated Taylor series in d: c[k] = f^(k)(x)/k!, k = 0..K.
using Jet = std::vector<double>;

Jet constant(int K, double v) {
  Jet j(K + 1, 0.0);
  j[0] = v;
  return j;
}
Jet operator+(Jet a, const Jet& b) {
  for (std::size_t k = 0; k < a.size(); ++k) a[k] += b[k];
  return a;
}
Jet operator-(Jet a, const Jet& b) {
  for (std::size_t k = 0; k < a.size(); ++k) a[k] -= b[k];
  return a;
}
Jet operator*(const Jet& a, const Jet& b) {
  Jet c(a.size(), 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t k = 0; i + k < a.size(); ++k) c[i + k] += a[i] * b[k];
  return c;
}
Jet operator/(const Jet& a, const Jet& b) {  // c = a / b: b c = a, solved term by term
  Jet c(a.size(), 0.0);
  for (std::size_t k = 0; k < a.size(); ++k) {
    double v = a[k];
    for (std::size_t i = 1; i <= k; ++i) v -= b[i] * c[k - i];
    c[k] = v / b[0];
  }
  return c;
}
double factorial(int k) {
  double f = 1;
  for (int i = 2; i <= k; ++i) f *= i;
  return f;
}
double derivative(const Jet& j, int k) { return j[k] * factorial(k); }  // f^(k)(x) = k! c[k]

// A rational "n" or "n/d" of a window's name, in double.
double ratio(const std::string& t) {
  const auto slash = t.find('/');
  return slash == std::string::npos ? std::stod(t) : std::stod(t.substr(0, slash)) / std::stod(t.substr(slash + 1));
}

Jet power_of(const Jet& a, int n) {
  Jet out = constant(static_cast<int>(a.size()) - 1, 1);
  for (int i = 0; i < n; ++i) out = out * a;
  return out;
}

// The windows as polynomials in r = |z|, composed with the jet of z. Near the
// edge of the support the expanded polynomials cancel; like any careful code,
// this one writes them in powers of s = 1 − r there: (1 − r)³(1 + 3r),
// (4/3)(1 − r)³, Wendland's (1 − r)^l times their factor, (1 − r^a)^b as
// written. A piecewise window, named "piecewise(end:c0,c1,…;…)", is summed by
// Horner in r on the piece that holds r.
Jet window(const std::string& kind, const Jet& z) {
  const int K = static_cast<int>(z.size()) - 1;
  if (std::fabs(z[0]) > 1) return constant(K, 0);
  const Jet r = z[0] < 0 ? constant(K, 0) - z : z, s = constant(K, 1) - r;
  auto c = [K](double v) { return constant(K, v); };
  if (kind == "quartic-spline") return s * s * s * (c(1) + c(3) * r);
  if (kind == "wendland-c2") return power_of(s, 4) * (c(1) + c(4) * r);
  if (kind == "wendland-c4") return power_of(s, 6) * (c(3) + c(18) * r + c(35) * r * r);
  if (kind == "wendland-c6") return power_of(s, 8) * (c(1) + c(8) * r + c(25) * r * r + c(32) * r * r * r);
  if (kind.rfind("power(", 0) == 0) {
    const auto comma = kind.find(',');
    const int a = std::stoi(kind.substr(6, comma - 6)), b = std::stoi(kind.substr(comma + 1));
    return power_of(c(1) - power_of(r, a), b);
  }
  // The Gaussian exp(−a z²), values only (it is C⁰ or cut): "gaussian" is
  // shape c = 2/5 (a = 1/c²) shifted to 0 at the edge, (g − g(1))/(1 − g(1));
  // "gaussian(decay=a,cut)" or "(shape=c,shifted)" give their parameters.
  if (kind.rfind("gaussian", 0) == 0) {
    double a = 1 / (0.4 * 0.4);
    bool shifted = true;
    if (kind != "gaussian") {
      const auto eq = kind.find('='), comma = kind.find(',');
      const double v = ratio(kind.substr(eq + 1, comma - eq - 1));
      a = kind.compare(9, 5, "decay") == 0 ? v : 1 / (v * v);
      shifted = kind.compare(comma + 1, 7, "shifted") == 0;
    }
    const double g = std::exp(-a * r[0] * r[0]);
    if (!shifted) return c(g);
    const double tail = std::exp(-a);
    return c((g - tail) / (1 - tail));
  }
  if (kind.rfind("piecewise(", 0) == 0) {
    std::stringstream pieces(kind.substr(10, kind.size() - 11));
    std::string piece;
    while (std::getline(pieces, piece, ';')) {
      const auto colon = piece.find(':');
      if (r[0] > ratio(piece.substr(0, colon))) continue;
      std::vector<double> coef;
      std::stringstream cs(piece.substr(colon + 1));
      for (std::string t; std::getline(cs, t, ',');) coef.push_back(ratio(t));
      Jet v = c(coef.back());
      for (std::size_t n = coef.size() - 1; n-- > 0;) v = v * r + c(coef[n]);
      return v;
    }
  }
  if (kind != "cubic-spline") {
    std::fprintf(stderr, "golden_other_code: window %s is not implemented here\n", kind.c_str());
    std::exit(2);
  }
  if (r[0] <= 0.5) return c(2.0 / 3) - c(4) * r * r + c(4) * r * r * r;
  return c(4.0 / 3) * s * s * s;
}

// d^k/dx^k of prod_{n != l} (x - xi_n) for k = 0, 1, 2: sums of products with
// k factors left out.
double product_derivative(const std::vector<double>& xi, int l, double x, int k) {
  const int q = static_cast<int>(xi.size());
  double total = 0;
  if (k == 0) {
    total = 1;
    for (int n = 0; n < q; ++n)
      if (n != l) total *= x - xi[n];
    return total;
  }
  for (int a = 0; a < q; ++a) {
    if (a == l) continue;
    if (k == 1) {
      double p = 1;
      for (int n = 0; n < q; ++n)
        if (n != l && n != a) p *= x - xi[n];
      total += p;
    } else {
      for (int b = 0; b < q; ++b) {
        if (b == l || b == a) continue;
        double p = 1;
        for (int n = 0; n < q; ++n)
          if (n != l && n != a && n != b) p *= x - xi[n];
        total += p;  // ordered pairs (a, b): the factor 2 of the second derivative
      }
    }
  }
  return total;
}

// Gaussian elimination with partial pivoting (on the values), A x = b, in
// jet arithmetic: the solution's jet holds α and its derivatives.
std::vector<Jet> solve(std::vector<std::vector<Jet>> A, std::vector<Jet> b) {
  const int n = static_cast<int>(b.size());
  for (int c = 0; c < n; ++c) {
    int piv = c;
    for (int r = c + 1; r < n; ++r)
      if (std::fabs(A[r][c][0]) > std::fabs(A[piv][c][0])) piv = r;
    std::swap(A[c], A[piv]);
    std::swap(b[c], b[piv]);
    for (int r = c + 1; r < n; ++r) {
      const Jet f = A[r][c] / A[c][c];
      for (int k = c; k < n; ++k) A[r][k] = A[r][k] - f * A[c][k];
      b[r] = b[r] - f * b[c];
    }
  }
  std::vector<Jet> x(n);
  for (int r = n - 1; r >= 0; --r) {
    Jet s = b[r];
    for (int k = r + 1; k < n; ++k) s = s - A[r][k] * x[k];
    x[r] = s / A[r][r];
  }
  return x;
}

void row(const std::string& scene, const std::string& x, const char* q, const std::string& idx, double v) {
  std::printf("%s,%s,%s,%s,,%.17g\n", scene.c_str(), x.c_str(), q, idx.c_str(), v);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: golden_other_code GOLDEN.json [--perturb]\n";
    return 2;
  }
  const bool perturb = argc > 2 && std::strcmp(argv[2], "--perturb") == 0;
  std::ifstream in(argv[1]);
  const auto doc = nlohmann::json::parse(in);
  const std::string scene = doc["name"];
  const auto& pr = doc["problem"];
  const int p = pr["p"], m = pr["m"], K = pr["derivatives"];
  const bool mls = pr.value("mode", std::string("enriched")) == "mls";
  const std::string kind = pr["window"];
  // A per-target support (a GMLS code's): at each point ρ = ε(x) = factor ×
  // the distance from x to its neighbour-th nearest particle.
  const bool per_target = pr.contains("target_factor");
  const double rho_all = per_target ? 0 : number(pr["rho"]);
  const double target_factor = per_target ? number(pr["target_factor"]) : 0;
  const int target_neighbour = per_target ? pr["target_neighbour"].get<int>() : 0;
  std::vector<double> vertices, particles, dilations;
  for (const auto& v : pr["vertices"]) vertices.push_back(number(v));
  for (const auto& v : pr["particles"]) particles.push_back(number(v));
  // Per-particle dilations (an EFG/RKPM code's ρ_j): particle j's window is
  // φ((x − x_j)/ρ_j); the basis stays scaled by ρ, the largest.
  if (pr.contains("dilations"))
    for (const auto& v : pr["dilations"]) dilations.push_back(number(v));
  double rho = rho_all;  // the point's (per-target: set at each point)
  double slope = 0;       // per-target: dε/dx just right of the point
  auto dilation = [&](int j) { return dilations.empty() ? rho : dilations[static_cast<std::size_t>(j)]; };
  const int elements = static_cast<int>(vertices.size()) - 1;

  std::puts("scene,x,quantity,indices,exact,double");
  int point = 0;
  for (const auto& pt : doc["points"]) {
    const std::string xs = pt["x"];
    const double x = number(xs);
    if (per_target) {
      // (distance, its slope just right of x): a particle at or left of x
      // moves away (+1), one right of it comes nearer (−1) and, at equal
      // distance, is the nearer just right of x, so it sorts first.
      std::vector<std::pair<double, int>> d;
      for (double xj : particles) d.emplace_back(std::fabs(x - xj), xj <= x ? 1 : -1);
      std::sort(d.begin(), d.end());
      rho = target_factor * d[static_cast<std::size_t>(target_neighbour - 1)].first;
      slope = target_factor * d[static_cast<std::size_t>(target_neighbour - 1)].second;
    }
    int e = 0;  // the element to the right of an interface; b belongs to the last
    while (e + 1 < elements && x >= vertices[e + 1]) ++e;
    std::vector<double> xi(p + 1);
    for (int l = 0; l <= p; ++l) xi[l] = vertices[e] + (vertices[e + 1] - vertices[e]) * l / p;
    std::vector<std::vector<double>> N(p + 1, std::vector<double>(K + 1));
    for (int l = 0; l <= p; ++l) {
      double w = 1;
      for (int n = 0; n <= p; ++n)
        if (n != l) w *= xi[l] - xi[n];
      for (int k = 0; k <= K; ++k) {
        N[l][k] = product_derivative(xi, l, x, k) / w;
        if (!mls) row(scene, xs, "N_h", std::to_string(e * p + l) + ";" + std::to_string(k), N[l][k]);
      }
    }
    for (int r = 0; !mls && r <= m + 1; ++r)
      for (int k = 0; k <= K; ++k) {
        double s = 0;
        for (int l = 0; l <= p; ++l) s += std::pow(x - xi[l], r) * N[l][k];
        row(scene, xs, "S", std::to_string(r) + ";" + std::to_string(k), s);
      }
    // N_i^h as jets: the derivatives above divided by k!.
    std::vector<Jet> Nh(p + 1, constant(K, 0));
    for (int l = 0; l <= p; ++l)
      for (int k = 0; k <= K; ++k) Nh[l][k] = N[l][k] / factorial(k);
    // z_j = (x + d − x_j)/ρ as a jet: value (x − x_j)/ρ, slope 1/ρ.
    auto z_of = [&](double centre) {
      Jet z = constant(K, (x - centre) / rho);
      if (K >= 1) z[1] = 1 / rho;
      return z;
    };
    // M(x) = sum_j P(z_j) P(z_j)^T phi(z_j)  (2.8)
    std::vector<std::vector<Jet>> M(m + 1, std::vector<Jet>(m + 1, constant(K, 0)));
    std::vector<int> near;
    for (int j = 0; j < static_cast<int>(particles.size()); ++j)
      if (std::fabs(x - particles[j]) <= rho) near.push_back(j);
    // The window of particle j as a jet: (x + d − x_j)/ρ_j; per-target,
    // (x + d − x_j)/ε(x + d) with ε(x + d) = ε + slope·d to the right of x.
    auto window_of = [&](int j) {
      Jet u = constant(K, (x - particles[j]) / dilation(j));
      if (K >= 1) u[1] = 1 / dilation(j);
      if (per_target && K >= 1) {
        Jet inverse = constant(K, 1 / rho);  // 1/(ε + slope·d) = Σ (−slope)^i d^i / ε^(i+1)
        for (int i = 1; i <= K; ++i) inverse[i] = inverse[i - 1] * (-slope / rho);
        Jet offset = constant(K, x - particles[j]);
        offset[1] = 1;
        u = offset * inverse;
      }
      return window(kind, u);
    };
    for (int j : near) {
      const Jet z = z_of(particles[j]), f = window_of(j);
      std::vector<Jet> P(m + 1, constant(K, 1));
      for (int a = 1; a <= m; ++a) P[a] = P[a - 1] * z;
      for (int a = 0; a <= m; ++a)
        for (int b = 0; b <= m; ++b) M[a][b] = M[a][b] + P[a] * P[b] * f;
    }
    for (int a = 0; a <= m; ++a)
      for (int b = a; b <= m; ++b)
        for (int k = 0; k <= K; ++k)
          row(scene, xs, "M", std::to_string(a) + ";" + std::to_string(b) + ";" + std::to_string(k), derivative(M[a][b], k));
    // T = P(0) - sum_i P((x - x_i)/rho) N_i^h  (2.7); MLS: T = P(0)
    std::vector<Jet> T(m + 1, constant(K, 0));
    T[0] = constant(K, 1);
    for (int l = 0; !mls && l <= p; ++l) {
      const Jet z = z_of(xi[l]);
      Jet power = constant(K, 1);
      for (int a = 0; a <= m; ++a, power = power * z) T[a] = T[a] - power * Nh[l];
    }
    for (int a = 0; a <= m; ++a)
      for (int k = 0; k <= K; ++k) row(scene, xs, "T", std::to_string(a) + ";" + std::to_string(k), derivative(T[a], k));
    const auto alpha = solve(M, T);
    for (int a = 0; a <= m; ++a)
      for (int k = 0; k <= K; ++k) row(scene, xs, "alpha", std::to_string(a) + ";" + std::to_string(k), derivative(alpha[a], k));
    for (std::size_t t = 0; t < near.size(); ++t) {
      const Jet z = z_of(particles[near[t]]);
      Jet v = constant(K, 0), power = constant(K, 1);
      for (int a = 0; a <= m; ++a, power = power * z) v = v + power * alpha[a];
      v = v * window_of(near[t]);  // (2.4)
      if (perturb && point == 1 && t == 1) v[0] += 1e-6;
      for (int k = 0; k <= K; ++k) row(scene, xs, "N_rho", std::to_string(near[t]) + ";" + std::to_string(k), derivative(v, k));
    }
    const int D = pr.value("diffuse", -1);
    if (D >= 0) {  // values only: jets of order 0
      std::vector<std::vector<double>> Q;
      std::vector<double> w;
      std::vector<std::vector<Jet>> G(m + 1, std::vector<Jet>(m + 1, constant(0, 0)));
      for (int j : near) {
        const double y = (particles[j] - x) / rho;
        std::vector<double> q(m + 1, 1);
        for (int a = 1; a <= m; ++a) q[a] = q[a - 1] * y / a;
        w.push_back(window(kind, constant(0, (x - particles[j]) / dilation(j)))[0]);
        for (int a = 0; a <= m; ++a)
          for (int b = 0; b <= m; ++b) G[a][b][0] += w.back() * q[a] * q[b];
        Q.push_back(q);
      }
      std::vector<std::vector<Jet>> sol;
      for (int k = 0; k <= D; ++k) {
        std::vector<Jet> e(m + 1, constant(0, 0));
        e[k][0] = 1;
        sol.push_back(solve(G, e));
      }
      for (std::size_t t = 0; t < near.size(); ++t)
        for (int k = 0; k <= D; ++k) {
          double c = 0;
          for (int a = 0; a <= m; ++a) c += Q[t][a] * sol[k][a][0];
          row(scene, xs, "diffuse", std::to_string(near[t]) + ";" + std::to_string(k), w[t] * c / std::pow(rho, k));
        }
    }
    ++point;
  }
  return 0;
}
