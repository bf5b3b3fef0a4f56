#include "prove/cloud_radial.hpp"

#include "model/compose_linear.hpp"

#include <boost/multiprecision/integer.hpp>
#include <gmp.h>

#include <algorithm>
#include <cmath>

namespace enrich::prove {

namespace {

Rational value(const std::vector<Rational>& p, const Rational& s) {
  Rational v(0);
  for (std::size_t n = p.size(); n-- > 0;) v = v * s + p[n];
  return v;
}

void trim(std::vector<Rational>& p) {
  while (!p.empty() && p.back() == 0) p.pop_back();
}

/// The Bernstein coefficients b on [0, 1] are all ≥ 0, or are after halving
/// (de Casteljau at 1/2) at most `halvings` times; false when an end value is
/// < 0 (p < 0 there) or the halvings run out.
bool bernstein_check(const std::vector<Rational>& b, int halvings) {
  if (std::all_of(b.begin(), b.end(), [](const Rational& v) { return v >= 0; })) return true;
  if (b.front() < 0 || b.back() < 0 || halvings == 0) return false;
  const std::size_t n = b.size();
  std::vector<Rational> left(n), right(n), work = b;
  for (std::size_t r = 0; r < n; ++r) {
    left[r] = work[0];
    right[n - 1 - r] = work[n - 1 - r];
    for (std::size_t i = 0; i + 1 < n - r; ++i) work[i] = (work[i] + work[i + 1]) / 2;
  }
  return bernstein_check(left, halvings - 1) && bernstein_check(right, halvings - 1);
}

}  // namespace

bool bernstein_nonnegative(const std::vector<Rational>& p0, const Rational& lo, const Rational& hi, int halvings) {
  std::vector<Rational> q = compose_linear(p0, lo, Rational(hi - lo));  // p(lo + (hi − lo) τ), τ ∈ [0, 1]
  trim(q);
  if (q.empty()) return true;
  const std::size_t n = q.size() - 1;
  // b_k = Σ_(i ≤ k) C(k, i) / C(n, i) q_i.
  std::vector<Rational> b(n + 1, Rational(0));
  for (std::size_t k = 0; k <= n; ++k) {
    Rational cki(1), cni(1);  // C(k, i), C(n, i)
    for (std::size_t i = 0; i <= k; ++i) {
      if (i > 0) {
        cki = cki * Rational(static_cast<long>(k - i + 1)) / Rational(static_cast<long>(i));
        cni = cni * Rational(static_cast<long>(n - i + 1)) / Rational(static_cast<long>(i));
      }
      b[k] += cki / cni * q[i];
    }
  }
  return bernstein_check(b, halvings);
}

std::optional<RadialPieces> RadialPieces::of(const CloudWindow& window, std::string& why) {
  const Window& w = window.window();
  if (!window.in_squares()) {
    why = "the radial " + w.name() + " window " +
          (w.is_rational() ? "has odd powers of r = ‖z‖ = √s on its pieces"
                           : "is not piecewise polynomial") +
          ": w(z) is not a polynomial in the coordinates on any box, so neither is M(x); use a power window "
          "(1 - r^a)^b with a even, a tensor-product window, or audit sample points";
    return std::nullopt;
  }
  RadialPieces out;
  Rational lo(0);
  for (const WindowPiece& piece : w.pieces()) {
    std::vector<Rational> psi;
    for (std::size_t n = 0; n < piece.in_r.size(); n += 2) psi.push_back(piece.in_r[n]);  // the odd ones are 0
    trim(psi);
    const Rational hi = piece.end * piece.end;
    if (!out.pieces.empty() && out.pieces.back().psi == psi) {
      out.pieces.back().hi = hi;  // one polynomial held as two pieces
    } else {
      RadialPiece p{lo, hi, psi};
      if (!out.pieces.empty()) p.lo_closed = value(psi, lo) == value(out.pieces.back().psi, lo);
      out.pieces.push_back(std::move(p));
    }
    lo = hi;
  }
  RadialPiece& last = out.pieces.back();
  const Rational at_edge = value(last.psi, Rational(1));
  last.hi_closed = !w.open() || at_edge == 0;
  out.edge_zero = w.open() || at_edge == 0;
  for (const RadialPiece& p : out.pieces) {
    if (!bernstein_nonnegative(p.psi, p.lo, p.hi)) {
      why = "the radial " + w.name() + " window's ψ is not shown >= 0 on s in [" + rational_string(p.lo) + ", " +
            rational_string(p.hi) + "] by its Bernstein coefficients, and the Loewner bound M ⪰ M_A needs w >= 0";
      return std::nullopt;
    }
    out.degree = std::max(out.degree, static_cast<int>(p.psi.size()) - 1);
    for (const Rational& c : p.psi) out.alpha = boost::multiprecision::lcm(out.alpha, Integer(denominator(c)));
  }
  for (const RadialPiece& p : out.pieces) {
    std::vector<Integer> a;
    for (const Rational& c : p.psi) a.push_back(Integer(numerator(c)) * (out.alpha / Integer(denominator(c))));
    out.integer_psi.push_back(std::move(a));
  }
  return out;
}

int RadialPieces::piece_holding(const Rational& smin, const Rational& smax) const {
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    const RadialPiece& q = pieces[p];
    const bool lo_ok = p == 0 || smin > q.lo || (smin == q.lo && q.lo_closed);
    const bool hi_ok = smax < q.hi || (smax == q.hi && q.hi_closed);
    if (lo_ok && hi_ok) return static_cast<int>(p);
  }
  return -1;
}

