// Wall-clock timing for the benchmarks: median over batches of repeated calls.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

namespace irkgen_bench {

// Median time of one call of f in microseconds, over `batches` batches that
// each last at least min_batch_us (after one warm-up batch).
template <class F>
double median_us(F&& f, int batches = 15, double min_batch_us = 20000) {
  using clock = std::chrono::steady_clock;
  long calls = 1;
  for (;;) {  // warm up and size the batches
    const auto start = clock::now();
    for (long i = 0; i < calls; ++i) f();
    const double us = std::chrono::duration<double, std::micro>(clock::now() - start).count();
    if (us >= min_batch_us || calls > (1L << 30)) break;
    calls *= 2;
  }
  std::vector<double> per_call;
  for (int b = 0; b < batches; ++b) {
    const auto start = clock::now();
    for (long i = 0; i < calls; ++i) f();
    per_call.push_back(std::chrono::duration<double, std::micro>(clock::now() - start).count() / calls);
  }
  std::nth_element(per_call.begin(), per_call.begin() + batches / 2, per_call.end());
  return per_call[static_cast<std::size_t>(batches / 2)];
}

// The median of per-round figures, and "median (min-max)" for a table.
inline double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

inline std::string spread(const std::vector<double>& v) {
  char text[64];
  std::snprintf(text, sizeof text, "%.2fx (%.2f-%.2f)", median(v), *std::min_element(v.begin(), v.end()),
                *std::max_element(v.begin(), v.end()));
  return text;
}

}  // namespace irkgen_bench
