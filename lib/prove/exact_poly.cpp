#include "prove/exact_poly.hpp"

#include "prove/flint_handle.hpp"

#include <acb.h>
#include <arb.h>
#include <arb_fmpz_poly.h>
#include <flint/fmpq.h>
#include <flint/fmpq_mat.h>
#include <flint/fmpz_poly.h>
#include <flint/fmpz_poly_factor.h>
#include <mpfr.h>

#include <algorithm>
#include <stdexcept>

namespace enrich::prove {

namespace {

struct Roots {
  acb_ptr v;
  slong n;
  explicit Roots(slong n) : v(_acb_vec_init(n)), n(n) {}
  ~Roots() { _acb_vec_clear(v, n); }
  Roots(const Roots&) = delete;
  Roots& operator=(const Roots&) = delete;
};

/// The lower (or upper) end of a ball, exactly.
Rational end_of(const arb_t x, slong prec, bool up) {
  Arf a;
  (up ? arb_get_ubound_arf : arb_get_lbound_arf)(a.v, x, prec);
  Fmpq q;
  arf_get_fmpq(q.v, a.v);
  return q.rational();
}
Rational lower(const arb_t x, slong prec) { return end_of(x, prec, false); }
Rational upper(const arb_t x, slong prec) { return end_of(x, prec, true); }

/// The integer polynomial with the roots of p (its numerator).
void numerator(ZPoly& out, const Poly& p) { fmpq_poly_get_numerator(out.v, p.get()); }

/// The real roots of the irreducible g (degree ≥ 2, so none is rational)
/// inside (0, U), as balls that lie inside (0, U), at precision ≥ prec.
std::vector<Located> irrational_roots(const fmpz_poly_t g, const Rational& U, slong prec) {
  const slong d = fmpz_poly_degree(g);
  for (slong p = prec;; p *= 2) {
    if (p > 1 << 16) throw std::logic_error("prove: a real root could not be separated from the ends of a piece");
    Roots roots(d);
    arb_fmpz_poly_complex_roots(roots.v, g, 0, p);
    std::vector<Located> out;
    bool separated = true;
    for (slong i = 0; i < d; ++i) {
      if (!arb_is_zero(acb_imagref(roots.v + i))) continue;  // real roots have exactly 0 imaginary part
      const Rational lo = lower(acb_realref(roots.v + i), p), hi = upper(acb_realref(roots.v + i), p);
      if (hi <= 0 || lo >= U) continue;    // outside [0, U]
      if (lo <= 0 || hi >= U) {            // straddles an end: an irrational root is not at it
        separated = false;
        break;
      }
      out.push_back({lo, hi});
    }
    if (separated) return out;
  }
}

/// The irreducible factors of p's numerator (p not the zero polynomial).
void factor(Factors& fac, const Poly& p) {
  ZPoly f;
  numerator(f, p);
  fmpz_poly_factor(fac.v, f.v);
}

/// Every root in the open interval (0, U) of the polynomial factored as
/// `fac`: the rational ones exactly (linear factors), the others as balls
/// at precision ≥ prec.
std::vector<Located> interior_roots(const Factors& fac, const Rational& U, slong prec) {
  std::vector<Located> out;
  for (slong i = 0; i < fac.v->num; ++i) {
    const fmpz_poly_struct* g = fac.v->p + i;
    if (fmpz_poly_degree(g) == 1) {  // c1 u + c0: the root −c0/c1
      Fmpq r;
      fmpq_set_fmpz_frac(r.v, fmpz_poly_get_coeff_ptr(g, 0), fmpz_poly_get_coeff_ptr(g, 1));
      fmpq_neg(r.v, r.v);
      const Rational root = r.rational();
      if (root > 0 && root < U) out.push_back({root, root});
    } else if (fmpz_poly_degree(g) > 1) {
      for (auto& l : irrational_roots(g, U, prec)) out.push_back(l);
    }
  }
  return out;
}

/// The number of distinct roots of p in (0, U), exactly: the squarefree part
/// mapped by u = U t/(1 + t) onto t ∈ (0, ∞), then a Sturm count of its
/// positive roots.
slong count_interior_roots(const Poly& p, const Rational& U) {
  ZPoly f, df, g, sqf;
  numerator(f, p);
  fmpz_poly_derivative(df.v, f.v);
  fmpz_poly_gcd(g.v, f.v, df.v);
  fmpz_poly_div(sqf.v, f.v, g.v);
  const slong d = fmpz_poly_degree(sqf.v);
  if (d < 1) return 0;
  // q1(t) = den^d · sqf(U t), U = num/den: coefficient c_n num^n den^(d−n).
  Fmpq u(U);
  ZPoly q1;
  Fmpz a, b, c;
  for (slong n = 0; n <= d; ++n) {
    fmpz_pow_ui(a.v, fmpq_numref(u.v), static_cast<ulong>(n));
    fmpz_pow_ui(b.v, fmpq_denref(u.v), static_cast<ulong>(d - n));
    fmpz_mul(c.v, a.v, b.v);
    fmpz_mul(c.v, c.v, fmpz_poly_get_coeff_ptr(sqf.v, n));
    fmpz_poly_set_coeff_fmpz(q1.v, n, c.v);
  }
  // Q(t) = (1 + t)^d q1(t/(1 + t)) = rev(shift₁(rev(q1))).
  ZPoly r, s, Q;
  fmpz_poly_reverse(r.v, q1.v, d + 1);
  Fmpz one;
  fmpz_one(one.v);
  fmpz_poly_taylor_shift(s.v, r.v, one.v);
  fmpz_poly_reverse(Q.v, s.v, d + 1);
  // Q(0) = q1(0) = 0 only when p(0) = 0 (the caller tests that end itself).
  while (fmpz_poly_length(Q.v) > 0 && fmpz_is_zero(fmpz_poly_get_coeff_ptr(Q.v, 0))) fmpz_poly_shift_right(Q.v, Q.v, 1);
  if (fmpz_poly_degree(Q.v) < 1) return 0;
  slong negative = 0, positive = 0;
  _fmpz_poly_num_real_roots_sturm(&negative, &positive, Q.v->coeffs, Q.v->length);
  return positive;
}

}  // namespace

Poly::Poly() { fmpq_poly_init(p_); }
Poly::~Poly() { fmpq_poly_clear(p_); }
Poly::Poly(const Poly& other) {
  fmpq_poly_init(p_);
  fmpq_poly_set(p_, other.p_);
}
Poly& Poly::operator=(const Poly& other) {
  if (this != &other) fmpq_poly_set(p_, other.p_);
  return *this;
}

Poly Poly::interpolate(const std::vector<Rational>& values) {
  const slong n = static_cast<slong>(values.size());
  Poly out;
  if (n == 0) return out;
  // Integer values: scale by the lcm L of the denominators, divide after.
  Fmpz L;
  fmpz_one(L.v);
  std::vector<Fmpq> q(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    fmpq_set_mpq(q[i].v, values[i].backend().data());
    fmpz_lcm(L.v, L.v, fmpq_denref(q[i].v));
  }
  fmpz* xs = _fmpz_vec_init(n);
  fmpz* ys = _fmpz_vec_init(n);
  for (slong i = 0; i < n; ++i) {
    fmpz_set_si(xs + i, i + 1);
    fmpz_divexact(ys + i, L.v, fmpq_denref(q[static_cast<std::size_t>(i)].v));
    fmpz_mul(ys + i, ys + i, fmpq_numref(q[static_cast<std::size_t>(i)].v));
  }
  fmpq_poly_interpolate_fmpz_vec(out.p_, xs, ys, n);
  fmpq_poly_scalar_div_fmpz(out.p_, out.p_, L.v);
  _fmpz_vec_clear(xs, n);
  _fmpz_vec_clear(ys, n);
  return out;
}

long Poly::degree() const { return fmpq_poly_degree(p_); }

Rational Poly::operator()(const Rational& u) const {
  Fmpq x(u), y;
  fmpq_poly_evaluate_fmpq(y.v, p_, x.v);
  return y.rational();
}

Poly Poly::derivative() const {
  Poly out;
  fmpq_poly_derivative(out.p_, p_);
  return out;
}

std::optional<Located> root_in(const Poly& p, const Rational& U) {
  if (p.is_zero()) throw std::logic_error("prove: root_in of the zero polynomial");
  if (p(Rational(0)) == 0) return Located{Rational(0), Rational(0)};
  if (p(U) == 0) return Located{U, U};
  if (count_interior_roots(p, U) == 0) return std::nullopt;
  Factors fac;
  factor(fac, p);
  const auto roots = interior_roots(fac, U, 128);
  if (roots.empty()) throw std::logic_error("prove: Sturm counted a root that factoring did not find");
  // An exact root when there is one.
  for (const auto& r : roots)
    if (r.exact()) return r;
  return roots.front();
}

Supremum sup_abs(const Poly& p, const Rational& U, int bits) {
  using std::abs;
  const Rational r0 = abs(p(Rational(0))), rU = abs(p(U));
  Supremum best{std::max(r0, rU), std::max(r0, rU), r0 >= rU ? Located{0, 0} : Located{U, U}};
  const Poly dp = p.derivative();
  if (dp.is_zero()) return best;
  ZPoly num;
  Fmpz den;
  fmpq_poly_get_numerator(num.v, p.get());
  fmpz_set(den.v, fmpq_poly_denref(p.get()));
  Factors fac;  // of p′: factored once, its irrational roots refined per precision
  factor(fac, dp);
  for (slong prec = 2 * bits + 32;; prec *= 2) {
    if (prec > 1 << 16) throw std::logic_error("prove: a supremum could not be enclosed to the width asked");
    Supremum s = best;
    for (const Located& c : interior_roots(fac, U, prec)) {
      if (c.exact()) {
        const Rational v = abs(p(c.lo));
        if (v > s.lo) s.argmax = c;
        s.lo = std::max(s.lo, v);
        s.hi = std::max(s.hi, v);
        continue;
      }
      // |p| on the root's ball: p′ vanishes there, so the ball's width enters squared.
      Ball x, y;
      const Fmpq lo(c.lo), hi(c.hi);
      arb_set_fmpq(x.v, lo.v, prec);
      Ball xh;
      arb_set_fmpq(xh.v, hi.v, prec);
      arb_union(x.v, x.v, xh.v, prec);
      arb_fmpz_poly_evaluate_arb(y.v, num.v, x.v, prec);
      arb_div_fmpz(y.v, y.v, den.v, prec);
      arb_abs(y.v, y.v);
      const Rational vlo = lower(y.v, prec), vhi = upper(y.v, prec);
      if (vlo > s.lo) {
        s.lo = vlo;
        s.argmax = c;
      }
      s.hi = std::max(s.hi, vhi);
    }
    // Relative width 2^−bits (an exact 0 is its own enclosure).
    Rational allowed = s.hi;
    for (int b = 0; b < bits; ++b) allowed /= 2;
    if (s.hi - s.lo <= allowed) return s;
  }
}

namespace {
/// M ← A (M initialised with A's size).
void set_matrix(fmpq_mat_t M, const Matrix<Rational>& A) {
  for (Eigen::Index i = 0; i < A.rows(); ++i)
    for (Eigen::Index j = 0; j < A.cols(); ++j) fmpq_set_mpq(fmpq_mat_entry(M, i, j), A(i, j).backend().data());
}
}  // namespace

Rational determinant(const Matrix<Rational>& A) {
  fmpq_mat_t M;
  fmpq_mat_init(M, A.rows(), A.cols());
  set_matrix(M, A);
  Fmpq det;
  fmpq_mat_det(det.v, M);
  fmpq_mat_clear(M);
  return det.rational();
}

Matrix<Rational> inverse(const Matrix<Rational>& A) {
  fmpq_mat_t M, I;
  fmpq_mat_init(M, A.rows(), A.cols());
  fmpq_mat_init(I, A.rows(), A.cols());
  set_matrix(M, A);
  if (!fmpq_mat_inv(I, M)) throw std::logic_error("prove: inverse of a singular matrix");
  Matrix<Rational> out(A.rows(), A.cols());
  for (Eigen::Index i = 0; i < A.rows(); ++i)
    for (Eigen::Index j = 0; j < A.cols(); ++j) fmpq_get_mpq(out(i, j).backend().data(), fmpq_mat_entry(I, i, j));
  fmpq_mat_clear(M);
  fmpq_mat_clear(I);
  return out;
}

std::string decimal(const Rational& q, int digits, bool up) {
  mpfr_t f;
  mpfr_init2(f, static_cast<mpfr_prec_t>(digits * 4 + 64));
  const mpfr_rnd_t rnd = up ? MPFR_RNDU : MPFR_RNDD;
  mpfr_set_q(f, q.backend().data(), rnd);
  char* text = nullptr;
  mpfr_asprintf(&text, "%.*R*e", digits - 1, rnd, f);
  std::string out = text ? text : "?";
  mpfr_free_str(text);
  mpfr_clear(f);
  return out;
}

}  // namespace enrich::prove