namespace {

mpz_ptr z(Integer& v) { return v.backend().data(); }
mpz_srcptr z(const Integer& v) { return v.backend().data(); }

/// The exponents of total degree ≤ D in d variables, by total degree: their
/// dense index (k_1 + (D + 1)(k_2 + (D + 1) k_3)), their exponent and their total.
struct Term {
  std::size_t at;
  Exponent k;
  int total;
};
std::size_t dense_index(const Exponent& k, int d, int D) {
  std::size_t at = 0;
  for (int i = d; i-- > 0;) at = at * static_cast<std::size_t>(D + 1) + static_cast<std::size_t>(k[static_cast<std::size_t>(i)]);
  return at;
}
std::vector<Term> terms_up_to(int d, int D) {
  std::vector<Term> out;
  const MultiIndices all(d, D);
  for (int a = 0; a < all.size(); ++a) out.push_back(Term{dense_index(all[a], d, D), all[a], all.total_degree(a)});
  return out;  // graded: ascending total degree
}
std::size_t dense_size(int d, int D) {
  std::size_t n = 1;
  for (int i = 0; i < d; ++i) n *= static_cast<std::size_t>(D + 1);
  return n;
}

Integer power(const Integer& b, int e) {
  Integer r(1);
  for (int n = 0; n < e; ++n) r *= b;
  return r;
}

}  // namespace

std::size_t RadialGram::index(const Exponent& k) const { return dense_index(k, d, D); }

Rational RadialGram::coefficient(int g, const Exponent& k) const {
  int total = 0;
  for (int i = 0; i < d; ++i) total += k[static_cast<std::size_t>(i)];
  const Integer& S = sums[static_cast<std::size_t>(g)][index(k)];
  if (S == 0) return Rational(0);
  return Rational(S, alpha * power(delta, D + orders[static_cast<std::size_t>(g)] - total));
}

