// The Python module `enrich` (issue 15): the library's scene reader, its
// one-point evaluation (every object of Section 2) and the commands' batch
// sweep, and the checks, audit, convergence study and golden comparison with
// their results as Python objects (the content of the commands' JSON reports).
//
// Values keep their engine's type: double as numpy float64 arrays, long
// double as numpy longdouble, exact rationals as fractions.Fraction, MPFR as
// decimal strings with enough digits to recover the binary value (the
// Python side, enrich/__init__.py, turns them into mpmath.mpf on request).
// Bad input raises ValueError with the text of the command's exit-2 line
// (after "enrich: bad input: "); a non-finite value of a floating engine
// raises ArithmeticError. Long computations release the GIL.
#include "arith/engine_dispatch.hpp"
#include "audit/audit_report.hpp"
#include "audit/cloud_audit.hpp"
#include "audit/scene_audit.hpp"
#include "checks/runner.hpp"
#include "converge/settings.hpp"
#include "converge/sweep.hpp"
#include "converge/sweep_report.hpp"
#include "core/cloud_sweep.hpp"
#include "core/evaluator.hpp"
#include "core/evaluation_convert.hpp"
#include "core/lemmas.hpp"
#include "core/diffuse_operators.hpp"
#include "core/sweep_points.hpp"
#include "eval/cloud_json.hpp"
#include "golden/check.hpp"
#include "golden/generate.hpp"
#include "golden/golden_file.hpp"
#include "output/version.hpp"
#include "scene/scene.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <toml++/toml.h>

#include <sstream>

namespace py = pybind11;

