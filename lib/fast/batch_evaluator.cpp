// The batched double kernels of batch_evaluator.hpp, one per K = 0..2 and per
// m + 1 = 3, 4, 5 with compile-time sizes; larger m share one kernel whose
// sizes are set at run time inside fixed-capacity (13) storage. Every matrix
// and vector of a point lives on the stack.
#include "fast/batch_evaluator.hpp"

#include "enrichment.hpp"  // SingularGram
#include "errors.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

namespace enrich::fast {
namespace {

// C(k, t) for k, t ≤ 2.
constexpr double binom[3][3] = {{1, 0, 0}, {1, 1, 0}, {1, 2, 1}};

/// One spline piece of window.hpp with its derivative coefficients
/// c[k][n] = n!/(n−k)! · coefficient of t^n, rounded as Window::derivatives
/// rounds them, so the Horner steps below give the same φ^(k) bit for bit.
struct PieceTable {
  bool in_s = false;
  double c[max_derivative + 1][5] = {};
};

PieceTable table_of(const detail::Piece& piece) {
  PieceTable t;
  t.in_s = piece.in_s;
  for (int k = 0; k <= max_derivative; ++k)
    for (int n = k; n < 5; ++n) {
      long long falling = 1;
      for (int f = 0; f < k; ++f) falling *= n - f;
      t.c[k][n] = static_cast<double>(piece.c[n][0] * falling) / static_cast<double>(piece.c[n][1]);
    }
  return t;
}

/// φ^(k)(z), k = 0..KK, by the piecewise Horner scheme of Window::derivatives
/// without its per-call table work (the Gaussian goes to Window itself).
struct FastWindow {
  explicit FastWindow(const Window& w)
      : window(&w), inner(table_of(detail::cubic_inner)), outer(table_of(detail::cubic_outer)),
        quartic(table_of(detail::quartic)) {}
  const Window* window;
  PieceTable inner, outer, quartic;

