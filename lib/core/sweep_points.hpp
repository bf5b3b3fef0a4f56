// The commands' sweep over many points (`enrich converge`, `converge-engines`,
// `converge-cost`): N_j^ρ(k) and α^(k) at every point, in order, from the
// batch call (batch_evaluator.hpp) with its running-error bound, a chunk of
// points per call. The batch redoes a point it does not certify in the
// wider scalars itself, as the point evaluator would (double → long double
// → float128); a point it still hands over (needs_engine: I_x^ρ moved in the
// wider scalar) goes to the point evaluator (evaluator.hpp), so every point
// meets the engine's accuracy. The batch takes every scene the reader accepts
// (K ≤ 2, m ≤ 30, p ≤ 12) but a per-target support, which the point
// evaluator takes point by point; a problem beyond them is refused with
// BadInput.
#pragma once

#include "arith/parallel.hpp"
#include "arith/scalar.hpp"
#include "core/batch_evaluator.hpp"
#include "core/evaluator.hpp"

#include <algorithm>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace enrich::core {

/// One point's values, from the batch or from the point evaluator.
template <class S>
class PointValues {
 public:
  PointValues(const BatchOf<S>& batch, std::size_t q) : batch_(&batch), q_(q) {}
  explicit PointValues(const PointEvaluation<S>& ev) : engine_(&ev) {}

  int first_particle() const { return engine_ ? engine_->first_particle : batch_->first[q_]; }
  int count() const { return engine_ ? static_cast<int>(engine_->N.rows()) : batch_->count[q_]; }
  /// d^k N_(first_particle + j)^ρ/dx^k
  const S& N(int j, int k) const { return engine_ ? engine_->N(j, k) : batch_->shape(q_, j, k); }
  /// α^(k)_r
  const S& alpha(int k, int r) const { return engine_ ? engine_->alpha[k](r) : batch_->alpha_of(q_, k, r); }

 private:
  const BatchOf<S>* batch_ = nullptr;
  std::size_t q_ = 0;
  const PointEvaluation<S>* engine_ = nullptr;
};

/// The most particles a point of x has in I_x^ρ (at least the batch's
/// bound with one ρ, which holds for every x): the row stride of arrays of
/// the sweep's N values.
template <class S>
int sweep_stride(const Problem<S>& pb, int K, std::span<const S> x) {
  if (!pb.particles.per_target()) return BatchEvaluatorOf<S>(pb, K).max_neighbours();
  int most = 0;
  for (const S& xi : x) {
    const auto [first, last] = pb.particles.neighbours(xi, pb.particles.support_at(xi));
    most = std::max(most, last - first);
  }
  return most;
}

/// Points per batch call: the batch's set-up is negligible, a chunk's values stay in cache.
inline constexpr std::size_t sweep_chunk = 4096;

/// How many contiguous parts sweep_points() splits n points into on
/// `threads` threads (at least sweep_chunk points per part).
inline int sweep_parts(int threads, std::size_t n) {
  return static_cast<int>(std::clamp<std::size_t>(n / sweep_chunk, 1, static_cast<std::size_t>(std::max(threads, 1))));
}

/// Calls visit(part, i, PointValues) for every x[i]: the points are split
/// into sweep_parts(threads, n) contiguous parts, each visited in order on
/// its own thread (part 0 on the calling thread), so `visit` may touch only
/// what belongs to its part. The values do not depend on the split. An MPFR
/// sweep runs at the calling thread's precision in every part. `text(i)`
/// names point i in the error raised where M(x) is singular; the first
/// part's error (in part order) is rethrown. With PrecisionPolicy::plain()
/// the batch runs without its error bound, so nothing is widened: S's
/// arithmetic as it comes (converge-engines' plain row); a singular point
/// still goes to the point evaluator, which names it.
///
/// A per-target support (a dilation of its own at every point) goes point
/// by point through the point evaluator, which sets it up at each x.
template <class S, class Visit>
void sweep_points(const Problem<S>& pb, int K, std::span<const S> x, const std::function<std::string(std::size_t)>& text,
                  Visit&& visit, int threads = 1, PrecisionPolicy policy = {}) {
  std::optional<BatchEvaluatorOf<S>> batch;
  if (!pb.particles.per_target())
    batch.emplace(pb, K, BatchOptions(policy.widens() ? update_alpha | update_error_bound : update_alpha), policy);
  auto run_part = [&](int part, std::size_t begin, std::size_t end) {
    BatchOf<S> values;
    Evaluator<S> point(pb, K, update_alpha, {}, policy);
    if (!batch) {
      for (std::size_t i = begin; i < end; ++i) visit(part, i, PointValues<S>(point.reinit(x[i], text(i))));
      return;
    }
    for (std::size_t c0 = begin; c0 < end; c0 += sweep_chunk) {
      const std::size_t c1 = std::min(end, c0 + sweep_chunk);
      batch->evaluate(x.subspan(c0, c1 - c0), values, 1);
      for (std::size_t q = 0; q < c1 - c0; ++q) {
        if (values.needs_engine[q] || values.singular[q]) {  // widened, or the singular point named
          visit(part, c0 + q, PointValues<S>(point.reinit(x[c0 + q], text(c0 + q))));
        } else {
          visit(part, c0 + q, PointValues<S>(values, q));
        }
      }
    }
  };
  const int parts = sweep_parts(threads, x.size());  // per-target: the same parts, each point its own support
  if (parts == 1) return run_part(0, 0, x.size());
  for_each_part(x.size(), static_cast<std::size_t>(parts),
                [&](std::size_t part, std::size_t begin, std::size_t end) { run_part(static_cast<int>(part), begin, end); });
}

}  // namespace enrich::core
