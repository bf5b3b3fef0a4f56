// Values and first derivatives of every shape function that is nonzero at a
// quadrature point x inside element e: the p + 1 Lagrange functions N_i^h of
// e, (2.2), and, on an enriched element, the particle functions N_j^ρ with
// j ∈ I_x^ρ, (2.4) and (3.24) with k ≤ 1.
//
// The particle functions come from the library's batch evaluation
// (lib/core/batch_evaluator.hpp: M^(k) by Lemma 3.2, T^(k) by (2.7) with the
// product form of S_(r,0), α^(k) by the recursion in the proof of Lemma 3.6),
// many quadrature points per call and in every engine of the solve; the
// Lagrange functions from lagrange.hpp.
#pragma once

#include "core/batch_evaluator.hpp"
#include "core/evaluator.hpp"  // evaluate(): names a singular point
#include "model/lagrange.hpp"
#include "solve/enriched_space.hpp"

#include <span>
#include <vector>

namespace enrich::solve {

template <class S>
struct ShapeValues {
  int first_node = 0;
  std::vector<S> fe0, fe1;  ///< N_i^h, dN_i^h/dx for the element's p + 1 nodes
  int first_particle = 0;   ///< I_x^ρ starts here
  std::vector<S> pa0, pa1;  ///< N_j^ρ, dN_j^ρ/dx (empty on an element without enrichment)
};

template <class S>
class ShapeEvaluator {
 public:
  /// With `space` in the summed particle basis (enriched_space.hpp), fill()
  /// gives Ñ_k instead of N_k.
  explicit ShapeEvaluator(const Problem<S>& pb, const EnrichedSpace* space = nullptr)
      : pb_(pb), summed_(space && space->summed), order_(space ? space->order : 0), batch_(pb, 1) {}

  /// N_j^ρ and dN_j^ρ/dx at every point of xs (ascending is fastest: the
  /// neighbour searches are then shared), in one batch call; fill() reads
  /// them back. Throws SingularGram where M(x) is singular (the batch's
  /// status there, raised through evaluate(), which names the point).
  void evaluate_particles(std::span<const S> xs) {
    batch_.evaluate(xs, particles_);
    for (std::size_t q = 0; q < xs.size(); ++q)
      if (particles_.singular[q]) (void)evaluate(pb_, xs[q], 1, ScalarTraits<S>::to_json(xs[q]).dump());
  }

  /// Fills `out` at x ∈ element e (x interior to e): the Lagrange functions,
  /// and, when q ≥ 0, the particle functions of point q of the last
  /// evaluate_particles() call (which must have been at x).
  void fill(int e, const S& x, std::ptrdiff_t q, ShapeValues<S>& out) const {
    const LagrangeValues<S> fe = lagrange(pb_.mesh, e, x, 1);
    out.first_node = fe.first_node;
    out.fe0.resize(static_cast<std::size_t>(fe.d.rows()));
    out.fe1.resize(static_cast<std::size_t>(fe.d.rows()));
    for (Eigen::Index i = 0; i < fe.d.rows(); ++i) {
      out.fe0[static_cast<std::size_t>(i)] = fe.d(i, 0);
      out.fe1[static_cast<std::size_t>(i)] = fe.d(i, 1);
    }
    out.pa0.clear();
    out.pa1.clear();
    if (q < 0) return;
    const auto point = static_cast<std::size_t>(q);
    out.first_particle = particles_.first[point];
    for (int t = 0; t < particles_.count[point]; ++t) {
      out.pa0.push_back(particles_.shape(point, t, 0));
      out.pa1.push_back(particles_.shape(point, t, 1));
    }
    if (summed_) sum_up(out);
  }

  /// One point: evaluate_particles() on {x} (when `enriched`), then fill().
  void operator()(int e, const S& x, bool enriched, ShapeValues<S>& out) {
    if (enriched) evaluate_particles(std::span<const S>(&x, 1));
    fill(e, x, enriched ? 0 : -1, out);
  }

 private:
  // N_j → Ñ_k = Σ_{j ≥ k} π_k(x_j) N_j over I_x = [f, f + n): zero for
  // k ≤ f + p (the whole sum, by (2.6)), else the tail from k.
  void sum_up(ShapeValues<S>& out) const {
    const int f = out.first_particle, n = static_cast<int>(out.pa0.size()), p = order_;
    s0_.assign(n, S(0));
    s1_.assign(n, S(0));
    for (int t = p + 1; t < n; ++t) {
      const int k = f + t;
      for (int u = t; u < n; ++u) {
        S w(1);  // π_k(x_{f+u}) = ∏_{i=1}^{p} (x_{f+u} − x_{k−i}) / (x_k − x_{k−i})
        for (int i = 1; i <= p; ++i)
          w *= (pb_.particles.position(f + u) - pb_.particles.position(k - i)) /
               (pb_.particles.position(k) - pb_.particles.position(k - i));
        s0_[t] += w * out.pa0[u];
        s1_[t] += w * out.pa1[u];
      }
    }
    out.pa0.swap(s0_);
    out.pa1.swap(s1_);
  }

  const Problem<S>& pb_;
  bool summed_;
  int order_;
  mutable std::vector<S> s0_, s1_;
  core::BatchEvaluatorOf<S> batch_;
  core::BatchOf<S> particles_;
};

}  // namespace enrich::solve
