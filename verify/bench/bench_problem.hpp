// The benchmark problems of issue 7: [0, 1] with `elements` linear (or order
// p) elements, particles at spacing 1/(2·elements), ρ = ratio × spacing, a
// cubic spline and consistency m; the points are (2q + 1)/(2n), ascending.
// Every number is an exact rational rounded once into the scalar.
#pragma once

#include "problem.hpp"
#include "scalar.hpp"

#include <vector>

namespace enrich::bench {

struct ProblemSpec {
  int p = 1, m = 3, elements = 64;
  Rational rho_over_spacing{7, 2};  ///< ρ = 3.5 × spacing
};

template <class S>
Problem<S> make_problem(const ProblemSpec& spec) {
  const int particles = 2 * spec.elements + 1;
  std::vector<S> vertices, positions;
  for (int e = 0; e <= spec.elements; ++e)
    vertices.push_back(ScalarTraits<S>::from_rational(Rational(e, spec.elements)));
  for (int j = 0; j < particles; ++j)
    positions.push_back(ScalarTraits<S>::from_rational(Rational(j, particles - 1)));
  const Rational rho = spec.rho_over_spacing / Rational(particles - 1);
  return Problem<S>{FeMesh<S>(std::move(vertices), spec.p),
                    Particles<S>(std::move(positions), ScalarTraits<S>::from_rational(rho)),
                    Window(WindowKind::cubic_spline), spec.m};
}

template <class S>
std::vector<S> make_points(long n) {
  std::vector<S> x;
  x.reserve(static_cast<std::size_t>(n));
  for (long q = 0; q < n; ++q) x.push_back(ScalarTraits<S>::from_rational(Rational(2 * q + 1, 2 * n)));
  return x;
}

}  // namespace enrich::bench
