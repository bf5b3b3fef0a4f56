// Values and first derivatives of every shape function that is nonzero at a
// quadrature point x inside element e: the p + 1 Lagrange functions N_i^h of
// e, (2.2), and, on an enriched element, the particle functions N_j^ρ with
// j ∈ I_x^ρ, (2.4) and (3.24) with k ≤ 1.
//
// The generic path calls the foundation's evaluate(); in double the lean
// fast path of shape_fast.hpp computes the same quantities without heap
// allocations (it is tested against evaluate() in tests/solve_shape_fast).
#pragma once

#include "enrichment.hpp"
#include "solve/shape_fast.hpp"

#include <string>
#include <type_traits>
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
  explicit ShapeEvaluator(const Problem<S>& pb) : pb_(pb) {}

  /// Fills `out` at x ∈ element e (x interior to e). `enriched` chooses
  /// whether the particle functions are evaluated.
  void operator()(int e, const S& x, bool enriched, ShapeValues<S>& out) {
    if constexpr (std::is_same_v<S, double>) {
      fast_.evaluate(pb_, e, x, enriched, out.first_node, out.fe0, out.fe1, out.first_particle, out.pa0,
                     out.pa1);
    } else {
      if (!enriched) {
        const auto fe = lagrange(pb_.mesh, e, x, 1);
        copy_fe(fe, out);
        out.pa0.clear();
        out.pa1.clear();
        return;
      }
      const auto ev = evaluate(pb_, x, 1, "quadrature point");
      copy_fe(ev.fe, out);
      out.first_particle = ev.first_particle;
      out.pa0.resize(ev.N.rows());
      out.pa1.resize(ev.N.rows());
      for (Eigen::Index j = 0; j < ev.N.rows(); ++j) {
        out.pa0[j] = ev.N(j, 0);
        out.pa1[j] = ev.N(j, 1);
      }
    }
  }

 private:
  static void copy_fe(const LagrangeValues<S>& fe, ShapeValues<S>& out) {
    out.first_node = fe.first_node;
    out.fe0.resize(fe.d.rows());
    out.fe1.resize(fe.d.rows());
    for (Eigen::Index i = 0; i < fe.d.rows(); ++i) {
      out.fe0[i] = fe.d(i, 0);
      out.fe1[i] = fe.d(i, 1);
    }
  }
  const Problem<S>& pb_;
  FastShapes fast_;
};

}  // namespace enrich::solve