namespace enrich::python {

namespace {

/// fractions.Fraction (looked up per call: a static py::object would be
/// destroyed after the interpreter, without the GIL).
py::object fraction_type() { return py::module_::import("fractions").attr("Fraction"); }

// ---- scenes ------------------------------------------------------------------

/// A scene as read (SceneSpec) with its TOML text, so that the commands that
/// read their own tables from it ([converge]) see what the user gave.
struct Scene {
  SceneSpec spec;
  std::string text, origin;
};

/// singular_ok: M(x) may be singular somewhere (Remark 2.3), as `enrich
/// audit` reads scenes to find and explain the singular points.
Scene scene_from_text(const std::string& text, const std::string& origin, bool singular_ok) {
  SceneOptions options;
  options.gram_everywhere = !singular_ok;
  return Scene{parse_scene(text, origin, options), text, origin};
}

/// A Python value as a TOML node: dict → table, list/tuple → array, bool,
/// int, float, str (fractions.Fraction → its "n/d" string, which the scene
/// reader takes exactly). Anything else is bad input naming the key.
toml::table to_table(const py::dict& d, const std::string& where);

void append(toml::array& out, const py::handle& v, const std::string& where);

template <class Put>
void put_value(const py::handle& v, const std::string& where, Put&& put) {
  const py::object fraction = fraction_type();
  if (py::isinstance<py::bool_>(v)) {
    put(toml::value<bool>(v.cast<bool>()));
  } else if (py::isinstance<py::int_>(v)) {
    put(toml::value<int64_t>(v.cast<int64_t>()));
  } else if (py::isinstance<py::float_>(v)) {
    put(toml::value<double>(v.cast<double>()));
  } else if (py::isinstance<py::str>(v)) {
    put(toml::value<std::string>(v.cast<std::string>()));
  } else if (py::isinstance(v, fraction)) {
    put(toml::value<std::string>(py::str(v).cast<std::string>()));
  } else if (py::isinstance<py::dict>(v)) {
    put(to_table(v.cast<py::dict>(), where));
  } else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    toml::array a;
    for (const auto& item : v) append(a, item, where + "[]");
    put(std::move(a));
  } else {
    throw BadInput(where, py::repr(v).cast<std::string>(),
                   "not a TOML value (dict, list, bool, int, float, str or Fraction)");
  }
}

void append(toml::array& out, const py::handle& v, const std::string& where) {
  put_value(v, where, [&](auto&& node) { out.push_back(std::forward<decltype(node)>(node)); });
}

toml::table to_table(const py::dict& d, const std::string& where) {
  toml::table t;
  for (const auto& [k, v] : d) {
    const std::string key = py::str(k).cast<std::string>();
    const std::string name = where.empty() ? key : where + "." + key;
    put_value(v, name, [&](auto&& node) { t.insert_or_assign(key, std::forward<decltype(node)>(node)); });
  }
  return t;
}

Scene scene_from_dict(const py::dict& d, const std::string& origin, bool singular_ok) {
  std::ostringstream text;
  text << to_table(d, "");
  return scene_from_text(text.str(), origin, singular_ok);
}

// ---- values ------------------------------------------------------------------

/// Python values of one scalar: numpy dtypes for hardware floats, Fraction
/// for rationals, decimal strings for MPFR.
template <class S>
struct ToPython {
  static constexpr bool numeric = std::is_floating_point_v<S>;
  static py::object scalar(const S& v) {
    if constexpr (numeric) {
      return py::array_t<S>(std::vector<py::ssize_t>{}, &v).attr("__getitem__")(py::tuple());  // a numpy scalar
    } else if constexpr (std::is_same_v<S, Rational>) {
      return fraction_type()(rational_string(v));
    } else {
      return py::str(ScalarTraits<S>::to_json(v).template get<std::string>());
    }
  }
  /// A rows × cols table (cols = 0: a vector of rows entries): a numpy array
  /// for hardware floats, nested lists otherwise.
  template <class At>
  static py::object table(int rows, int cols, At&& at) {
    if constexpr (numeric) {
      std::vector<py::ssize_t> shape{rows};
      if (cols > 0) shape.push_back(cols);
      py::array_t<S> a(shape);
      S* out = a.mutable_data();
      for (int i = 0; i < rows; ++i)
        for (int j = 0; j < std::max(cols, 1); ++j) *out++ = at(i, j);
      return a;
    } else {
      py::list outer;
      for (int i = 0; i < rows; ++i) {
        if (cols == 0) {
          outer.append(scalar(at(i, 0)));
          continue;
        }
        py::list row;
        for (int j = 0; j < cols; ++j) row.append(scalar(at(i, j)));
        outer.append(row);
      }
      return outer;
    }
  }
};

/// A point given as float, int, str ("n/d", "0.1": exact) or Fraction, as
/// the exact rational the engines round once.
SamplePoint point_of(const SceneSpec& scene, const py::handle& x) {
  std::string text;
  if (py::isinstance<py::float_>(x)) {
    const double v = x.cast<double>();
    if (!std::isfinite(v)) throw BadInput("x", py::repr(x).cast<std::string>(), "not a finite number");
    text = rational_string(exact_rational(v));  // the float's exact binary value
  } else {
    text = py::str(x).cast<std::string>();
  }
  return parse_point(scene, text, "x");
}

py::list index_range(int first, int n) {
  py::list out;
  for (int i = 0; i < n; ++i) out.append(first + i);
  return out;
}

/// Every object of Section 2 at x (evaluate(), evaluator.hpp) as a dict.
template <class S>
py::dict point_dict(const Problem<S>& pb, const PointEvaluation<S>& ev) {
  using P = ToPython<S>;
  const int K = ev.K, m = pb.m, n = static_cast<int>(ev.N.rows());
  py::dict d;
  d["x"] = P::scalar(ev.x);
  d["element"] = ev.fe.element;
  d["particles"] = index_range(ev.first_particle, n);  // the global indices of I_x^ρ
  d["N_rho"] = P::table(n, K + 1, [&](int j, int k) { return ev.N(j, k); });
  d["T"] = P::table(K + 1, m + 1, [&](int k, int a) { return ev.T[static_cast<std::size_t>(k)](a); });
  d["alpha"] = P::table(K + 1, m + 1, [&](int k, int a) { return ev.alpha[static_cast<std::size_t>(k)](a); });
  py::list M;
  for (int k = 0; k <= K; ++k)
    M.append(P::table(m + 1, m + 1, [&](int a, int b) { return ev.gram[static_cast<std::size_t>(k)](a, b); }));
  d["M"] = M;
  d["extended"] = ev.extended;
  if (pb.particles.per_target()) {  // ε(x) and its slopes, as eval's JSON gives them
    const auto at = pb.particles.support_near(ev.x);
    d["support"] = P::scalar(at.distance);
    d["support_slope"] = P::scalar(S(pb.particles.target()->factor * at.slope_right));
    d["support_kink"] = at.kink();
  }
  if (pb.mls()) return d;  // no FE part
  const int nf = static_cast<int>(ev.fe.d.rows());
  d["fe_nodes"] = index_range(ev.fe.first_node, nf);
  d["N_h"] = P::table(nf, K + 1, [&](int l, int k) { return ev.fe.d(l, k); });
  const auto sums = fe_moment_sums(pb.mesh, ev.fe, ev.x, m + 1);  // S_{r,k}, Lemma 3.3
  d["S"] = P::table(m + 2, K + 1, [&](int r, int k) { return sums.value(r, k); });
  return d;
}

/// With diffuse = D ≥ 0 (MLS) the dict also holds "diffuse" (n, D + 1): the
/// diffuse (GMLS) operator coefficients c_j^(k) of the same particles.
py::object evaluate_point(const Scene& scene, const py::handle& x, const std::string& engine_name, int K, int diffuse) {
  const EngineSpec engine = EngineSpec::parse_or_throw("engine", engine_name);
  check_engine_allowed(scene.spec, engine);
  check_derivative_order(scene.spec, K, "derivatives");
  if (diffuse >= 0 && scene.spec.mode != Mode::mls)
    throw BadInput("diffuse", std::to_string(diffuse),
                   "diffuse operator coefficients are those of plain MLS (enrichment.mode = \"mls\")");
  if (diffuse < -1 || diffuse > scene.spec.m)
    throw BadInput("diffuse", std::to_string(diffuse), "outside -1..m = " + std::to_string(scene.spec.m));
  const SamplePoint pt = point_of(scene.spec, x);
  return with_engine(engine, [&](auto tag) -> py::object {
    using S = typename decltype(tag)::type;
    const Problem<S> pb = instantiate<S>(scene.spec);
    PointEvaluation<S> ev;
    std::vector<PointEvaluation<S>> ops;
    {
      py::gil_scoped_release release;
      const S xs = ScalarTraits<S>::from_rational(pt.x);
      ev = evaluate(pb, xs, K, pt.text);
      require_finite(ev, ScalarTraits<S>::name(), pt.text);
      ops = core::DiffuseOperators<S>(pb, diffuse).reinit(xs, pt.text);
    }
    py::dict d = point_dict(pb, ev);
    if (diffuse >= 0)
      d["diffuse"] = ToPython<S>::table(static_cast<int>(ev.N.rows()), diffuse + 1,
                                        [&](int j, int k) { return ops[static_cast<std::size_t>(k)].N(j, 0); });
    return d;
  });
}

/// N_j^ρ(k) and α^(k) at many points in double or long double: the
/// commands' sweep (core/sweep_points.hpp: the batch call, evaluate() where
/// the batch does not certify a point), into numpy arrays
///   first (n,), count (n,), N (n, stride, K + 1), alpha (n, K + 1, m + 1) if asked,
/// N[q, i, k] = d^k N_(first[q] + i)^ρ/dx^k for i < count[q], 0 beyond.
template <class S>
py::dict sweep_arrays(const Scene& scene, py::array_t<double, py::array::c_style | py::array::forcecast> xs, int K,
                      int threads, bool with_alpha) {
  if (xs.ndim() != 1) throw BadInput("x", "(array of " + std::to_string(xs.ndim()) + " dimensions)", "give a 1-D array");
  const Problem<S> pb = instantiate<S>(scene.spec);
  const auto n = static_cast<std::size_t>(xs.shape(0));
  const double* xd = xs.data();
  // Outside [a, b] is bad input. Compared in double against a and b rounded
  // (every x is a double): exactly, by rationals, only at those two values.
  const Rational a = scene.spec.a(), b = scene.spec.b();
  const double da = round_to_double(a), db = round_to_double(b);
  std::vector<S> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double v = xd[i];
    const bool outside = !(v >= da && v <= db) || (v == da && exact_rational(v) < a) || (v == db && exact_rational(v) > b);
    if (outside)
      throw BadInput("x[" + std::to_string(i) + "]", std::isfinite(v) ? rational_string(exact_rational(v)) : "non-finite",
                     "outside the domain [" + rational_string(a) + ", " + rational_string(b) + "]");
    x[i] = static_cast<S>(v);
  }
  const int stride = core::sweep_stride<S>(pb, K, x), m1 = pb.m + 1;
  py::array_t<int> first(static_cast<py::ssize_t>(n)), count(static_cast<py::ssize_t>(n));
  py::array_t<S> N({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(stride), static_cast<py::ssize_t>(K + 1)});
  py::array_t<S> alpha(with_alpha ? std::vector<py::ssize_t>{static_cast<py::ssize_t>(n), K + 1, m1}
                                  : std::vector<py::ssize_t>{0, K + 1, m1});
  int* f = first.mutable_data();
  int* c = count.mutable_data();
  S* Nd = N.mutable_data();
  S* ad = alpha.mutable_data();
  {
    py::gil_scoped_release release;
    core::sweep_points<S>(
        pb, K, std::span<const S>(x), [&](std::size_t i) { return rational_string(exact_rational(xd[i])); },
        [&](int, std::size_t i, const core::PointValues<S>& v) {
          f[i] = v.first_particle();
          c[i] = v.count();
          S* row = Nd + i * static_cast<std::size_t>(stride * (K + 1));
          for (int j = 0; j < v.count(); ++j)
            for (int k = 0; k <= K; ++k) row[j * (K + 1) + k] = v.N(j, k);
          std::fill(row + v.count() * (K + 1), row + stride * (K + 1), S(0));
          if (!with_alpha) return;
          S* al = ad + i * static_cast<std::size_t>((K + 1) * m1);
          for (int k = 0; k <= K; ++k)
            for (int r = 0; r < m1; ++r) al[k * m1 + r] = v.alpha(k, r);
        },
        threads);
  }
  py::dict d;
  d["first"] = first;
  d["count"] = count;
  d["N"] = N;
  if (with_alpha) d["alpha"] = alpha;
  return d;
}

