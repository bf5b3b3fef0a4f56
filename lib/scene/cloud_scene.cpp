#include "scene/cloud_scene.hpp"

#include "scene/scene.hpp"
#include "scene/scene_toml.hpp"
#include "scene/window_reader.hpp"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace enrich {

namespace {

using Reader = TomlReader;

constexpr int max_cloud_consistency = 10;  // C(13, 3) = 286 entries of P in 3D

/// A list of d-vectors [[x, y], …] at `field`.
std::vector<std::vector<Rational>> vectors(const Reader& in, const toml::node& node, const std::string& field, int d,
                                           long max_count) {
  const auto* arr = node.as_array();
  if (!arr) in.fail(field, in.literal(node), "must be a list of points, each a list of " + std::to_string(d) + " numbers");
  if (static_cast<long>(arr->size()) > max_count)
    in.fail(field, "[" + std::to_string(arr->size()) + " points]", "more than the limit of " + std::to_string(max_count));
  std::vector<std::vector<Rational>> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const std::string f = field + "[" + std::to_string(i) + "]";
    auto x = in.numbers((*arr)[i], f, d);
    if (static_cast<int>(x.size()) != d)
      in.fail(f, in.literal((*arr)[i]), "has " + std::to_string(x.size()) + " coordinates, the cloud's dimension is " + std::to_string(d));
    out.push_back(std::move(x));
  }
  return out;
}

/// Points from a CSV file, one a line, d numbers separated by commas.
std::vector<std::vector<Rational>> csv_vectors(const Reader& in, const std::string& field, const std::string& file, int d,
                                               long max_count) {
  namespace fs = std::filesystem;
  const fs::path path = fs::path(in.origin()).parent_path() / file;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) in.fail(field, "\"" + file + "\"", "is not a readable file (" + path.string() + ")");
  std::ifstream f(path);
  if (!f) in.fail(field, "\"" + file + "\"", "cannot be opened (" + path.string() + ")");
  std::vector<std::vector<Rational>> out;
  int lineno = 0;
  for (std::string line; std::getline(f, line);) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::string where = field + " (" + file + ":" + std::to_string(lineno) + ")";
    std::vector<Rational> x;
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) {
      const auto a = cell.find_first_not_of(" \t"), b = cell.find_last_not_of(" \t");
      const std::string t = a == std::string::npos ? "" : cell.substr(a, b - a + 1);
      const auto q = parse_rational(t);
      if (!q) in.fail(where, "\"" + t + "\"", "not an exact number (n, n/d or d.ddd[e±x])");
      x.push_back(*q);
    }
    if (static_cast<int>(x.size()) != d)
      in.fail(where, "\"" + line + "\"", "has " + std::to_string(x.size()) + " numbers, the cloud's dimension is " + std::to_string(d));
    out.push_back(std::move(x));
    if (static_cast<long>(out.size()) > max_count)
      in.fail(field, "\"" + file + "\"", "more than the limit of " + std::to_string(max_count) + " points");
  }
  return out;
}

/// `points` or `points_csv` of a table: exactly one of them.
std::vector<std::vector<Rational>> point_list(const Reader& in, const std::string& table, const std::string& key, int d,
                                              long max_count) {
  const std::string csv = key + "_csv";
  if (in.has(table, key) && in.has(table, csv))
    in.fail(table + "." + csv, in.literal(*in.find(table, csv)), "give " + table + "." + key + " or " + table + "." + csv + ", not both");
  if (in.has(table, key)) return vectors(in, *in.find(table, key), table + "." + key, d, max_count);
  if (in.has(table, csv)) return csv_vectors(in, table + "." + csv, *in.string(table, csv), d, max_count);
  return {};
}

