// A point cloud in d = 1, 2 or 3 dimensions, instantiated in one scalar:
// the particles x_j, one dilation ρ, the window w and the degree m of the
// complete basis P(z), z = (x − x_j)/ρ (plain MLS: the particle functions
// alone reproduce every polynomial of total degree ≤ m).
#pragma once

#include "model/cloud_window.hpp"
#include "model/multi_index.hpp"

#include <vector>

namespace enrich {

template <class S>
struct Cloud {
  int d;
  std::vector<S> points;  ///< particle j at points[j d .. j d + d)
  S rho;
  CloudWindow window;
  int m;

  int size() const { return static_cast<int>(points.size()) / d; }
  const S* point(int j) const { return points.data() + static_cast<std::size_t>(j) * static_cast<std::size_t>(d); }
  MultiIndices basis() const { return MultiIndices(d, m); }
};

}  // namespace enrich