py::dict evaluate_many(const Scene& scene, py::array_t<double, py::array::c_style | py::array::forcecast> xs,
                       const std::string& engine_name, int K, int threads, bool with_alpha) {
  const EngineSpec engine = EngineSpec::parse_or_throw("engine", engine_name);
  check_derivative_order(scene.spec, K, "derivatives");
  if (threads < 1 || threads > 256) throw BadInput("threads", std::to_string(threads), "must be between 1 and 256");
  if (engine.kind == EngineSpec::Kind::double_)
    return sweep_arrays<double>(scene, xs, K, threads, with_alpha);
  if (engine.kind == EngineSpec::Kind::long_double)
    return sweep_arrays<long double>(scene, xs, K, threads, with_alpha);
  throw BadInput("engine", engine.name(),
                 "arrays of points take double or long-double (evaluate one point at a time in exact or MPFR)");
}

/// The C++ sweep alone on the same points, visiting each point's values
/// without storing them: the benchmark's reference for the module's
/// overhead (lib/python/bench_overhead.py). Returns seconds.
double time_sweep(const Scene& scene, py::array_t<double, py::array::c_style | py::array::forcecast> xs, int K) {
  const Problem<double> pb = instantiate<double>(scene.spec);
  const double* xd = xs.data();
  const std::span<const double> x(xd, static_cast<std::size_t>(xs.shape(0)));
  py::gil_scoped_release release;
  double sink = 0;
  const auto start = std::chrono::steady_clock::now();
  core::sweep_points<double>(
      pb, K, x, [](std::size_t) { return std::string("x"); },
      [&](int, std::size_t, const core::PointValues<double>& v) { sink += v.N(0, 0); });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  volatile double keep = sink;  // the visits are not optimised away
  (void)keep;
  return seconds;
}

