#include "golden/golden_file.hpp"

#include "arith/errors.hpp"
#include "golden/sha256.hpp"
#include "output/atomic_write.hpp"

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>

namespace enrich::golden {

std::string indices_text(const std::vector<int>& indices) {
  std::string s;
  for (std::size_t i = 0; i < indices.size(); ++i) {
    if (i) s += ';';
    s += std::to_string(indices[i]);
  }
  return s;
}

std::string point_text(const GoldenPoint& pt) {
  if (pt.coords.empty()) return rational_string(pt.x);
  std::string s;
  for (std::size_t i = 0; i < pt.coords.size(); ++i) {
    if (i) s += ';';
    s += rational_string(pt.coords[i]);
  }
  return s;
}

std::string double_text(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

namespace {

using ojson = nlohmann::ordered_json;

ojson value_json(const GoldenValue& v) {
  ojson o;
  o["quantity"] = v.quantity;
  o["indices"] = v.indices;
  o["exact"] = rational_string(v.exact);
  o["double"] = v.rounded;
  return o;
}

}  // namespace

std::string to_json_text(const GoldenFile& g) {
  ojson provenance;
  provenance["scene"] = g.scene;
  provenance["scene_sha256"] = g.scene_sha256;
  provenance["generator"] = g.generator;
  provenance["version"] = g.version;
  // An MPFR reference file (a window that is not rational) names its MPFR engine.
  provenance["engine"] = g.problem.contains("reference") ? g.problem["reference"]["engine"] : ojson("exact");
  std::ostringstream os;
  os << "{\n"
     << "  \"format\": " << ojson(format_name).dump() << ",\n"
     << "  \"name\": " << ojson(g.name).dump() << ",\n"
     << "  \"csv_sha256\": " << ojson(sha256_hex(to_csv_text(g))).dump() << ",\n"
     << "  \"provenance\": " << provenance.dump() << ",\n"
     << "  \"problem\": " << g.problem.dump() << ",\n"
     << "  \"points\": [";
  for (std::size_t p = 0; p < g.points.size(); ++p) {
    const auto& pt = g.points[p];
    os << (p ? "," : "") << "\n    {\"x\": ";
    if (pt.coords.empty()) {
      os << ojson(rational_string(pt.x)).dump() << ", \"element\": " << pt.element;
    } else {
      ojson xs = ojson::array();
      for (const auto& c : pt.coords) xs.push_back(rational_string(c));
      os << xs.dump();
    }
    os << ", \"values\": [";
    for (std::size_t i = 0; i < pt.values.size(); ++i)
      os << (i ? "," : "") << "\n      " << value_json(pt.values[i]).dump();
    os << "\n    ]}";
  }
  os << "\n  ]\n}\n";
  return os.str();
}

std::string to_csv_text(const GoldenFile& g) {
  std::ostringstream os;
  os << csv_header << "\n";
  for (const auto& pt : g.points)
    for (const auto& v : pt.values)
      os << g.name << "," << point_text(pt) << "," << v.quantity << "," << indices_text(v.indices)
         << "," << rational_string(v.exact) << "," << double_text(v.rounded) << "\n";
  return os.str();
}

std::string json_path(const std::string& dir, const std::string& name) {
  return (std::filesystem::path(dir) / (name + ".json")).string();
}
std::string csv_path(const std::string& dir, const std::string& name) {
  return (std::filesystem::path(dir) / (name + ".csv")).string();
}

namespace {

namespace fs = std::filesystem;

std::string directory_of(const std::string& path) {
  const fs::path p(path);
  return p.has_parent_path() ? p.parent_path().string() : std::string(".");
}

// Where write_golden_pair keeps a new CSV until its JSON is committed: keyed
// by the digest, so a second interrupted write never replaces the pending
// CSV of the first.
std::string pending_prefix(const std::string& name) { return "." + name + ".csv.pending."; }
std::string pending_csv_path(const std::string& dir, const std::string& name, const std::string& sha256) {
  return (fs::path(dir) / (pending_prefix(name) + sha256)).string();
}

// A file's bytes, or nothing when it cannot be read.
std::optional<std::string> file_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return std::nullopt;
  std::ostringstream os;
  os << f.rdbuf();
  return os.str();
}

// The SHA-256 of a file's bytes, or nothing when it cannot be read.
std::optional<std::string> file_sha256(const std::string& path) {
  const auto bytes = file_bytes(path);
  if (!bytes) return std::nullopt;
  return sha256_hex(*bytes);
}

// Pending CSVs of writes killed before their commit point: the JSON now
// names another CSV, so none of them will ever be put in place.
void remove_orphan_pendings(const std::string& dir, const std::string& name) {
  const std::string prefix = pending_prefix(name);
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code ignored;
    if (it->path().filename().string().rfind(prefix, 0) == 0) fs::remove(it->path(), ignored);
  }
}

// Test hook (tests/test_reliability.cpp): ENRICH_TEST_PAUSE_BETWEEN_GOLDEN_RENAMES=MS
// pauses after the JSON is committed and before its CSV is renamed into
// place, so a test can SIGKILL the writer there.
void pause_between_renames() {
  if (const char* ms = std::getenv("ENRICH_TEST_PAUSE_BETWEEN_GOLDEN_RENAMES"))
    std::this_thread::sleep_for(std::chrono::milliseconds(std::atol(ms)));
}

// A golden JSON document of this format (BadInput naming the file if not).
nlohmann::json parse_golden_json(const std::string& path) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(read_bytes(path));
  } catch (const nlohmann::json::parse_error& e) {
    throw BadInput(path, "(JSON)", e.what());
  }
  if (doc.value("format", std::string()) != format_name)
    throw BadInput(path + ": format", doc.value("format", std::string("(missing)")),
                   std::string("not a golden file (expected \"") + format_name + "\")");
  return doc;
}

