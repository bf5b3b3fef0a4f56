// The 1D finite element mesh of (2.2): elements [x_e, x_{e+1}] on [a, b], each
// with p + 1 equispaced Lagrange nodes; global nodes numbered 0.. from left to
// right (interior element nodes included), node e·p + l is local node l of
// element e.
#pragma once

#include <algorithm>
#include <cassert>
#include <stdexcept>
#include <vector>

namespace enrich {

template <class S>
class FeMesh {
 public:
  /// `vertices` are the element end points x_0 < x_1 < ... < x_N (checked by
  /// the scene reader); `order` is p ≥ 1.
  FeMesh(std::vector<S> vertices, int order) : vertices_(std::move(vertices)), order_(order) {
    assert(vertices_.size() >= 2 && order_ >= 1);
    nodes_.reserve(static_cast<std::size_t>(elements() * order_ + 1));
    for (int e = 0; e < elements(); ++e)
      for (int l = 0; l < order_; ++l) nodes_.push_back(interior_node(e, l));
    nodes_.push_back(vertices_.back());
  }

  /// A mesh whose global node coordinates are given (the twin of a floating
  /// engine uses that engine's rounded interior nodes, so both evaluate the
  /// same basis).
  FeMesh(std::vector<S> vertices, int order, std::vector<S> nodes)
      : vertices_(std::move(vertices)), order_(order), nodes_(std::move(nodes)) {
    assert(static_cast<int>(nodes_.size()) == elements() * order_ + 1);
  }

  int order() const { return order_; }
  int elements() const { return static_cast<int>(vertices_.size()) - 1; }
  int node_count() const { return static_cast<int>(nodes_.size()); }
  const S& a() const { return vertices_.front(); }
  const S& b() const { return vertices_.back(); }
  const std::vector<S>& vertices() const { return vertices_; }
  const std::vector<S>& nodes() const { return nodes_; }
  const S& node(int i) const { return nodes_[static_cast<std::size_t>(i)]; }
  /// Global index of local node 0 of element e.
  int first_node(int e) const { return e * order_; }
  S h(int e) const { return vertices_[e + 1] - vertices_[e]; }

  /// The element that holds x ∈ [a, b]: an interface point belongs to the
  /// element on its right, except x = b, which belongs to the last element.
  /// Binary search, O(log N).
  int element_of(const S& x) const {
    auto it = std::upper_bound(vertices_.begin(), vertices_.end(), x);
    int e = static_cast<int>(it - vertices_.begin()) - 1;
    return std::clamp(e, 0, elements() - 1);
  }

 private:
  // x_e + l (x_{e+1} − x_e) / p; the end points are the vertices themselves,
  // so neighbouring elements share their interface node bit for bit.
  S interior_node(int e, int l) const {
    if (l == 0) return vertices_[e];
    return vertices_[e] + h(e) * S(l) / S(order_);
  }

  std::vector<S> vertices_;
  int order_;
  std::vector<S> nodes_;
};

}  // namespace enrich
