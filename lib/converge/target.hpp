// The targets of the interpolation studies of Section 3 by the names
// `converge` takes: the combined interpolant u^h + u^ρ of (2.1)–(2.3) is
// compared with u and its derivatives d^k u / dx^k (model/target.hpp).
//
//   poly-m      Σ_{n=0}^{m} x^n/(n+1): degree m, reproduced exactly by the
//               m-consistent interpolant (2.6), so in rationals the error is 0
//   poly-m+1    the same sum to degree m + 1: the first polynomial that is not
//               reproduced, |u|_{W^{m+1}_∞} = (m+1)!/(m+2)
//   poly:D      the same sum to a fixed degree D
//   sin         sin(2πx)
//   exp         exp(x)
//   atan50      atan(50(x − 1/2)): a steep layer of width ~1/50 at x = 1/2
//   expr:TEXT   a user expression in x (muparser, double only)
#pragma once

#include "model/target.hpp"

#include <string>

namespace enrich::converge {

using model::Target;
using model::TargetAt;

/// The target a name gives; `m` resolves "poly-m" and "poly-m+1".
/// Throws BadInput(field, name, why) for unknown names or bad expressions.
Target parse_target(const std::string& name, int m, const std::string& field);
/// The names `parse_target` knows (for help texts).
std::string target_names();

}  // namespace enrich::converge
