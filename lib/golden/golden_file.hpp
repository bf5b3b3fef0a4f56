// A golden file: the exact values of one scene at its sample points, with the
// provenance that makes it reproducible byte for byte. Two renderings of the
// same data, both language-neutral:
//
//   JSON  {"format": "enrich-golden-2", "name", "csv_sha256", "provenance":
//         {scene, scene_sha256, generator, version, engine}, "problem":
//         {...}, "points": [{"x", "element", "values": [{"quantity",
//         "indices", "exact", "double"}, ...]}, ...]}, one value per line;
//         a point cloud's file has "x": [x_1, .., x_d] and no element;
//   CSV   NAME.csv beside it: scene,x,quantity,indices,exact,double — one
//         value per row, indices joined by ';', exact as a reduced rational
//         "n/d", double as the shortest decimal that reads back as the
//         correctly rounded double.
//
// The JSON records the SHA-256 of its CSV's bytes, which is what makes the
// two one pair: write_golden_pair puts the new CSV on disk under a pending
// name before it commits the JSON, and every reader (read_golden) completes
// an interrupted write or refuses a mismatched pair.
// No date and no host name: the same scene bytes give the same file bytes.
#pragma once

#include "arith/scalar.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace enrich::golden {

inline constexpr const char* format_name = "enrich-golden-2";
inline constexpr const char* csv_header = "scene,x,quantity,indices,exact,double";

struct GoldenValue {
  std::string quantity;
  std::vector<int> indices;
  Rational exact;
  double rounded = 0;  ///< the correctly rounded double of `exact`
};

struct GoldenPoint {
  Rational x;                   ///< a 1D file's point
  int element = 0;              ///< a 1D file's element of x
  std::vector<Rational> coords;  ///< a point cloud's point (d entries; empty in 1D)
  std::vector<GoldenValue> values;
};

/// The point as the CSV's x column writes it: "n/d" in 1D, the coordinates
/// joined by ';' for a point cloud ("1/4;3/8").
std::string point_text(const GoldenPoint& pt);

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

/// The JSON (recording the SHA-256 of to_csv_text) and the CSV of `g`.
std::string to_json_text(const GoldenFile& g);
std::string to_csv_text(const GoldenFile& g);

/// The JSON and CSV file names of a golden pair in `dir`.
std::string json_path(const std::string& dir, const std::string& name);
std::string csv_path(const std::string& dir, const std::string& name);

/// Writes DIR/NAME.json and DIR/NAME.csv so that a kill at any moment leaves
/// the old pair, the new pair, or the new JSON with its CSV pending (which
/// the next reader puts in place): the CSV goes to a temporary, fsync, and
/// the name .NAME.csv.pending.SHA256; then the JSON is written atomically
/// (the commit point); then the pending CSV is renamed into place. One
/// writer per pair at a time. Throws WriteFailed naming the file.
void write_golden_pair(const std::string& dir, const GoldenFile& g);

/// Checks that the CSV beside a golden JSON has the SHA-256 the JSON
/// records; if not, puts in place the pending CSV of an interrupted
/// write_golden_pair when its bytes have that SHA-256, else throws BadInput
/// ("mismatched golden pair", naming both files and the command that
/// regenerates them).
void complete_golden_pair(const std::string& json_path);

/// `golden generate`'s writes (the command's and Python's): the pairs of
/// `files` into `dir`, created if missing. A golden file on disk is the
/// reference: without `update`, one that exists with different content is
/// refused (BadInput "golden file" = its path) before anything is written,
/// after an unchanged JSON whose CSV write was interrupted has been
/// completed. Throws WriteFailed naming a directory or file that cannot be
/// written.
void write_golden_files(const std::vector<GoldenFile>& files, const std::string& dir, bool update);

/// Reads a golden JSON file after complete_golden_pair, and checks that its
/// values render to the CSV it records; throws BadInput naming the file and
/// field.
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