RadialGram radial_gram(const CloudSpec& spec, const Cloud<Rational>& cloud, const CloudSearch& search,
                       const RadialPieces& pieces, const CellBox& box) {
  const int d = spec.d, N = pieces.degree;
  const MultiIndices gamma(d, 2 * spec.m);
  const Rational& rho = spec.rho;
  const Rational rho2 = rho * rho;
  RadialGram out;
  out.d = d;
  out.D = 2 * N;
  out.alpha = pieces.alpha;
  for (int g = 0; g < gamma.size(); ++g) out.orders.push_back(gamma.total_degree(g));
  const std::size_t size = dense_size(d, out.D);
  out.sums.assign(static_cast<std::size_t>(gamma.size()), std::vector<Integer>(size, Integer(0)));
  const std::vector<Term> terms = terms_up_to(d, out.D);
  std::size_t stride[max_dimension];
  for (int i = 0; i < d; ++i) stride[i] = i == 0 ? 1 : stride[i - 1] * static_cast<std::size_t>(out.D + 1);

  // A: the particles whose s_j stays in one piece on the box, with t_j.
  double cd[max_dimension], reach = 0;
  for (int i = 0; i < d; ++i) {
    cd[i] = to_double(box.centre[static_cast<std::size_t>(i)]);
    const double h = to_double(box.half[static_cast<std::size_t>(i)]);
    reach += h * h;
  }
  std::vector<int> piece_of;
  std::vector<Rational> t;  // t_j,i of the kept, row by row
  out.delta = 1;
  // A particle that weighs somewhere on the box is within ρ + ‖h‖ of its centre.
  for (const int j : search.candidates(cd, to_double(rho) + std::sqrt(reach))) {
    const Rational* x = cloud.point(j);
    Rational near2(0), far2(0);  // ρ² min and max of s_j over the box, per axis from the distance to x_j,i
    for (int i = 0; i < d; ++i) {
      const Rational a = abs(Rational(box.centre[static_cast<std::size_t>(i)] - x[i]));
      const Rational& h = box.half[static_cast<std::size_t>(i)];
      if (a > h) near2 += (a - h) * (a - h);
      far2 += (a + h) * (a + h);
    }
    const Rational smin = near2 / rho2, smax = far2 / rho2;
    if (smin > 1 || (smin == 1 && pieces.edge_zero)) continue;  // w_j = 0 on the box
    const int p = pieces.piece_holding(smin, smax);
    if (p < 0) {
      out.dropped.push_back(j);
      continue;
    }
    out.kept.push_back(j);
    piece_of.push_back(p);
    for (int i = 0; i < d; ++i) {
      t.push_back((box.centre[static_cast<std::size_t>(i)] - x[i]) / rho);
      out.delta = boost::multiprecision::lcm(out.delta, Integer(denominator(t.back())));
    }
  }
  // Per kept particle: Ψ_j(v) = Σ_n α a_n Δ^(2(N − n)) q(v)^n, q(v) = ‖T_j + v‖²,
  // by Horner in q, then S_γ += Ψ_j T_j^γ; all in integers.
  std::vector<Integer> delta2(static_cast<std::size_t>(N + 1), Integer(1));
  for (int n = 1; n <= N; ++n) delta2[static_cast<std::size_t>(n)] = delta2[static_cast<std::size_t>(n - 1)] * out.delta * out.delta;
  std::vector<Integer> P(size), next(size), tg(static_cast<std::size_t>(gamma.size()));
  Integer T[max_dimension], two_T[max_dimension], sigma, B;
  for (std::size_t q = 0; q < out.kept.size(); ++q) {
    sigma = 0;
    for (int i = 0; i < d; ++i) {
      const Rational& ti = t[q * static_cast<std::size_t>(d) + static_cast<std::size_t>(i)];
      T[i] = Integer(numerator(ti)) * (out.delta / Integer(denominator(ti)));
      two_T[i] = 2 * T[i];
      mpz_addmul(z(sigma), z(T[i]), z(T[i]));
    }
    const std::vector<Integer>& a = pieces.integer_psi[static_cast<std::size_t>(piece_of[q])];
    const int top = static_cast<int>(a.size()) - 1;
    if (top < 0) continue;
    for (auto& v : P) v = 0;
    mpz_mul(z(P[0]), z(a[static_cast<std::size_t>(top)]), z(delta2[static_cast<std::size_t>(N - top)]));
    for (int n = top - 1, degree = 0; n >= 0; --n, degree += 2) {
      for (auto& v : next) v = 0;
      for (const Term& term : terms) {
        if (term.total > degree) break;
        const Integer& v = P[term.at];
        if (v == 0) continue;
        mpz_addmul(z(next[term.at]), z(sigma), z(v));
        for (int i = 0; i < d; ++i) {
          mpz_addmul(z(next[term.at + stride[i]]), z(two_T[i]), z(v));
          mpz_add(z(next[term.at + 2 * stride[i]]), z(next[term.at + 2 * stride[i]]), z(v));
        }
      }
      mpz_mul(z(B), z(a[static_cast<std::size_t>(n)]), z(delta2[static_cast<std::size_t>(N - n)]));
      mpz_add(z(next[0]), z(next[0]), z(B));
      std::swap(P, next);
    }
    gamma.values(T, tg.data());
    for (const Term& term : terms) {
      const Integer& v = P[term.at];
      if (v == 0) continue;
      for (std::size_t g = 0; g < tg.size(); ++g) mpz_addmul(z(out.sums[g][term.at]), z(v), z(tg[g]));
    }
  }
  return out;
}