std::string regenerate_hint(const std::string& scene) {
  return "regenerate both with `enrich golden generate " + scene + " --update`";
}

// The pair check of complete_golden_pair, given what the JSON records.
void complete_pair(const std::string& json, const std::string& name, const std::string& sha256,
                   const std::string& scene) {
  const std::string dir = directory_of(json), csv = csv_path(dir, name);
  const auto found = file_sha256(csv);
  if (found == sha256) return;
  const std::string pending = pending_csv_path(dir, name, sha256);
  if (file_sha256(pending) == sha256) {
    rename_durably(pending, csv);  // the interrupted write_golden_pair, finished
    return;
  }
  throw BadInput(json + ": csv_sha256", sha256,
                 "mismatched golden pair: " + csv + (found ? " has SHA-256 " + *found : std::string(" is missing")) +
                     " and no pending CSV " + pending + " completes it; " + regenerate_hint(scene));
}

}  // namespace

void write_golden_pair(const std::string& dir, const GoldenFile& g) {
  const std::string csv_text = to_csv_text(g);
  const std::string pending = pending_csv_path(dir, g.name, sha256_hex(csv_text));
  const std::string csv = csv_path(dir, g.name);
  commit_temporary(write_temporary(csv, csv_text), pending);  // on disk before the commit point
  write_file_atomically(json_path(dir, g.name), to_json_text(g));  // the commit point
  pause_between_renames();
  rename_durably(pending, csv);
  remove_orphan_pendings(dir, g.name);
}

void complete_golden_pair(const std::string& path) {
  const nlohmann::json doc = parse_golden_json(path);
  try {
    complete_pair(path, doc.at("name").get<std::string>(), doc.at("csv_sha256").get<std::string>(),
                  doc.at("provenance").at("scene").get<std::string>());
  } catch (const nlohmann::json::exception& e) {
    throw BadInput(path, "(golden file)", std::string("malformed: ") + e.what());
  }
}

