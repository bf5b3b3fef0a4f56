#include "scene/gram_regularity.hpp"

#include "arith/errors.hpp"

#include <algorithm>

namespace enrich {

namespace {

// How many particles have |x − x_j| < ρ.
long active_count(const std::vector<Rational>& xs, const Rational& rho, const Rational& x) {
  auto first = std::upper_bound(xs.begin(), xs.end(), Rational(x - rho));
  auto last = std::lower_bound(first, xs.end(), Rational(x + rho));
  return static_cast<long>(last - first);
}

// The runs of consecutive marked elements, as closed intervals.
std::vector<std::pair<Rational, Rational>> marked_runs(const std::vector<Rational>& v, const std::vector<char>& marked) {
  std::vector<std::pair<Rational, Rational>> runs;
  for (std::size_t k = 0; k + 1 < v.size();) {
    if (!marked[k]) {
      ++k;
      continue;
    }
    std::size_t end = k;
    while (end + 1 < v.size() && marked[end]) ++end;
    runs.emplace_back(v[k], v[end]);
    k = end;
  }
  return runs;
}

}  // namespace

// m + 1 particles lie in (x − ρ, x + ρ) iff some m + 1 consecutive ones
// x_i … x_{i+m} do, i.e. iff x ∈ J_i = (x_{i+m} − ρ, x_i + ρ). Both ends of
// J_i increase with i, so the J_i merge, in one pass, into ascending disjoint
// open runs (lo, hi) (two touch only when the next starts below hi: at hi
// itself particle i leaves). The first uncovered point of an interval is its
// left end, or the right end of the run that holds that end.
std::optional<Rational> first_singular_point(const std::vector<Rational>& xs, int m, const Rational& rho,
                                             const std::vector<std::pair<Rational, Rational>>& where) {
  const std::size_t need = static_cast<std::size_t>(m) + 1;
  std::size_t i = 0;
  std::optional<std::pair<Rational, Rational>> run;
  auto next_run = [&] {
    run.reset();
    for (; i + need <= xs.size(); ++i) {
      const Rational left = xs[i + need - 1] - rho, right = xs[i] + rho;
      if (!(left < right)) continue;  // J_i empty
      if (run && !(left < run->second)) break;
      if (run) run->second = right;
      else run.emplace(left, right);
    }
  };
  next_run();
  for (const auto& [lo, hi] : where) {
    while (run && run->second <= lo) next_run();
    if (!run || !(run->first < lo)) return lo;
    if (!(run->second > hi)) return run->second;
  }
  return std::nullopt;
}

// Per-particle dilations: the open supports (x_j − ρ_j, x_j + ρ_j), counted
// at x as #{starts < x} − #{ends ≤ x}. The count is constant between
// consecutive ends of supports and at an end no larger than on either side
// (the supports are open), so the first deficient x of [lo, hi] is lo or an
// end of a support inside it. Exact and O(n log n).
std::optional<Rational> first_singular_point(const std::vector<Rational>& xs, const std::vector<Rational>& radii, int m,
                                             const std::vector<std::pair<Rational, Rational>>& where) {
  std::vector<Rational> starts, ends;
  for (std::size_t j = 0; j < xs.size(); ++j) {
    starts.push_back(xs[j] - radii[j]);
    ends.push_back(xs[j] + radii[j]);
  }
  std::sort(starts.begin(), starts.end());
  std::sort(ends.begin(), ends.end());
  std::vector<Rational> events = starts;
  events.insert(events.end(), ends.begin(), ends.end());
  std::sort(events.begin(), events.end());
  auto count = [&](const Rational& x) {
    return (std::lower_bound(starts.begin(), starts.end(), x) - starts.begin()) -
           (std::upper_bound(ends.begin(), ends.end(), x) - ends.begin());
  };
  for (const auto& [lo, hi] : where) {
    if (count(lo) <= m) return lo;
    for (auto it = std::upper_bound(events.begin(), events.end(), lo); it != events.end() && *it <= hi; ++it)
      if (count(*it) <= m) return *it;
  }
  return std::nullopt;
}

namespace {

long active_count(const SceneSpec& s, const Rational& x) {
  if (!s.per_particle()) return active_count(s.particles, s.rho, x);
  long n = 0;
  for (std::size_t j = 0; j < s.particles.size(); ++j) n += abs(Rational(x - s.particles[j])) < s.dilations[j];
  return n;
}

std::optional<Rational> first_singular_of(const SceneSpec& s, const std::vector<std::pair<Rational, Rational>>& where) {
  return s.per_particle() ? first_singular_point(s.particles, s.dilations, s.m, where)
                          : first_singular_point(s.particles, s.m, s.rho, where);
}

}  // namespace

void require_regular_gram(const SceneSpec& s, const std::string& origin) {
  const auto x = first_singular_of(s, {{s.a(), s.b()}});
  if (!x) return;
  if (s.per_particle())
    throw BadInput(origin + ": particles", "(at x = " + rational_string(*x) + ")",
                   "M(x) is singular: " + std::to_string(active_count(s, *x)) +
                       " particle(s) with |x − x_j| < ρ_j, m + 1 = " + std::to_string(s.m + 1) +
                       " needed (Remark 2.3 (i)); enlarge the dilations there or add particles");
  throw BadInput(origin + ": particles", "(at x = " + rational_string(*x) + ")",
                 "M(x) is singular: " + std::to_string(active_count(s.particles, s.rho, *x)) +
                     " particle(s) with |x − x_j| < ρ, m + 1 = " + std::to_string(s.m + 1) +
                     " needed (Remark 2.3 (i)); " + regular_dilation_advice(s.particles, s.m, s.a(), s.b()));
}

void require_regular_gram_on(const SceneSpec& s, const std::vector<char>& on_elements, const std::string& where) {
  const auto runs = marked_runs(s.vertices, on_elements);
  const auto x = first_singular_of(s, runs);
  if (!x) return;
  // The cure names the dilation that every marked run of elements needs.
  std::string advice;
  if (s.particles.size() <= static_cast<std::size_t>(s.m)) {
    advice = regular_dilation_advice(s.particles, s.m, s.a(), s.b());
  } else {
    Rational rho0 = 0;
    for (const auto& [lo, hi] : runs) rho0 = std::max(rho0, smallest_regular_dilation(s.particles, s.m, lo, hi));
    advice = "every dilation ρ > " + rational_string(rho0) + " makes it regular on the enriched elements";
  }
  throw BadInput(where + ": particles", "(at x = " + rational_string(*x) + ")",
                 "M(x) is singular on an enriched element: " + std::to_string(active_count(s.particles, s.rho, *x)) +
                     " particle(s) with |x − x_j| < ρ, m + 1 = " + std::to_string(s.m + 1) +
                     " needed (Remark 2.3 (i)); " + advice + "; or add particles or enrich fewer elements");
}

// d_{m+1}(x) = min_i max(x − x_i, x_{i+m} − x) is a minimum of V-shaped
// functions whose consecutive arms cross at (x_i + x_{i+m+1})/2 with value
// (x_{i+m+1} − x_i)/2; so its supremum over [lo, hi] is the largest of those
// crossings inside (lo, hi) and of d_{m+1}(lo), d_{m+1}(hi). Exact and O(n).
Rational smallest_regular_dilation(const std::vector<Rational>& xs, int m, const Rational& lo, const Rational& hi) {
  const std::size_t need = static_cast<std::size_t>(m) + 1;
  Rational sup = std::max(kth_nearest_distance(xs, lo, need), kth_nearest_distance(xs, hi, need));
  for (std::size_t i = 0; i + need < xs.size(); ++i) {
    const Rational mid = (xs[i] + xs[i + need]) / 2;
    if (mid > lo && mid < hi) sup = std::max(sup, Rational((xs[i + need] - xs[i]) / 2));
  }
  return sup;
}

std::string regular_dilation_advice(const std::vector<Rational>& xs, int m, const Rational& lo, const Rational& hi) {
  if (xs.size() <= static_cast<std::size_t>(m))
    return "add particles: there are " + std::to_string(xs.size()) + ", fewer than m + 1 whatever ρ is";
  return "every dilation ρ > " + rational_string(smallest_regular_dilation(xs, m, lo, hi)) +
         " makes it regular for these particles (the largest distance from a point of [" + rational_string(lo) +
         ", " + rational_string(hi) + "] to its (m+1)-th nearest particle)";
}

}  // namespace enrich
