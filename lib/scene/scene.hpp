// A scene: the TOML input that fixes mesh, particles, window, m, sample points,
// checks and engines. Every number is held as an exact rational; each engine
// rounds it once into its scalar (instantiate<S>).
//
//   [mesh]        domain = [a, b], elements = N | nodes = [x_0, ..., x_N], order = p
//   [particles]   spacing = d | positions = [...], dilation = ρ | dilations = [ρ_j...] |
//                 dilation_factor = c with dilation_neighbour = k |
//                 target_factor = c with target_neighbour = k (MLS), window = "cubic-spline"
//   [enrichment]  consistency = m, mode = "enriched" | "mls"
//   [sample]      points = [...], per_element = n, derivatives = K, diffuse = k (MLS)
//   [checks]      run = [...], engines = [...], R = 40
//
// Numbers may be TOML integers, TOML floats or strings ("1/3", "0.1",
// "2.5e-3"); a float is read from its literal text, so 0.1 means 1/10.
#pragma once

#include "arith/engine_spec.hpp"
#include "arith/errors.hpp"
#include "arith/scalar.hpp"
#include "model/problem.hpp"
#include "model/window.hpp"

#include <set>
#include <string>
#include <vector>

namespace enrich {

struct SamplePoint {
  Rational x;
  std::string text;  ///< how reports name the point: the scene's literal or "n/d"
};

struct SceneSpec {
  std::string path;
  std::vector<Rational> vertices;   ///< element end points
  int order = 1;                    ///< p
  /// Global FE node coordinates when they are not the exact equispaced ones:
  /// set only by rounded_scene(), for a twin that must see a floating
  /// engine's rounded nodes. Empty for scenes read from files.
  std::vector<Rational> fe_nodes;
  std::vector<Rational> particles;  ///< ascending
  /// One ρ, or with per-particle dilations the largest ρ_j: the basis scale
  /// (z = (x − x_j)/ρ in P(z)) and the widest support.
  Rational rho;
  /// ρ_j per particle (`dilations`, or `dilation_factor` × the distance from
  /// x_j to its `dilation_neighbour`-th nearest other particle); empty: every
  /// particle has ρ. The window of particle j is φ((x − x_j)/ρ_j).
  std::vector<Rational> dilations;
  /// A per-target support (GMLS codes; MLS mode): at x the one dilation
  /// ε(x) = target_factor · (distance from x to its target_neighbour-th
  /// nearest particle), piecewise linear in x; derivatives d^k N_j/dx^k
  /// see it move and are taken from the right where it has a kink; rho is
  /// then 0 (unused).
  Rational target_factor;
  int target_neighbour = 0;
  Window window{WindowKind::cubic_spline};
  int m = 2;
  Mode mode = Mode::enriched;       ///< [enrichment] mode
  std::vector<SamplePoint> points;  ///< ascending, no repeats
  int K = 0;                        ///< highest derivative order asked for
  /// [sample] diffuse: the highest order of the diffuse (GMLS) operator
  /// coefficients c_j^(k), k = 0..diffuse ≤ m (MLS mode); −1: none.
  int diffuse = -1;
  std::vector<std::string> checks;
  bool checks_by_default = false;   ///< no `checks.run`: every check the sample allows
  std::vector<EngineSpec> engines;
  int R = 40;                       ///< identity-3.9 range

