// Many points of a point cloud on several threads: the commands' and
// Python's sweeps over a cloud (the plot's grid, enrich.cloud_shape_functions,
// enrich-bench's cloud rows) go through this one loop.
#pragma once

#include "arith/parallel.hpp"
#include "core/cloud_evaluator.hpp"
#include "core/sweep_points.hpp"  // sweep_parts

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <span>
#include <vector>

namespace enrich::core {

/// The points of `xyz` (d coordinates a point) in ascending Morton (Z-order)
/// code of their coordinates quantised to 21 bits an axis on the points'
/// bounding box, ties by index: consecutive points are near each other, so
/// the k-d tree's queries and the particles they read stay in cache.
template <class S>
std::vector<std::size_t> locality_order(std::span<const S> xyz, int d) {
  const std::size_t n = xyz.size() / static_cast<std::size_t>(d);
  double lo[max_dimension], hi[max_dimension];
  for (int i = 0; i < d; ++i) lo[i] = INFINITY, hi[i] = -INFINITY;
  for (std::size_t q = 0; q < n; ++q)
    for (int i = 0; i < d; ++i) {
      const double v = to_double(xyz[q * static_cast<std::size_t>(d) + static_cast<std::size_t>(i)]);
      lo[i] = std::min(lo[i], v);
      hi[i] = std::max(hi[i], v);
    }
  std::vector<std::pair<std::uint64_t, std::size_t>> keyed(n);  // (code, index): sorted in place, in cache
  for (std::size_t q = 0; q < n; ++q) {
    std::uint64_t code = 0;
    for (int i = 0; i < d; ++i) {
      const double v = to_double(xyz[q * static_cast<std::size_t>(d) + static_cast<std::size_t>(i)]);
      const double t = hi[i] > lo[i] ? (v - lo[i]) / (hi[i] - lo[i]) : 0.0;
      const auto cell = static_cast<std::uint64_t>((t > 0 ? std::min(t, 1.0) : 0.0) * 2097151.0);  // 2^21 − 1; NaN: 0
      for (int b = 0; b < 21; ++b) code |= ((cell >> b) & 1u) << (b * d + i);
    }
    keyed[q] = {code, q};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<std::size_t> order(n);
  for (std::size_t q = 0; q < n; ++q) order[q] = keyed[q].second;
  return order;
}

/// Calls visit(part, i, evaluator, evaluated) once for every point i of
/// `xyz` (d coordinates a point), `evaluated` false where M(x) is singular
/// in S (CloudEvaluator::reinit). The points are taken in locality_order and
/// split into sweep_parts(threads, n) contiguous runs of it, each on its own
/// thread with its own evaluator over the shared tree, so `visit` may touch
/// only what belongs to point i (and to its part); neither the values nor
/// which points a part visits depend on anything but n, the points and the
/// thread count. MPFR runs at the calling thread's precision.
template <class S, class Visit>
void sweep_cloud(const Cloud<S>& cloud, const CloudSearch& search, int K, bool diffuse, std::span<const S> xyz,
                 Visit&& visit, int threads = 1) {
  const std::size_t d = static_cast<std::size_t>(cloud.d), n = xyz.size() / d;
  const std::vector<std::size_t> order = locality_order(xyz, cloud.d);
  auto run_part = [&](std::size_t part, std::size_t begin, std::size_t end) {
    CloudEvaluator<S> point(cloud, search, K, diffuse);
    for (std::size_t k = begin; k < end; ++k) {
      const std::size_t i = order[k];
      const bool evaluated = point.reinit(xyz.data() + i * d);
      visit(static_cast<int>(part), i, static_cast<const CloudEvaluator<S>&>(point), evaluated);
    }
  };
  const int parts = sweep_parts(threads, n);
  if (parts == 1) return run_part(0, 0, n);
  for_each_part(n, static_cast<std::size_t>(parts), run_part);
}

}  // namespace enrich::core
