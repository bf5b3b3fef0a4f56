// Evaluating a function of the combined space at a point: given coefficients
// c_i on the FE nodes and c_j on the particles,
//   d^k/dx^k [ Σ_i c_i N_i^h + Σ_j c_j N_j^ρ ] (x),  k = 0..K,
// from one PointEvaluation (evaluator.hpp). With c_i = u(x_i), c_j = u(x_j)
// this is the interpolant u^h + u^ρ of (2.1)–(2.3) and its derivatives
// (3.27); a Galerkin solution passes its computed coefficients instead.
#pragma once

#include "arith/inplace.hpp"
#include "converge/target.hpp"
#include "core/evaluator.hpp"

#include <vector>

namespace enrich::converge {

/// Coefficients of a combined-space function: one per FE node (FeMesh
/// numbering) and one per particle (Particles numbering).
template <class S>
struct Coefficients {
  std::vector<S> fe;
  std::vector<S> particles;
};

/// The nodal values u(x_i), u(x_j) of a target: the interpolation
/// coefficients of (2.2) and (2.3).
template <class S>
Coefficients<S> nodal_values(const Problem<S>& pb, const Target& u) {
  Coefficients<S> c;
  const TargetAt<S> at(u, 0);
  S value[1];
  c.fe.reserve(static_cast<std::size_t>(pb.mesh.node_count()));
  for (const S& xi : pb.mesh.nodes()) {
    at(xi, value);
    c.fe.push_back(value[0]);
  }
  c.particles.reserve(static_cast<std::size_t>(pb.particles.count()));
  for (const S& xj : pb.particles.positions()) {
    at(xj, value);
    c.particles.push_back(value[0]);
  }
  return c;
}

/// The value and derivatives of Σ c_i N_i^h + Σ c_j N_j^ρ at ev.x, with the
/// sum of the absolute values of the terms beside each (Σ|c_i||N_i^(k)| +
/// Σ|c_j||N_j^(k)|): a round-off scale for the value, since cancellation in
/// the sum can only lose ε times this much (0 in rationals, where nothing is
/// lost and ε = 0).
template <class S>
struct CombinedValue {
  std::vector<S> value;      ///< value[k] = d^k/dx^k of the combination
  std::vector<S> magnitude;  ///< Σ of |terms| of value[k]
  S term;                    ///< combine_into's scratch
};

/// The combination from the FE values `fe` at x and the particle values
/// N(j, k) = d^k N_(first_particle + j)^ρ/dx^k, j < n (wherever they were
/// computed: evaluate() or the batch call), into `out` (sized K + 1), in
/// place (inplace.hpp: the expressions' roundings, no temporaries).
template <class S, class ParticleShapes>
void combine_into(const LagrangeValues<S>& fe, int first_particle, int n, ParticleShapes&& N,
                  const Coefficients<S>& c, int K, CombinedValue<S>& out) {
  using Op = InPlace<S>;
  out.value.resize(static_cast<std::size_t>(K + 1));
  out.magnitude.resize(static_cast<std::size_t>(K + 1));
  auto add = [&](int k, const S& coefficient, const S& shape) {
    Op::mul(out.term, coefficient, shape);
    Op::add(out.value[k], out.value[k], out.term);
    if constexpr (!is_exact_v<S>) {
      if (out.term < 0)
        Op::sub(out.magnitude[k], out.magnitude[k], out.term);
      else
        Op::add(out.magnitude[k], out.magnitude[k], out.term);
    }
  };
  for (int k = 0; k <= K; ++k) {
    out.value[k] = 0;
    out.magnitude[k] = 0;
    for (int l = 0; l < fe.d.rows(); ++l) add(k, c.fe[static_cast<std::size_t>(fe.first_node + l)], fe.d(l, k));
    for (int j = 0; j < n; ++j) add(k, c.particles[static_cast<std::size_t>(first_particle + j)], N(j, k));
  }
}

template <class S>
CombinedValue<S> combine(const PointEvaluation<S>& ev, const Coefficients<S>& c) {
  CombinedValue<S> out;
  combine_into(ev.fe, ev.first_particle, static_cast<int>(ev.N.rows()), [&](int j, int k) { return ev.N(j, k); },
               c, ev.K, out);
  return out;
}

/// The same for a plain FE function Σ c_i N_i^h (no particles): the FE
/// reference discretisations of the cost study.
template <class S>
std::vector<S> combine_fe(const FeMesh<S>& mesh, const std::vector<S>& c, const S& x, int K) {
  const LagrangeValues<S> fe = lagrange(mesh, mesh.element_of(x), x, K);
  std::vector<S> out(K + 1, S(0));
  for (int k = 0; k <= K; ++k)
    for (int l = 0; l < fe.d.rows(); ++l)
      out[k] += c[static_cast<std::size_t>(fe.first_node + l)] * fe.d(l, k);
  return out;
}

}  // namespace enrich::converge
