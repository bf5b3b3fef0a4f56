// The readable table of `enrich run` and the totals line over scenes.
#pragma once

#include "checks/runner.hpp"

#include <ostream>
#include <string>

namespace enrich {

/// One row per (check, engine).
void print_table(std::ostream& os, const SceneReport& report);

/// Totals over scenes: "N checks: P pass, F fail, A n/a[, S partial]".
struct RunSummary {
  long pass = 0, fail = 0, not_applicable = 0, partial = 0, scenes = 0;
  void add(const SceneReport& r);
  std::string line() const;
};

}  // namespace enrich
