// Fuzz harnesses (issue 8), shared by the libFuzzer targets (fuzz_scene.cpp,
// fuzz_eval.cpp, clang builds with ENRICH_FUZZ) and by test_fuzz_replay, which
// replays the committed corpus and every past finding in the ordinary build.
//
// The contract being fuzzed is the developer guide's: bad input throws
// BadInput (field and value, exit 2) and a floating engine that loses every
// digit throws NumericalBreakdown (exit 4); anything else (another exception,
// a crash, a sanitizer report, a NaN in output) is a finding.
#pragma once

#include <string_view>

namespace enrich::fuzz {

/// parse_scene on arbitrary text; an accepted scene must satisfy the
/// invariants the engine relies on (ascending particles and points inside
/// [a, b], sizes within SceneLimits).
void scene_one(std::string_view text);

/// `enrich eval` on fuzzed numbers. The input is split on newlines into
/// tokens: dilation ρ, particle spacing, consistency m, then up to eight
/// points x; they are put into a fixed P1 scene on [0, 1] and evaluated in
/// double (and, for short inputs, exactly). The JSON must hold no NaN/null.
void eval_one(std::string_view text);

}  // namespace enrich::fuzz
