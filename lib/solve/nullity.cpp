#include "solve/nullity.hpp"

#include "core/evaluator.hpp"
#include "core/sweep_points.hpp"
#include "model/piece_degrees.hpp"
#include "solve/cells.hpp"

#include <optional>

namespace enrich::solve {

namespace {

// One row of the echelon form: entries for columns offset, offset + 1, ...
struct Row {
  int offset = 0;
  std::vector<Rational> v;
  void trim() {
    std::size_t k = 0;
    while (k < v.size() && v[k] == 0) ++k;
    v.erase(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k));
    offset += static_cast<int>(k);
    while (!v.empty() && v.back() == 0) v.pop_back();
  }
};

// Exact rank of the sampled family with `points(e, cell)` points per cell.
NullityResult sample_rank(const EnrichedSpace& space, const Problem<Rational>& pb,
                          int fixed_points) {
  NullityResult out;
  out.candidates = space.candidates();
  out.structural = static_cast<int>(space.structural_drop().size());
  std::vector<std::optional<Row>> basis(space.candidates());
  CellSplitter<Rational> cells(pb);
  int most_points = 0;
  std::vector<Rational> xs;  // ascending: every enriched cell's points in turn
  for (int e = 0; e < space.elements; ++e) {
    if (!space.enriched[e]) continue;
    const auto c = cells(space, e);
    const int s = fixed_points > 0 ? fixed_points : space.last[e] - space.first[e] + 1;
    most_points = std::max(most_points, s);
    for (std::size_t k = 0; k + 1 < c.size(); ++k)
      for (int i = 0; i < s; ++i) xs.push_back(c[k] + (c[k + 1] - c[k]) * Rational(i + 1, s + 1));
  }
  // N_j^ρ by the commands' sweep (the exact batch call), one row per point.
  core::sweep_points<Rational>(
      pb, 0, xs, [&](std::size_t i) { return rational_string(xs[i]); },
      [&](int, std::size_t, const core::PointValues<Rational>& v) {
        Row row;
        row.offset = -1;
        for (int t = 0; t < v.count(); ++t) {
          const int d = space.dof_of_particle[v.first_particle() + t];
          if (d < 0) continue;
          const int col = d - space.nodes;
          if (row.offset < 0) row.offset = col;
          row.v.resize(static_cast<std::size_t>(col - row.offset + 1));
          row.v[col - row.offset] = v.N(t, 0);
        }
        // The kernel identity Σ_j x_j^r N_j^ρ(x) = 0, r ≤ p, exactly.
        for (int r = 0; r <= space.order; ++r) {
          Rational sum = 0;
          for (int t = 0; t < v.count(); ++t) {
            Rational xr = 1;
            for (int q = 0; q < r; ++q) xr *= pb.particles.position(v.first_particle() + t);
            sum += xr * v.N(t, 0);
          }
          if (sum != 0) ++out.kernel_residual_nonzero;
        }
        if (row.offset < 0) return;
        row.trim();
        while (!row.v.empty()) {
          auto& b = basis[row.offset];
          if (!b) {
            b = std::move(row);
            break;
          }
          const Rational f = row.v[0] / b->v[0];
          if (b->v.size() > row.v.size()) row.v.resize(b->v.size());
          for (std::size_t t = 0; t < b->v.size(); ++t) row.v[t] -= f * b->v[t];
          row.trim();
        }
      });
  out.points_per_cell = most_points;
  for (int col = 0; col < space.candidates(); ++col) {
    if (basis[col]) ++out.rank;
    else out.dropped.push_back(space.nodes + col);
  }
  out.nullity = out.candidates - out.rank;
  out.matches_structural_drop = out.dropped == space.structural_drop();
  return out;
}

}  // namespace

NullityResult exact_nullity(const SceneSpec& scene, const EnrichedSpace& space) {
  const Problem<Rational> pb = instantiate<Rational>(scene);
  // Pass 1: a few points per cell give a lower bound on the rank; equal to
  // the upper bound candidates − structural, it is the rank.
  NullityResult r = sample_rank(space, pb, 0);
  if (r.nullity == r.structural && r.kernel_residual_nonzero == 0) {
    r.certified = true;
    return r;
  }
  // Pass 2: D + 1 points per cell, exact by the degree argument.
  r = sample_rank(space, pb, particle_numerator_degree(scene.m, scene.order, scene.window) + 1);
  r.certified = true;
  return r;
}

}  // namespace enrich::solve
