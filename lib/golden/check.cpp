#include "golden/check.hpp"

#include "arith/engine_dispatch.hpp"
#include "core/diffuse_operators.hpp"
#include "core/evaluation_convert.hpp"
#include "golden/cloud_entries.hpp"
#include "golden/entries.hpp"
#include "golden/sha256.hpp"
#include "golden/ulps.hpp"
#include "scene/cloud_scene.hpp"
#include "scene/rounded_scene.hpp"
#include "scene/scene.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <filesystem>
#include <iomanip>
#include <map>
#include <sstream>

namespace enrich::golden {

long Outcome::exceeded() const {
  return std::count_if(values.begin(), values.end(), [](const Comparison& c) { return c.exceeded(); });
}

long Outcome::compared() const {
  return std::count_if(values.begin(), values.end(), [](const Comparison& c) { return c.provided; });
}

namespace {

namespace fs = std::filesystem;

// The recorded scene path, from the working directory, else from the golden
// file's directory and its ancestors (a catalogue checked from elsewhere).
std::string locate_scene(const GoldenFile& g, const std::string& golden_path) {
  if (fs::exists(g.scene)) return g.scene;
  for (fs::path dir = fs::absolute(golden_path).parent_path(); !dir.empty(); dir = dir.parent_path()) {
    if (fs::exists(dir / g.scene)) return (dir / g.scene).string();
    if (dir == dir.root_path()) break;
  }
  throw BadInput(golden_path + ": provenance.scene", g.scene, "scene file not found (run from the repository root)");
}

// The scene's path and bytes, which must still have the recorded SHA-256.
std::pair<std::string, std::string> scene_bytes(const GoldenFile& g, const std::string& golden_path) {
  const std::string path = locate_scene(g, golden_path);
  const std::string bytes = read_bytes(path);
  const std::string sha = sha256_hex(bytes);
  if (sha != g.scene_sha256)
    throw BadInput(golden_path + ": provenance.scene_sha256", g.scene_sha256,
                   "the scene " + path + " has changed since the golden file was made (its SHA-256 is now " + sha +
                       "); regenerate with: " + g.generator);
  return {path, bytes};
}

SceneSpec load_scene(const GoldenFile& g, const std::string& golden_path) {
  const auto [path, bytes] = scene_bytes(g, golden_path);
  SceneSpec scene = parse_scene(bytes, path);
  if (scene.points.size() != g.points.size())
    throw BadInput(golden_path + ": points", std::to_string(g.points.size()),
                   "the scene has " + std::to_string(scene.points.size()) + " sample points");
  for (std::size_t i = 0; i < scene.points.size(); ++i)
    if (scene.points[i].x != g.points[i].x)
      throw BadInput(golden_path + ": points[" + std::to_string(i) + "].x", rational_string(g.points[i].x),
                     "the scene's point is " + rational_string(scene.points[i].x));
  return scene;
}

// A point cloud's file (problem.dimension) and its scene, held to the
// recorded digest, points and particles (a positions CSV that changed).
bool is_cloud_golden(const GoldenFile& g) { return g.problem.contains("dimension"); }

CloudSpec load_cloud_scene(const GoldenFile& g, const std::string& golden_path) {
  const auto [path, bytes] = scene_bytes(g, golden_path);
  CloudSpec spec = parse_cloud_scene(bytes, path);
  if (spec.points.size() != g.points.size())
    throw BadInput(golden_path + ": points", std::to_string(g.points.size()),
                   "the scene has " + std::to_string(spec.points.size()) + " sample points");
  for (std::size_t i = 0; i < spec.points.size(); ++i)
    if (spec.points[i].x != g.points[i].coords)
      throw BadInput(golden_path + ": points[" + std::to_string(i) + "].x", point_text(g.points[i]),
                     "the scene's point is " + spec.points[i].text);
  const auto& recorded = g.problem.at("particles");
  bool same = recorded.size() == static_cast<std::size_t>(spec.size());
  for (int j = 0; same && j < spec.size(); ++j)
    for (int i = 0; same && i < spec.d; ++i)
      same = parse_rational(recorded[static_cast<std::size_t>(j)][static_cast<std::size_t>(i)].get<std::string>()) ==
             spec.particles[static_cast<std::size_t>(j * spec.d + i)];
  if (!same)
    throw BadInput(golden_path + ": problem.particles", std::to_string(recorded.size()) + " particles",
                   "the scene's particles differ (a positions CSV changed?); regenerate with: " + g.generator);
  return spec;
}

// The file's own consistency: its double column is the correctly rounded
// exact value (so a hand-edited value is noticed even where it is not compared).
void check_doubles(const GoldenFile& g, Outcome& out) {
  for (const auto& pt : g.points)
    for (const auto& v : pt.values)
      if (v.rounded != round_to_double(v.exact))
        out.problems.push_back("x=" + point_text(pt) + " " + v.quantity + " " + indices_text(v.indices) +
                               ": double " + double_text(v.rounded) + " is not the correctly rounded exact value " +
                               rational_string(v.exact) + " (" + double_text(round_to_double(v.exact)) + ")");
}

template <class S>
bool representable(const Rational& q) {
  return ScalarTraits<S>::to_rational(ScalarTraits<S>::from_rational(q)) == q;
}

using Key = std::pair<std::string, std::vector<int>>;

// What an engine recomputed at one golden point: its values with their
// allowances, and, when the engine cannot hold the inputs exactly, the exact
// values at the rounded inputs.
struct Recomputed {
  std::map<Key, Entry<Rational>> entries;
  std::optional<std::map<Key, Rational>> shifted;
};

// The entries (values and allowances) of scalar S at every golden point.
// Inputs that S cannot hold exactly (x = 1/3, a node at 1/10) move the exact
// value itself; that shift, |y(rounded inputs) − y|, is computed exactly by
// evaluating the rounded scene in rationals and added to the allowance.
template <class S>
std::vector<Recomputed> recompute(const SceneSpec& scene, Outcome& out) {
  const Problem<S> pb = instantiate<S>(scene);
  const Problem<Rational> exact_pb = instantiate<Rational>(scene);
  bool exact_inputs = std::all_of(scene.points.begin(), scene.points.end(),
                                  [](const SamplePoint& p) { return representable<S>(p.x); });
  for (int i = 0; i < pb.mesh.node_count(); ++i)
    exact_inputs = exact_inputs && ScalarTraits<S>::to_rational(pb.mesh.node(i)) == exact_pb.mesh.node(i);
  for (int j = 0; j < pb.particles.count(); ++j)
    exact_inputs = exact_inputs && ScalarTraits<S>::to_rational(pb.particles.position(j)) == exact_pb.particles.position(j);
  exact_inputs = exact_inputs && ScalarTraits<S>::to_rational(pb.particles.rho()) == scene.rho;
  for (std::size_t j = 0; j < scene.dilations.size(); ++j)
    exact_inputs = exact_inputs && ScalarTraits<S>::to_rational(pb.particles.dilation(static_cast<int>(j))) == scene.dilations[j];
  if (scene.per_target())
    exact_inputs = exact_inputs && ScalarTraits<S>::to_rational(pb.particles.target()->factor) == scene.target_factor;

  std::optional<Problem<Rational>> rounded_pb;
  if (!exact_inputs && !scene.window.is_rational())
    throw BadInput(scene.path + ": particles", "(inputs not representable in " + ScalarTraits<S>::name() + ")",
                   "a golden file of the " + scene.window.name() + " window is checked where the engine holds its "
                   "inputs exactly (the input shift is computed in rationals, which that window is not)");
  if (!exact_inputs) {
    rounded_pb = instantiate<Rational>(rounded_scene(scene, pb));
    for (int i = 0; i < pb.mesh.node_count(); ++i)
      if (ScalarTraits<S>::to_rational(pb.mesh.node(i)) != rounded_pb->mesh.node(i))
        throw BadInput(scene.path + ": mesh", "node " + std::to_string(i),
                       "an interior FE node is not representable in " + ScalarTraits<S>::name() +
                           " after rounding the vertices, and the allowances do not cover that (use element "
                           "lengths whose p-th parts are binary fractions)");
    out.notes.push_back("inputs not exactly representable in " + ScalarTraits<S>::name() +
                        ": each allowance includes the exact effect of rounding them");
  }
  std::vector<Recomputed> result;
  const auto flags = is_exact_v<S> ? core::update_default : core::update_default | core::update_inverse;
  Evaluator<S> point(pb, scene.K, flags);
  core::DiffuseOperators<S> operators(pb, scene.diffuse, flags);
  std::optional<core::DiffuseOperators<Rational>> rounded_operators;
  if (rounded_pb) rounded_operators.emplace(*rounded_pb, scene.diffuse);
  for (const auto& sp : scene.points) {
    const S x = ScalarTraits<S>::from_rational(sp.x);
    const auto& ev = point.reinit(x, sp.text);
    require_finite(ev, ScalarTraits<S>::name(), sp.text);
    std::vector<Entry<S>> entries;
    const auto& ops = operators.reinit(x, sp.text);
    std::vector<PointAllowances<S>> ops_al;
    if constexpr (!is_exact_v<S>)
      for (int k = 0; k < operators.orders(); ++k) ops_al.push_back(point_allowances(operators.order(k).problem(), operators.order(k)));
    if constexpr (is_exact_v<S>) {
      entries = point_entries<S>(pb, ev, nullptr);
      for (auto& e : diffuse_entries<S>(ops, nullptr)) entries.push_back(std::move(e));
    } else {
      const auto al = point_allowances(point.problem(), point);
      entries = point_entries<S>(pb, ev, &al);
      for (auto& e : diffuse_entries<S>(ops, &ops_al)) entries.push_back(std::move(e));
    }
    Recomputed rc;
    for (const auto& e : entries)
      rc.entries[{e.quantity, e.indices}] = {e.quantity, e.indices, ScalarTraits<S>::to_rational(e.value),
                                             ScalarTraits<S>::to_rational(e.allowance),
                                             ScalarTraits<S>::to_rational(e.scale)};
    if (rounded_pb) {
      const Rational xr = ScalarTraits<S>::to_rational(x);
      const auto rev = evaluate(*rounded_pb, xr, scene.K, sp.text);
      rc.shifted.emplace();
      for (const auto& e : point_entries<Rational>(*rounded_pb, rev, nullptr)) (*rc.shifted)[{e.quantity, e.indices}] = e.value;
      for (const auto& e : diffuse_entries<Rational>(rounded_operators->reinit(xr, sp.text), nullptr))
        (*rc.shifted)[{e.quantity, e.indices}] = e.value;
    }
    result.push_back(std::move(rc));
  }
  return result;
}

// The same for a point cloud: the entries of cloud_entries.hpp with the
// allowances of cloud_allowance.hpp. A point the engine refuses (M(x)
// numerically singular in S) has no entries and is a problem.
template <class S>
std::vector<Recomputed> recompute_cloud(const CloudSpec& spec, Outcome& out) {
  const Cloud<S> cloud = instantiate_cloud<S>(spec);
  bool exact_inputs = representable<S>(spec.rho);
  for (const auto& q : spec.particles) exact_inputs = exact_inputs && representable<S>(q);
  for (const auto& p : spec.points)
    for (const auto& q : p.x) exact_inputs = exact_inputs && representable<S>(q);
  if (!exact_inputs && !spec.window.is_rational())
    throw BadInput(spec.path + ": particles", "(inputs not representable in " + ScalarTraits<S>::name() + ")",
                   "a golden file of the " + spec.window.name() + " window is checked where the engine holds its "
                   "inputs exactly (the input shift is computed in rationals, which that window is not)");
  // Inputs S cannot hold: the exact values at the rounded inputs, whose
  // distance from the golden ones joins every allowance.
  auto rounded = [](const Rational& q) { return ScalarTraits<S>::to_rational(ScalarTraits<S>::from_rational(q)); };
  std::optional<Cloud<Rational>> rounded_cloud;
  if (!exact_inputs) {
    rounded_cloud.emplace(instantiate_cloud<Rational>(spec));
    rounded_cloud->rho = rounded(spec.rho);
    for (auto& q : rounded_cloud->points) q = rounded(q);
    out.notes.push_back("inputs not exactly representable in " + ScalarTraits<S>::name() +
                        ": each allowance includes the exact effect of rounding them");
  }
  std::optional<CloudEvaluator<Rational>> rounded_ev;
  if (rounded_cloud) rounded_ev.emplace(*rounded_cloud, spec.K, spec.diffuse);
  CloudEvaluator<S> ev(cloud, spec.K, spec.diffuse);
  std::vector<Recomputed> result;
  for (const auto& sp : spec.points) {
    std::vector<S> x;
    for (const auto& c : sp.x) x.push_back(ScalarTraits<S>::from_rational(c));
    Recomputed rc;
    if (!ev.reinit(x.data())) {
      out.problems.push_back("x=" + sp.text + ": M(x) is numerically singular in " + ScalarTraits<S>::name() +
                             " (rcond <= L eps): the point is not evaluated");
      result.push_back(std::move(rc));
      continue;
    }
    std::vector<Entry<S>> entries;
    if constexpr (is_exact_v<S>) {
      entries = cloud_point_entries<S>(ev, spec.diffuse, nullptr);
    } else {
      const auto al = cloud_allowances(ev, spec.diffuse);
      entries = cloud_point_entries<S>(ev, spec.diffuse, &al);
    }
    for (const auto& e : entries)
      rc.entries[{e.quantity, e.indices}] = {e.quantity, e.indices, ScalarTraits<S>::to_rational(e.value),
                                             ScalarTraits<S>::to_rational(e.allowance),
                                             ScalarTraits<S>::to_rational(e.scale)};
    if (rounded_ev) {
      std::vector<Rational> xr;
      for (const auto& c : x) xr.push_back(ScalarTraits<S>::to_rational(c));
      rc.shifted.emplace();
      if (!rounded_ev->reinit(xr.data()))
        out.problems.push_back("x=" + sp.text + ": M(x) is singular at the inputs rounded to " + ScalarTraits<S>::name());
      else
        for (const auto& e : cloud_point_entries<Rational>(*rounded_ev, spec.diffuse, nullptr))
          (*rc.shifted)[{e.quantity, e.indices}] = e.value;
    }
    result.push_back(std::move(rc));
  }
  return result;
}

// Golden value v at point x against the recomputed entry: the allowance
// (plus the exact input shift) and the computed value. A value the engine
// does not produce (a particle outside its I_x^ρ) is computed as 0 with the
// allowance 0: then only an exact 0 passes.
//
// A point cloud's floating support test may leave out a particle that lies
// on the support's edge (the exact value is then 0, and so is the engine's):
// with `missing_is_zero` that is no problem when the golden value is 0.
Comparison compare_value(const GoldenPoint& pt, const GoldenValue& v, const Recomputed& rc, const Rational& reference_error,
                         Outcome& out, bool missing_is_zero = false) {
  Comparison c{point_text(pt), v.quantity, indices_text(v.indices), v.exact, Rational(0), Rational(0), Rational(0)};
  const Key key{v.quantity, v.indices};
  auto it = rc.entries.find(key);
  if (it == rc.entries.end()) {
    if (!(missing_is_zero && v.exact == 0))
      out.problems.push_back("x=" + c.x + " " + c.quantity + " " + c.indices + ": not computed by the engine");
    c.computed = Rational(0);
  } else {
    c.computed = it->second.value;
    c.allowance = it->second.allowance;
    c.scale = it->second.scale;
  }
  if (rc.shifted) {
    auto s = rc.shifted->find(key);
    const Rational shifted = s == rc.shifted->end() ? Rational(0) : s->second;
    c.allowance += abs(Rational(shifted - v.exact));
  }
  c.allowance += reference_error * (1 + abs(v.exact));  // an MPFR reference value's own error (0 when exact)
  return c;
}

// The bound on |file value − true value| relative to 1 + |value| of a file
// of MPFR reference values (problem.reference.error); 0 for exact values.
Rational reference_error(const GoldenFile& g) {
  return g.problem.contains("reference") ? *parse_rational(g.problem["reference"]["error"].get<std::string>()) : Rational(0);
}

}  // namespace

bool holds_exact_values(const std::string& golden_path) { return !read_golden(golden_path).problem.contains("reference"); }

namespace {

// The values of a point cloud's file at one point against the engine's, and
// the engine's values the file lacks, whose exact value is 0 (a particle on
// the support's edge that the floating test took).
void compare_cloud_point(const GoldenPoint& pt, const Recomputed& rc, const Rational& ref_error, Outcome& out) {
  std::map<Key, bool> in_file;
  for (const auto& v : pt.values) {
    out.values.push_back(compare_value(pt, v, rc, ref_error, out, true));
    in_file[{v.quantity, v.indices}] = true;
  }
  for (const auto& [key, e] : rc.entries) {
    if (in_file.count(key)) continue;
    Rational allowance = e.allowance;
    if (rc.shifted) {
      auto s = rc.shifted->find(key);
      if (s != rc.shifted->end()) allowance += abs(s->second);
    }
    out.values.push_back({point_text(pt), e.quantity, indices_text(e.indices), Rational(0), e.value, allowance, e.scale});
  }
}

Outcome new_outcome(const GoldenFile& g, const std::string& golden_path, const std::string& engine) {
  Outcome out;
  out.golden = golden_path;
  out.engine = engine;
  out.points = static_cast<long>(g.points.size());
  check_doubles(g, out);
  return out;
}

}  // namespace

Outcome check_golden(const std::string& golden_path, const EngineSpec& engine) {
  const GoldenFile g = read_golden(golden_path);
  const Rational ref_error = reference_error(g);
  Outcome out = new_outcome(g, golden_path, engine.name());
  if (is_cloud_golden(g)) {
    const CloudSpec spec = load_cloud_scene(g, golden_path);
    check_cloud_engine(spec, engine, "--engine");
    std::vector<Recomputed> rc;
    with_engine(engine, [&](auto tag) {
      using S = typename decltype(tag)::type;
      out.bits = ScalarTraits<S>::bits();
      rc = recompute_cloud<S>(spec, out);
    });
    for (std::size_t p = 0; p < g.points.size(); ++p) compare_cloud_point(g.points[p], rc[p], ref_error, out);
    return out;
  }
  const SceneSpec scene = load_scene(g, golden_path);
  check_engine_allowed(scene, engine);
  std::vector<Recomputed> rc;
  with_engine(engine, [&](auto tag) {
    using S = typename decltype(tag)::type;
    out.bits = ScalarTraits<S>::bits();
    rc = recompute<S>(scene, out);
  });
  for (std::size_t p = 0; p < g.points.size(); ++p) {
    std::size_t matched = 0;
    for (const auto& v : g.points[p].values) {
      out.values.push_back(compare_value(g.points[p], v, rc[p], ref_error, out));
      ++matched;
    }
    if (matched != rc[p].entries.size())
      out.problems.push_back("x=" + point_text(g.points[p]) + ": the golden file has " + std::to_string(matched) +
                             " values, the engine computes " + std::to_string(rc[p].entries.size()));
  }
  return out;
}

Outcome compare_golden(const std::string& golden_path, const std::string& csv_path) {
  const GoldenFile g = read_golden(golden_path);
  const bool cloud = is_cloud_golden(g);
  const auto rows = read_csv(csv_path);
  Outcome out = new_outcome(g, golden_path, csv_path);
  out.bits = 53;
  const auto rc = cloud ? recompute_cloud<double>(load_cloud_scene(g, golden_path), out)
                        : recompute<double>(load_scene(g, golden_path), out);
  const Rational ref_error = reference_error(g);

  // Their x matches a golden x when it is the same rational or reads back as
  // the same double (a code that prints x with 17 digits), coordinate by
  // coordinate for a point cloud ("x;y").
  auto same = [](const Rational& a, const Rational& b) { return a == b || round_to_double(a) == round_to_double(b); };
  std::map<std::pair<std::size_t, Key>, std::pair<std::string, long>> theirs;
  long other_scenes = 0, unmatched = 0;
  for (const auto& row : rows) {
    if (row.scene != g.name) {
      ++other_scenes;
      continue;
    }
    std::vector<Rational> x;
    std::istringstream xs(row.x);
    for (std::string part; std::getline(xs, part, ';');) {
      const auto q = parse_rational(part);
      if (!q) throw BadInput(csv_path + ":" + std::to_string(row.line) + ": x", row.x, cloud ? "not numbers joined by ';'" : "not a number");
      x.push_back(*q);
    }
    std::optional<std::size_t> point;
    for (std::size_t p = 0; p < g.points.size() && !point; ++p) {
      const auto& pt = g.points[p];
      bool match = cloud ? x.size() == pt.coords.size() : x.size() == 1 && same(pt.x, x[0]);
      for (std::size_t i = 0; cloud && match && i < x.size(); ++i) match = same(pt.coords[i], x[i]);
      if (match) point = p;
    }
    std::vector<int> idx;
    std::istringstream is(row.indices);
    for (std::string part; std::getline(is, part, ';');) {
      try {
        idx.push_back(std::stoi(part));
      } catch (const std::exception&) {
        throw BadInput(csv_path + ":" + std::to_string(row.line) + ": indices", row.indices, "not integers joined by ';'");
      }
    }
    if (!point) {
      ++unmatched;
      continue;
    }
    theirs[{*point, {row.quantity, idx}}] = {row.value, row.line};
  }
  long provided = 0;
  for (std::size_t p = 0; p < g.points.size(); ++p)
    for (const auto& v : g.points[p].values) {
      Comparison c = compare_value(g.points[p], v, rc[p], ref_error, out, cloud);
      auto it = theirs.find({p, {v.quantity, v.indices}});
      c.provided = it != theirs.end();
      if (c.provided) {
        ++provided;
        const auto q = parse_rational(it->second.first);
        if (!q) {
          out.problems.push_back(csv_path + ":" + std::to_string(it->second.second) + ": x=" + c.x + " " + c.quantity +
                                 " " + c.indices + ": value " + it->second.first + " is not a finite number");
          c.provided = false;
        } else {
          c.computed = exact_rational(round_to_double(*q));  // the double their code printed
        }
        theirs.erase(it);
      }
      out.values.push_back(std::move(c));
    }
  unmatched += static_cast<long>(theirs.size());
  out.notes.push_back(std::to_string(provided) + " of the golden values compared; " +
                      std::to_string(out.values.size() - static_cast<std::size_t>(provided)) + " not in " + csv_path +
                      "; " + std::to_string(unmatched) + " row(s) of " + g.name + " match no golden value; " +
                      std::to_string(other_scenes) + " row(s) of other scenes ignored");
  out.notes.push_back(std::string("allowances: those of this tool's double engine at the same points (") +
                      (cloud ? "cloud_allowance.hpp)" : "allowance.hpp)"));
  if (provided == 0) out.problems.push_back("no value of " + csv_path + " matches a golden value of " + g.name);
  return out;
}

namespace {

std::string fmt(double v) {
  if (std::isinf(v)) return "inf";
  std::ostringstream os;
  os << std::setprecision(3) << v;
  return os.str();
}

}  // namespace

std::vector<QuantitySummary> summarise(const Outcome& out) {
  std::vector<QuantitySummary> rows;
  for (const auto& q : quantity_names()) {
    QuantitySummary row;
    row.quantity = q;
    std::vector<double> ulps;
    for (const auto& c : out.values) {
      if (c.quantity != q || !c.provided) continue;
      const Rational err = abs(Rational(c.computed - c.exact));
      const double u = out.bits ? error_ulps(err, c.exact, c.scale, out.bits) : (err == 0 ? 0.0 : INFINITY);
      ulps.push_back(u);
      if (c.exact == 0) ++row.zeros;
      if (c.exceeded()) ++row.exceeded;
      const double ratio = c.allowance > 0 ? to_double(Rational(err / c.allowance)) : (err == 0 ? 0.0 : INFINITY);
      row.max_error_over_allowance = std::max(row.max_error_over_allowance, ratio);
      if (u > row.max_ulps || ulps.size() == 1) {
        row.max_ulps = u;
        row.worst_x = c.x;
        row.worst_indices = c.indices;
        row.worst_allowance_ulps = out.bits ? error_ulps(c.allowance, c.exact, c.scale, out.bits) : 0.0;
      }
    }
    if (ulps.empty()) continue;
    row.values = static_cast<long>(ulps.size());
    std::sort(ulps.begin(), ulps.end());
    row.median_ulps = ulps.size() % 2 ? ulps[ulps.size() / 2] : (ulps[ulps.size() / 2 - 1] + ulps[ulps.size() / 2]) / 2;
    rows.push_back(row);
  }
  return rows;
}

void print_outcome(std::ostream& os, const Outcome& out) {
  os << "golden " << out.golden << ": " << (out.bits ? "" : "engine ") << out.engine;
  if (out.bits) os << " (ulps at " << out.bits << " bits)";
  os << ", " << out.points << " point(s)\n";
  os << "  " << std::left << std::setw(8) << "quantity" << std::right << std::setw(7) << "values" << std::setw(7)
     << "zeros" << std::setw(11) << "max ulps" << std::setw(9) << "median" << "  " << std::left << std::setw(26)
     << "worst point" << std::right << std::setw(12) << "allow ulps" << std::setw(11) << "err/allow" << std::setw(9)
     << "exceed" << "\n";
  for (const auto& r : summarise(out))
    os << "  " << std::left << std::setw(8) << r.quantity << std::right << std::setw(7) << r.values << std::setw(7)
       << r.zeros << std::setw(11) << fmt(r.max_ulps) << std::setw(9) << fmt(r.median_ulps) << "  " << std::left
       << std::setw(26) << "x=" + r.worst_x + " " + r.worst_indices << std::right << std::setw(12)
       << (out.bits ? fmt(r.worst_allowance_ulps) : "0") << std::setw(11)
       << (out.bits ? fmt(r.max_error_over_allowance) : "-") << std::setw(9) << r.exceeded << "\n";
  long shown = 0;
  for (const auto& c : out.values) {
    if (!c.exceeded()) continue;
    if (++shown > 20) continue;
    const Rational err = abs(Rational(c.computed - c.exact));
    os << "  EXCEEDED x=" << c.x << " " << c.quantity << " " << c.indices << ": computed "
       << double_text(round_to_double(c.computed)) << ", exact " << rational_string(c.exact) << " ("
       << double_text(round_to_double(c.exact)) << "), error ";
    if (out.bits)
      os << fmt(error_ulps(err, c.exact, c.scale, out.bits)) << " ulps > allowance "
         << fmt(error_ulps(c.allowance, c.exact, c.scale, out.bits)) << " ulps\n";
    else
      os << double_text(round_to_double(err)) << " (exact engine: must be 0)\n";
  }
  if (shown > 20) os << "  ... and " << shown - 20 << " more value(s) over their allowance\n";
  for (const auto& p : out.problems) os << "  PROBLEM " << p << "\n";
  for (const auto& n : out.notes) os << "  note: " << n << "\n";
  os << "  result: " << (out.failed() ? "FAIL" : "pass") << " (" << out.compared() << " values compared, "
     << out.exceeded() << " over their allowance, " << out.problems.size() << " problem(s))\n";
}

nlohmann::json outcome_json(const Outcome& out) {
  // JSON has no infinity: an unbounded ratio (a non-zero error against a zero
  // allowance, or any error in the exact engine) is written as null.
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json quantities = nlohmann::json::array();
  for (const auto& r : summarise(out))
    quantities.push_back({{"quantity", r.quantity}, {"values", r.values}, {"zeros", r.zeros},
                          {"max_ulps", number(r.max_ulps)}, {"median_ulps", number(r.median_ulps)},
                          {"worst_x", r.worst_x}, {"worst_indices", r.worst_indices},
                          {"worst_allowance_ulps", number(r.worst_allowance_ulps)},
                          {"max_error_over_allowance", number(r.max_error_over_allowance)},
                          {"exceeded", r.exceeded}});
  nlohmann::json exceeded = nlohmann::json::array();
  for (const auto& c : out.values)
    if (c.exceeded())
      exceeded.push_back({{"x", c.x}, {"quantity", c.quantity}, {"indices", c.indices},
                          {"computed", rational_string(c.computed)}, {"exact", rational_string(c.exact)},
                          {"allowance", rational_string(c.allowance)}});
  return {{"golden", out.golden},       {"engine", out.engine},
          {"bits", out.bits},           {"points", out.points},
          {"compared", out.compared()}, {"result", out.failed() ? "fail" : "pass"},
          {"quantities", quantities},   {"exceeded", exceeded},
          {"problems", out.problems},   {"notes", out.notes}};
}

}  // namespace enrich::golden
