// The neighbour search of a point cloud: a k-d tree (nanoflann) over the
// particles' nearest doubles gives, for a point x, a superset of the
// particles whose support may hold x; the support test itself is then
// decided in S's arithmetic (cloud_neighbours), as in 1D. The tree's query
// radius is the support's circumradius (ρ for a ball, ρ√d for a box) padded by
// 10⁻¹⁰ (ρ + the largest coordinate's magnitude): far above the rounding of
// the coordinates into double (ε/2 relative) and of the tree's distances.
#pragma once

#include "arith/scalar.hpp"

#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

namespace enrich {

class CloudSearch {
 public:
  /// d-dimensional points at xyz[j d .. j d + d) (copied).
  CloudSearch(int d, std::vector<double> xyz) : data_(std::make_unique<Points>(Points{d, std::move(xyz)})) {
    for (const double v : data_->xyz) scale_ = std::max(scale_, std::abs(v));
    tree_ = std::make_unique<Tree>(d, *data_, nanoflann::KDTreeSingleIndexAdaptorParams(16));
    tree_->buildIndex();
  }
  /// The particles of `cloud`, each coordinate rounded to its nearest double.
  template <class Cloud>
  static CloudSearch of(const Cloud& cloud) {
    std::vector<double> xyz;
    xyz.reserve(cloud.points.size());
    for (const auto& v : cloud.points) xyz.push_back(to_double(v));
    return CloudSearch(cloud.d, std::move(xyz));
  }

  /// The particles within (1 + pad) · `radius` of x, ascending.
  std::vector<int> candidates(const double* x, double radius) const {
    std::vector<int> out;
    Found found;
    candidates(x, radius, out, found);
    return out;
  }
  /// The same into `out`, with `found` the tree's scratch (both keep their
  /// capacity from call to call: a sweep allocates nothing per point).
  using Found = std::vector<std::pair<unsigned, double>>;
  void candidates(const double* x, double radius, std::vector<int>& out, Found& found) const {
    double far = 0;
    for (int i = 0; i < data_->d; ++i) far = std::max(far, std::abs(x[i]));
    const double r = radius + 1e-10 * (radius + std::max(scale_, far));
    nanoflann::SearchParams params;
    params.sorted = false;
    tree_->radiusSearch(x, r * r, found, params);
    out.clear();
    for (const auto& f : found) out.push_back(static_cast<int>(f.first));
    std::sort(out.begin(), out.end());
  }

 private:
  struct Points {
    int d;
    std::vector<double> xyz;
    std::size_t kdtree_get_point_count() const { return xyz.size() / static_cast<std::size_t>(d); }
    double kdtree_get_pt(std::size_t j, std::size_t i) const { return xyz[j * static_cast<std::size_t>(d) + i]; }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
      return false;
    }
  };
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Points>, Points, -1, unsigned>;

  std::unique_ptr<Points> data_;  // the tree refers to it: held on the heap so that a move keeps it
  double scale_ = 0;
  std::unique_ptr<Tree> tree_;
};

}  // namespace enrich
