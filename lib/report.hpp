// Output: the readable table of `enrich run` and atomic file writes.
#pragma once

#include "runner.hpp"

#include <ostream>
#include <stdexcept>
#include <string>

namespace enrich {

/// A report file could not be written; nothing (not even a partial file) is
/// left at the destination.
struct WriteFailed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Writes `content` to `path` through a temporary file in the same directory
/// and a rename, so readers see the old file or the whole new one, never a
/// part.
void write_file_atomically(const std::string& path, const std::string& content);

/// One row per (check, engine).
void print_table(std::ostream& os, const SceneReport& report);

/// Totals over scenes: "N checks: P pass, F fail, A n/a[, S partial]".
struct RunSummary {
  long pass = 0, fail = 0, not_applicable = 0, partial = 0, scenes = 0;
  void add(const SceneReport& r);
  std::string line() const;
};

}  // namespace enrich
