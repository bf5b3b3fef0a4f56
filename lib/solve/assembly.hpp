// Galerkin assembly of −(κu′)′ + cu = f in the enriched space:
//   A_ab = ∫ κ N_a′ N_b′ + c N_a N_b,   F_a = ∫ f N_a,   f = −κu″ + cu,
// element by element over the integration cells (cells.hpp) with a
// Gauss–Legendre rule per cell. Each element's dense local matrix (its p + 1
// nodes and the candidates that touch it) is scattered into an Eigen
// SparseMatrix reserved from the exact per-column counts: nothing of the
// size of the system is ever dense.
#pragma once

#include "solve/cells.hpp"
#include "solve/gauss_legendre.hpp"
#include "solve/shape_values.hpp"
#include "model/target.hpp"

#include <Eigen/SparseCore>

#include <chrono>
#include <functional>
#include <iostream>

namespace enrich::solve {

template <class S>
using SparseMatrix = Eigen::SparseMatrix<S, Eigen::ColMajor, int>;

template <class S>
struct LinearSystem {
  SparseMatrix<S> A;
  Vector<S> F;
};

/// The DOFs of element e: its p + 1 nodes, then the candidates touching it.
inline void element_dofs(const EnrichedSpace& space, int e, std::vector<int>& dofs) {
  dofs.clear();
  for (int l = 0; l <= space.order; ++l) dofs.push_back(e * space.order + l);
  if (space.enriched[e])
    for (int j = space.first[e]; j < space.last[e]; ++j) dofs.push_back(space.dof_of_particle[j]);
}

/// Quadrature points per batch call of the shape functions: enough that the
/// batch's set-up per call is negligible, few enough that a chunk's values
/// stay in cache.
inline constexpr std::size_t quadrature_chunk = 1024;

/// Calls body(e, x, w, shapes) at every quadrature point x (weight w) of
/// every element e, in order (element, cell, Gauss point), and element_done(e)
/// after an element's last point. The particle functions of a run of
/// elements holding about quadrature_chunk points are evaluated in one batch
/// call (ShapeEvaluator::evaluate_particles).
template <class S, class Body>
void for_each_quadrature_point(const Problem<S>& pb, const EnrichedSpace& space, int points,
                               Body&& body, const std::function<void(int)>& element_done = {}) {
  const QuadratureRule<S> rule = gauss_legendre<S>(points);
  CellSplitter<S> cells(pb);
  ShapeEvaluator<S> shapes(pb, &space);
  ShapeValues<S> sv;
  std::vector<S> xs, ws, enriched_x;  // the run's points and weights; its points on enriched elements
  std::vector<std::size_t> element_end;  // where each element of the run ends in xs
  for (int e0 = 0; e0 < space.elements;) {
    xs.clear();
    ws.clear();
    enriched_x.clear();
    element_end.clear();
    int e1 = e0;
    for (; e1 < space.elements && (e1 == e0 || xs.size() < quadrature_chunk); ++e1) {
      const auto& c = cells(space, e1);
      for (std::size_t k = 0; k + 1 < c.size(); ++k) {
        const S half = (c[k + 1] - c[k]) / S(2), mid = (c[k + 1] + c[k]) / S(2);
        for (int q = 0; q < points; ++q) {
          xs.push_back(mid + half * rule.nodes[q]);
          ws.push_back(half * rule.weights[q]);
          if (space.enriched[e1]) enriched_x.push_back(xs.back());
        }
      }
      element_end.push_back(xs.size());
    }
    if (!enriched_x.empty()) shapes.evaluate_particles(enriched_x);
    std::size_t i = 0;
    std::ptrdiff_t q = 0;  // index in enriched_x
    for (int e = e0; e < e1; ++e) {
      const bool enriched = space.enriched[e] != 0;
      for (; i < element_end[static_cast<std::size_t>(e - e0)]; ++i) {
        shapes.fill(e, xs[i], enriched ? q++ : -1, sv);
        body(e, xs[i], ws[i], sv);
      }
      if (element_done) element_done(e);
    }
    e0 = e1;
  }
}

/// Whether long runs report progress on stderr (`enrich solve --quiet` turns it off).
inline bool& show_progress() {
  static bool on = true;
  return on;
}

/// Progress on stderr for long runs (more than 10⁵ elements): every 10 %.
inline std::function<void(int)> progress(const std::string& what, int elements) {
  if (elements < 100'000 || !show_progress()) return {};
  return [what, elements, next = elements / 10](int e) mutable {
    if (e + 1 >= next) {
      std::cerr << "  " << what << ": " << (100L * (e + 1)) / elements << " %\n";
      next += elements / 10;
    }
  };
}

template <class S>
LinearSystem<S> assemble(const Problem<S>& pb, const EnrichedSpace& space, const model::TargetAt<S>& u,
                         const S& kappa, const S& c, int points) {
  const int n = space.dofs();
  // Exact column counts: the union of the element DOF sets that hold the column.
  std::vector<int> dofs;
  Eigen::VectorXi reserve = Eigen::VectorXi::Zero(n);
  for (int e = 0; e < space.elements; ++e) {
    element_dofs(space, e, dofs);
    for (int d : dofs) reserve(d) += static_cast<int>(dofs.size());
  }
  LinearSystem<S> sys{SparseMatrix<S>(n, n), Vector<S>::Zero(n)};
  sys.A.reserve(reserve);
  Matrix<S> Ke;
  Vector<S> Fe;
  std::vector<S> v0, v1;  // local values and derivatives at one point
  int current = -1;
  auto flush = [&](int e) {
    element_dofs(space, e, dofs);
    for (std::size_t b = 0; b < dofs.size(); ++b) {
      for (std::size_t a = 0; a < dofs.size(); ++a)
        if (Ke(a, b) != S(0)) sys.A.coeffRef(dofs[a], dofs[b]) += Ke(a, b);
      sys.F(dofs[b]) += Fe(b);
    }
  };
  auto body = [&](int e, const S& x, const S& w, const ShapeValues<S>& sv) {
    const int p1 = space.order + 1;
    const int L = p1 + (space.enriched[e] ? space.last[e] - space.first[e] : 0);
    if (e != current) {
      Ke = Matrix<S>::Zero(L, L);
      Fe = Vector<S>::Zero(L);
      current = e;
    }
    v0.assign(L, S(0));
    v1.assign(L, S(0));
    for (int i = 0; i < p1; ++i) {
      v0[i] = sv.fe0[i];
      v1[i] = sv.fe1[i];
    }
    for (std::size_t t = 0; t < sv.pa0.size(); ++t) {
      const int j = sv.first_particle + static_cast<int>(t);
      if (j < space.first[e] || j >= space.last[e]) continue;  // |x − x_j| = ρ: N_j^ρ = 0
      v0[p1 + j - space.first[e]] = sv.pa0[t];
      v1[p1 + j - space.first[e]] = sv.pa1[t];
    }
    const auto uu = u.up_to_second(x);
    const S f = c * uu[0] - kappa * uu[2];
    for (int b = 0; b < L; ++b) {
      if (v0[b] == S(0) && v1[b] == S(0)) continue;
      const S kb = w * kappa * v1[b], cb = w * c * v0[b];
      for (int a = 0; a < L; ++a) Ke(a, b) += kb * v1[a] + cb * v0[a];
      Fe(b) += w * f * v0[b];
    }
  };
  auto done = progress("assembly", space.elements);
  for_each_quadrature_point<S>(pb, space, points, body, [&](int e) {
    flush(e);
    if (done) done(e);
  });
  sys.A.makeCompressed();
  return sys;
}

}  // namespace enrich::solve
