// A convergence scene: an ordinary scene (scene.hpp) plus a [converge]
// table that says how to sweep it and what order to expect.
//
//   [converge]
//   regime = "both" | "h" | "rho"     (Remark 3.3; default "both")
//   levels = 5                        refinement levels 0..levels−1
//   fit_levels = 3                    levels used by the least-squares fit
//   per_element = 16                  sample points per element (sample.hpp)
//   targets = ["poly-m", "sin", ...]  target functions (target.hpp)
//   engine = "double"                 engines.hpp names
//   expected = [4, 3]                 the order this scene is expected to show
//                                     for k = 0..K (stated, and checked by tests)
//   expected_targets = ["sin", "exp"] the targets `expected` applies to
//   expected_note = "..."             why (which Remark 3.3 case)
#pragma once

#include "arith/engine_spec.hpp"
#include "converge/regime.hpp"
#include "scene/scene.hpp"

#include <string>
#include <vector>

namespace enrich::converge {

struct Settings {
  Regime regime = Regime::both;
  int levels = 5;
  int fit_levels = 3;
  int per_element = 16;
  int threads = 1;  ///< threads for the sample points (command line only; the figures do not depend on it)
  std::vector<std::string> targets{"poly-m", "poly-m+1", "sin", "exp", "atan50"};
  EngineSpec engine{};
  std::vector<double> expected;
  std::vector<std::string> expected_targets;
  std::string expected_note;
};

inline constexpr int max_levels = 16, max_per_element = 4096;

struct ConvergeScene {
  SceneSpec scene;
  Settings settings;
};

/// What a caller (the command line, the Python module) may change of a
/// scene's [converge] table; 0 and "" keep the scene's value.
struct Overrides {
  std::string regime;
  int levels = 0, fit_levels = 0, per_element = 0;
  std::string engine;
  std::vector<std::string> targets;
  int threads = 1;
};

/// Applies the overrides, each checked (BadInput naming `--name`, the
/// command-line option, and the value). A changed regime drops the scene's
/// stated order (it is for its own regime); chosen targets keep the stated
/// orders of those targets only.
void apply_overrides(Settings& s, const Overrides& o);

/// Reads a scene file and its optional [converge] table (BadInput naming the
/// field on any error; unknown [converge] keys are errors).
ConvergeScene read_converge_scene(const std::string& path);
ConvergeScene parse_converge_scene(const std::string& text, const std::string& origin);

}  // namespace enrich::converge
