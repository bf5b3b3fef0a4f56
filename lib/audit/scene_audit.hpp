// `enrich audit`: where and why M(x) of (2.8) is ill-conditioned or singular
// for a scene, how far the double engine can be trusted there, and whether
// C^M = sup_x ‖M⁻¹(x)‖∞ stays bounded under homothetic refinement
// (Hypothesis 2.1, Lemma 3.2, Corollary 3.1).
#pragma once

#include "audit/audit_points.hpp"
#include "audit/gram_figures.hpp"
#include "model/basis_kind.hpp"
#include "scene/scene.hpp"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace enrich::audit {

struct AuditOptions {
  int samples = 4;                 ///< points per element besides the breakpoints
  std::vector<int> refine{1};      ///< refinement levels (1 = the scene itself)
  Basis basis = Basis::scaled;     ///< the basis of the headline figures
  int threads = 1;                 ///< threads for the points (the figures do not depend on it)
};

/// Why a point has no forward-error figure: each such point is counted and
/// named by summarize(), never silently left out of a maximum.
enum class Unmeasured {
  no,               ///< measured
  twin_singular,    ///< M of the rounded problem is singular in the reference arithmetic
  double_singular,  ///< double found M singular where the twin's is regular (a goal violation)
  reference_zero,   ///< every N_j^ρ^(k) of the twin is exactly 0 (an FE node, K = 0):
                    ///< no relative figure; max |N| is kept in SolveErrors::N_abs instead
};
std::string to_string(Unmeasured u);

/// Double-engine forward errors at one point in one basis, in units of ε,
/// normwise against the exact (or MPFR-256) twin of the rounded problem:
/// max_k ‖v^(k) − v_ref^(k)‖∞ / (ε ‖v_ref^(k)‖∞). N is compared particle by
/// particle over the union of both supports (a particle that rounding moves
/// across |x − x_j| = ρ counts with the value 0 on the side that lacks it).
/// A derivative order whose reference is all zero adds to N_abs, the largest
/// |computed value| there.
struct SolveErrors {
  std::optional<double> alpha, N;
  std::optional<double> N_abs;
  Unmeasured unmeasured = Unmeasured::no;
  bool breakdown = false;  ///< non-finite values (never reported as numbers)
};

struct BasisAudit {
  GramFigures gram;                   ///< of the exact scene at the exact point
  SolveErrors plain, qr, engine;      ///< core::Factorisation::lu, weighted_qr, engine
  bool extended = false;              ///< the engine redid the point in float128
  std::optional<double> eta;          ///< the engine's error bound η (in ε) for the plain solve
};

struct PointAudit {
  AuditPoint at;
  std::map<Basis, BasisAudit> bases;  ///< all three bases
  /// N_j^ρ of the twin identical (exactly, in rationals) in the three bases;
  /// empty for the MPFR reference or where the twin is singular.
  std::optional<bool> N_identical;
};

struct LevelAudit {
  int level = 1;
  Rational h_max, rho;
  long points = 0, singular = 0;
  std::map<Basis, std::optional<Rational>> C_M;  ///< sup ‖M⁻¹‖∞ over regular points
  std::map<Basis, std::string> worst_x;
};

struct SceneAudit {
  SceneSpec scene;
  AuditOptions options;
  std::string reference;  ///< "exact" or "mpfr:256"
  std::vector<PointAudit> points;
  std::vector<LevelAudit> levels;
};

/// Runs the audit (levels in the order given). The scene may have singular
/// points (read it with SceneOptions{.gram_everywhere = false}).
SceneAudit audit_scene(const SceneSpec& scene, const AuditOptions& options);

/// Headline figures of one basis.
struct AuditSummary {
  std::optional<Rational> C_M, kappa_max;
  std::string worst_x, kappa_max_x;
  std::optional<double> kappa2_max;
  std::optional<double> err_plain_max, err_qr_max, err_engine_max, alpha_err_engine_max;
  std::string err_engine_max_x;
  long singular = 0, extended = 0, regular = 0;
  /// Regular points with no engine error figure, by reason, with their x.
  std::map<Unmeasured, std::vector<std::string>> unmeasured;
  /// Largest |N_j^ρ| of the engine where the twin's is exactly 0.
  std::optional<double> zero_reference_N_abs;
  /// The engine's goal: N error ≤ 1e3 ε where κ∞ ≤ 1e6 and ≤ goal_kappa_factor·κ∞·ε everywhere.
  bool goal_met = true;
  std::string goal_violation;
};
inline constexpr double goal_kappa_factor = 16;
AuditSummary summarize(const SceneAudit& audit, Basis basis);

}  // namespace enrich::audit
