// The discrete space span{N_i^h} ∪ span{N_j^ρ} restricted to the enriched
// elements, as index sets fixed once in exact rationals, so that every
// engine uses the same functions.
//
// Local enrichment. Each kept N_j^ρ is set to zero outside the enriched
// elements. Since N_j^ρ(x_k) = 0 at every FE node (Remark 2.4), the cut at
// an element end is where N_j^ρ vanishes anyway, so the restricted function
// is still continuous and lies in H¹: a conforming Galerkin space. α(x), and
// hence M(x)⁻¹, is needed only where the function is kept: M must be regular
// on the enriched elements only (require_regular_gram_on, scene/gram_regularity.hpp).
//
// A particle j is a candidate when its support (x_j − ρ, x_j + ρ) meets the
// interior of an enriched element; otherwise its restriction is zero. DOFs:
// FE nodes 0..nodes−1 first, then the candidates in particle order.
#pragma once

#include "scene/scene.hpp"

#include <vector>

namespace enrich::solve {

struct EnrichedSpace {
  int elements = 0, order = 1, nodes = 0;
  std::vector<char> enriched;           ///< per element
  std::vector<int> first, last;         ///< per element: particles [first, last) touching it (enriched only)
  std::vector<int> dof_of_particle;     ///< −1 for particles that are not candidates
  std::vector<int> particle_of_candidate;
  std::vector<int> cluster_of_candidate;
  int clusters = 0;
  /// The particle functions of the DOFs: N_k (false) or, in the summed
  /// basis, Ñ_k = Σ_{j ≥ k} π_k(x_j) N_j with π_k(y) = ∏_{i=1}^{p}
  /// (y − x_{k−i})/(x_k − x_{k−i}) (true). Same span (the change is
  /// triangular with unit diagonal); Ñ_k is local, since by (2.6) the sum over
  /// all of I_x vanishes, and Ñ_k ≡ 0 where I_x starts at or after k − p.
  bool summed = false;

  int candidates() const { return static_cast<int>(particle_of_candidate.size()); }
  int dofs() const { return nodes + candidates(); }
  int enriched_count() const;
  /// The functions dropped for the structural kernel (nullity.hpp), as DOF
  /// indices: the candidates that start no window of p + 2 consecutive
  /// candidates inside one enriched element's particle set. Their number is
  /// the structural nullity; on one cluster whose neighbouring elements
  /// share at least p + 1 particles they are its last p + 1 candidates.
  std::vector<int> structural_drop() const;
  /// In the summed basis, the DOFs whose Ñ_k vanishes on every enriched
  /// element: on element e, I_e ∩ [k, ∞) = ∅ or first[e] ≥ k − p.
  std::vector<int> summed_drop() const;
};

/// Index sets of the scene's space. Two exact forward sweeps, O(N + n).
/// A cluster is a maximal set of enriched elements connected through shared
/// elements ends or shared candidate particles.
EnrichedSpace build_space(const SceneSpec& scene, const std::vector<char>& enriched);

}  // namespace enrich::solve
