#include "solve/enriched_space.hpp"

#include <algorithm>

namespace enrich::solve {

int EnrichedSpace::enriched_count() const {
  return static_cast<int>(std::count(enriched.begin(), enriched.end(), 1));
}

std::vector<int> EnrichedSpace::structural_drop() const {
  // A candidate k starts a window when k, ..., k + p + 1 all lie in the
  // particle set I_e of one enriched element (candidate indices: the
  // particles of I_e are consecutive candidates).
  std::vector<char> starts(static_cast<std::size_t>(candidates()), 0);
  for (int e = 0; e < elements; ++e) {
    if (!enriched[e] || last[e] - first[e] < order + 2) continue;
    const int k0 = dof_of_particle[first[e]] - nodes;
    for (int k = k0; k + order + 1 < k0 + last[e] - first[e]; ++k) starts[k] = 1;
  }
  std::vector<int> out;
  for (int k = 0; k < candidates(); ++k)
    if (!starts[k]) out.push_back(nodes + k);
  return out;
}

std::vector<int> EnrichedSpace::summed_drop() const {
  // Ñ_j is nonzero on e for first[e] + p < j < last[e]: mark the union of
  // those particle ranges with a difference array.
  const int n = static_cast<int>(dof_of_particle.size());
  std::vector<int> cover(static_cast<std::size_t>(n) + 1, 0);
  for (int e = 0; e < elements; ++e)
    if (enriched[e] && first[e] + order + 1 < last[e]) {
      ++cover[first[e] + order + 1];
      --cover[last[e]];
    }
  std::vector<int> out;
  int c = 0;
  for (int j = 0; j < n; ++j) {
    c += cover[j];
    if (dof_of_particle[j] >= 0 && c == 0) out.push_back(dof_of_particle[j]);
  }
  return out;
}

EnrichedSpace build_space(const SceneSpec& scene, const std::vector<char>& enriched) {
  EnrichedSpace s;
  const auto& v = scene.vertices;
  const auto& xs = scene.particles;
  s.elements = static_cast<int>(v.size()) - 1;
  s.order = scene.order;
  s.nodes = s.elements * s.order + 1;
  s.enriched = enriched;
  s.first.assign(s.elements, 0);
  s.last.assign(s.elements, 0);
  s.dof_of_particle.assign(xs.size(), -1);
  const int n = static_cast<int>(xs.size());
  int lo = 0, hi = 0, last_enriched = -1, cluster = -1;
  std::vector<int> cluster_of_particle(xs.size(), -1);
  for (int e = 0; e < s.elements; ++e) {
    // (x_j − ρ, x_j + ρ) ∩ (v_e, v_{e+1}) ≠ ∅  ⇔  x_j + ρ > v_e and x_j − ρ < v_{e+1}.
    while (lo < n && !(xs[lo] + scene.rho > v[e])) ++lo;
    hi = std::max(hi, lo);
    while (hi < n && xs[hi] - scene.rho < v[e + 1]) ++hi;
    if (!enriched[e]) continue;
    s.first[e] = lo;
    s.last[e] = hi;
    const bool connected = last_enriched >= 0 && (last_enriched == e - 1 || lo < s.last[last_enriched]);
    if (!connected) ++cluster;
    last_enriched = e;
    for (int j = lo; j < hi; ++j) cluster_of_particle[j] = cluster;
  }
  s.clusters = cluster + 1;
  for (int j = 0; j < n; ++j)
    if (cluster_of_particle[j] >= 0) {
      s.dof_of_particle[j] = s.nodes + static_cast<int>(s.particle_of_candidate.size());
      s.particle_of_candidate.push_back(j);
      s.cluster_of_candidate.push_back(cluster_of_particle[j]);
    }
  return s;
}

}  // namespace enrich::solve
