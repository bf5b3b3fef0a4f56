#include "prove/cloud_regularity.hpp"

#include "arith/parallel.hpp"
#include "core/cloud_degeneracy.hpp"
#include "core/cloud_search.hpp"
#include "model/compose_linear.hpp"
#include "prove/cloud_radial.hpp"

#include <boost/multiprecision/integer.hpp>
#include <flint/flint.h>
#include <flint/fmpz.h>
#include <flint/fmpz_mat.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <mutex>
#include <optional>

namespace enrich::prove {

namespace {

using Coefficients = std::vector<Rational>;  // coefficients, lowest degree first

/// φ on the piece that holds z = zc, as a polynomial in z (the sign of z is
/// fixed on a cell: 0 is one of its cuts).
Coefficients piece_in_z(const Window& w, const Rational& zc) {
  const Rational r = abs(zc);
  const WindowPiece& piece = w.pieces()[static_cast<std::size_t>(w.piece_of(r))];
  Coefficients p(piece.in_r.size());
  for (std::size_t n = 0; n < p.size(); ++n) p[n] = (zc < 0 && n % 2 == 1) ? Rational(-piece.in_r[n]) : piece.in_r[n];
  return p;
}

enum class Verdict { proved, refuted, unproved };

std::string box_text(const std::vector<Rational>& lower, const std::vector<Rational>& upper) {
  std::string s;
  for (std::size_t i = 0; i < lower.size(); ++i)
    s += (i ? " x [" : "[") + rational_string(lower[i]) + ", " + rational_string(upper[i]) + "]";
  return s;
}
std::string box_text(const CloudRegularity& r) { return box_text(r.lower, r.upper); }
std::string box_text(const CellBox& b) {
  std::vector<Rational> lo = b.centre, hi = b.centre;
  for (std::size_t i = 0; i < lo.size(); ++i) {
    lo[i] -= b.half[i];
    hi[i] += b.half[i];
  }
  return box_text(lo, hi);
}

}  // namespace

GramEnclosure gram_enclosure(const CloudSpec& spec, const Cloud<Rational>& cloud, const CloudSearch& search,
                             const CellBox& box) {
  const int d = spec.d, top = 2 * spec.m;
  const MultiIndices basis(d, spec.m);
  const int L = basis.size();
  const Rational& rho = spec.rho;
  GramEnclosure out{Matrix<Rational>::Zero(L, L), std::vector<Matrix<Rational>>(static_cast<std::size_t>(d), Matrix<Rational>::Zero(L, L)),
                    Matrix<Rational>::Zero(L, L)};
  // The particles that weigh on the box: |c_i − x_j,i| < ρ on every axis.
  double cd[max_dimension];
  for (int i = 0; i < d; ++i) cd[i] = to_double(box.centre[static_cast<std::size_t>(i)]);
  // Per weighing particle, axis and k = 0..2m, q_k(t_c + u) = v + l u + r(u):
  // v, l and the bound R ≥ |r| on the box (|u| ≤ h/ρ).
  const std::size_t per = static_cast<std::size_t>(d * (top + 1));
  std::vector<Rational> v(per), l(per), R(per);
  for (const int j : search.candidates(cd, to_double(rho) * std::sqrt(double(d)))) {
    const Rational* p = cloud.point(j);
    bool weighs = true;
    for (int i = 0; i < d && weighs; ++i) weighs = abs(Rational(box.centre[static_cast<std::size_t>(i)] - p[i])) < rho;
    if (!weighs) continue;
    for (int i = 0; i < d; ++i) {
      const Rational tc = (box.centre[static_cast<std::size_t>(i)] - p[i]) / rho;
      const Rational hu = box.half[static_cast<std::size_t>(i)] / rho;
      Coefficients q = piece_in_z(spec.window.window(), tc);
      for (int k = 0; k <= top; ++k) {
        if (k > 0) q.insert(q.begin(), Rational(0));  // one more factor t
        const Coefficients s = compose_linear(q, tc, Rational(1));  // q(t_c + u) in u
        const std::size_t at = static_cast<std::size_t>(i * (top + 1) + k);
        v[at] = s[0];
        l[at] = s.size() > 1 ? s[1] : Rational(0);
        Rational rest(0), power = hu;
        for (std::size_t n = 2; n < s.size(); ++n) {
          power *= hu;
          rest += abs(s[n]) * power;
        }
        R[at] = rest;
      }
    }
    for (int a = 0; a < L; ++a)
      for (int b = a; b < L; ++b) {
        std::size_t at[max_dimension];
        for (int i = 0; i < d; ++i)
          at[i] = static_cast<std::size_t>(i * (top + 1) + basis[a][static_cast<std::size_t>(i)] + basis[b][static_cast<std::size_t>(i)]);
        Rational value(1), with(1), without(1), linear(0);
        for (int i = 0; i < d; ++i) {
          value *= v[at[i]];
          with *= abs(v[at[i]]) + abs(l[at[i]]) * (box.half[static_cast<std::size_t>(i)] / rho) + R[at[i]];
          without *= abs(v[at[i]]);
        }
        for (int i = 0; i < d; ++i) {
          Rational others(1), others_abs(1);
          for (int k = 0; k < d; ++k)
            if (k != i) {
              others *= v[at[k]];
              others_abs *= abs(v[at[k]]);
            }
          out.gradient[static_cast<std::size_t>(i)](a, b) += l[at[i]] / rho * others;  // ∂/∂x_i = ρ⁻¹ ∂/∂t
          linear += abs(l[at[i]]) * (box.half[static_cast<std::size_t>(i)] / rho) * others_abs;
        }
        out.centre(a, b) += value;
        out.remainder(a, b) += with - without - linear;
      }
  }
  for (int a = 0; a < L; ++a)
    for (int b = 0; b < a; ++b) {
      out.centre(a, b) = out.centre(b, a);
      out.remainder(a, b) = out.remainder(b, a);
      for (auto& g : out.gradient) g(a, b) = g(b, a);
    }
  return out;
}

namespace {

/// A = Â / λ with Â an integer matrix (FLINT) and λ the least common
/// denominator of A's entries.
struct IntegerMatrix {
  fmpz_mat_t m;
  Integer lambda{1};
  explicit IntegerMatrix(const Matrix<Rational>& A) {
    fmpz_mat_init(m, A.rows(), A.cols());
    for (Eigen::Index i = 0; i < A.rows(); ++i)
      for (Eigen::Index j = 0; j < A.cols(); ++j)
        if (A(i, j) != 0) lambda = boost::multiprecision::lcm(lambda, Integer(denominator(A(i, j))));
    Integer v;
    for (Eigen::Index i = 0; i < A.rows(); ++i)
      for (Eigen::Index j = 0; j < A.cols(); ++j) {
        v = Integer(numerator(A(i, j))) * (lambda / Integer(denominator(A(i, j))));
        fmpz_set_mpz(fmpz_mat_entry(m, i, j), v.backend().data());
      }
  }
  IntegerMatrix(long rows, long cols) { fmpz_mat_init(m, rows, cols); }
  IntegerMatrix(const IntegerMatrix&) = delete;
  IntegerMatrix& operator=(const IntegerMatrix&) = delete;
  ~IntegerMatrix() { fmpz_mat_clear(m); }
};

Integer to_integer(const fmpz_t v) {
  Integer out;
  fmpz_get_mpz(out.backend().data(), v);
  return out;
}

/// True when the symmetric integer Â is positive definite: every leading
/// principal minor > 0, the pivots of Bareiss's fraction-free elimination
/// without pivoting (the LDLᵀ pivots are their ratios).
bool positive_definite(const fmpz_mat_t A) {
  const long L = fmpz_mat_nrows(A);
  IntegerMatrix W(L, L);
  fmpz_mat_set(W.m, A);
  fmpz_t previous, a, b;
  fmpz_init_set_ui(previous, 1);
  fmpz_init(a);
  fmpz_init(b);
  bool definite = true;
  for (long k = 0; k < L && definite; ++k) {
    const fmpz* pivot = fmpz_mat_entry(W.m, k, k);
    definite = fmpz_sgn(pivot) > 0;
    for (long i = k + 1; i < L && definite; ++i)
      for (long j = k + 1; j < L; ++j) {
        fmpz_mul(a, fmpz_mat_entry(W.m, i, j), pivot);
        fmpz_mul(b, fmpz_mat_entry(W.m, i, k), fmpz_mat_entry(W.m, k, j));
        fmpz_sub(a, a, b);
        fmpz_divexact(fmpz_mat_entry(W.m, i, j), a, previous);
      }
    fmpz_set(previous, pivot);
  }
  fmpz_clear(previous);
  fmpz_clear(a);
  fmpz_clear(b);
  return definite;
}

/// The criterion on an enclosure (see the header): whether K(c) ≻ 0, and
/// then whether η < 1 proves K regular on the box. Exact, in integers: with
/// K = K̂/λ_K, K̂⁻¹ = B/δ (FLINT), a term X = Â/λ_A (∂_i K or E₂) gives
/// K⁻¹X = λ_K B Â/(δ λ_A), and its equilibrated row sums (S = diag 2^(−e_a),
/// e_a = round(log2(K_aa)/2), the norm of S⁻¹K⁻¹XS) are
///   Σ_b |(B Â)_ab| 2^(e_a − e_b) · λ_K/(|δ| λ_A),
/// integers up to that one factor and 2^(e_max − e_min).
struct Settled {
  bool centre_definite = false, proved = false;
};
Settled settle(const GramEnclosure& g, const CellBox& box) {
  const IntegerMatrix K(g.centre);
  if (!positive_definite(K.m)) return {};  // K ⪰ 0 always: singular at the centre
  const long L = fmpz_mat_nrows(K.m);
  std::vector<long> e(static_cast<std::size_t>(L));
  for (long a = 0; a < L; ++a) e[static_cast<std::size_t>(a)] = std::lround(std::log2(to_double(g.centre(a, a))) / 2);
  const long emin = *std::min_element(e.begin(), e.end()), emax = *std::max_element(e.begin(), e.end());
  IntegerMatrix B(L, L), product(L, L);
  fmpz_t delta, row, weighted, largest;
  fmpz_init(delta);
  fmpz_init(row);
  fmpz_init(weighted);
  fmpz_init(largest);
  fmpz_mat_inv(B.m, delta, K.m);  // K̂ is regular: it is positive definite
  fmpz_abs(delta, delta);
  // max_a of the equilibrated row sums of K⁻¹X, times |δ| λ_A 2^(e_max − e_min) / λ_K.
  auto norm = [&](const IntegerMatrix& X, bool absolute) {
    if (absolute) {
      IntegerMatrix absB(L, L);
      for (long a = 0; a < L; ++a)
        for (long b = 0; b < L; ++b) fmpz_abs(fmpz_mat_entry(absB.m, a, b), fmpz_mat_entry(B.m, a, b));
      fmpz_mat_mul(product.m, absB.m, X.m);
    } else {
      fmpz_mat_mul(product.m, B.m, X.m);
    }
    fmpz_zero(largest);
    for (long a = 0; a < L; ++a) {
      fmpz_zero(row);
      for (long b = 0; b < L; ++b) {
        fmpz_abs(weighted, fmpz_mat_entry(product.m, a, b));
        fmpz_mul_2exp(weighted, weighted, static_cast<ulong>(emax - e[static_cast<std::size_t>(b)]));
        fmpz_add(row, row, weighted);
      }
      fmpz_mul_2exp(row, row, static_cast<ulong>(e[static_cast<std::size_t>(a)] - emin));
      if (fmpz_cmp(row, largest) > 0) fmpz_set(largest, row);
    }
    return Rational(to_integer(largest) * K.lambda, to_integer(delta) * X.lambda * (Integer(1) << (emax - emin)));
  };
  // K(x) = K(c) (I + K(c)⁻¹ Δ(x)) with Δ = Σ_i ∂_i K(c)(x_i − c_i) + r(x):
  // ‖K(c)⁻¹Δ‖ ≤ Σ_i h_i ‖K(c)⁻¹ ∂_i K(c)‖ + ‖|K(c)⁻¹| E₂‖ < 1 keeps K(x)
  // regular on the box, hence positive definite (it is at c). The signed
  // first-order products keep their cancellation.
  Rational eta = norm(IntegerMatrix(g.remainder), true);
  for (std::size_t i = 0; i < g.gradient.size() && eta < 1; ++i) eta += box.half[i] * norm(IntegerMatrix(g.gradient[i]), false);
  fmpz_clear(delta);
  fmpz_clear(row);
  fmpz_clear(weighted);
  fmpz_clear(largest);
  return {true, eta < 1};
}

/// What one first-level box and its parts came to.
struct Tally {
  long proved = 0, lowered = 0, splits = 0, unproved = 0;
  int deepest = 0;
  std::vector<UnprovedBox> first;  ///< the first unproved parts, in the order met (at most `keep`)
  std::vector<Rational> lo, hi;    ///< the hull of every unproved part
  static constexpr std::size_t keep = 10;

