// The particle part of the shifted reproduction sums of Lemma 3.1 and of
// the diffuse coefficients: Σ_{j ∈ I_x^ρ} (x_j − x)^r N(j, k) with the sum of
// its terms' magnitudes Σ_j |x_j − x|^r N_bound(j, k) (the running-error
// companions), the scale a check's allowance multiplies.
#pragma once

#include "core/evaluator.hpp"

namespace enrich {

/// Adds the sum into `sum` and the magnitudes into `terms`, term by term
/// (a check that sums an FE part first goes on in the same accumulators).
template <class S>
void add_particle_moment(const Problem<S>& pb, const PointEvaluation<S>& ev, int r, int k, S& sum, S& terms) {
  using std::abs;
  for (int j = 0; j < ev.N.rows(); ++j) {
    const S d = pb.particles.position(ev.first_particle + j) - ev.x;
    S w(1);
    for (int t = 0; t < r; ++t) w *= d;
    sum += w * ev.N(j, k);
    terms += abs(w) * ev.N_bound(j, k);
  }
}

}  // namespace enrich
