#include "prove/inverse_norm.hpp"

#include "prove/flint_handle.hpp"

#include <arb.h>
#include <arb_poly.h>
#include <flint/fmpq.h>
#include <flint/fmpq_poly.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <queue>

namespace enrich::prove {

namespace {

constexpr slong prec = 256;

/// A piece's polynomials in s ∈ [−1, 1] (u = U (s + 1)/2) with their derivatives.
struct Local {
  Rational lo, half_span;  ///< x = lo + half_span (s + 1)
  std::vector<std::unique_ptr<ArbPoly>> p, dp;  ///< adj entries, then det last
};

Local localize(const InversePiece& piece) {
  Local out{piece.lo, piece.w * piece.U / 2, {}, {}};
  // u = (U/2) s + U/2.
  QPoly lin, s;
  const Fmpq c(piece.U / 2);
  fmpq_poly_set_coeff_fmpq(lin.v, 0, c.v);
  fmpq_poly_set_coeff_fmpq(lin.v, 1, c.v);
  auto add = [&](const Poly& q) {
    fmpq_poly_compose(s.v, q.get(), lin.v);
    auto a = std::make_unique<ArbPoly>(), d = std::make_unique<ArbPoly>();
    arb_poly_set_fmpq_poly(a->v, s.v, prec);
    arb_poly_derivative(d->v, a->v, prec);
    out.p.push_back(std::move(a));
    out.dp.push_back(std::move(d));
  };
  for (const auto& q : piece.adj) add(q);
  add(piece.det);
  return out;
}

struct Box {
  double upper;  ///< rounded up: a rigorous upper bound of ‖M⁻¹‖∞ on the box
  int piece;
  double centre, radius;  ///< dyadic, exact in double
  bool operator<(const Box& o) const { return upper < o.upper; }
};

/// ‖M⁻¹‖∞ at s = centre (lower bound, rounded down) and over the box (upper, rounded up).
std::pair<double, double> bounds(const Local& L, int m1, double centre, double radius) {
  Ball c, ball, v, d, num, den, best_lo, best_hi, t, r;
  arb_set_d(c.v, centre);
  arb_set_d(ball.v, centre);
  mag_set_d(arb_radref(ball.v), radius);
  const std::size_t det = L.p.size() - 1;
  // Denominator: |det(c)| exactly-ish, and |det(c)| − r sup |det′|.
  arb_poly_evaluate(v.v, L.p[det]->v, c.v, prec);
  arb_abs(v.v, v.v);
  arb_poly_evaluate(d.v, L.dp[det]->v, ball.v, prec);
  Arf a;
  arb_get_abs_ubound_arf(a.v, d.v, prec);
  arb_set_arf(t.v, a.v);
  arb_set_d(r.v, radius);
  arb_mul(t.v, t.v, r.v, prec);
  arb_sub(den.v, v.v, t.v, prec);  // lower bound of |det| on the box (may be ≤ 0)
  double lo = 0, hi = 0;
  const bool den_positive = arb_is_positive(den.v);
  for (int row = 0; row < m1; ++row) {
    arb_zero(num.v);  // Σ_b |adj(c)|
    arb_zero(best_hi.v);
    for (int b = 0; b < m1; ++b) {
      const std::size_t i = static_cast<std::size_t>(row * m1 + b);
      arb_poly_evaluate(t.v, L.p[i]->v, c.v, prec);
      arb_abs(t.v, t.v);
      arb_add(num.v, num.v, t.v, prec);
      arb_poly_evaluate(d.v, L.dp[i]->v, ball.v, prec);
      arb_get_abs_ubound_arf(a.v, d.v, prec);
      arb_set_arf(d.v, a.v);
      arb_mul(d.v, d.v, r.v, prec);
      arb_add(best_hi.v, best_hi.v, d.v, prec);
    }
    arb_div(best_lo.v, num.v, v.v, prec);  // the value at the centre
    arb_get_lbound_arf(a.v, best_lo.v, prec);
    lo = std::max(lo, arf_get_d(a.v, ARF_RND_DOWN));
    if (den_positive) {
      arb_add(best_hi.v, best_hi.v, num.v, prec);
      arb_div(best_hi.v, best_hi.v, den.v, prec);
      arb_get_ubound_arf(a.v, best_hi.v, prec);
      hi = std::max(hi, arf_get_d(a.v, ARF_RND_UP));
    }
  }
  if (!den_positive) hi = std::numeric_limits<double>::infinity();
  return {lo, hi};
}

}  // namespace

InverseNormSup sup_inverse_norm(const std::vector<InversePiece>& pieces, int m1, double relative_width,
                                long max_boxes) {
  std::vector<Local> local;
  for (const auto& p : pieces) local.push_back(localize(p));
  InverseNormSup out;
  double best = 0, best_centre = 0, discarded = 0;
  int best_piece = 0;
  std::priority_queue<Box> queue;
  auto visit = [&](int piece, double centre, double radius) {
    const auto [lo, hi] = bounds(local[static_cast<std::size_t>(piece)], m1, centre, radius);
    ++out.boxes;
    if (lo > best) {
      best = lo;
      best_piece = piece;
      best_centre = centre;
    }
    queue.push({hi, piece, centre, radius});
  };
  for (int i = 0; i < static_cast<int>(local.size()); ++i)
    for (double s : {-1.0, 1.0}) visit(i, s, 0.0);  // the piece's ends, as points
  for (int i = 0; i < static_cast<int>(local.size()); ++i) visit(i, 0.0, 1.0);
  const double keep = 1 + relative_width / 2;
  while (!queue.empty()) {
    const Box top = queue.top();
    if (top.upper <= best * keep) break;
    queue.pop();
    if (top.radius == 0) {  // a point: its bound is its value
      discarded = std::max(discarded, top.upper);
      continue;
    }
    if (out.boxes >= max_boxes || top.radius < 1e-15) {
      queue.push(top);
      break;
    }
    for (double side : {-0.5, 0.5}) visit(top.piece, top.centre + side * top.radius, top.radius / 2);
  }
  const double hi = std::max(queue.empty() ? 0.0 : queue.top().upper, discarded);
  const Local& b = local[static_cast<std::size_t>(best_piece)];
  out.lo = Rational(best);  // exact: a double is a dyadic rational
  out.hi = std::isfinite(hi) ? Rational(std::max(hi, best)) : Rational(0);
  out.argmax = b.lo + b.half_span * (Rational(best_centre) + 1);
  out.converged = std::isfinite(hi) && hi <= best * (1 + relative_width);
  return out;
}

}  // namespace enrich::prove