namespace {

/// For each (a, b) of P the moment α_a + α_b in MultiIndices(d, 2m).
std::vector<int> moment_of_entry(const MultiIndices& basis, const MultiIndices& gamma) {
  const int L = basis.size();
  std::vector<int> at(static_cast<std::size_t>(L * L));
  for (int a = 0; a < L; ++a)
    for (int b = 0; b < L; ++b) {
      Exponent e{};
      for (std::size_t i = 0; i < e.size(); ++i) e[i] = basis[a][i] + basis[b][i];
      at[static_cast<std::size_t>(a * L + b)] = gamma.index_of(e);
    }
  return at;
}

}  // namespace

Matrix<Rational> RadialGram::at(const CloudSpec& spec, const CellBox& box, const Rational* x) const {
  const MultiIndices basis(spec.d, spec.m), gamma(spec.d, 2 * spec.m);
  const std::vector<int> of = moment_of_entry(basis, gamma);
  Rational u[max_dimension];
  for (int i = 0; i < spec.d; ++i) u[i] = (x[i] - box.centre[static_cast<std::size_t>(i)]) / spec.rho;
  const std::vector<Term> terms = terms_up_to(d, D);
  std::vector<Rational> h(static_cast<std::size_t>(gamma.size()), Rational(0));
  for (int g = 0; g < gamma.size(); ++g)
    for (const Term& term : terms) {
      Rational v = coefficient(g, term.k);
      for (int i = 0; i < d; ++i)
        for (int n = 0; n < term.k[static_cast<std::size_t>(i)]; ++n) v *= u[i];
      h[static_cast<std::size_t>(g)] += v;
    }
  const int L = basis.size();
  Matrix<Rational> K(L, L);
  for (int a = 0; a < L; ++a)
    for (int b = 0; b < L; ++b) K(a, b) = h[static_cast<std::size_t>(of[static_cast<std::size_t>(a * L + b)])];
  return K;
}

