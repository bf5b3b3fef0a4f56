// The exact nullity of the enriched family and a verified set of dropped
// particle functions.
//
// Where the dependence comes from. With P = (1, x, ..., x^m), (2.6) reads
// x^r = Σ_i x_i^r N_i^h(x) + Σ_j x_j^r N_j^ρ(x) for r ≤ m. For r ≤ p the FE
// part alone already reproduces x^r, hence
//     Σ_j x_j^r N_j^ρ(x) = 0   for every x and r = 0..p:
// on each enriched element e, for its particle set I_e. The FE functions
// take no part: N_j^ρ vanishes at the FE nodes (Remark 2.4), so a
// combination that vanishes has zero FE coefficients.
//
// The structural kernel. So every coefficient vector c with c|I_e = (q_e(x_j))
// for a polynomial q_e of degree ≤ p, on every enriched e, is in the kernel.
// c|I_e is such a polynomial's values exactly when every (p + 1)-th divided
// difference of c over p + 2 consecutive particles of I_e vanishes. Those
// rows, one per window of p + 2 consecutive candidates inside some I_e,
// have distinct first columns, so they are independent and
//     nullity ≥ structural = candidates − windows,
// and the candidates that start no window parametrise the kernel: dropping
// them removes it (EnrichedSpace::structural_drop). On a cluster whose
// neighbouring elements share at least p + 1 particles that is p + 1, its
// last p + 1 candidates; two zones that share s < p + 1 particles add
// p + 1 − s (counting (p + 1) per cluster got such zones wrong).
//
// Exact rank. On one integration cell every N_j^ρ is q_j(x)/det M(x) with
// deg q_j ≤ D = m(2m + w) + 2m + p + w (w the window's degree: φ(z_j) of
// degree w, M entries of degree 2m + w, adj M of degree m(2m + w), T of
// degree m + p). A combination that vanishes at D + 1 points of the cell
// therefore vanishes on the cell. The rank of the family is thus the exact
// rank of the matrix of values at D + 1 points per cell; fewer points give a
// lower bound, and a lower bound equal to candidates − structural already
// proves the nullity (the upper bound is the kernel above). The rank is found
// by exact elimination on rows ordered by x, keeping each pivot row under its
// leading column: rows are banded, so the work is O(rows · band²). The
// non-pivot columns are the greedy left-to-right dependent set: the dropped
// functions, each in the span of those before it.
#pragma once

#include "scene/scene.hpp"
#include "solve/enriched_space.hpp"

#include <vector>

namespace enrich::solve {

struct NullityResult {
  int candidates = 0;
  int structural = 0;          ///< candidates − windows (above)
  int rank = 0;                ///< exact rank of the particle family
  int nullity = 0;             ///< candidates − rank
  int points_per_cell = 0;     ///< sample points used in the certifying pass
  bool certified = false;      ///< by the degree bound or by meeting the structural bound
  std::vector<int> dropped;    ///< DOF indices of the non-pivot columns
  bool matches_structural_drop = false;
  int kernel_residual_nonzero = 0;  ///< sampled Σ_j x_j^r N_j^ρ ≠ 0 (must be 0)
};

/// Exact rank of the candidate particle functions of `space`.
NullityResult exact_nullity(const SceneSpec& scene, const EnrichedSpace& space);

/// What SuiteSparseQR's numerical nullities say of a structural nullity (a
/// lower bound, used beyond solve.exact_rank_max_particles): `before` of the
/// whole family, `after` of the family left after the structural drop.
///   verified    — after = 0: the kept family has full rank;
///   refuted     — after > 0 and before > structural: dependence the
///                 structural count missed, the solve must stop;
///   unverified  — after > 0 but before ≤ structural: at a large condition
///                 number SPQR's rank can find "dependent" columns in a correct
///                 drop (p = 2, m = 3, level 6: 2 after the drop, 3 =
///                 structural before it), so the value stands, unverified.
enum class StructuralVerdict { verified, unverified, refuted };
inline StructuralVerdict judge_structural(long structural, long before, long after) {
  if (after == 0) return StructuralVerdict::verified;
  return before > structural ? StructuralVerdict::refuted : StructuralVerdict::unverified;
}

}  // namespace enrich::solve