  void add_unproved(const CellBox& box, std::string cause) {
    ++unproved;
    if (lo.empty()) {
      lo = hi = box.centre;
      for (std::size_t i = 0; i < lo.size(); ++i) {
        lo[i] -= box.half[i];
        hi[i] += box.half[i];
      }
    }
    for (std::size_t i = 0; i < box.centre.size(); ++i) {
      lo[i] = std::min(lo[i], Rational(box.centre[i] - box.half[i]));
      hi[i] = std::max(hi[i], Rational(box.centre[i] + box.half[i]));
    }
    if (first.size() < keep) first.push_back({box, std::move(cause)});
  }
};

/// The bisection over one first-level box, with the window's enclosure.
struct Prover {
  const Cloud<Rational>& cloud;
  const CloudSearch& search;
  int max_depth;
  std::function<GramEnclosure(const CellBox&)> enclose;

  // The box's verdict, bisecting it where the bound does not settle it.
  Verdict prove(const CellBox& box, int depth, Tally& tally, std::vector<Rational>& refuted_at) const {
    tally.deepest = std::max(tally.deepest, depth);
    const int d = cloud.d;
    const GramEnclosure g = enclose(box);
    const int dropped = g.dropped;
    const Settled s = settle(g, box);
    if (s.proved) {
      ++tally.proved;
      if (dropped > 0) ++tally.lowered;
      return Verdict::proved;
    }
    std::string cause = "eta >= 1: the Taylor bound does not settle it";
    if (!s.centre_definite) {
      // K(c) is M(c) when no particle was dropped; else M(c) ⪰ K(c) may still be regular.
      if (dropped == 0 || !cloud_degeneracy(cloud, search, box.centre.data()).regular()) {
        refuted_at = box.centre;
        return Verdict::refuted;
      }
      cause = "M_A singular at the centre (M is regular there): " + std::to_string(dropped) +
              " particle(s) dropped, their support circles crossing the box";
    }
    // A singular point of a lattice-like cloud is often a vertex of the
    // arrangement (or a node of the grid): try a first-level box's corners
    // exactly before bisecting it.
    for (int corner = 0; depth == 0 && corner < (1 << d); ++corner) {
      std::vector<Rational> x = box.centre;
      for (int i = 0; i < d; ++i)
        x[static_cast<std::size_t>(i)] += (corner >> i & 1) ? box.half[static_cast<std::size_t>(i)]
                                                            : Rational(-box.half[static_cast<std::size_t>(i)]);
      const CloudDegeneracy why = cloud_degeneracy(cloud, search, x.data());
      if (why.rank < why.size) {
        refuted_at = x;
        return Verdict::refuted;
      }
    }
    if (depth >= max_depth) {
      tally.add_unproved(box, std::move(cause));
      return Verdict::unproved;
    }
    ++tally.splits;
    Verdict worst = Verdict::proved;
    for (int corner = 0; corner < (1 << d); ++corner) {
      CellBox child{box.centre, box.half};
      for (int i = 0; i < d; ++i) {
        auto& h = child.half[static_cast<std::size_t>(i)];
        h /= 2;
        child.centre[static_cast<std::size_t>(i)] += (corner >> i & 1) ? h : Rational(-h);
      }
      const Verdict v = prove(child, depth + 1, tally, refuted_at);
      if (v == Verdict::refuted) return v;
      if (v == Verdict::unproved) worst = v;
    }
    return worst;
  }
};

/// Every first-level box of the cuts (the cells between consecutive cuts of
/// each axis) through the prover, on `threads` threads; fills the counts, the
/// refutation and the unproved boxes of `out` (none of it depends on threads
/// but the counts of a refuted run, which are cleared).
void run_cells(const std::vector<std::vector<Rational>>& cuts, const Prover& prover, int threads, CloudRegularity& out) {
  const int d = static_cast<int>(cuts.size());
  out.cells = 1;
  for (int i = 0; i < d; ++i) {
    out.axis_cells[i] = static_cast<long>(cuts[static_cast<std::size_t>(i)].size()) - 1;
    out.cells *= out.axis_cells[i];
  }
  std::atomic<long> next{0};
  std::mutex lock;
  long first_refuted = -1;
  bool any_unproved = false;
  std::vector<std::pair<long, Tally>> unproved_cells;  // the cells with unproved parts, their tallies
  auto work = [&] {
    Tally total;
    for (long cell; (cell = next.fetch_add(1)) < out.cells;) {
      {
        const std::lock_guard<std::mutex> g(lock);
        if (first_refuted >= 0 && cell > first_refuted) break;
      }
      CellBox box{std::vector<Rational>(static_cast<std::size_t>(d)), std::vector<Rational>(static_cast<std::size_t>(d))};
      long rest = cell;
      for (int i = 0; i < d; ++i) {
        const long k = rest % out.axis_cells[i];
        rest /= out.axis_cells[i];
        const auto& c = cuts[static_cast<std::size_t>(i)];
        box.centre[static_cast<std::size_t>(i)] = (c[static_cast<std::size_t>(k)] + c[static_cast<std::size_t>(k + 1)]) / 2;
        box.half[static_cast<std::size_t>(i)] = (c[static_cast<std::size_t>(k + 1)] - c[static_cast<std::size_t>(k)]) / 2;
      }
      std::vector<Rational> at;
      Tally here;
      const Verdict v = prover.prove(box, 0, here, at);
      total.proved += here.proved;
      total.lowered += here.lowered;
      total.splits += here.splits;
      total.unproved += here.unproved;
      total.deepest = std::max(total.deepest, here.deepest);
      const std::lock_guard<std::mutex> g(lock);
      if (v == Verdict::refuted && (first_refuted < 0 || cell < first_refuted)) {
        first_refuted = cell;
        out.refuted_at = at;
      }
      if (v == Verdict::unproved) {
        any_unproved = true;
        unproved_cells.emplace_back(cell, std::move(here));
      }
    }
    const std::lock_guard<std::mutex> g(lock);
    out.proved += total.proved;
    out.lowered += total.lowered;
    out.splits += total.splits;
    out.unproved += total.unproved;
    out.deepest = std::max(out.deepest, total.deepest);
  };
  // Each worker frees FLINT's per-thread caches (pooled integers) before it ends.
  run_workers(static_cast<std::size_t>(std::max(threads, 1)), [&](std::size_t) { work(); }, flint_cleanup);

  if (first_refuted >= 0) {
    // The counts of a refuted run depend on where the threads stopped.
    out.proved = out.lowered = out.splits = out.unproved = 0;
    return;
  }
  if (!any_unproved) return;
  std::sort(unproved_cells.begin(), unproved_cells.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  out.unproved_lower = unproved_cells.front().second.lo;
  out.unproved_upper = unproved_cells.front().second.hi;
  for (const auto& [cell, tally] : unproved_cells) {
    for (std::size_t i = 0; i < tally.lo.size(); ++i) {
      out.unproved_lower[i] = std::min(out.unproved_lower[i], tally.lo[i]);
      out.unproved_upper[i] = std::max(out.unproved_upper[i], tally.hi[i]);
    }
    for (const auto& b : tally.first)
      if (out.unproved_boxes.size() < Tally::keep) out.unproved_boxes.push_back(b);
  }
}

/// The cuts of each axis where a tensor window changes its piece: x_j,i + ρ e,
/// e = 0, ±(each piece's end), inside the box.
std::vector<std::vector<Rational>> arrangement_cuts(const CloudSpec& spec, const CloudRegularity& out) {
  std::vector<Rational> offsets{Rational(0)};
  for (const auto& piece : spec.window.window().pieces()) {
    offsets.push_back(piece.end);
    offsets.push_back(Rational(-piece.end));
  }
  const int d = spec.d;
  std::vector<std::vector<Rational>> cuts(static_cast<std::size_t>(d));
  for (int i = 0; i < d; ++i) {
    auto& c = cuts[static_cast<std::size_t>(i)];
    const Rational &lo = out.lower[static_cast<std::size_t>(i)], &hi = out.upper[static_cast<std::size_t>(i)];
    c = {lo, hi};
    for (int j = 0; j < spec.size(); ++j)
      for (const auto& e : offsets) {
        const Rational y = spec.particles[static_cast<std::size_t>(j * d + i)] + spec.rho * e;
        if (y > lo && y < hi) c.push_back(y);
      }
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
    if (c.size() == 1) c.push_back(c.front());  // a flat box: one degenerate interval
  }
  return cuts;
}

/// The radial window's grid: ⌈L_i/ρ⌉ equal intervals on axis i, side ≤ ρ
/// (the header says why).
std::vector<std::vector<Rational>> grid_cuts(const CloudSpec& spec, const CloudRegularity& out) {
  std::vector<std::vector<Rational>> cuts(static_cast<std::size_t>(spec.d));
  for (int i = 0; i < spec.d; ++i) {
    const Rational &lo = out.lower[static_cast<std::size_t>(i)], &hi = out.upper[static_cast<std::size_t>(i)];
    const Rational ratio = (hi - lo) / spec.rho;
    Integer n = numerator(ratio) / denominator(ratio);
    if (n * denominator(ratio) < numerator(ratio)) ++n;  // the ceiling
    if (n < 1) n = 1;
    auto& c = cuts[static_cast<std::size_t>(i)];
    for (Integer k = 0; k <= n; ++k) c.push_back(lo + (hi - lo) * Rational(k) / Rational(n));
  }
  return cuts;
}

}  // namespace

CloudRegularity prove_cloud_regularity(const CloudSpec& spec, int max_depth, int threads) {
  const auto start = std::chrono::steady_clock::now();
  CloudRegularity out;
  const int d = spec.d;
  out.lower.assign(static_cast<std::size_t>(d), Rational(0));
  out.upper = out.lower;
  for (int i = 0; i < d; ++i) {
    Rational lo = spec.particles[static_cast<std::size_t>(i)], hi = lo;
    for (int j = 0; j < spec.size(); ++j) {
      lo = std::min(lo, spec.particles[static_cast<std::size_t>(j * d + i)]);
      hi = std::max(hi, spec.particles[static_cast<std::size_t>(j * d + i)]);
    }
    out.lower[static_cast<std::size_t>(i)] = lo;
    out.upper[static_cast<std::size_t>(i)] = hi;
  }
  const Window& w = spec.window.window();
  std::optional<RadialPieces> radial;
  if (spec.window.form() == WindowForm::tensor) {
    if (!w.is_rational()) {
      out.status = "not handled";
      out.reason = "the " + w.name() + " window is not a polynomial on its pieces";
      return out;
    }
  } else {
    radial = RadialPieces::of(spec.window, out.reason);
    if (!radial) {
      out.status = "not handled";
      return out;
    }
    out.grid = true;
  }
  const auto cuts = radial ? grid_cuts(spec, out) : arrangement_cuts(spec, out);

  const Cloud<Rational> cloud = instantiate_cloud<Rational>(spec);
  const CloudSearch search = CloudSearch::of(cloud);
  std::function<GramEnclosure(const CellBox&)> enclose;
  if (radial)
    enclose = [&](const CellBox& box) { return radial_enclosure(spec, radial_gram(spec, cloud, search, *radial, box), box); };
  else
    enclose = [&](const CellBox& box) { return gram_enclosure(spec, cloud, search, box); };
  run_cells(cuts, Prover{cloud, search, max_depth, enclose}, threads, out);

  if (!out.refuted_at.empty()) {
    out.status = "refuted";
    out.reason = cloud_degeneracy(cloud, search, out.refuted_at.data()).reason;
  } else if (out.unproved > 0) {
    out.status = "unproved";
    out.reason = std::to_string(out.unproved) + " box(es) left at bisection depth " + std::to_string(max_depth) +
                 ", all within " + box_text(out.unproved_lower, out.unproved_upper) + "; the first, " +
                 box_text(out.unproved_boxes.front().box) + ": " + out.unproved_boxes.front().cause;
  } else {
    out.status = "proved";
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}


void print_cloud_regularity(std::ostream& out, const CloudSpec& spec, const CloudRegularity& r, bool times) {
  out << "prove " << spec.path << ": point cloud, d = " << spec.d << ", m = " << spec.m << ", " << spec.window.name()
      << ", rho = " << rational_string(spec.rho) << ", " << spec.size() << " particles\n";
  if (r.status != "not handled") {
    out << "  box " << box_text(r) << ": ";
    for (int i = 0; i < spec.d; ++i) out << (i ? " x " : "") << r.axis_cells[i];
    out << " = " << r.cells << " cells" << (r.grid ? " (a grid of side <= rho)" : "") << "\n";
  }
  out << "  regularity (M(x) positive definite on the box): ";
  if (r.status == "proved") {
    out << "proved: " << r.proved << " boxes proved, ";
    if (r.grid) out << r.lowered << " of them with particles dropped, ";
    out << r.splits << " bisected, deepest " << r.deepest;
    if (times)
      out << "; " << r.seconds << " s, " << (r.cells ? 1e3 * r.seconds / double(r.cells) : 0.0) << " ms per cell";
    out << "\n";
  } else if (r.status == "refuted") {
    out << "REFUTED at x = " << cloud_point_text(r.refuted_at) << ": " << r.reason << "\n";
  } else if (r.status == "unproved") {
    out << "UNPROVED: " << r.reason << " (" << r.proved << " boxes proved)\n";
  } else {
    out << "NOT HANDLED: " << r.reason << "\n";
  }
}

nlohmann::json cloud_regularity_json(const CloudSpec& spec, const CloudRegularity& r, bool times) {
  nlohmann::json lower = nlohmann::json::array(), upper = nlohmann::json::array(), axes = nlohmann::json::array();
  for (int i = 0; i < spec.d; ++i) {
    lower.push_back(rational_string(r.lower[static_cast<std::size_t>(i)]));
    upper.push_back(rational_string(r.upper[static_cast<std::size_t>(i)]));
    axes.push_back(r.axis_cells[i]);
  }
  nlohmann::json claim{{"claim", "regularity"}, {"status", r.status}, {"reason", r.reason},
                       {"first_level", r.grid ? "grid" : "arrangement"}, {"cells", r.cells},      {"axis_cells", axes},   {"boxes_proved", r.proved},
                       {"bisected", r.splits},  {"unproved", r.unproved}, {"deepest", r.deepest}};
  if (!r.refuted_at.empty()) {
    nlohmann::json at = nlohmann::json::array();
    for (const auto& q : r.refuted_at) at.push_back(rational_string(q));
    claim["refuted_at"] = at;
  }
  if (r.grid) claim["boxes_lowered"] = r.lowered;
  if (!r.unproved_boxes.empty()) {
    auto point = [](const std::vector<Rational>& x) {
      nlohmann::json a = nlohmann::json::array();
      for (const auto& q : x) a.push_back(rational_string(q));
      return a;
    };
    nlohmann::json boxes = nlohmann::json::array();
    for (const auto& b : r.unproved_boxes) {
      std::vector<Rational> lo = b.box.centre, hi = b.box.centre;
      for (std::size_t i = 0; i < lo.size(); ++i) {
        lo[i] -= b.box.half[i];
        hi[i] += b.box.half[i];
      }
      boxes.push_back({{"lower", point(lo)}, {"upper", point(hi)}, {"cause", b.cause}});
    }
    claim["unproved_boxes"] = boxes;
    claim["unproved_hull"] = {{"lower", point(r.unproved_lower)}, {"upper", point(r.unproved_upper)}};
  }
  if (times) {
    claim["seconds"] = r.seconds;
    claim["seconds_per_cell"] = r.cells ? r.seconds / double(r.cells) : 0.0;
  }
  return {{"scene", spec.path}, {"kind", "cloud"}, {"dimension", spec.d}, {"box", {{"lower", lower}, {"upper", upper}}},
          {"claims", nlohmann::json::array({claim})}};
}

}  // namespace enrich::prove
