// Degrees of the objects of Section 2 on a piece between breakpoints (element
// ends, x_j, x_j ± ρ and the window's knots x_j ± cρ), where every window
// φ_j(x) = φ((x − x_j)/ρ) is one polynomial of degree d_φ. In the scaled basis
// M_ab = Σ_j φ_j z_j^(a+b) (2.8) has degree ≤ d_φ + a + b, so
//   det M                        ≤ (m + 1)(d_φ + m) = D_M,
//   adj(M)_ab                    ≤ m d_φ + m(m + 1) − a − b,
//   det M · α_a (T_b ≤ b + p)    ≤ m d_φ + m(m + 1) − a + p,
//   det M · N_j^ρ = φ_j Σ_a z_j^a det M α_a   ≤ D_M + p
// (lib/README.md, "Proofs on the whole domain"). `enrich prove` and the
// solve's exact nullity rest on these bounds.
#pragma once

#include "model/window.hpp"


namespace enrich {

/// d_φ: the degree of the window's polynomial pieces (the Gaussian has none).
inline int window_degree(const Window& w) { return w.degree(); }

/// D_M = (m + 1)(d_φ + m), the degree bound of det M(x) on a piece.
inline int gram_det_degree(int m, const Window& w) { return (m + 1) * (window_degree(w) + m); }

/// D_M + p, the degree bound of det M(x) · N_j^ρ(x) on a piece.
inline int particle_numerator_degree(int m, int p, const Window& w) { return gram_det_degree(m, w) + p; }

}  // namespace enrich