  bool per_particle() const { return !dilations.empty(); }
  bool per_target() const { return target_neighbour > 0; }
  Rational a() const { return vertices.front(); }
  Rational b() const { return vertices.back(); }
};

/// The checks `enrich run` knows, in report order.
const std::vector<std::string>& known_checks();

/// Limits that keep a scene's cost bounded (data/README.md, "Limits"). Reading is
/// exact: every vertex and particle is a GMP rational (≈ 0.4 µs and ≈ 100 bytes
/// each to build), so 10⁷ particles took 4 s and 1 GB just to read, and timed
/// out under fuzz_scene's sanitizers; 2·10⁶ still holds the 10⁶-element solve.
/// The defaults are the documented limits; the fuzz harnesses read with
/// smaller ones (the sanitizers slow reading about 25-fold).
struct SceneLimits {
  int max_order = 12, max_consistency = 30, max_R = 2000;
  long max_elements = 2'000'000, max_particles = 2'000'000;
  long max_points = 1'000'000, max_per_element = 100'000;
  /// Digits (numerator and denominator bits) of all generated numbers together:
  /// 2.56·10⁸ bits is 32 MB, against ≈ 8·10⁷ for 2·10⁶ particles j/10⁶.
  long max_generated_bits = 256'000'000;
};

/// How a command that adds its own tables reuses the shared reader. The
/// defaults are the plain scene: no extra tables, M(x) regular everywhere.
struct SceneOptions {
  /// Top-level tables another reader validates (e.g. the solve's [problem]):
  /// skipped here instead of being refused as unknown.
  std::set<std::string> foreign_tables;
  /// Whether M(x) must be regular on all of [a, b] (Remark 2.3). A locally
  /// enriched solve needs it only on its enriched elements and checks that
  /// itself; `enrich audit` reads singular scenes to find and explain the
  /// singular points.
  bool gram_everywhere = true;
  SceneLimits limits;
};

/// Reads and validates a scene; throws BadInput naming the field and value.
SceneSpec read_scene(const std::string& path, const SceneOptions& options = {});
/// The same from TOML text (`origin` names it in errors).
SceneSpec parse_scene(const std::string& text, const std::string& origin,
                      const SceneOptions& options = {});
/// The file's text, with the same size limit read_scene applies.
std::string read_scene_text(const std::string& path);

/// Throws BadInput (field enrichment.mode) when `command` needs the FE part
/// that an MLS scene has not (convergence studies, the solve, the proofs).
void require_enriched(const SceneSpec& scene, const std::string& command);
/// Throws BadInput (field particles.dilations) when `command` needs one ρ for
/// every particle (convergence studies, the solve, the proofs).
void require_one_dilation(const SceneSpec& scene, const std::string& command);
/// Throws BadInput when the engine cannot run this scene (exact + Gaussian).
void check_engine_allowed(const SceneSpec& scene, const EngineSpec& engine);
/// Throws BadInput when K exceeds p or the window's smoothness.
void check_derivative_order(const SceneSpec& scene, int K, const std::string& field);
/// The largest gap between neighbours of an ascending sequence (0 for fewer
/// than two): h of a mesh's vertices, the spacing of its particles.
Rational largest_gap(const std::vector<Rational>& ascending);

/// Parses a point given on the command line and checks it lies in [a, b].
SamplePoint parse_point(const SceneSpec& scene, const std::string& text, const std::string& field);
/// Parses a grid "A:B:N": N ≥ 2 equispaced exact points A + i(B − A)/(N − 1)
/// of [a, b], A < B, N at most SceneLimits::max_points (`enrich eval --grid`,
/// the Python module's Scene.grid). Throws BadInput naming `field`.
std::vector<SamplePoint> parse_grid(const SceneSpec& scene, const std::string& text, const std::string& field);

/// The scene rounded into scalar S (each number rounded once).
template <class S>
Problem<S> instantiate(const SceneSpec& scene) {
  auto convert = [](const std::vector<Rational>& v) {
    std::vector<S> out;
    out.reserve(v.size());
    for (const auto& q : v) out.push_back(ScalarTraits<S>::from_rational(q));
    return out;
  };
  // Interior FE nodes are derived inputs: each is rounded once from its exact
  // value, not computed in S as v_e + h_e·l/p, so a point the scene gives
  // exactly at a node is the engine's node and there N_i^h = δ_il and
  // N_j^ρ = 0 exactly (Remark 2.4).
  const std::vector<Rational> nodes =
      scene.fe_nodes.empty() ? FeMesh<Rational>(scene.vertices, scene.order).nodes() : scene.fe_nodes;
  FeMesh<S> mesh(convert(scene.vertices), scene.order, convert(nodes));
  std::optional<TargetSupport<S>> target;
  if (scene.per_target()) target = TargetSupport<S>{ScalarTraits<S>::from_rational(scene.target_factor), scene.target_neighbour};
  return Problem<S>{std::move(mesh),
                    Particles<S>(convert(scene.particles), ScalarTraits<S>::from_rational(scene.rho),
                                 convert(scene.dilations), target),
                    scene.window, scene.m, scene.mode};
}

}  // namespace enrich