// ---- the commands' results -----------------------------------------------------

py::object json_to_python(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

py::object run_checks(const Scene& scene, const std::vector<std::string>& engines) {
  SceneSpec spec = scene.spec;
  if (!engines.empty()) {
    spec.engines.clear();
    for (const auto& name : engines) {
      const auto e = EngineSpec::parse_or_throw("engines", name);
      check_engine_allowed(spec, e);
      spec.engines.push_back(e);
    }
  }
  nlohmann::json doc;
  {
    py::gil_scoped_release release;
    doc = run_scene(spec).to_json(spec);
  }
  return json_to_python(doc);
}

py::object run_audit(const Scene& scene, int samples, const std::vector<int>& refine, const std::string& basis,
                     int threads) {
  audit::AuditOptions options;
  if (samples < 1 || samples > SceneLimits{}.max_per_element)
    throw BadInput("samples", std::to_string(samples), "must be between 1 and " + std::to_string(SceneLimits{}.max_per_element));
  options.samples = samples;
  if (threads < 1 || threads > 256) throw BadInput("threads", std::to_string(threads), "must be between 1 and 256");
  options.threads = threads;
  for (int r : refine)
    if (r < 1 || r > 1024) throw BadInput("refine", std::to_string(r), "levels must be between 1 and 1024");
  options.refine = refine;
  const auto b = parse_basis(basis);
  if (!b) throw BadInput("basis", basis, "unknown basis (scaled, global, legendre)");
  options.basis = *b;
  nlohmann::json doc;
  {
    py::gil_scoped_release release;
    doc = audit::to_json(audit::audit_scene(scene.spec, options));
  }
  return json_to_python(doc);
}

py::object run_converge(const Scene& scene, const converge::Overrides& overrides) {
  converge::ConvergeScene cs = converge::parse_converge_scene(scene.text, scene.origin);
  converge::apply_overrides(cs.settings, overrides);
  nlohmann::json doc;
  {
    py::gil_scoped_release release;
    doc = converge::sweep_json(converge::run_sweep(cs.scene, cs.settings, nullptr));
  }
  return json_to_python(doc);
}

py::object golden_compare(const std::string& golden, const std::string& csv) {
  nlohmann::json doc;
  {
    py::gil_scoped_release release;
    doc = golden::outcome_json(golden::compare_golden(golden, csv));
  }
  return json_to_python(doc);
}

// ---- point clouds ([cloud] scenes) ------------------------------------------------

/// `enrich eval` on a point cloud: its JSON as Python objects.
py::object evaluate_cloud(const std::string& path, const std::vector<std::string>& xs, const std::string& engine, int K,
                          int diffuse) {
  const CloudSpec spec = read_cloud_scene(path);
  nlohmann::json doc;
  {
    py::gil_scoped_release release;
    doc = evaluate_cloud_request(spec, xs, engine, K, diffuse);
  }
  return json_to_python(doc);
}

/// N_j and its derivatives at many points of a cloud (core/cloud_sweep.hpp),
/// in double or long double, as numpy arrays in compressed rows:
///   offsets (n + 1,), particles (nnz,): point i's particles are
///   particles[offsets[i]:offsets[i + 1]] (ascending; none where M is singular);
///   N (nnz, slots) in x-units, slot order value, ∂_x_i, ∂²_x_i x_k (i ≤ k);
///   diffuse (nnz, slots) the GMLS coefficients, 0 in the slots above m;
///   singular (n,); with `check`, consistent (n,) (2.5) within its allowance
///   at every slot.
std::string shape_text(const py::array& a) {
  std::string t = "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) t += (k ? ", " : "") + std::to_string(a.shape(k));
  return t + ")";
}

template <class S>
py::dict cloud_sweep_arrays(const CloudSpec& spec, py::array_t<double, py::array::c_style | py::array::forcecast> xs,
                            int K, bool diffuse, bool check, int threads) {
  const int d = spec.d;
  if (xs.ndim() != 2 || xs.shape(1) != d)
    throw BadInput("x", "(an array of shape " + shape_text(xs) + ")", "give an (n, " + std::to_string(d) + ") array");
  const auto n = static_cast<std::size_t>(xs.shape(0));
  const double* xd = xs.data();
  std::vector<S> x(n * static_cast<std::size_t>(d));
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(xd[i]))
      throw BadInput("x[" + std::to_string(i / static_cast<std::size_t>(d)) + "]", "non-finite", "give finite coordinates");
    x[i] = static_cast<S>(xd[i]);
  }
  const Cloud<S> cloud = instantiate_cloud<S>(spec);
  const CloudSearch search = CloudSearch::of(cloud);
  const int slots = derivative_slots(d, K);
  // Each part appends its points' rows as it visits them, noting where each
  // point's rows start; they are placed by point afterwards.
  struct Part {
    std::vector<std::pair<std::size_t, std::size_t>> starts;  ///< (point, its first row here)
    std::vector<int> particles;
    std::vector<S> N, G;
  };
  std::vector<Part> parts(static_cast<std::size_t>(core::sweep_parts(threads, n)));
  std::vector<long> count(n);
  std::vector<char> singular(n), consistent(n, 1);
  {
    py::gil_scoped_release release;
    core::sweep_cloud<S>(
        cloud, search, K, diffuse, std::span<const S>(x),
        [&](int part, std::size_t i, const CloudEvaluator<S>& point, bool evaluated) {
          singular[i] = !evaluated;
          if (!evaluated) return;
          Part& p = parts[static_cast<std::size_t>(part)];
          const int nb = static_cast<int>(point.neighbours().size());
          count[i] = nb;
          p.starts.emplace_back(i, p.particles.size());
          for (int q = 0; q < nb; ++q) {
            p.particles.push_back(point.neighbours()[static_cast<std::size_t>(q)]);
            for (int s = 0; s < slots; ++s) p.N.push_back(point.shape(q, s));
            if (diffuse)
              for (int s = 0; s < slots; ++s) p.G.push_back(slot_order(d, s) <= spec.m ? point.diffuse(q, s) : S(0));
          }
          if (check) consistent[i] = point.consistency().holds;
        },
        threads);
  }
  std::size_t nnz = 0;
  for (const Part& p : parts) nnz += p.particles.size();
  py::array_t<long> offsets(static_cast<py::ssize_t>(n + 1));
  py::array_t<int> particles(static_cast<py::ssize_t>(nnz));
  py::array_t<S> N({static_cast<py::ssize_t>(nnz), static_cast<py::ssize_t>(slots)});
  py::array_t<S> G({static_cast<py::ssize_t>(diffuse ? nnz : 0), static_cast<py::ssize_t>(slots)});
  long* o = offsets.mutable_data();
  o[0] = 0;
  for (std::size_t i = 0; i < n; ++i) o[i + 1] = o[i] + count[i];
  int* pj = particles.mutable_data();
  S* Nd = N.mutable_data();
  S* Gd = G.mutable_data();
  const auto w = static_cast<std::size_t>(slots);
  for (const Part& p : parts)
    for (const auto& [i, start] : p.starts) {
      const auto c = static_cast<std::size_t>(count[i]), at = static_cast<std::size_t>(o[i]);
      std::copy_n(p.particles.begin() + static_cast<std::ptrdiff_t>(start), c, pj + at);
      std::copy_n(p.N.begin() + static_cast<std::ptrdiff_t>(start * w), c * w, Nd + at * w);
      if (diffuse) std::copy_n(p.G.begin() + static_cast<std::ptrdiff_t>(start * w), c * w, Gd + at * w);
    }
  py::array_t<bool> sing(static_cast<py::ssize_t>(n)), cons(static_cast<py::ssize_t>(check ? n : 0));
  std::copy(singular.begin(), singular.end(), sing.mutable_data());
  if (check) std::copy(consistent.begin(), consistent.end(), cons.mutable_data());
  py::list names;
  static const char* const axes[] = {"x", "y", "z"};
  for (int s = 0; s < slots; ++s) {
    const Exponent e = slot_exponent(d, s);
    std::string name = s == 0 ? "N" : "d";
    for (int i = 0; i < d; ++i)
      for (int r = 0; r < e[static_cast<std::size_t>(i)]; ++r) name += axes[i];
    names.append(name);
  }
  py::dict out;
  out["offsets"] = offsets;
  out["particles"] = particles;
  out["N"] = N;
  if (diffuse) out["diffuse"] = G;
  out["singular"] = sing;
  if (check) out["consistent"] = cons;
  out["slots"] = names;
  return out;
}