void read_cloud(const Reader& in, const SceneLimits& limits, CloudSpec& s) {
  s.d = static_cast<int>(in.integer(in.require("cloud", "dimension"), "cloud.dimension", 1, max_dimension));
  const auto particles = point_list(in, "cloud", "positions", s.d, limits.max_particles);
  if (particles.empty()) in.fail("cloud.positions", "(missing)", "give the particles: cloud.positions or cloud.positions_csv");
  std::set<std::vector<Rational>> seen;
  for (std::size_t j = 0; j < particles.size(); ++j) {
    if (!seen.insert(particles[j]).second)
      in.fail("cloud.positions[" + std::to_string(j) + "]", cloud_point_text(particles[j]), "repeats an earlier particle");
    s.particles.insert(s.particles.end(), particles[j].begin(), particles[j].end());
  }
  s.rho = in.number(in.require("cloud", "dilation"), "cloud.dilation");
  if (!(s.rho > 0)) in.fail("cloud.dilation", rational_string(s.rho), "must be > 0");
  WindowForm form = WindowForm::radial;
  if (const auto f = in.string("cloud", "form")) {
    if (*f != "radial" && *f != "tensor")
      in.fail("cloud.form", "\"" + *f + "\"", "must be \"radial\" (φ(‖z‖), a ball) or \"tensor\" (φ(z₁)⋯φ(z_d), a box)");
    form = *f == "tensor" ? WindowForm::tensor : WindowForm::radial;
  }
  s.window = CloudWindow(read_window(in, "cloud"), form);
}

void read_cloud_sample(const Reader& in, const SceneLimits& limits, CloudSpec& s) {
  if (in.has("sample", "derivatives")) {
    s.K = static_cast<int>(in.integer(*in.find("sample", "derivatives"), "sample.derivatives", 0, 2));
    if (s.K > s.window.derivative_limit())
      in.fail("sample.derivatives", std::to_string(s.K),
              "the " + s.window.name() + " window is only C^" + std::to_string(s.window.window().smoothness()));
  }
  s.diffuse = in.boolean("sample", "diffuse").value_or(false);
  for (auto& x : point_list(in, "sample", "points", s.d, limits.max_points)) {
    const std::string text = cloud_point_text(x);
    s.points.push_back({std::move(x), text});
  }
  if (const auto* g = in.find("sample", "grid")) {
    const auto* t = g->as_table();
    if (!t) in.fail("sample.grid", in.literal(*g), "must be a table { lower = [..], upper = [..], counts = [..] }");
    for (const auto& [key, value] : *t)
      if (key.str() != "lower" && key.str() != "upper" && key.str() != "counts")
        in.fail("sample.grid." + std::string(key.str()), in.literal(value), "unknown field (lower, upper, counts)");
    auto field = [&](const char* key) -> const toml::node& {
      const auto* n = t->get(key);
      if (!n) in.fail(std::string("sample.grid.") + key, "(missing)", "required field");
      return *n;
    };
    const auto lower = in.numbers(field("lower"), "sample.grid.lower", s.d), upper = in.numbers(field("upper"), "sample.grid.upper", s.d);
    const auto* counts = field("counts").as_array();
    if (!counts || static_cast<int>(counts->size()) != s.d)
      in.fail("sample.grid.counts", in.literal(field("counts")), "must be " + std::to_string(s.d) + " integers ≥ 1");
    if (static_cast<int>(lower.size()) != s.d || static_cast<int>(upper.size()) != s.d)
      in.fail("sample.grid", in.literal(*g), "lower and upper need " + std::to_string(s.d) + " coordinates each");
    std::vector<long> n;
    long total = 1;
    for (int i = 0; i < s.d; ++i) {
      n.push_back(in.integer(*counts->get(static_cast<std::size_t>(i)), "sample.grid.counts[" + std::to_string(i) + "]", 1, limits.max_points));
      total *= n.back();
      if (total > limits.max_points) in.fail("sample.grid.counts", in.literal(field("counts")), "gives more than " + std::to_string(limits.max_points) + " points");
      if (!(lower[static_cast<std::size_t>(i)] <= upper[static_cast<std::size_t>(i)]))
        in.fail("sample.grid.upper[" + std::to_string(i) + "]", rational_string(upper[static_cast<std::size_t>(i)]), "is below lower");
    }
    // lower + k (upper − lower)/(n − 1) per axis (n = 1: lower), the first axis slowest.
    for (long flat = 0; flat < total; ++flat) {
      std::vector<Rational> x(static_cast<std::size_t>(s.d));
      long rest = flat;
      for (int i = s.d; i-- > 0;) {
        const long k = rest % n[static_cast<std::size_t>(i)];
        rest /= n[static_cast<std::size_t>(i)];
        const auto u = static_cast<std::size_t>(i);
        x[u] = n[u] == 1 ? lower[u] : lower[u] + (upper[u] - lower[u]) * Rational(k, n[u] - 1);
      }
      const std::string text = cloud_point_text(x);
      s.points.push_back({std::move(x), text});
    }
  }
  if (s.points.size() > static_cast<std::size_t>(limits.max_points))
    in.fail("sample", std::to_string(s.points.size()) + " points", "more than the limit of " + std::to_string(limits.max_points));
}

}  // namespace