void write_golden_files(const std::vector<GoldenFile>& files, const std::string& dir, bool update) {
  if (!update) {
    // An unchanged JSON whose write was interrupted before its CSV was
    // renamed into place has that CSV pending: finish it first.
    for (const auto& g : files) {
      const std::string json = json_path(dir, g.name);
      if (fs::exists(json) && file_bytes(json) == to_json_text(g)) complete_golden_pair(json);
    }
    for (const auto& g : files)
      for (const auto& [path, text] : {std::pair{json_path(dir, g.name), to_json_text(g)},
                                        std::pair{csv_path(dir, g.name), to_csv_text(g)}})
        if (fs::exists(path) && file_bytes(path) != text)
          throw BadInput("golden file", path, "exists with different content (pass --update to overwrite it)");
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw WriteFailed("golden directory " + dir + ": cannot create it: " + ec.message());
  for (const auto& g : files) write_golden_pair(dir, g);
}

namespace {

Rational rational_field(const nlohmann::json& j, const std::string& path, const std::string& field) {
  if (!j.is_string()) throw BadInput(path + ": " + field, j.dump(), "must be a string \"n/d\"");
  auto q = parse_rational(j.get<std::string>());
  if (!q) throw BadInput(path + ": " + field, j.dump(), "not an exact rational");
  return *q;
}

}  // namespace

GoldenFile read_golden(const std::string& path) {
  const nlohmann::json doc = parse_golden_json(path);
  try {
    GoldenFile g;
    g.name = doc.at("name").get<std::string>();
    const auto& prov = doc.at("provenance");
    g.scene = prov.at("scene").get<std::string>();
    g.scene_sha256 = prov.at("scene_sha256").get<std::string>();
    g.generator = prov.at("generator").get<std::string>();
    g.version = prov.at("version").get<std::string>();
    g.problem = nlohmann::ordered_json::parse(doc.at("problem").dump());
    const auto& points = doc.at("points");
    for (std::size_t p = 0; p < points.size(); ++p) {
      const std::string where = "points[" + std::to_string(p) + "]";
      GoldenPoint pt;
      const auto& x = points[p].at("x");
      if (x.is_array()) {
        for (std::size_t i = 0; i < x.size(); ++i)
          pt.coords.push_back(rational_field(x[i], path, where + ".x[" + std::to_string(i) + "]"));
        if (pt.coords.empty()) throw BadInput(path + ": " + where + ".x", "[]", "a point needs its coordinates");
      } else {
        pt.x = rational_field(x, path, where + ".x");
        pt.element = points[p].at("element").get<int>();
      }
      const auto& values = points[p].at("values");
      for (std::size_t i = 0; i < values.size(); ++i) {
        const auto& v = values[i];
        const std::string vw = where + ".values[" + std::to_string(i) + "]";
        pt.values.push_back({v.at("quantity").get<std::string>(), v.at("indices").get<std::vector<int>>(),
                             rational_field(v.at("exact"), path, vw + ".exact"), v.at("double").get<double>()});
      }
      g.points.push_back(std::move(pt));
    }
    // The recorded digest must be that of these values' CSV (it is not when
    // the JSON was edited alone), and the CSV beside it must have it.
    const std::string csv_sha256 = doc.at("csv_sha256").get<std::string>();
    if (sha256_hex(to_csv_text(g)) != csv_sha256)
      throw BadInput(path + ": csv_sha256", csv_sha256,
                     "mismatched golden pair: the values of this JSON do not render to the CSV it records (edited "
                     "alone?); " + regenerate_hint(g.scene));
    complete_pair(path, g.name, csv_sha256, g.scene);
    return g;
  } catch (const nlohmann::json::exception& e) {
    throw BadInput(path, "(golden file)", std::string("malformed: ") + e.what());
  }
}

namespace {

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r");
  const auto e = s.find_last_not_of(" \t\r");
  s = b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
  return s;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    if (c == ',' && !quoted) {
      out.push_back(trim(field));
      field.clear();
    } else {
      field += c;
    }
  }
  out.push_back(trim(field));
  return out;
}

}  // namespace

std::vector<CsvRow> read_csv(const std::string& path) {
  std::istringstream in(read_bytes(path));
  std::vector<CsvRow> rows;
  std::string line;
  long n = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++n;
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    const auto f = split(line);
    if (!header) {
      std::string joined;
      for (std::size_t i = 0; i < f.size(); ++i) joined += (i ? "," : "") + f[i];
      if (joined != csv_header)
        throw BadInput(path + ":" + std::to_string(n), line, std::string("the header must be ") + csv_header);
      header = true;
      continue;
    }
    if (f.size() != 6)
      throw BadInput(path + ":" + std::to_string(n), line, "needs 6 fields (" + std::string(csv_header) + ")");
    rows.push_back({n, f[0], f[1], f[2], f[3], f[4], f[5]});
  }
  if (!header) throw BadInput(path, "(empty)", std::string("no header line ") + csv_header);
  return rows;
}

}  // namespace enrich::golden