py::dict cloud_shape_functions(const std::string& path, py::array_t<double, py::array::c_style | py::array::forcecast> xs,
                               const std::string& engine_name, int K_asked, bool diffuse, bool check, int threads) {
  const CloudSpec spec = read_cloud_scene(path);
  const EngineSpec engine = EngineSpec::parse_or_throw("engine", engine_name);
  check_cloud_engine(spec, engine, "engine");
  const int K = cloud_derivatives(spec, K_asked, "derivatives");
  if (threads < 1 || threads > 256) throw BadInput("threads", std::to_string(threads), "must be between 1 and 256");
  if (engine.kind == EngineSpec::Kind::double_) return cloud_sweep_arrays<double>(spec, xs, K, diffuse, check, threads);
  if (engine.kind == EngineSpec::Kind::long_double)
    return cloud_sweep_arrays<long double>(spec, xs, K, diffuse, check, threads);
  throw BadInput("engine", engine.name(),
                 "arrays of points take double or long-double (evaluate_cloud takes points one by one in exact or MPFR)");
}

/// `enrich audit --report` on a point cloud.
py::object audit_cloud(const std::string& path, int threads) {
  if (threads < 1 || threads > 256) throw BadInput("threads", std::to_string(threads), "must be between 1 and 256");
  const CloudSpec spec = read_cloud_scene(path);
  nlohmann::json doc;
  {
    py::gil_scoped_release release;
    doc = audit::to_json(audit::audit_cloud(spec, threads));
  }
  return json_to_python(doc);
}

