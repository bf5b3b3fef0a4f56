// Many points of a point cloud on several threads: the commands' and
// Python's sweeps over a cloud (the plot's grid, enrich.cloud_shape_functions,
// enrich-bench's cloud rows) go through this one loop.
#pragma once

#include "arith/parallel.hpp"
#include "core/cloud_evaluator.hpp"
#include "core/sweep_points.hpp"  // sweep_parts

#include <cstddef>
#include <span>

namespace enrich::core {

/// Calls visit(part, i, evaluator, evaluated) for every point i of `xyz`
/// (d coordinates a point), `evaluated` false where M(x) is singular in S
/// (CloudEvaluator::reinit). The points are split into sweep_parts(threads, n)
/// contiguous parts, each on its own thread with its own evaluator over the
/// shared tree, so `visit` may touch only what belongs to point i; the values
/// do not depend on the split. MPFR runs at the calling thread's precision.
template <class S, class Visit>
void sweep_cloud(const Cloud<S>& cloud, const CloudSearch& search, int K, bool diffuse, std::span<const S> xyz,
                 Visit&& visit, int threads = 1) {
  const std::size_t d = static_cast<std::size_t>(cloud.d), n = xyz.size() / d;
  auto run_part = [&](std::size_t part, std::size_t begin, std::size_t end) {
    CloudEvaluator<S> point(cloud, search, K, diffuse);
    for (std::size_t i = begin; i < end; ++i) {
      const bool evaluated = point.reinit(xyz.data() + i * d);
      visit(static_cast<int>(part), i, static_cast<const CloudEvaluator<S>&>(point), evaluated);
    }
  };
  const int parts = sweep_parts(threads, n);
  if (parts == 1) return run_part(0, 0, n);
  for_each_part(n, static_cast<std::size_t>(parts), run_part);
}

}  // namespace enrich::core