GramEnclosure radial_enclosure(const CloudSpec& spec, const RadialGram& gram, const CellBox& box) {
  const int d = spec.d, D = gram.D;
  const MultiIndices basis(d, spec.m), gamma(d, 2 * spec.m);
  const std::vector<int> of = moment_of_entry(basis, gamma);
  const int L = basis.size(), G = gamma.size();
  const std::vector<Term> terms = terms_up_to(d, D);
  // E₂ of H_γ = Σ_(|k| ≥ 2) |S_γ,k| (h/ρ)^k / (α Δ^(D + |γ| − |k|))
  //           = Σ_(|k| ≥ 2) |S_γ,k| E^k F^(D − |k|) / (α Δ^(D + |γ|) F^D),
  // E_i/F = Δ h_i/ρ over a common denominator F: one integer sum per moment.
  Integer F(1), E[max_dimension];
  Rational scaled[max_dimension];
  for (int i = 0; i < d; ++i) {
    scaled[i] = Rational(gram.delta) * box.half[static_cast<std::size_t>(i)] / spec.rho;
    F = boost::multiprecision::lcm(F, Integer(denominator(scaled[i])));
  }
  for (int i = 0; i < d; ++i) E[i] = Integer(numerator(scaled[i])) * (F / Integer(denominator(scaled[i])));
  std::vector<std::vector<Integer>> Epow(static_cast<std::size_t>(d)), Fpow(1);
  for (int i = 0; i < d; ++i) {
    auto& pw = Epow[static_cast<std::size_t>(i)];
    pw.assign(static_cast<std::size_t>(D + 1), Integer(1));
    for (int n = 1; n <= D; ++n) pw[static_cast<std::size_t>(n)] = pw[static_cast<std::size_t>(n - 1)] * E[i];
  }
  std::vector<Integer>& fp = Fpow[0];
  fp.assign(static_cast<std::size_t>(D + 1), Integer(1));
  for (int n = 1; n <= D; ++n) fp[static_cast<std::size_t>(n)] = fp[static_cast<std::size_t>(n - 1)] * F;
  std::vector<Rational> value(static_cast<std::size_t>(G)), rest(static_cast<std::size_t>(G));
  std::vector<std::vector<Rational>> slope(static_cast<std::size_t>(d), std::vector<Rational>(static_cast<std::size_t>(G)));
  Integer sum, term;
  for (int g = 0; g < G; ++g) {
    value[static_cast<std::size_t>(g)] = gram.coefficient(g, Exponent{});
    for (int i = 0; i < d; ++i) {
      Exponent e{};
      e[static_cast<std::size_t>(i)] = 1;
      slope[static_cast<std::size_t>(i)][static_cast<std::size_t>(g)] = gram.coefficient(g, e) / spec.rho;  // ∂/∂x_i = ρ⁻¹ ∂/∂u_i
    }
    const std::vector<Integer>& S = gram.sums[static_cast<std::size_t>(g)];
    sum = 0;
    for (const Term& t : terms) {
      if (t.total < 2 || S[t.at] == 0) continue;
      mpz_abs(z(term), z(S[t.at]));
      for (int i = 0; i < d; ++i) mpz_mul(z(term), z(term), z(Epow[static_cast<std::size_t>(i)][static_cast<std::size_t>(t.k[static_cast<std::size_t>(i)])]));
      mpz_addmul(z(sum), z(term), z(fp[static_cast<std::size_t>(D - t.total)]));
    }
    rest[static_cast<std::size_t>(g)] =
        sum == 0 ? Rational(0) : Rational(sum, gram.alpha * power(gram.delta, D + gram.orders[static_cast<std::size_t>(g)]) * fp[static_cast<std::size_t>(D)]);
  }
  GramEnclosure out{Matrix<Rational>(L, L), std::vector<Matrix<Rational>>(static_cast<std::size_t>(d), Matrix<Rational>(L, L)),
                    Matrix<Rational>(L, L), static_cast<int>(gram.dropped.size())};
  for (int a = 0; a < L; ++a)
    for (int b = 0; b < L; ++b) {
      const std::size_t g = static_cast<std::size_t>(of[static_cast<std::size_t>(a * L + b)]);
      out.centre(a, b) = value[g];
      out.remainder(a, b) = rest[g];
      for (int i = 0; i < d; ++i) out.gradient[static_cast<std::size_t>(i)](a, b) = slope[static_cast<std::size_t>(i)][g];
    }
  return out;
}

}  // namespace enrich::prove