py::object golden_check(const std::string& golden, const std::string& engine_name) {
  const EngineSpec engine = EngineSpec::parse_or_throw("engine", engine_name);
  nlohmann::json doc;
  {
    py::gil_scoped_release release;
    doc = golden::outcome_json(golden::check_golden(golden, engine));
  }
  return json_to_python(doc);
}

/// `enrich golden generate`: the exact golden pairs of `scenes` written into
/// `out` with the command's overwrite policy (golden::write_golden_files).
py::list golden_generate(const std::vector<std::string>& scenes, const std::string& out, bool update) {
  std::vector<golden::GoldenFile> files;
  {
    py::gil_scoped_release release;
    for (const auto& s : scenes) files.push_back(golden::generate_golden(s, version));
    golden::write_golden_files(files, out, update);
  }
  py::list written;
  for (const auto& g : files) {
    std::size_t n = 0;
    for (const auto& p : g.points) n += p.values.size();
    py::dict d;
    d["json"] = golden::json_path(out, g.name);
    d["csv"] = golden::csv_path(out, g.name);
    d["points"] = g.points.size();
    d["values"] = n;
    written.append(d);
  }
  return written;
}

py::list rationals(const std::vector<Rational>& v) {
  const py::object fraction = fraction_type();
  py::list out;
  for (const auto& q : v) out.append(fraction(rational_string(q)));
  return out;
}

}  // namespace

}  // namespace enrich::python

