#include "golden_file.hpp"

#include "errors.hpp"
#include "sha256.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

namespace enrich::golden {

std::string indices_text(const std::vector<int>& indices) {
  std::string s;
  for (std::size_t i = 0; i < indices.size(); ++i) {
    if (i) s += ';';
    s += std::to_string(indices[i]);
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
  provenance["engine"] = "exact";
  std::ostringstream os;
  os << "{\n"
     << "  \"format\": " << ojson(format_name).dump() << ",\n"
     << "  \"name\": " << ojson(g.name).dump() << ",\n"
     << "  \"provenance\": " << provenance.dump() << ",\n"
     << "  \"problem\": " << g.problem.dump() << ",\n"
     << "  \"points\": [";
  for (std::size_t p = 0; p < g.points.size(); ++p) {
    const auto& pt = g.points[p];
    os << (p ? "," : "") << "\n    {\"x\": " << ojson(rational_string(pt.x)).dump()
       << ", \"element\": " << pt.element << ", \"values\": [";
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
      os << g.name << "," << rational_string(pt.x) << "," << v.quantity << "," << indices_text(v.indices)
         << "," << rational_string(v.exact) << "," << double_text(v.rounded) << "\n";
  return os.str();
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
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(read_bytes(path));
  } catch (const nlohmann::json::parse_error& e) {
    throw BadInput(path, "(JSON)", e.what());
  }
  try {
    if (doc.value("format", std::string()) != format_name)
      throw BadInput(path + ": format", doc.value("format", std::string("(missing)")),
                     std::string("not a golden file (expected \"") + format_name + "\")");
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
      pt.x = rational_field(points[p].at("x"), path, where + ".x");
      pt.element = points[p].at("element").get<int>();
      const auto& values = points[p].at("values");
      for (std::size_t i = 0; i < values.size(); ++i) {
        const auto& v = values[i];
        const std::string vw = where + ".values[" + std::to_string(i) + "]";
        pt.values.push_back({v.at("quantity").get<std::string>(), v.at("indices").get<std::vector<int>>(),
                             rational_field(v.at("exact"), path, vw + ".exact"), v.at("double").get<double>()});
      }
      g.points.push_back(std::move(pt));
    }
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
