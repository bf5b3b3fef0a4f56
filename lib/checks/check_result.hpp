// The result of one check in one engine, and the tallies the checks share.
#pragma once

#include "arith/scalar.hpp"
#include "core/forward_error.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace enrich {

/// `partial`: what was evaluated holds, but part of the check was not
/// evaluated (the result says how much and why); never reported as a pass.
enum class CheckStatus { pass, fail, not_applicable, partial };
std::string to_string(CheckStatus s);

struct CheckResult {
  std::string check, engine;
  CheckStatus status = CheckStatus::pass;
  long points = 0;  ///< points at which the check was evaluated
  long values = 0;  ///< individual identities and bounds tested
  std::string worst_x, worst_at;  ///< where the figure is worst ("x", "r=2 k=1")
  /// Largest |residual| of the check's identities (exactly 0 in the exact engine).
  double residual = 0;
  /// Floating engines: largest |residual| / (c·ε·A); ≤ 1 where the identity holds.
  std::optional<double> allowance_ratio;
  /// Bounds: largest |value| / bound (how sharp the bound is; ≤ 1 holds).
  std::optional<double> sharpness;
  std::string sharpness_at;
  /// Floating engines with a twin: largest normwise forward error in ε.
  std::optional<double> forward_error_eps;
  std::string note;
  nlohmann::json details = nlohmann::json::object();

  nlohmann::json to_json() const;
};

/// Tracks identities "value == expected" within an allowance.
template <class S>
class IdentityTally {
 public:
  /// `allowance` is c·ε·A (0 in the exact engine).
  void add(const S& value, const S& expected, const S& allowance, const std::string& x,
           const std::string& at) {
    using std::abs;
    ++count_;
    const S res = abs(value - expected);
    const bool holds = res <= allowance;
    const double r = to_double(res);
    const double ratio = allowance > S(0) ? to_double(S(res / allowance)) : (holds ? 0.0 : INFINITY);
    // The worst point is the one that fails, else the one with the largest
    // share of its allowance, else the largest residual.
    const auto key = std::make_tuple(!holds, ratio, r);
    if (count_ == 1 || key > worst_) {
      worst_ = key;
      worst_x_ = x;
      worst_at_ = at;
    }
    if (!holds) ++failures_;
    max_residual_ = std::max(max_residual_, r);
    if (allowance > S(0)) max_ratio_ = std::max(max_ratio_, ratio);
  }
  void fill(CheckResult& out) const {
    out.values += count_;
    out.residual = std::max(out.residual, max_residual_);
    if (!is_exact_v<S>) out.allowance_ratio = std::max(out.allowance_ratio.value_or(0.0), max_ratio_);
    if (failures_ > 0) out.status = CheckStatus::fail;
    if (count_ > 0 && (out.worst_x.empty() || failures_ > 0)) {
      out.worst_x = worst_x_;
      out.worst_at = worst_at_;
    }
    if (failures_ > 0) out.details["identity_failures"] = failures_;
  }

 private:
  long count_ = 0, failures_ = 0;
  double max_residual_ = 0, max_ratio_ = 0;
  std::tuple<bool, double, double> worst_{false, 0.0, 0.0};
  std::string worst_x_, worst_at_;
};

/// Tracks bounds "|value| ≤ bound" (with a round-off allowance in floating
/// engines) and their sharpness |value| / bound.
template <class S>
class BoundTally {
 public:
  void add(const S& value, const S& bound, const S& allowance, const std::string& x,
           const std::string& at) {
    using std::abs;
    ++count_;
    const S v = abs(value);
    const bool holds = v <= bound + allowance;
    const double ratio = to_double(S(v / bound));
    if (!holds) ++failures_;
    if (count_ == 1 || std::make_pair(!holds, ratio) > std::make_pair(worst_fail_, sharpness_)) {
      worst_fail_ = !holds;
      sharpness_ = ratio;
      at_ = x + " " + at;
      worst_x_ = x;
    }
  }
  void fill(CheckResult& out) const {
    if (count_ == 0) return;
    out.values += count_;
    if (!out.sharpness || sharpness_ > *out.sharpness) {
      out.sharpness = sharpness_;
      out.sharpness_at = at_;
    }
    if (failures_ > 0) {
      out.status = CheckStatus::fail;
      out.worst_x = worst_x_;
      out.details["bound_failures"] = failures_;
    }
  }

 private:
  long count_ = 0, failures_ = 0;
  bool worst_fail_ = false;
  double sharpness_ = 0;
  std::string at_, worst_x_;
};

/// Keeps the largest forward error of a check; a (point, k) pair whose
/// reference is exactly zero has no relative figure and is counted and
/// named instead (details.forward_error_zero_reference: count and x).
inline void keep_forward_error(CheckResult& out, std::optional<double> v, const std::string& x) {
  if (v) {
    keep_max(out.forward_error_eps, v);
    return;
  }
  auto& zero = out.details["forward_error_zero_reference"];
  if (zero.is_null()) zero = {{"count", 0}, {"x", nlohmann::json::array()}};
  zero["count"] = zero["count"].get<long>() + 1;
  if (zero["x"].empty() || zero["x"].back() != x) zero["x"].push_back(x);
}

}  // namespace enrich
