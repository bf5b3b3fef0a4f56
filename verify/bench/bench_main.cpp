// enrich-bench: the engines of enrich against the straightforward baseline
// (baseline.hpp), side by side in one process and one run (issue 7).
//
// Cases: p = 1, m = 3, cubic spline, ρ = 3.5 × particle spacing, 64 elements,
// 129 particles, k = 0 and k = 2; per scalar (double, MPFR at 256 bits, exact
// rationals) the baseline over that scalar, the scalar engine evaluate(), the
// command path of `enrich converge` (one level, converge::measure_level: the
// batch call with its error bound, FE values, the interpolant's error) and
// the batch call lib/core/ alone over that scalar (for double both also on
// `--threads` threads).
// Point clouds (--no-clouds leaves them out): 2D, m = 2 (6 monomials), a
// 1000 × 1000 lattice (10⁶ particles), the radial Wendland C2 window with
// ρ = 1.95 × spacing (about 12 neighbours), at random points, k = 0 and 2:
// core::sweep_cloud, the loop of `enrich plot` and of Python's
// cloud_shape_functions, on 1 and `--threads` threads; the cost per
// neighbour-term (neighbours × monomials) is compared with the 1D fast batch's.
// Each side evaluates the same ascending points once per repetition (Google
// Benchmark, one iteration per repetition; CPU time of the process, except
// the thread comparison in wall-clock time); the table gives
// the median over repetitions of points per second and the ratio to the
// baseline of the same scalar. Google Benchmark's own lines go to stderr; the
// Markdown table (the README's) to stdout.
#include "bench/baseline.hpp"
#include "bench/bench_problem.hpp"
#include "bench/flops.hpp"
#include "bench/peak.hpp"
#include "converge/sweep.hpp"
#include "converge/target.hpp"
#include "core/batch_evaluator.hpp"
#include "core/cloud_sweep.hpp"
#include "core/evaluator.hpp"

#include <CLI/CLI.hpp>
#include <benchmark/benchmark.h>
#include <valgrind/callgrind.h>

#include <cmath>
#include <cstdio>
#include <deque>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace {

using namespace enrich;

struct Row {
  std::string name, scase, engine, side;
  long points;
  std::string versus;          ///< the row this one is divided by (the baseline)
  std::string versus2 = "";    ///< a second reference (threads: the one-thread row)
};

std::map<std::string, double> median_rate;  // benchmark name → points per second

/// Google Benchmark's console lines (to stderr) plus the median rates.
class Capture : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    // One repetition reports only its run; more report their median (later).
    for (const Run& r : runs)
      if (r.run_type == Run::RT_Iteration || r.aggregate_name == "median")
        median_rate[r.run_name.function_name] = r.counters.at("items_per_second");
    ConsoleReporter::ReportRuns(runs);
  }
};

/// Single-thread rows are timed in CPU time of the process (this machine is
/// shared: wall time there mostly measures the other jobs); rows with
/// `wall` set, the thread comparison, in wall-clock time.
void add(std::vector<Row>& rows, Row row, int repetitions, std::function<void()> body, bool wall = false) {
  const long points = row.points;
  auto* b = benchmark::RegisterBenchmark(row.name.c_str(),
                               [points, body](benchmark::State& st) {
                                 // Only the bodies count under callgrind --collect-atstart=no.
                                 for (auto _ : st) {
                                   CALLGRIND_TOGGLE_COLLECT;
                                   body();
                                   CALLGRIND_TOGGLE_COLLECT;
                                 }
                                 st.SetItemsProcessed(st.iterations() * points);
                               })
      ->Iterations(1)
      ->Repetitions(repetitions)
      ->ReportAggregatesOnly(true)
      ->Unit(benchmark::kMillisecond);
  if (wall) b->UseRealTime();
  rows.push_back(std::move(row));
}