  template <int KK>
  void operator()(double z, double* out) const {
    const double r = std::abs(z);
    if (r > 1.0) {
      for (int k = 0; k <= KK; ++k) out[k] = 0.0;
      return;
    }
    if (window->kind() == WindowKind::gaussian) {
      window->derivatives(z, KK, out);
      return;
    }
    const PieceTable& pc = window->kind() == WindowKind::quartic_spline ? quartic
                           : (r * 2.0 <= 1.0)                          ? inner
                                                                       : outer;
    const double t = pc.in_s ? 1.0 - r : r;
    const bool negative = z < 0.0;
    for (int k = 0; k <= KK; ++k) {
      double value = 0.0;
      for (int n = 4; n >= k; --n) value = value * t + pc.c[k][n];
      const bool flip = (negative && k % 2 == 1) != (pc.in_s && k % 2 == 1);
      out[k] = flip ? -value : value;
    }
  }
};

constexpr int capacity = max_consistency + 1;
/// Compile-time size M1, or Eigen::Dynamic with capacity 13.
template <int M1>
using VecOf = Eigen::Matrix<double, M1, 1, 0, (M1 == Eigen::Dynamic ? capacity : M1), 1>;
template <int M1>
using MatOf = Eigen::Matrix<double, M1, M1, 0, (M1 == Eigen::Dynamic ? capacity : M1),
                            (M1 == Eigen::Dynamic ? capacity : M1)>;

/// d^a z^n / dz^a for n < m1, a = 0..KK into P[a] (as monomial_derivatives).
template <int M1, int KK>
void monomials(double z, int m1, std::array<VecOf<M1>, KK + 1>& P) {
  double power[capacity];
  power[0] = 1.0;
  for (int n = 1; n < m1; ++n) power[n] = power[n - 1] * z;
  for (int a = 0; a <= KK; ++a) P[a].setZero(m1);
  for (int n = 0; n < m1; ++n) {
    long long falling = 1;
    for (int a = 0; a <= KK && a <= n; ++a) {
      P[a](n) = static_cast<double>(falling) * power[n - a];
      falling *= n - a;
    }
  }
}

/// In place LDLᵀ of the symmetric M (lower triangle read; L unit lower below
/// the diagonal, D on it) without pivoting: stable for a symmetric positive
/// definite M, which M^(0) is when regular (Remark 2.3). False on a pivot
/// that is not positive (then the caller uses partial-pivoting LU).
template <class Mat>
bool ldlt_in_place(Mat& A, int m1) {
  double w[capacity];
  for (int j = 0; j < m1; ++j) {
    double d = A(j, j);
    for (int k = 0; k < j; ++k) {
      w[k] = A(j, k) * A(k, k);  // L(j,k) D(k)
      d -= A(j, k) * w[k];
    }
    if (!(d > 0.0)) return false;
    A(j, j) = d;
    for (int i = j + 1; i < m1; ++i) {
      double v = A(i, j);
      for (int k = 0; k < j; ++k) v -= A(i, k) * w[k];
      A(i, j) = v / d;
    }
  }
  return true;
}

/// Solves L D Lᵀ y = b in place for the factor of ldlt_in_place.
template <class Mat, class Vec>
void ldlt_solve(const Mat& A, int m1, Vec& b) {
  for (int i = 1; i < m1; ++i)
    for (int k = 0; k < i; ++k) b(i) -= A(i, k) * b(k);
  for (int i = 0; i < m1; ++i) b(i) /= A(i, i);
  for (int i = m1 - 2; i >= 0; --i)
    for (int k = i + 1; k < m1; ++k) b(i) -= A(k, i) * b(k);
}

/// The whole chain of evaluate() for the points [begin, end), m + 1 = M1.
template <int M1, int KK>
void kernel(const Problem<double>& pb, int stride, const double* xs, std::size_t begin,
            std::size_t end, Batch& out) {
  using Vec = VecOf<M1>;
  using Mat = MatOf<M1>;
  const int m1 = M1 == Eigen::Dynamic ? pb.m + 1 : M1, m = m1 - 1;
  const int p = pb.p();
  const double rho = pb.particles.rho();
  double rho_pow[KK + 1];
  rho_pow[0] = 1.0;
  for (int k = 1; k <= KK; ++k) rho_pow[k] = rho_pow[k - 1] * rho;
  const std::vector<double>& xp = pb.particles.positions();
  const std::vector<double>& vertices = pb.mesh.vertices();
  const int np = static_cast<int>(xp.size()), nv = static_cast<int>(vertices.size());
  const FastWindow window(pb.window);

  // Per-neighbour G_j^(s) (the factor of (3.24)): allocated once per chunk.
  std::vector<std::array<Vec, KK + 1>> G(static_cast<std::size_t>(stride));

  int lo = 0, hi = 0, below = 0;  // I_x^ρ = [lo, hi); `below` vertices are ≤ x
  bool ascending_from_previous = false;
  double previous = 0.0;
  for (std::size_t q = begin; q < end; ++q) {
    const double x = xs[q];
    if (ascending_from_previous && x >= previous) {
      // The predicates of Particles::neighbours and FeMesh::element_of, advanced.
      while (lo < np && x - xp[lo] > rho) ++lo;
      hi = std::max(hi, lo);
      while (hi < np && xp[hi] - x <= rho) ++hi;
      while (below < nv && vertices[below] <= x) ++below;
    } else {
      std::tie(lo, hi) = pb.particles.neighbours(x);
      below = static_cast<int>(std::upper_bound(vertices.begin(), vertices.end(), x) - vertices.begin());
    }
    ascending_from_previous = true;
    previous = x;
    const int n = hi - lo;
    if (n > stride) throw std::logic_error("fast batch: more neighbours than the stride");
    const int e = std::clamp(below - 1, 0, pb.mesh.elements() - 1);

    // G_j and M^(k) = ρ^(−k) Σ_j Σ_t C(k,t) P^(t) (G^(k−t))ᵀ  (Lemma 3.2).
    std::array<Mat, KK + 1> M;
    for (auto& Mk : M) Mk.setZero(m1, m1);
    std::array<Vec, KK + 1> P;
    int positive = 0;
    for (int j = 0; j < n; ++j) {
      const double z = (x - xp[lo + j]) / rho;
      double phi[KK + 1];
      window.template operator()<KK>(z, phi);
      if (phi[0] > 0.0) ++positive;
      monomials<M1, KK>(z, m1, P);
      for (int s = 0; s <= KK; ++s) {
        G[j][s].setZero(m1);
        for (int t = 0; t <= s; ++t) G[j][s] += (binom[s][t] * phi[s - t]) * P[t];
      }
      for (int k = 0; k <= KK; ++k)
        for (int t = 0; t <= k; ++t) M[k].noalias() += (binom[k][t] * P[t]) * G[j][k - t].transpose();
    }
    if (positive < m + 1) throw SingularGram(std::to_string(x), n, positive, m + 1);
    for (int k = 1; k <= KK; ++k) M[k] /= rho_pow[k];

    // T^(k): zero for r ≤ p (Lemma 3.4); for k = 0, r > p, −ρ^(−r) S_{r,0} in
    // product form (remainder_product.hpp); for k ≥ 1 the direct sum of (2.7).
    std::array<Vec, KK + 1> T;
    for (auto& Tk : T) Tk.setZero(m1);
    const int first_node = pb.mesh.first_node(e);
    if constexpr (KK >= 1) {
      double d[(max_fe_order + 1)][KK + 1];
      for (int l = 0; l <= p; ++l) {
        const double xi_l = pb.mesh.node(first_node + l);
        double D[KK + 1] = {};
        D[0] = 1.0;
        double w = 1.0;
        for (int nn = 0; nn <= p; ++nn) {
          if (nn == l) continue;
          const double xi_n = pb.mesh.node(first_node + nn);
          const double f = x - xi_n;
          for (int k = KK; k >= 1; --k) D[k] = f * D[k] + static_cast<double>(k) * D[k - 1];
          D[0] = f * D[0];
          w = w * (xi_l - xi_n);
        }
        for (int k = 0; k <= KK; ++k) d[l][k] = D[k] / w;
      }
      std::array<Vec, KK + 1> Pi;
      for (int i = 0; i <= p; ++i) {
        const double zi = (x - pb.mesh.node(first_node + i)) / rho;
        monomials<M1, KK>(zi, m1, Pi);
        for (int k = 1; k <= KK; ++k)
          for (int t = 0; t <= k; ++t) T[k] -= ((binom[k][t] / rho_pow[t]) * d[i][k - t]) * Pi[t];
      }
      for (int k = 1; k <= KK; ++k) T[k].head(std::min(p, m) + 1).setZero();
    }
    {
      const int dmax = m - p - 1;
      double omega = 1.0, h[capacity] = {};
      h[0] = 1.0;
      for (int i = 0; i <= p; ++i) {
        const double y = pb.mesh.node(first_node + i) - x;
        omega *= -y;
        for (int dd = 1; dd <= dmax; ++dd) h[dd] += y * h[dd - 1];
      }
      double rho_r = 1.0;
      for (int r = 1; r <= m; ++r) {
        rho_r *= rho;
        if (r <= p) continue;
        const double v = omega * h[r - p - 1];
        const double S0 = (r % 2 == 1) ? v : -v;
        T[0](r) = -S0 / rho_r;
      }
    }

    // α^(k) = M⁻¹ [T^(k) − Σ_{s<k} C(k,s) M^(k−s) α^(s)]  (proof of Lemma 3.6).
    std::array<Vec, KK + 1> alpha;
    Mat factor = M[0];
    const bool spd = ldlt_in_place(factor, m1);
    Eigen::PartialPivLU<Mat> lu;
    if (!spd) lu.compute(M[0]);
    for (int k = 0; k <= KK; ++k) {
      Vec rhs = T[k];
      for (int s = 0; s < k; ++s) rhs.noalias() -= binom[k][s] * (M[k - s] * alpha[s]);
      if (spd) {
        ldlt_solve(factor, m1, rhs);
        alpha[k] = rhs;
      } else {
        alpha[k] = lu.solve(rhs);
      }
    }

    // d^k N_j^ρ/dx^k = Σ_s C(k,s) ρ^(s−k) α^(s)ᵀ G_j^(k−s)  (3.24).
    out.first[q] = lo;
    out.count[q] = n;
    double* Nq = out.N.data() + q * static_cast<std::size_t>(stride) * (KK + 1);
    for (int j = 0; j < n; ++j)
      for (int k = 0; k <= KK; ++k) {
        double v = 0.0;
        for (int s = 0; s <= k; ++s) v += (binom[k][s] / rho_pow[k - s]) * alpha[s].dot(G[j][k - s]);
        Nq[j * (KK + 1) + k] = v;
      }
  }
}

template <int M1>
void run_K(int K, const Problem<double>& pb, int stride, const double* xs, std::size_t b,
           std::size_t e, Batch& out) {
  switch (K) {
    case 0: return kernel<M1, 0>(pb, stride, xs, b, e, out);
    case 1: return kernel<M1, 1>(pb, stride, xs, b, e, out);
    default: return kernel<M1, 2>(pb, stride, xs, b, e, out);
  }
}

void run_m(int m, int K, const Problem<double>& pb, int stride, const double* xs, std::size_t b,
           std::size_t e, Batch& out) {
  switch (m + 1) {
    case 3: return run_K<3>(K, pb, stride, xs, b, e, out);
    case 4: return run_K<4>(K, pb, stride, xs, b, e, out);
    case 5: return run_K<5>(K, pb, stride, xs, b, e, out);
    default: return run_K<Eigen::Dynamic>(K, pb, stride, xs, b, e, out);
  }
}

}  // namespace

BatchEvaluator::BatchEvaluator(const Problem<double>& pb, int K) : pb_(pb), K_(K) {
  if (pb.m < 2 || pb.m > max_consistency)
    throw BadInput("consistency", std::to_string(pb.m), "the fast batch path takes 2 ≤ m ≤ 12");
  if (K < 0 || K > std::min(max_derivative, pb.window.smoothness()))
    throw BadInput("derivatives", std::to_string(K),
                   "the fast batch path takes K ≤ min(2, smoothness of the window)");
  if (pb.p() + 1 > (max_fe_order + 1))
    throw BadInput("order", std::to_string(pb.p()), "the fast batch path takes p ≤ 12");
  // The widest I_x^ρ: particles in a closed interval of length 2ρ, widened by
  // a few ε for the rounding of the membership tests (checked per point).
  const auto& xp = pb.particles.positions();
  const double width = 2.0 * pb.particles.rho() * (1.0 + 8.0 * std::numeric_limits<double>::epsilon());
  int widest = 0;
  for (std::size_t i = 0, j = 0; i < xp.size(); ++i) {
    j = std::max(j, i);
    while (j < xp.size() && xp[j] - xp[i] <= width) ++j;
    widest = std::max(widest, static_cast<int>(j - i));
  }
  stride_ = widest + 1;
}

void BatchEvaluator::evaluate_range(const double* x, std::size_t begin, std::size_t end,
                                    Batch& out) const {
  run_m(pb_.m, K_, pb_, stride_, x, begin, end, out);
}

void BatchEvaluator::evaluate(std::span<const double> x, Batch& out, int threads) const {
  const std::size_t n = x.size();
  out.K = K_;
  out.stride = stride_;
  if (out.first.size() < n) out.first.resize(n);
  if (out.count.size() < n) out.count.resize(n);
  const std::size_t values = n * static_cast<std::size_t>(stride_) * static_cast<std::size_t>(K_ + 1);
  if (out.N.size() < values) out.N.resize(values);
  threads = std::max(1, std::min<int>(threads, static_cast<int>(n / 64) + 1));
  if (threads == 1) return evaluate_range(x.data(), 0, n, out);
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> failure(static_cast<std::size_t>(threads));
  for (int t = 0; t < threads; ++t) {
    const std::size_t b = n * t / threads, e = n * (t + 1) / threads;
    pool.emplace_back([&, t, b, e] {
      try {
        evaluate_range(x.data(), b, e, out);
      } catch (...) {
        failure[static_cast<std::size_t>(t)] = std::current_exception();
      }
    });
  }
  for (auto& th : pool) th.join();
  for (auto& f : failure)
    if (f) std::rethrow_exception(f);
}

}  // namespace enrich::fast