PYBIND11_MODULE(_enrich, m) {
  using namespace enrich;
  using namespace enrich::python;
  m.doc() = "enrich: FE enriched with mesh-less particle shape functions (the C++ library's Python module)";
  m.attr("__version__") = version;
  // Held for the life of the process (never destroyed after the interpreter).
  static auto* breakdown = new py::exception<NumericalBreakdown>(m, "NumericalBreakdown", PyExc_ArithmeticError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const BadInput& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const NumericalBreakdown& e) {
      (*breakdown)(e.what());
    }
  });

  py::class_<Scene>(m, "Scene", "a scene as the reader validated it (data/README.md lists every field)")
      .def_property_readonly("path", [](const Scene& s) { return s.spec.path; })
      .def_property_readonly("text", [](const Scene& s) { return s.text; }, "the TOML text read")
      .def_property_readonly("mode", [](const Scene& s) { return std::string(mode_name(s.spec.mode)); })
      .def_property_readonly("p", [](const Scene& s) { return s.spec.order; })
      .def_property_readonly("m", [](const Scene& s) { return s.spec.m; })
      .def_property_readonly("derivatives", [](const Scene& s) { return s.spec.K; })
      .def_property_readonly("diffuse", [](const Scene& s) { return s.spec.diffuse; },
                             "sample.diffuse: the highest diffuse operator order (-1: none)")
      .def_property_readonly("window", [](const Scene& s) { return s.spec.window.name(); })
      .def_property_readonly(
          "rho",
          [](const Scene& s) -> py::object {
            if (s.spec.per_target()) return py::none();  // ρ = ε(x) is chosen at each point
            return fraction_type()(rational_string(s.spec.rho));
          },
          "the dilation rho (the largest rho_j with per-particle dilations; None with a per-target support)")
      .def_property_readonly("dilations", [](const Scene& s) { return rationals(s.spec.dilations); },
                             "the per-particle dilations rho_j (empty: every particle has rho)")
      .def_property_readonly("domain", [](const Scene& s) { return rationals({s.spec.a(), s.spec.b()}); })
      .def_property_readonly("vertices", [](const Scene& s) { return rationals(s.spec.vertices); })
      .def_property_readonly("particles", [](const Scene& s) { return rationals(s.spec.particles); })
      .def_property_readonly("points", [](const Scene& s) {
        std::vector<Rational> x;
        for (const auto& p : s.spec.points) x.push_back(p.x);
        return rationals(x);
      })
      .def_property_readonly("engines", [](const Scene& s) {
        std::vector<std::string> names;
        for (const auto& e : s.spec.engines) names.push_back(e.name());
        return names;
      })
      .def(
          "grid",
          [](const Scene& s, const std::string& text) {
            std::vector<Rational> x;
            for (const auto& p : parse_grid(s.spec, text, "grid")) x.push_back(p.x);
            return rationals(x);
          },
          py::arg("text"), "the exact points of a grid \"A:B:N\" of the domain, as enrich eval --grid reads it")
      .def("__repr__", [](const Scene& s) {
        return "<enrich.Scene " + s.spec.path + ": " + mode_name(s.spec.mode) + ", p = " + std::to_string(s.spec.order) +
               ", m = " + std::to_string(s.spec.m) + ", " + std::to_string(s.spec.particles.size()) + " particles>";
      });

  m.def(
      "read_scene",
      [](const std::string& path, bool singular_ok) { return scene_from_text(read_scene_text(path), path, singular_ok); },
      py::arg("path"), py::arg("singular_ok") = false,
      "read and validate a scene file (TOML); singular_ok: M(x) may be singular somewhere (for audit)");
  m.def("parse_scene", &scene_from_text, py::arg("text"), py::arg("origin") = "<text>", py::arg("singular_ok") = false,
        "read and validate a scene from TOML text");
  m.def("scene_from_dict", &scene_from_dict, py::arg("scene"), py::arg("origin") = "<dict>",
        py::arg("singular_ok") = false,
        "read and validate a scene given as a dict of tables ({'mesh': {...}, 'particles': {...}, ...})");
  m.def("_evaluate_point", &evaluate_point, py::arg("scene"), py::arg("x"), py::arg("engine"), py::arg("derivatives"),
        py::arg("diffuse") = -1);
  m.def("_evaluate_many", &evaluate_many, py::arg("scene"), py::arg("x"), py::arg("engine"), py::arg("derivatives"),
        py::arg("threads"), py::arg("alpha"));
  m.def("_time_sweep", &time_sweep, py::arg("scene"), py::arg("x"), py::arg("derivatives"));
  m.def("_run", &run_checks, py::arg("scene"), py::arg("engines"));
  m.def("_evaluate_cloud", &evaluate_cloud, py::arg("path"), py::arg("x"), py::arg("engine"), py::arg("derivatives"),
        py::arg("diffuse"));
  m.def("_audit_cloud", &audit_cloud, py::arg("path"), py::arg("threads"));
  m.def("_cloud_shape_functions", &cloud_shape_functions, py::arg("path"), py::arg("x"), py::arg("engine"),
        py::arg("derivatives"), py::arg("diffuse"), py::arg("check"), py::arg("threads"));
  m.def("_audit", &run_audit, py::arg("scene"), py::arg("samples"), py::arg("refine"), py::arg("basis"),
        py::arg("threads"));
  m.def(
      "_converge",
      [](const Scene& scene, const std::string& regime, int levels, int fit_levels, int per_element,
         const std::string& engine, const std::vector<std::string>& targets, int threads) {
        return run_converge(scene, converge::Overrides{regime, levels, fit_levels, per_element, engine, targets, threads});
      },
      py::arg("scene"), py::arg("regime"), py::arg("levels"), py::arg("fit_levels"), py::arg("per_element"),
      py::arg("engine"), py::arg("targets"), py::arg("threads"));
  m.def("_golden_compare", &golden_compare, py::arg("golden"), py::arg("csv"));
  m.def("_golden_check", &golden_check, py::arg("golden"), py::arg("engine"));
  m.def("_golden_generate", &golden_generate, py::arg("scenes"), py::arg("out"), py::arg("update"));
}
