// `enrich prove`: the paper's identities and bounds proved on the whole domain
// [a, b] of a scene, not at sample points (verify/README.md "prove", the
// method in lib/README.md "Proofs on the whole domain").
//
// Between consecutive breakpoints — element ends, x_j, x_j ± ρ and, for the
// cubic spline, x_j ± ρ/2 — every object is an explicit function of x of
// known degree:
//   φ_j(x) = φ((x − x_j)/ρ)      a polynomial of degree ≤ d_φ (3 or 4),
//   det M(x)                     degree ≤ D_M = (m + 1)(d_φ + m)       (2.8),
//   det M(x) · N_j^ρ(x)          degree ≤ D_M + p                      (2.4), (2.7),
//   S_{r,k}, t_r^(k) on an element  degree ≤ r + p − k                (3.4), (3.17).
// So an identity holds on a piece when it holds at more exact points than
// the degree of its polynomial form (each point evaluated by the exact
// engine), det M has no root on a closed piece when an exact Sturm count says
// so, and the supremum of a bound's left-hand side over an element comes from
// the exact real roots of its derivative (lib/prove/exact_poly.hpp).
#pragma once

#include "arith/numeric_types.hpp"
#include "scene/scene.hpp"

#include <optional>
#include <string>
#include <vector>

namespace enrich::prove {

/// The claims, in report order.
const std::vector<std::string>& known_claims();

/// One claim over one scene.
struct ClaimProof {
  std::string name;
  std::string status;  ///< "proved", "refuted", "unproved" (pieces skipped) or "n/a"
  std::string method;
  long examined = 0;   ///< pieces examined (intervals, elements, nodes or (r, k) cases: `unit`)
  long skipped = 0;    ///< pieces that could not be examined (M(x) singular there)
  std::string unit;
  /// Bounds: the largest sharpness |lhs| / bound over the domain, enclosed,
  /// with where it is attained (x enclosed, the element, r and k).
  std::optional<std::pair<Rational, Rational>> sharpness;
  std::optional<std::pair<Rational, Rational>> argmax;
  std::string argmax_where;
  /// Bounds: the same per (r, k), over every element.
  struct Case {
    int r, k;
    Rational lo, hi;
  };
  std::vector<Case> cases;
  /// C_M: lo ≤ sup_x ‖M⁻¹(x)‖∞ ≤ hi; `argmax` then holds an exact point
  /// where ‖M⁻¹‖∞ ≥ lo.
  std::optional<std::pair<Rational, Rational>> enclosure;
  /// A refuted claim: an exact point where it fails (or an enclosure of a
  /// root of det M), and what fails there.
  std::optional<std::pair<Rational, Rational>> counterexample;
  std::string counterexample_what;
  std::string note;
};

struct SceneProof {
  std::string scene;
  std::vector<ClaimProof> claims;
  long intervals = 0;  ///< pieces between breakpoints
  double seconds = 0;
};

struct ProveOptions {
  std::vector<std::string> claims;  ///< empty: all of known_claims()
  /// The refutation path's own tests (tests/prove_refutes.cpp): the right-hand
  /// side of (2.6) for r = k = 0 moved by `identity_offset`, and every
  /// bound's constant (μ, λ) multiplied by `bound_factor`. 0 and 1 otherwise.
  Rational identity_offset{0};
  Rational bound_factor{1};
  /// Threads for the pieces (the results do not depend on it).
  int threads = 1;
};

/// Proves the claims on one scene (read with SceneOptions::gram_everywhere
/// false: a singular M(x) is what `regularity` refutes).
SceneProof prove_scene(const SceneSpec& scene, const ProveOptions& options = {});

}  // namespace enrich::prove