/// Wall-clock rows on 1 and `threads` threads (names NAME1_wall, NAMEt_wall),
/// the second divided by the first, neither compared with the baseline.
void add_thread_rows(std::vector<Row>& rows, const std::string& name, const std::string& scase,
                     const std::string& engine, const std::string& side, long points, int repetitions, int threads,
                     const std::function<void(int)>& body) {
  for (int t : {1, threads})
    add(rows,
        {name + std::to_string(t) + "_wall", scase, engine, side + ", " + std::to_string(t) + " thread(s), wall clock",
         points, "-", t == 1 ? "" : name + "1_wall"},
        repetitions, [body, t] { body(t); }, true);
}

/// Keeps problems, points and outputs alive until the benchmarks have run.
struct Store {
  std::deque<std::shared_ptr<void>> items;
  template <class T>
  T& keep(T value) {
    auto ptr = std::make_shared<T>(std::move(value));
    items.push_back(ptr);
    return *ptr;
  }
};

/// Baseline and evaluate() over S for one case.
template <class S>
void add_scalar_sides(std::vector<Row>& rows, Store& store, const std::string& scase,
                      const std::string& engine, const bench::ProblemSpec& spec, int K, long n,
                      int repetitions, int threads) {
  const auto& pb = store.keep(bench::make_problem<S>(spec));
  const auto& x = store.keep(bench::make_points<S>(n));
  const std::string base = scase + "/" + engine + "/";
  add(rows, {base + "baseline", scase, engine, "baseline (Eigen fixed-size, LDLT)", n, ""}, repetitions,
      [&pb, &x, K] {
        const bench::Baseline<S, 4> bl(pb, K);
        std::array<std::array<S, 3>, bench::Baseline<S, 4>::max_neighbours> N;
        int first = 0;
        for (const S& xq : x) {
          bl.point(xq, N, first);
          benchmark::DoNotOptimize(N[0][K]);
        }
      });
  add(rows, {base + "evaluate", scase, engine, "engine evaluate()", n, base + "baseline"}, repetitions,
      [&pb, &x, K] {
        for (const S& xq : x) {
          const auto ev = evaluate(pb, xq, K, "");
          benchmark::DoNotOptimize(ev.N(0, K));
        }
      });
  // The command path of `enrich converge`: one level of the sweep with one
  // target, n/elements points per element (the FE values, N_j^ρ(k), α^(k),
  // the interpolant's error and the suprema at every point).
  const auto& scene = store.keep(bench::make_scene(spec, K));
  const int per_element = static_cast<int>(std::max<long>(1, n / spec.elements));
  const auto& targets = store.keep(std::vector<converge::Target>{converge::parse_target("poly-m+1", spec.m, "target")});
  const long points = per_element * static_cast<long>(spec.elements) + 1;
  add(rows, {base + "converge", scase, engine, "command path: converge level (poly-m+1)", points, base + "baseline"},
      repetitions, [&scene, &targets, per_element] {
        converge::LevelResult lr;
        converge::measure_level<S>(scene, targets, per_element, lr);
        benchmark::DoNotOptimize(lr.N_sup.data());
      });
  if (threads > 1 && std::is_same_v<S, double>)
    add_thread_rows(rows, base + "converge", scase, engine, "command path: converge level", points, repetitions, threads,
                    [&scene, &targets, per_element](int t) {
                      converge::LevelResult lr;
                      converge::measure_level<S>(scene, targets, per_element, lr, t);
                      benchmark::DoNotOptimize(lr.N_sup.data());
                    });
}

