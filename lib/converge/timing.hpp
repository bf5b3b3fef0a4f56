// Wall-clock timing for the cost tables: the median of repeated runs
// (robust against the other processes on a shared machine).
#pragma once

#include <algorithm>
#include <chrono>
#include <vector>

namespace enrich::converge {

/// Runs `body` `repeats` times and returns the median wall time in seconds.
template <class Body>
double median_seconds(int repeats, Body&& body) {
  std::vector<double> t;
  for (int r = 0; r < std::max(repeats, 1); ++r) {
    const auto start = std::chrono::steady_clock::now();
    body();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(t.begin(), t.end());
  return t.size() % 2 ? t[t.size() / 2] : (t[t.size() / 2 - 1] + t[t.size() / 2]) / 2;
}

}  // namespace enrich::converge
