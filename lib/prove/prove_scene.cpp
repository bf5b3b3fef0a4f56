#include "prove/prove_scene.hpp"

#include "arith/parallel.hpp"
#include "core/evaluator.hpp"
#include "core/lemmas.hpp"
#include "model/piece_degrees.hpp"
#include "prove/exact_poly.hpp"
#include "prove/inverse_norm.hpp"

#include <flint/flint.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <stdexcept>

namespace enrich::prove {

const std::vector<std::string>& known_claims() {
  static const std::vector<std::string> names{"regularity",   "consistency",  "hierarchy",   "identity-3.4",
                                              "bound-3.5",    "identity-3.9", "identity-3.14", "bound-3.15",
                                              "bound-3.19",   "C_M"};
  return names;
}

namespace {

/// A piece [lo, hi] in the local coordinate u ∈ [0, U], x = lo + w u, whose
/// n sample nodes are u = 1 … n (U = n + 1: both ends stay outside, where
/// a breakpoint may change the formula).
struct Chart {
  Rational lo, w, U;
  Chart(const Rational& lo, const Rational& hi, int n) : lo(lo), w((hi - lo) / Rational(n + 1)), U(n + 1) {}
  Rational x(const Rational& u) const { return lo + w * u; }
  std::pair<Rational, Rational> x(const Located& u) const { return {x(u.lo), x(u.hi)}; }
};

/// Element ends, x_j, x_j ± ρ and the window's inner knots x_j ± cρ, inside (a, b).
std::vector<Rational> breakpoints(const SceneSpec& scene) {
  std::vector<Rational> knots{Rational(0)};
  for (const auto& text : scene.window.breakpoints()) knots.push_back(*parse_rational(text));
  std::vector<Rational> out(scene.vertices.begin(), scene.vertices.end());
  for (const auto& xj : scene.particles)
    for (const auto& c : knots)
      for (const Rational& x : {Rational(xj - c * scene.rho), Rational(xj + c * scene.rho)})
        if (x > scene.a() && x < scene.b()) out.push_back(x);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

Rational power(const Rational& x, int n) {
  Rational out(1);
  for (int i = 0; i < n; ++i) out *= x;
  return out;
}

Rational factorial(int n) {
  Rational out(1);
  for (int i = 2; i <= n; ++i) out *= i;
  return out;
}

std::string rk(int r, int k) { return "r=" + std::to_string(r) + " k=" + std::to_string(k); }

/// A claim being proved: counts, the first counterexample, the largest sharpness.
struct Claim {
  ClaimProof out;
  bool refuted = false;

  void refute(const std::pair<Rational, Rational>& x, const std::string& what) {
    if (refuted) return;
    refuted = true;
    out.counterexample = x;
    out.counterexample_what = what;
  }
  void refute(const Rational& x, const std::string& what) { refute(std::pair<Rational, Rational>{x, x}, what); }
  /// A case that is not a point of [a, b] (identity-3.9).
  void refute_case(const std::string& what) {
    if (refuted) return;
    refuted = true;
    out.counterexample_what = what;
  }

  /// sup |q| over the piece of chart c against `bound`; `where` names the case (r, k).
  void bound(const Poly& q, const Chart& c, const Rational& bound, const std::string& where, int r, int k) {
    const Supremum s = sup_abs(q, c.U);
    const Rational lo = s.lo / bound, hi = s.hi / bound;
    auto it = std::find_if(out.cases.begin(), out.cases.end(), [&](const auto& cs) { return cs.r == r && cs.k == k; });
    if (it == out.cases.end()) {
      out.cases.push_back({r, k, lo, hi});
    } else {
      it->lo = std::max(it->lo, lo);
      it->hi = std::max(it->hi, hi);
    }
    if (!out.sharpness || lo > out.sharpness->first) {
      out.argmax = c.x(s.argmax);
      out.argmax_where = where;
    }
    out.sharpness = out.sharpness ? std::pair{std::max(out.sharpness->first, lo), std::max(out.sharpness->second, hi)}
                                   : std::pair{lo, hi};
    if (lo > 1 && !refuted) {
      // An exact point past the bound: the argmax itself, or the midpoint of its ball.
      using std::abs;
      const Rational u = s.argmax.exact() ? s.argmax.lo : Rational((s.argmax.lo + s.argmax.hi) / 2);
      const Rational v = abs(q(u));
      if (v > bound)
        refute(c.x(u), where + ": |lhs| = " + decimal(v, 17, false) + " > bound " + decimal(bound, 17, true));
      else
        refute(c.x(s.argmax), where + ": sup |lhs| > bound inside this enclosure");
    }
  }

  ClaimProof finish() {
    if (refuted) {
      out.status = "refuted";
    } else if (out.examined == 0) {
      out.status = "n/a";
    } else if (out.skipped > 0) {
      out.status = "unproved";
    } else if (out.sharpness && !(out.sharpness->second <= 1)) {
      out.status = "unproved";
      out.note = "the enclosure of the sharpness contains 1";
    } else {
      out.status = "proved";
    }
    return out;
  }
};

/// The FE claims on every element: (3.4) and (3.14) at more exact points
/// than the degree r + p − k of S_{r,k} and t_r^(k); (3.5), (3.15) and
/// (3.19) from the exact suprema of those polynomials.
void fe_claims(const SceneSpec& scene, const Problem<Rational>& pb, std::map<std::string, Claim>& claims,
               const ProveOptions& opt) {
  const int p = pb.p(), m = pb.m, rmax = m + 2, n = rmax + p + 2;
  const Rational& rho = pb.particles.rho();
  for (const char* name : {"identity-3.4", "identity-3.14"}) {
    claims[name].out.method = "exact at " + std::to_string(n) + " points per element > degree r + p - k";
    claims[name].out.unit = "elements";
  }
  for (const char* name : {"bound-3.5", "bound-3.15", "bound-3.19"}) {
    claims[name].out.method = "exact sup per element: real roots of the derivative (Arb), r <= " +
                              std::to_string(name == std::string("bound-3.19") ? m : rmax) + ", k <= p";
    claims[name].out.unit = "elements";
  }
  long outside_q = 0;
  for (int e = 0; e < pb.mesh.elements(); ++e) {
    const Chart c(scene.vertices[static_cast<std::size_t>(e)], scene.vertices[static_cast<std::size_t>(e) + 1], n);
    const Rational h = pb.mesh.h(e);
    // S[r][k][i] and t[r][k][i] at the sample nodes u = i + 1.
    std::vector<std::vector<std::vector<Rational>>> S(rmax + 1, std::vector<std::vector<Rational>>(p + 1)), T = S;
    for (int i = 0; i < n; ++i) {
      const Rational x = c.x(Rational(i + 1));
      const auto sums = fe_moment_sums(pb.mesh, lagrange(pb.mesh, e, x, p), x, rmax);
      const auto t = t_derivatives(sums, rho, rmax);
      for (int r = 0; r <= rmax; ++r)
        for (int k = 0; k <= p; ++k) {
          S[r][k].push_back(sums.value(r, k));
          T[r][k].push_back(t.value(r, k));
        }
      for (int r = 0; r <= p; ++r)
        for (int k = 0; k <= p; ++k) {
          // (3.4), r = 0 and Remark 3.2: S_{r,k} = (−1)^k k! δ_rk.
          const Rational expected = r == k ? Rational((k % 2 ? -1 : 1) * factorial(k)) : Rational(0);
          if (sums.value(r, k) != expected)
            claims["identity-3.4"].refute(x, rk(r, k) + ": S = " + rational_string(sums.value(r, k)));
          if (t.value(r, k) != 0)
            claims["identity-3.14"].refute(x, rk(r, k) + ": d^k t_r = " + rational_string(t.value(r, k)));
        }
    }
    ++claims["identity-3.4"].out.examined;
    ++claims["identity-3.14"].out.examined;
    const std::string at = "element " + std::to_string(e) + " ";
    bool any_q = false;
    for (int k = 0; k <= p; ++k) {
      const bool q_holds = meets_Q_hypothesis(p, m, k, h / rho);
      if (!q_holds) ++outside_q;
      any_q = any_q || q_holds;
      for (int r = p + 1; r <= rmax; ++r) {
        const Poly s = Poly::interpolate(S[r][k]), t = Poly::interpolate(T[r][k]);
        if (s.degree() > r + p - k || t.degree() > r + p - k)
          throw std::logic_error("prove: S_{r,k} or t_r^(k) exceeds its degree r + p - k");
        claims["bound-3.5"].bound(s, c, opt.bound_factor * Rational(mu(p, r, k)) * power(h, r - k), at + rk(r, k), r, k);
        claims["bound-3.15"].bound(t, c, opt.bound_factor * Rational(lambda(p, k, r)) * power(h, r - k) / power(rho, r),
                                   at + rk(r, k), r, k);
        if (q_holds && r <= m)
          claims["bound-3.19"].bound(t, c,
                                     opt.bound_factor * Rational(lambda(p, k, p + 1)) * power(h, p + 1 - k) /
                                         power(rho, p + 1),
                                     at + rk(r, k), r, k);
      }
    }
    ++claims["bound-3.5"].out.examined;
    ++claims["bound-3.15"].out.examined;
    if (any_q) ++claims["bound-3.19"].out.examined;
  }
  Claim& q = claims["bound-3.19"];
  if (outside_q > 0)
    q.out.note = std::to_string(outside_q) + " (element, k) pair(s) with h > Q_k rho: Lemma 3.5 does not apply there";
  if (q.out.examined == 0) q.out.note = "h > Q_k rho on every element: the hypothesis of Lemma 3.5 is never met";
}

/// What one piece between breakpoints gives the particle claims.
struct PieceOutcome {
  std::optional<std::pair<Rational, Rational>> singular;  ///< where M(x) is singular (det M = 0)
  std::string singular_what;
  std::optional<Rational> inconsistent;                   ///< where (2.6) fails
  std::string inconsistent_what;
  std::optional<InversePiece> inverse;                    ///< adj M and det M (C_M), when regular
};

/// `regularity` and `consistency` on the piece [lo, hi]: the exact engine at
/// the n nodes of its chart gives det M(x) (FLINT's fmpq_mat_det of M) and
/// the residual of (2.6) in the shifted form of Lemma 3.1, k = 0,
///   Σ_i (x_i − x)^r N_i^h(x) + Σ_j (x_j − x)^r N_j^ρ(x) − δ_r0,  r = 0..m.
/// n = D_M + m + 1 exceeds the degree D_M + m of det M times the residual of
/// (2.6) written with (x_i − lo)^s (a polynomial identity on the piece), so
/// zero residuals at the nodes prove (2.6) on the open piece; det M,
/// interpolated from the same values (degree ≤ D_M checked on the n > D_M + 1
/// values), has no root on the closed piece when the Sturm count says so,
/// and then (2.6) extends to the ends by continuity.
PieceOutcome prove_piece(const Problem<Rational>& pb, const Chart& c, int n, int DM, const ProveOptions& opt,
                         bool inverse) {
  const int m = pb.m, m1 = m + 1;
  PieceOutcome out;
  std::vector<Rational> dets;
  std::vector<std::vector<Rational>> adj(inverse ? static_cast<std::size_t>(m1 * m1) : 0);
  for (int i = 0; i < n; ++i) {
    const Rational x = c.x(Rational(i + 1));
    PointEvaluation<Rational> ev;
    try {
      ev = evaluate(pb, x, 0, rational_string(x));
    } catch (const SingularGram& s) {
      out.singular = std::pair{x, x};
      out.singular_what = "M(x) singular: " + std::to_string(s.positive) + " particle(s) with phi > 0, m + 1 = " +
                          std::to_string(m + 1) + " needed";
      return out;
    }
    dets.push_back(determinant(ev.gram[0]));
    if (inverse) {  // adj M = det M · M⁻¹, entries of degree ≤ D_M
      const Matrix<Rational> inv = enrich::prove::inverse(ev.gram[0]);
      for (int a = 0; a < m1; ++a)
        for (int b = 0; b < m1; ++b) adj[static_cast<std::size_t>(a * m1 + b)].push_back(dets.back() * inv(a, b));
    }
    if (out.inconsistent) continue;
    std::vector<Rational> sums(static_cast<std::size_t>(m + 1), Rational(0));
    sums[0] = -1 - opt.identity_offset;
    auto add = [&](const Rational& xi, const Rational& value) {
      Rational w = value;  // (x_i − x)^r value, r = 0..m
      const Rational d = xi - x;
      for (int r = 0; r <= m; ++r) {
        sums[static_cast<std::size_t>(r)] += w;
        w *= d;
      }
    };
    for (int l = 0; l < ev.fe.d.rows(); ++l) add(pb.mesh.node(ev.fe.first_node + l), ev.fe.d(l, 0));
    for (int j = 0; j < ev.N.rows(); ++j) add(pb.particles.position(ev.first_particle + j), ev.N(j, 0));
    for (int r = 0; r <= m; ++r)
      if (sums[static_cast<std::size_t>(r)] != 0) {
        out.inconsistent = x;
        out.inconsistent_what = rk(r, 0) + ": residual = " + rational_string(sums[static_cast<std::size_t>(r)]);
        break;
      }
  }
  const Poly det = Poly::interpolate(dets);
  if (det.degree() > DM) throw std::logic_error("prove: det M exceeds its degree bound D_M");
  if (const auto root = root_in(det, c.U)) {
    out.singular = c.x(*root);
    out.singular_what = root->exact() ? "det M(x) = 0" : "det M has a root in this enclosure";
  } else if (inverse) {
    InversePiece piece{c.lo, c.w, c.U, {}, det};
    for (const auto& values : adj) {
      piece.adj.push_back(Poly::interpolate(values));
      if (piece.adj.back().degree() > DM) throw std::logic_error("prove: adj M exceeds its degree bound D_M");
    }
    out.inverse = std::move(piece);
  }
  return out;
}

/// The particle claims on every piece, the pieces shared out over `threads`
/// threads and merged in order (the report does not depend on the count).
void particle_claims(const SceneSpec& scene, const Problem<Rational>& pb, const std::vector<Rational>& cuts,
                     std::map<std::string, Claim>& claims, const ProveOptions& opt, bool inverse) {
  const int m = pb.m, DM = gram_det_degree(m, scene.window), n = DM + m + 1;
  Claim& reg = claims["regularity"];
  Claim& con = claims["consistency"];
  reg.out.method = "exact Sturm count of det M on each closed piece (degree <= " + std::to_string(DM) + ")";
  con.out.method = "(2.6) exact at " + std::to_string(n) + " points per piece > degree " + std::to_string(DM + m) +
                   "; Lemma 3.1 (k <= " + std::to_string(std::min(pb.p(), scene.window.smoothness())) +
                   ") by differentiation";
  reg.out.unit = con.out.unit = "intervals";
  const std::size_t pieces = cuts.size() - 1;
  std::vector<PieceOutcome> outcomes(pieces);
  // Each worker frees FLINT's per-thread caches (pooled integers) before it ends.
  parallel_for(
      pieces, opt.threads,
      [&](std::size_t i) { outcomes[i] = prove_piece(pb, Chart(cuts[i], cuts[i + 1], n), n, DM, opt, inverse); },
      flint_cleanup);
  for (const auto& o : outcomes) {
    if (o.singular) reg.refute(*o.singular, o.singular_what);
    if (o.inconsistent) con.refute(*o.inconsistent, o.inconsistent_what);
    ++reg.out.examined;
    ++(o.singular ? con.out.skipped : con.out.examined);
  }
  if (con.out.skipped > 0 && !con.refuted)
    con.out.note = std::to_string(con.out.skipped) + " interval(s) where M(x) is singular: not examined";
  if (!inverse) return;
  Claim& cm = claims["C_M"];
  cm.out.unit = "intervals";
  if (reg.refuted) {
    cm.out.note = "M(x) is singular somewhere (see regularity): C^M is infinite";
    return;
  }
  std::vector<InversePiece> pieces_inv;
  for (auto& o : outcomes) pieces_inv.push_back(std::move(*o.inverse));
  const InverseNormSup s = sup_inverse_norm(pieces_inv, m + 1);
  // The lower end exactly: ‖M⁻¹‖∞ at the point that gave it, in rationals.
  const Matrix<Rational> inv = enrich::prove::inverse(evaluate(pb, s.argmax, 0, rational_string(s.argmax)).gram[0]);
  Rational at_argmax(0);
  for (Eigen::Index a = 0; a < inv.rows(); ++a) {
    Rational row(0);
    for (Eigen::Index b = 0; b < inv.cols(); ++b) row += abs(inv(a, b));
    at_argmax = std::max(at_argmax, row);
  }
  cm.out.examined = static_cast<long>(pieces);
  cm.out.enclosure = std::pair{std::max(s.lo, at_argmax), std::max(s.hi, at_argmax)};
  cm.out.argmax = std::pair{s.argmax, s.argmax};
  cm.out.method = "branch and bound on adj M / det M (Arb mean-value forms), " + std::to_string(s.boxes) + " boxes";
  if (!s.converged) {
    ++cm.out.skipped;
    cm.out.note = "the enclosure did not reach relative width 1e-6 within the box budget";
  }
}

/// Remark 2.4: N_j^ρ(x_k) = 0 at every FE node, exactly.
void hierarchy_claim(const Problem<Rational>& pb, Claim& claim) {
  claim.out.method = "exact at every FE node";
  claim.out.unit = "nodes";
  for (const Rational& x : pb.mesh.nodes()) {
    try {
      const auto ev = evaluate(pb, x, 0, rational_string(x));
      for (int j = 0; j < ev.N.rows(); ++j)
        if (ev.N(j, 0) != 0)
          claim.refute(x, "N_" + std::to_string(ev.first_particle + j) + " = " + rational_string(ev.N(j, 0)));
      ++claim.out.examined;
    } catch (const SingularGram&) {
      ++claim.out.skipped;
    }
  }
  if (claim.out.skipped > 0) claim.out.note = std::to_string(claim.out.skipped) + " node(s) where M(x) is singular";
}

/// (3.9) for 0 ≤ k ≤ r ≤ R: exact integer sums.
void identity39_claim(const SceneSpec& scene, Claim& claim) {
  claim.out.method = "exact integer sums, 0 <= k <= r <= R = " + std::to_string(scene.R);
  claim.out.unit = "cases";
  for (int r = 1; r <= scene.R; ++r)
    for (int k = 0; k <= r; ++k) {
      Integer expected(0);
      if (k == r) {
        expected = r % 2 ? -1 : 1;
        for (int f = 2; f <= r; ++f) expected *= f;
      }
      const Identity39 v = identity39_exact(r, k);
      if (v.value != expected) claim.refute_case(rk(r, k) + ": sum = " + v.value.str());
      ++claim.out.examined;
    }
}

}  // namespace

SceneProof prove_scene(const SceneSpec& scene, const ProveOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<std::string> wanted = options.claims.empty() ? known_claims() : options.claims;
  auto want = [&](const std::string& n) { return std::find(wanted.begin(), wanted.end(), n) != wanted.end(); };
  std::map<std::string, Claim> claims;
  for (const auto& n : known_claims()) claims[n].out.name = n;
  const Problem<Rational> pb = instantiate<Rational>(scene);
  const std::vector<Rational> cuts = breakpoints(scene);
  SceneProof out{scene.path, {}, static_cast<long>(cuts.size()) - 1, 0};
  if (want("identity-3.4") || want("identity-3.14") || want("bound-3.5") || want("bound-3.15") || want("bound-3.19"))
    fe_claims(scene, pb, claims, options);
  if (want("identity-3.9")) identity39_claim(scene, claims["identity-3.9"]);
  if (scene.window.is_rational()) {
    if (want("regularity") || want("consistency") || want("C_M"))
      particle_claims(scene, pb, cuts, claims, options, want("C_M"));
    if (want("hierarchy")) hierarchy_claim(pb, claims["hierarchy"]);
  } else {
    for (const char* n : {"regularity", "consistency", "hierarchy", "C_M"})
      claims[n].out.note = "the " + scene.window.name() + " window is not piecewise polynomial: no degree bound";
  }
  for (const auto& n : known_claims())
    if (want(n)) out.claims.push_back(claims[n].finish());
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace enrich::prove
