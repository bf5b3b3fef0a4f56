// Reads the reference tables of tests/reference/ (made by
// tests/reference/generate.py, which shares no code with lib/): one record
// per line, fields separated by spaces, '#' lines are provenance comments.
#pragma once

#include "arith/scalar.hpp"

#include <doctest/doctest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace enrich::test {

/// The records of `file` (relative to tests/reference/) whose first field is `tag`.
inline std::vector<std::vector<std::string>> reference_records(const std::string& file, const std::string& tag) {
  const std::string path = std::string(ENRICH_SOURCE_DIR) + "/tests/reference/" + file;
  std::ifstream in(path);
  REQUIRE_MESSAGE(in.good(), "cannot read " << path);
  std::vector<std::vector<std::string>> out;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::vector<std::string> record;
    for (std::string f; fields >> f;) record.push_back(f);
    if (!record.empty() && record[0] == tag) out.push_back(record);
  }
  REQUIRE_MESSAGE(!out.empty(), "no '" << tag << "' records in " << path);  // an empty table checks nothing
  return out;
}

/// An exact rational from a reference field ("n/d" or a 100-digit decimal).
inline Rational reference_rational(const std::string& text) {
  const auto q = parse_rational(text);
  REQUIRE_MESSAGE(q.has_value(), "not a number in the reference table: " << text);
  return *q;
}

}  // namespace enrich::test
