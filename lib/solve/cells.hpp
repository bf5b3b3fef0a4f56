// Integration cells: element e split at every breakpoint of the integrand
// inside it. On an enriched element N_j^ρ is smooth except where a window
// piece ends, x_j ± ρ·r_b for the window's breakpoints r_b ∈ (0, 1]
// (x_j ± ρ/2 and x_j ± ρ for the cubic spline, x_j ± ρ for the quartic);
// M(x) changes its formula exactly there too. On a plain FE element the
// integrand is polynomial: one cell.
#pragma once

#include "model/problem.hpp"
#include "solve/enriched_space.hpp"

#include <algorithm>
#include <vector>

namespace enrich::solve {

template <class S>
class CellSplitter {
 public:
  explicit CellSplitter(const Problem<S>& pb) : pb_(pb) {
    radii_.push_back(S(0));  // x_j itself (see above)
    for (const auto& r : pb.window.breakpoints()) radii_.push_back(ScalarTraits<S>::from_rational(*parse_rational(r)) * pb.particles.rho());
  }

  /// Cell end points of element e, ascending, first = x_e, last = x_{e+1}.
  const std::vector<S>& operator()(const EnrichedSpace& space, int e) {
    const S& lo = pb_.mesh.vertices()[e];
    const S& hi = pb_.mesh.vertices()[e + 1];
    points_.clear();
    points_.push_back(lo);
    if (space.enriched[e])
      for (int j = space.first[e]; j < space.last[e]; ++j)
        for (const S& r : radii_)
          for (const S& y : {S(pb_.particles.position(j) - r), S(pb_.particles.position(j) + r)})
            if (y > lo && y < hi) points_.push_back(y);
    points_.push_back(hi);
    std::sort(points_.begin(), points_.end());
    points_.erase(std::unique(points_.begin(), points_.end()), points_.end());
    return points_;
  }

 private:
  const Problem<S>& pb_;
  std::vector<S> radii_;
  std::vector<S> points_;
};

}  // namespace enrich::solve