/// The batched path over S for one case, on 1 and (double only) on
/// `threads` threads.
template <class S>
void add_fast_sides(std::vector<Row>& rows, Store& store, const std::string& scase, const std::string& engine,
                    const bench::ProblemSpec& spec, int K, long n, int repetitions, int threads) {
  const auto& pb = store.keep(bench::make_problem<S>(spec));
  const auto& x = store.keep(bench::make_points<S>(n));
  const auto& fast = store.keep(std::make_shared<core::BatchEvaluatorOf<S>>(pb, K));
  auto& out = store.keep(core::BatchOf<S>{});
  fast->evaluate(x, out, 1);  // sizes `out` once, outside the timing
  const std::string base = scase + "/" + engine + "/";
  add(rows, {base + "fast1", scase, engine, "fast batch, 1 thread", n, base + "baseline"},
      repetitions, [&] {
        fast->evaluate(x, out, 1);
        benchmark::DoNotOptimize(out.N.data());
        benchmark::ClobberMemory();
      });
  if (threads > 1 && std::is_same_v<S, double>)
    add_thread_rows(rows, base + "fast", scase, engine, "fast batch", n, repetitions, threads, [&](int t) {
      fast->evaluate(x, out, t);
      benchmark::DoNotOptimize(out.N.data());
      benchmark::ClobberMemory();
    });
}

/// Plain evaluate() and the batched path only (the baseline's size is fixed
/// at compile time for m = 3): how the cost grows with m, ρ/spacing and points.
void add_sweep_sides(std::vector<Row>& rows, Store& store, const std::string& scase,
                     const bench::ProblemSpec& spec, int K, long n, int repetitions) {
  const auto& pb = store.keep(bench::make_problem<double>(spec));
  const auto& x = store.keep(bench::make_points<double>(n));
  const auto& fast = store.keep(std::make_shared<core::BatchEvaluator>(pb, K));
  auto& out = store.keep(core::Batch{});
  fast->evaluate(x, out, 1);
  const std::string base = scase + "/double/";
  // The plain double path (LU, no wider re-evaluation of stiff points) is
  // what the batch implements, so that is the reference here.
  add(rows, {base + "evaluate", scase, "double", "evaluate(), plain LU", n, ""}, repetitions, [&pb, &x, K] {
    for (const double xq : x) {
      const auto ev = evaluate(pb, xq, K, "", EvalOptions{Basis::scaled, core::Factorisation::lu});
      benchmark::DoNotOptimize(ev.N(0, K));
    }
  });
  rows.back().versus = "-";  // this table's reference row
  add(rows, {base + "fast1", scase, "double", "fast batch, 1 thread (ratio to plain evaluate())", n, base + "evaluate"},
      repetitions, [&] {
        fast->evaluate(x, out, 1);
        benchmark::DoNotOptimize(out.N.data());
        benchmark::ClobberMemory();
      });
}

/// Largest |fast − evaluate()| and |baseline − evaluate()| over the points, in
/// units of max_j |N_j^ρ(k)| at the point: a sanity line printed before the
/// timings (the tested allowance is in tests/test_fast_batch.cpp).
void print_agreement(const bench::ProblemSpec& spec, int K, long n) {
  const auto pb = bench::make_problem<double>(spec);
  const auto x = bench::make_points<double>(n);
  const core::BatchEvaluator fe(pb, K);
  core::Batch out;
  fe.evaluate(x, out, 1);
  const bench::Baseline<double, 4> bl(pb, K);
  std::array<std::array<double, 3>, bench::Baseline<double, 4>::max_neighbours> N;
  double worst_fast = 0, worst_base = 0;
  for (long q = 0; q < n; ++q) {
    const auto ev = evaluate(pb, x[static_cast<std::size_t>(q)], K, "");
    int first = 0;
    bl.point(x[static_cast<std::size_t>(q)], N, first);
    for (int k = 0; k <= K; ++k) {
      const double scale = ev.N.col(k).cwiseAbs().maxCoeff();
      for (int j = 0; j < ev.N.rows(); ++j) {
        worst_fast = std::max(worst_fast, std::abs(out.shape(static_cast<std::size_t>(q), j, k) - ev.N(j, k)) / scale);
        worst_base = std::max(worst_base, std::abs(N[static_cast<std::size_t>(j)][static_cast<std::size_t>(k)] - ev.N(j, k)) / scale);
      }
    }
  }
  std::printf("agreement k = %d over %ld points: max |fast − evaluate()| = %.2e, max |baseline − evaluate()| = %.2e "
              "(relative to max_j |N_j^ρ(k)|)\n", K, n, worst_fast, worst_base);
}

