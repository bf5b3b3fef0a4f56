// parallel_for: the independent items of a sweep (audit points, the pieces of
// `enrich prove`) shared out over threads. Each item is computed exactly as
// it would be alone and stored by index, so results do not depend on the
// thread count.
#pragma once

#include "scalar.hpp"

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mpfr.h>
#include <optional>
#include <thread>
#include <vector>

namespace enrich {

/// Calls body(i) for every i < n, each once, on `threads` threads (the
/// calling thread among them; fewer when n is smaller). Every worker runs at
/// the calling thread's MPFR precision, and each thread started here calls
/// `at_thread_exit` before it ends (a library's per-thread caches: FLINT's
/// flint_cleanup()) and frees MPFR's. The first exception a body throws is rethrown here
/// after every worker has stopped.
template <class Body>
void parallel_for(std::size_t n, int threads, Body&& body, void (*at_thread_exit)() = nullptr) {
  const std::size_t workers = std::clamp<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)), 1, std::max<std::size_t>(n, 1));
  const unsigned bits = mpfr_bits();
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> failures(workers);
  auto work = [&](std::size_t w) {
    std::optional<MpfrPrecisionScope> scope;
    if (w > 0) scope.emplace(bits);
    try {
      for (std::size_t i = next++; i < n; i = next++) body(i);
    } catch (...) {
      failures[w] = std::current_exception();
      next = n;  // the others stop at their next item
    }
    if (w > 0) {
      if (at_thread_exit) at_thread_exit();
      mpfr_free_cache();  // MPFR's per-thread constants (log 2, π, …), else leaked at thread exit
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(work, w);
  work(0);
  for (auto& t : pool) t.join();
  for (const auto& f : failures)
    if (f) std::rethrow_exception(f);
}

}  // namespace enrich
