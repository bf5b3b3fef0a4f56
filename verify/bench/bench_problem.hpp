// The benchmark problems of issue 7: [0, 1] with `elements` linear (or order
// p) elements, particles at spacing 1/(2·elements), ρ = ratio × spacing, a
// cubic spline and consistency m; the points are (2q + 1)/(2n), ascending.
// Every number is an exact rational rounded once into the scalar.
#pragma once

#include "arith/scalar.hpp"
#include "model/problem.hpp"
#include "scene/scene.hpp"

#include <vector>

namespace enrich::bench {

struct ProblemSpec {
  int p = 1, m = 3, elements = 64;
  Rational rho_over_spacing{7, 2};  ///< ρ = 3.5 × spacing
};

/// The problem as a scene (what the commands read), K derivatives.
inline SceneSpec make_scene(const ProblemSpec& spec, int K) {
  SceneSpec scene;
  scene.path = "enrich-bench";
  const int particles = 2 * spec.elements + 1;
  for (int e = 0; e <= spec.elements; ++e) scene.vertices.push_back(Rational(e, spec.elements));
  for (int j = 0; j < particles; ++j) scene.particles.push_back(Rational(j, particles - 1));
  scene.order = spec.p;
  scene.rho = spec.rho_over_spacing / Rational(particles - 1);
  scene.window = Window(WindowKind::cubic_spline);
  scene.m = spec.m;
  scene.K = K;
  return scene;
}

template <class S>
Problem<S> make_problem(const ProblemSpec& spec) {
  return instantiate<S>(make_scene(spec, 0));
}

template <class S>
std::vector<S> make_points(long n) {
  std::vector<S> x;
  x.reserve(static_cast<std::size_t>(n));
  for (long q = 0; q < n; ++q) x.push_back(ScalarTraits<S>::from_rational(Rational(2 * q + 1, 2 * n)));
  return x;
}

}  // namespace enrich::bench
