// A problem instantiated in one scalar: the mesh, the particles, the window
// and the consistency order m. Everything below is built from it.
#pragma once

#include "model/fe_mesh.hpp"
#include "model/particles.hpp"
#include "model/window.hpp"

namespace enrich {

/// What the particle functions complete (`[enrichment] mode`).
///   enriched — the paper's: N_j^ρ enrich the FE basis, T = P(0) − Σ_i P(z_i) N_i^h (2.7);
///   mls      — plain MLS/EFG: the particle functions alone reproduce degree m,
///              T = P(0) (no FE part; the mesh only gives the domain and places sample points).
enum class Mode { enriched, mls };

inline const char* mode_name(Mode mode) { return mode == Mode::mls ? "mls" : "enriched"; }

template <class S>
struct Problem {
  FeMesh<S> mesh;
  Particles<S> particles;
  Window window;
  int m;  ///< order of consistency (m > p when enriched); P(z) has m + 1 entries
  Mode mode = Mode::enriched;
  int p() const { return mesh.order(); }
  bool mls() const { return mode == Mode::mls; }
};

/// Binomial coefficient C(n, k) as a scalar (exact in every scalar for the
/// small n used here).
template <class S>
S binomial(int n, int k) {
  if (k < 0 || k > n) return S(0);
  long long c = 1;
  for (int i = 1; i <= k; ++i) c = c * (n - k + i) / i;
  return S(c);
}

}  // namespace enrich
