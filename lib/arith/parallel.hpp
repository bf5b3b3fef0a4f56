// Threads for independent items: dynamic sharing (parallel_for: audit points,
// the pieces of `enrich prove`) or contiguous parts (for_each_part: the batch
// and the commands' sweep). Each item is computed exactly as it would be alone
// and stored by index, so results do not depend on the thread count.
#pragma once

#include "arith/scalar.hpp"

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mpfr.h>
#include <optional>
#include <thread>
#include <vector>

namespace enrich {

/// Runs work(w) for every worker w < workers, worker 0 on the calling thread
/// and each other on a thread of its own, all at the calling thread's MPFR
/// precision. Each thread started here calls `at_thread_exit` before it ends
/// (a library's per-thread caches: FLINT's flint_cleanup()) and frees MPFR's
/// (its per-thread constants, log 2, π, …, would leak at thread exit). When
/// work throws, the exception of the lowest-numbered worker that threw is
/// rethrown here after every worker has stopped. The one thread splitter of
/// lib/: parallel_for and for_each_part are built on it.
template <class Work>
void run_workers(std::size_t workers, Work&& work, void (*at_thread_exit)() = nullptr) {
  workers = std::max<std::size_t>(workers, 1);
  const unsigned bits = mpfr_bits();
  std::vector<std::exception_ptr> failures(workers);
  auto guarded = [&](std::size_t w) {
    std::optional<MpfrPrecisionScope> scope;
    if (w > 0) scope.emplace(bits);
    try {
      work(w);
    } catch (...) {
      failures[w] = std::current_exception();
    }
    if (w > 0) {
      if (at_thread_exit) at_thread_exit();
      mpfr_free_cache();
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(guarded, w);
  guarded(0);
  for (auto& t : pool) t.join();
  for (const auto& f : failures)
    if (f) std::rethrow_exception(f);
}

/// Calls body(i) for every i < n, each once, on `threads` threads (fewer when
/// n is smaller), each worker taking the next item when it is done with its
/// last (items of uneven cost: audit points, the pieces of `enrich prove`).
/// After a failure the other workers stop at their next item.
template <class Body>
void parallel_for(std::size_t n, int threads, Body&& body, void (*at_thread_exit)() = nullptr) {
  const std::size_t workers = std::clamp<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)), 1, std::max<std::size_t>(n, 1));
  std::atomic<std::size_t> next{0};
  run_workers(workers, [&](std::size_t) {
    try {
      for (std::size_t i = next++; i < n; i = next++) body(i);
    } catch (...) {
      next = n;  // the others stop at their next item
      throw;
    }
  }, at_thread_exit);
}

/// Splits [0, n) into `parts` contiguous ranges, part p = [n p / parts,
/// n (p + 1) / parts), and calls body(p, begin, end) for each on its own
/// worker (run_workers): items of even cost, each part visited in order.
template <class Body>
void for_each_part(std::size_t n, std::size_t parts, Body&& body) {
  parts = std::max<std::size_t>(parts, 1);
  run_workers(parts, [&](std::size_t p) { body(p, n * p / parts, n * (p + 1) / parts); });
}

}  // namespace enrich
