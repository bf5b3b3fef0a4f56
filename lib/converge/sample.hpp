// The dense sample on which L∞ norms are taken: n equispaced points per
// element, x_e + i h_e/n for i = 0..n−1, and b. Every element is sampled at
// the same relative positions at every refinement level, the element end
// points included (where derivatives of N_i^h jump; an interface point is
// evaluated in the element on its right, FeMesh::element_of). The points are
// exact rationals, rounded once into each engine's scalar.
#pragma once

#include "scalar.hpp"

#include <vector>

namespace enrich::converge {

inline std::vector<Rational> dense_sample(const std::vector<Rational>& vertices, int per_element) {
  std::vector<Rational> x;
  x.reserve((vertices.size() - 1) * static_cast<std::size_t>(per_element) + 1);
  for (std::size_t e = 0; e + 1 < vertices.size(); ++e)
    for (int i = 0; i < per_element; ++i)
      x.push_back(vertices[e] + (vertices[e + 1] - vertices[e]) * Rational(i, per_element));
  x.push_back(vertices.back());
  return x;
}

}  // namespace enrich::converge
