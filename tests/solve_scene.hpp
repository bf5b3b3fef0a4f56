// A shipped solve scene of data/scenes/solve/, read as the solve reads it
// (the solve tests' shared helper).
#pragma once

#include "solve/solve_spec.hpp"

#include <string>

namespace enrich::test {

inline solve::SolveSpec solve_scene(const std::string& name) {
  return solve::read_solve_scene(std::string(ENRICH_SOURCE_DIR) + "/data/scenes/solve/" + name);
}

}  // namespace enrich::test
