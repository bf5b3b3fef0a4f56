// Errors of a discrete solution u_h = Σ_a c_a N_a against the exact u:
// ‖u − u_h‖_{L²} and the H¹ seminorm |u − u_h|_{H¹} = ‖u′ − u_h′‖_{L²}, by
// quadrature on the same cells as the assembly, usually with more points
// (solve.error_quadrature). With no target the norms of u_h itself are
// returned (used for the difference of two engines' solutions); with a second
// coefficient vector the same pass also gives the norms of its difference to
// the first (two quadrature rules' solutions, quadrature_choice.hpp).
#pragma once

#include "solve/assembly.hpp"

#include <cmath>

namespace enrich::solve {

template <class S>
struct ErrorNorms {
  S l2_sq, h1_sq;  ///< squares: sqrt is not rational (the exact engine reports them exactly)
};

template <class S>
ErrorNorms<S> error_norms(const Problem<S>& pb, const EnrichedSpace& space, const Vector<S>& coeff,
                          const model::TargetAt<S>* u, int points, const Vector<S>* other = nullptr,
                          ErrorNorms<S>* difference = nullptr) {
  S l2(0), h1(0), d2(0), d1(0);
  // u_h and u_h′ of one coefficient vector at a point.
  auto value = [&](const Vector<S>& c, int e, const ShapeValues<S>& sv, S& v0, S& v1) {
    v0 = S(0);
    v1 = S(0);
    for (std::size_t i = 0; i < sv.fe0.size(); ++i) {
      v0 += c(sv.first_node + static_cast<int>(i)) * sv.fe0[i];
      v1 += c(sv.first_node + static_cast<int>(i)) * sv.fe1[i];
    }
    for (std::size_t t = 0; t < sv.pa0.size(); ++t) {
      const int j = sv.first_particle + static_cast<int>(t);
      if (j < space.first[e] || j >= space.last[e]) continue;
      const S& cj = c(space.dof_of_particle[j]);
      v0 += cj * sv.pa0[t];
      v1 += cj * sv.pa1[t];
    }
  };
  S v0, v1, o0, o1;
  auto body = [&](int e, const S& x, const S& w, const ShapeValues<S>& sv) {
    value(coeff, e, sv, v0, v1);
    if (other) {
      value(*other, e, sv, o0, o1);
      o0 -= v0;
      o1 -= v1;
      d2 += w * o0 * o0;
      d1 += w * o1 * o1;
    }
    if (u) {
      const auto uu = u->up_to_second(x);
      v0 = uu[0] - v0;
      v1 = uu[1] - v1;
    }
    l2 += w * v0 * v0;
    h1 += w * v1 * v1;
  };
  for_each_quadrature_point<S>(pb, space, points, body, progress("errors", space.elements));
  if (difference) *difference = {d2, d1};
  return {l2, h1};
}

}  // namespace enrich::solve