/// The 2D cloud of the cloud rows and its tree.
struct CloudCase {
  Cloud<double> cloud;
  CloudSearch search;
  std::vector<double> points;  ///< d per point
};

CloudCase make_cloud_case(long n) {
  const int side = 1000;
  const double h = 1.0 / (side - 1);
  Cloud<double> cloud{2, {}, 1.95 * h, CloudWindow(Window(WindowKind::wendland_c2), WindowForm::radial), 2};
  cloud.points.reserve(2 * side * side);
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j) {
      cloud.points.push_back(i * h);
      cloud.points.push_back(j * h);
    }
  CloudSearch search = CloudSearch::of(cloud);
  std::vector<double> points;
  std::uint64_t state = 12345;  // a fixed LCG: the same points in every run
  auto uniform = [&state] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return 0.05 + 0.9 * static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  for (long q = 0; q < 2 * n; ++q) points.push_back(uniform());
  return {std::move(cloud), std::move(search), std::move(points)};
}

void add_cloud_rows(std::vector<Row>& rows, Store& store, long n, int repetitions, int threads) {
  const auto& c = store.keep(std::make_shared<CloudCase>(make_cloud_case(n)));
  for (int K : {0, 2}) {
    const std::string scase = "cloud2d_m2_k" + std::to_string(K), base = scase + "/double/";
    auto body = [&c, K](int t) {
      double sink = 0;
      core::sweep_cloud<double>(
          c->cloud, c->search, K, false, c->points,
          [&sink](int part, std::size_t, const CloudEvaluator<double>& ev, bool ok) {
            if (ok && part == 0) sink += ev.shape(0, 0);
          },
          t);
      benchmark::DoNotOptimize(sink);
    };
    add(rows, {base + "sweep1", scase, "double", "cloud sweep (core::sweep_cloud), 1 thread", n, "-"}, repetitions,
        [body] { body(1); });
    if (threads > 1) add_thread_rows(rows, base + "sweep", scase, "double", "cloud sweep", n, repetitions, threads, body);
  }
}

/// Cost per neighbour-term: the cloud sweep against the 1D fast batch, 1 thread each.
void print_cloud_terms(const bench::ProblemSpec& spec, long n_double) {
  const std::string one_d[2] = {"m3_k0/double/fast1", "m3_k2/double/fast1"};
  if (!median_rate.count("cloud2d_m2_k0/double/sweep1")) return;
  const CloudCase c = make_cloud_case(std::min(n_double, 20000L));
  long neighbours = 0, points = 0;
  core::sweep_cloud<double>(c.cloud, c.search, 0, false, c.points,
                            [&](int, std::size_t, const CloudEvaluator<double>& ev, bool) {
                              neighbours += static_cast<long>(ev.neighbours().size());
                              ++points;
                            });
  const double cloud_terms = 6.0 * static_cast<double>(neighbours) / static_cast<double>(points);
  const auto pb = bench::make_problem<double>(spec);
  const auto x = bench::make_points<double>(std::min(n_double, 20000L));
  core::Batch out;
  core::BatchEvaluator(pb, 0).evaluate(x, out, 1);
  double mean = 0;
  for (std::size_t q = 0; q < x.size(); ++q) mean += out.count[q];
  const double line_terms = (spec.m + 1) * mean / static_cast<double>(x.size());
  std::printf("\n| case | neighbour-terms per point (neighbours × monomials) | 1 thread: neighbour-terms/s | "
              "1D fast batch (same k): neighbour-terms/s | ratio |\n|---|---:|---:|---:|---:|\n");
  for (int K : {0, 2}) {
    const std::string name = "cloud2d_m2_k" + std::to_string(K) + "/double/sweep1";
    if (!median_rate.count(name) || !median_rate.count(one_d[K / 2])) continue;
    const double cloud_rate = cloud_terms * median_rate[name], line_rate = line_terms * median_rate[one_d[K / 2]];
    std::printf("| cloud2d_m2_k%d | %.1f | %.3g | %.3g | %.2f× |\n", K, cloud_terms, cloud_rate, line_rate,
                cloud_rate / line_rate);
  }
}

}  // namespace

