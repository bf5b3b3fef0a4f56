// `enrich audit` on a point cloud: at every sample point the exact rank of
// M(x) and, where it is short, the reason in Remark 2.3's terms (too few
// particles, or the curve or surface they lie on); where it is regular
// ‖M⁻¹‖∞ and κ∞(M) in the reference arithmetic (rationals for a rational
// window, MPFR at 256 bits otherwise), and the double engine's verdict: its
// consistency (2.5) against its allowance and its forward error against the
// reference, in units of ε.
#pragma once

#include "core/cloud_degeneracy.hpp"
#include "scene/cloud_scene.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <ostream>
#include <string>

namespace enrich::audit {

struct CloudAuditPoint {
  std::string text;
  int neighbours = 0;
  CloudDegeneracy exact;                 ///< rank, active particles, reason
  std::optional<double> inv_norm_inf;    ///< ‖M⁻¹‖∞ (regular points)
  std::optional<double> kappa_inf;       ///< ‖M‖∞ ‖M⁻¹‖∞
  bool double_singular = false;          ///< double refused the point: a zero pivot, or rcond ≤ L ε
  bool double_consistent = true;         ///< every residual of (2.5) within its allowance
  double forward_error = 0;              ///< max |N̂ − N| / ((1 + |N|) ε) over particles and slots
};

struct CloudAudit {
  std::string path, window, reference;
  int d = 0, m = 0, K = 0, basis = 0;
  std::vector<CloudAuditPoint> points;
  /// Points M is exactly singular at, where double still gave values (none
  /// may be), and where double met a zero pivot though M is regular.
  int singular = 0, silently_evaluated = 0, double_refused = 0, inconsistent = 0;
  bool goal_met() const { return silently_evaluated == 0 && inconsistent == 0 && !points.empty(); }
};

/// The audit at every sample point, on `threads` threads (the figures do not depend on it).
CloudAudit audit_cloud(const CloudSpec& cloud, int threads = 1);
void print_cloud_audit(std::ostream& out, const CloudAudit& audit);
nlohmann::json to_json(const CloudAudit& audit);

}  // namespace enrich::audit
