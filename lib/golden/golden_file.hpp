// A golden file: the exact values of one scene at its sample points, with the
// provenance that makes it reproducible byte for byte. Two renderings of the
// same data, both language-neutral:
//
//   JSON  {"format": "enrich-golden-1", "name", "provenance": {scene,
//         scene_sha256, generator, version, engine}, "problem": {...},
//         "points": [{"x", "element", "values": [{"quantity", "indices",
//         "exact", "double"}, ...]}, ...]}, one value per line;
//   CSV   scene,x,quantity,indices,exact,double — one value per row, indices
//         joined by ';', exact as a reduced rational "n/d", double as the
//         shortest decimal that reads back as the correctly rounded double.
//
// No date and no host name: the same scene bytes give the same file bytes.
#pragma once

#include "scalar.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace enrich::golden {

inline constexpr const char* format_name = "enrich-golden-1";
inline constexpr const char* csv_header = "scene,x,quantity,indices,exact,double";

struct GoldenValue {
  std::string quantity;
  std::vector<int> indices;
  Rational exact;
  double rounded = 0;  ///< the correctly rounded double of `exact`
};

struct GoldenPoint {
  Rational x;
  int element = 0;
  std::vector<GoldenValue> values;
};

struct GoldenFile {
  std::string name;          ///< the scene file's stem: the CSV's scene column
  std::string scene;         ///< scene path as given to `golden generate`
  std::string scene_sha256;  ///< of the scene file's bytes
  std::string generator, version;
  nlohmann::ordered_json problem;  ///< mesh, particles, window, m, K (exact strings)
  std::vector<GoldenPoint> points;
};

/// "1;0" for {1, 0}.
std::string indices_text(const std::vector<int>& indices);
/// Shortest decimal that reads back as v (std::to_chars).
std::string double_text(double v);

std::string to_json_text(const GoldenFile& g);
std::string to_csv_text(const GoldenFile& g);

/// Reads a golden JSON file; throws BadInput naming the file and field.
GoldenFile read_golden(const std::string& path);

/// One data row of a CSV in the golden layout (for `golden compare`).
struct CsvRow {
  long line = 0;
  std::string scene, x, quantity, indices, exact, value;
};
/// Reads a CSV with the header `csv_header` (fields may be double-quoted;
/// blank lines and lines starting with '#' are skipped).
std::vector<CsvRow> read_csv(const std::string& path);

}  // namespace enrich::golden