std::string cloud_point_text(const std::vector<Rational>& x) {
  std::string s = "(";
  for (std::size_t i = 0; i < x.size(); ++i) s += (i ? ", " : "") + rational_string(x[i]);
  return s + ")";
}

bool is_cloud_scene(const std::string& text, const std::string& origin) {
  return parse_toml(text, origin).contains("cloud");
}

CloudSpec parse_cloud_scene(const std::string& text, const std::string& origin) {
  const toml::table root = parse_toml(text, origin);
  const Reader in(root, text, origin);
  in.allow({{"description", {}},
            {"cloud", {"dimension", "positions", "positions_csv", "dilation", "window", "form"}},
            {"window", {"support", "one_sided", "exponents", "ends", "pieces", "shape", "decay", "shifted"}},
            {"enrichment", {"consistency", "mode"}},
            {"sample", {"points", "points_csv", "grid", "derivatives", "diffuse"}}});
  const SceneLimits limits;
  CloudSpec s;
  s.path = origin;
  read_cloud(in, limits, s);
  if (const auto mode = in.string("enrichment", "mode"); mode && *mode != "mls")
    in.fail("enrichment.mode", "\"" + *mode + "\"", "a point cloud is plain MLS (\"mls\"): the FE enrichment is 1D");
  s.m = static_cast<int>(in.integer(in.require("enrichment", "consistency"), "enrichment.consistency", 0, max_cloud_consistency));
  read_cloud_sample(in, limits, s);
  return s;
}

CloudSpec read_cloud_scene(const std::string& path) { return parse_cloud_scene(read_scene_text(path), path); }

void check_cloud_engine(const CloudSpec& cloud, const EngineSpec& engine, const std::string& field) {
  if (engine.exact() && !cloud.window.is_rational())
    throw BadInput(field, engine.name(),
                   "the " + cloud.window.name() + " window of " + cloud.path + " is not rational, so the exact engine cannot evaluate it");
}

CloudSamplePoint parse_cloud_point(const CloudSpec& cloud, const std::string& text, const std::string& field) {
  std::vector<Rational> x;
  std::stringstream cells(text);
  for (std::string cell; std::getline(cells, cell, ',');) {
    const auto q = parse_rational(cell);
    if (!q) throw BadInput(field, text, "coordinate \"" + cell + "\" is not an exact number (n, n/d or d.ddd[e±x])");
    x.push_back(*q);
  }
  if (static_cast<int>(x.size()) != cloud.d)
    throw BadInput(field, text, "has " + std::to_string(x.size()) + " coordinates, the cloud's dimension is " + std::to_string(cloud.d));
  const std::string shown = cloud_point_text(x);
  return {std::move(x), shown};
}

}  // namespace enrich