namespace {

/// The m, ρ/spacing and point-count rows of --sweep (double).
void add_sweep_rows(std::vector<Row>& rows, Store& store, const bench::ProblemSpec& spec, long n_double,
                    int repetitions) {
  // M(x) is regular on all of [0, 1] only if the m + 1 particles nearest
  // an end lie inside the support there: ρ/h > m (Remark 2.3); ρ/h = 1.5
  // leaves 2 particles with φ > 0 between two particles, too few for m ≥ 2.
  const std::vector<std::pair<int, Rational>> shapes{{2, Rational(5, 2)}, {3, Rational(8)}, {4, Rational(9, 2)},
                                                     {6, Rational(13, 2)}, {8, Rational(17, 2)}, {12, Rational(25, 2)}};
  for (const auto& [m, ratio] : shapes) {
    bench::ProblemSpec s;
    s.m = m;
    s.rho_over_spacing = ratio;
    add_sweep_sides(rows, store, "m" + std::to_string(m) + "_rho" + rational_string(ratio) + "h_k0", s, 0,
                    n_double / 4, repetitions);
  }
  for (long n : {1000L, 10000L, 100000L, 1000000L, 10000000L})
    add_sweep_sides(rows, store, "m3_k0_n" + std::to_string(n), spec, 0, n, repetitions);
}

/// Google Benchmark over the registered rows; the medians land in median_rate.
void run_benchmarks(const char* argv0, const std::string& filter) {
  std::vector<std::string> gb_args{argv0, "--benchmark_counters_tabular=false", "--benchmark_color=false"};
  if (!filter.empty()) gb_args.push_back("--benchmark_filter=" + filter);
  std::vector<char*> gb_argv;
  for (auto& a : gb_args) gb_argv.push_back(a.data());
  int gb_argc = static_cast<int>(gb_argv.size());
  benchmark::Initialize(&gb_argc, gb_argv.data());
  Capture reporter;
  reporter.SetOutputStream(&std::cerr);
  reporter.SetErrorStream(&std::cerr);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
}

/// The table of rates and ratios, from median_rate.
void print_rates(const std::vector<Row>& rows, int repetitions) {
  std::printf("\n| case | engine | side | points | points/s (median of %d) | ratio to baseline | ratio to 1 thread |\n"
              "|---|---|---|---:|---:|---:|---:|\n", repetitions);
  for (const Row& r : rows) {
    if (!median_rate.count(r.name)) continue;
    const double rate = median_rate[r.name];
    auto ratio = [&](const std::string& ref) {
      if (ref.empty() || !median_rate.count(ref)) return std::string("");
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.2f×", rate / median_rate[ref]);
      return std::string(buf);
    };
    std::printf("| %s | %s | %s | %ld | %.4g | %s | %s |\n", r.scase.c_str(), r.engine.c_str(),
                r.side.c_str(), r.points, rate, r.versus.empty() ? "1" : r.versus == "-" ? "—" : ratio(r.versus).c_str(),
                ratio(r.versus2).c_str());
  }
}

/// Flops per point of the batched path (an estimate from its loops) against the peak.
void print_flops(const bench::ProblemSpec& spec, long n_double, double peak_flops) {
  if (peak_flops <= 0) return;
  std::printf("\n| case | mean card I_x^ρ | flops per point (estimate) | fast batch, 1 thread, flop/s | fraction of FMA peak |\n"
              "|---|---:|---:|---:|---:|\n");
  for (int K : {0, 2}) {
    const std::string name = "m3_k" + std::to_string(K) + "/double/fast1";
    if (!median_rate.count(name)) continue;
    const auto pb = bench::make_problem<double>(spec);
    const auto x = bench::make_points<double>(std::min(n_double, 20000L));
    core::Batch out;
    core::BatchEvaluator(pb, K).evaluate(x, out, 1);
    double mean = 0;
    for (std::size_t q = 0; q < x.size(); ++q) mean += out.count[q];
    mean /= static_cast<double>(x.size());
    const double flops = bench::fast_flops_per_point(spec.m, spec.p, mean, K);
    const double rate = flops * median_rate[name];
    std::printf("| m3_k%d | %.2f | %.0f | %.3g | %.1f%% |\n", K, mean, flops, rate, 100.0 * rate / peak_flops);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"enrich-bench: enrich's engines against the straightforward baseline (issue 7)"};
  long n_double = 200000, n_mpfr = 2000, n_exact = 500;
  int repetitions = 5, threads = 2;
  bool smoke = false, skip_twins = false, sweep = false, no_clouds = false;
  std::string filter;
  app.add_option("--points-double", n_double, "points per double benchmark")->check(CLI::PositiveNumber);
  app.add_option("--points-mpfr", n_mpfr, "points per MPFR benchmark")->check(CLI::PositiveNumber);
  app.add_option("--points-exact", n_exact, "points per exact benchmark")->check(CLI::PositiveNumber);
  app.add_option("--repetitions", repetitions, "repetitions (the median is reported)")->check(CLI::Range(1, 1000));
  app.add_option("--threads", threads, "threads of the multi-threaded fast row")->check(CLI::Range(1, 64));
  app.add_option("--filter", filter, "Google Benchmark filter (regex on names like m3_k0/double/fast1)");
  app.add_flag("--no-twins", skip_twins, "double only");
  app.add_flag("--no-clouds", no_clouds, "leave out the 2D cloud rows");
  app.add_flag("--sweep", sweep, "also m = 2..12, ρ/spacing = 2.5..12.5 and 10³..10⁷ points (double)");
  app.add_flag("--smoke", smoke, "tiny counts, one repetition (the ctest smoke run)");
  CLI11_PARSE(app, argc, argv);
  if (smoke) {
    n_double = 2000, n_mpfr = 20, n_exact = 4, repetitions = 1;
  }
  set_mpfr_bits(256);

  std::vector<Row> rows;
  Store store;
  double peak_flops = 0;
  bench::ProblemSpec spec;  // p = 1, m = 3, cubic spline, ρ = 3.5 × spacing
  for (int K : {0, 2}) {
    const std::string scase = "m3_k" + std::to_string(K);
    add_scalar_sides<double>(rows, store, scase, "double", spec, K, n_double, repetitions, threads);
    add_fast_sides<double>(rows, store, scase, "double", spec, K, n_double, repetitions, threads);
    if (!skip_twins) {
      add_scalar_sides<Mpfr>(rows, store, scase, "mpfr:256", spec, K, n_mpfr, repetitions, 1);
      add_fast_sides<Mpfr>(rows, store, scase, "mpfr:256", spec, K, n_mpfr, repetitions, 1);
      add_scalar_sides<Rational>(rows, store, scase, "exact", spec, K, n_exact, repetitions, 1);
      add_fast_sides<Rational>(rows, store, scase, "exact", spec, K, n_exact, repetitions, 1);
    }
  }
  if (!no_clouds) add_cloud_rows(rows, store, n_double, repetitions, threads);
  if (sweep) add_sweep_rows(rows, store, spec, n_double, repetitions);
  if (filter.empty()) {
    for (int K : {0, 2}) print_agreement(spec, K, std::min(n_double, 20000L));
    const double peak = bench::fma_peak_flops(smoke ? 1L << 22 : 1L << 28);
    std::printf("FMA peak (one thread, %s): %.3g flop/s\n", bench::fma_peak_kind(), peak);
    peak_flops = peak;
  }

  run_benchmarks(argv[0], filter);
  print_rates(rows, repetitions);
  print_flops(spec, n_double, peak_flops);
  print_cloud_terms(spec, n_double);
  return 0;
}
