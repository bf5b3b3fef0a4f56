// `enrich golden generate`: a scene's sample points evaluated in the exact
// engine (GMP rationals), every value kept as a reduced rational and as its
// correctly rounded double (ScalarTraits<double>::from_rational). A window
// that is not rational (the Gaussian) is evaluated in MPFR at 384 bits,
// checked against 320 bits and kept to 50 digits, with the bound on its
// error in problem.reference (data/README.md, "MPFR reference files").
#pragma once

#include "golden/golden_file.hpp"

namespace enrich::golden {

/// The golden data of one scene (its path is recorded lexically normalised,
/// as given: run from the repository root for paths that reproduce).
GoldenFile generate_golden(const std::string& scene_path, const std::string& version);

}  // namespace enrich::golden
