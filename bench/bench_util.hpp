// Helpers shared by the benchmark binaries: per-iteration timings (their total for the
// wall-time rate, their median) and the Google Benchmark main.
#pragma once

#include <benchmark/benchmark.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include <algorithm>
#include <chrono>
#include <numeric>
#include <vector>

namespace lbstall::bench {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// OpenMP threads for the kernels (a no-op in a build without OpenMP).
inline void set_threads([[maybe_unused]] int n) {
#ifdef _OPENMP
  omp_set_num_threads(n);
#endif
}

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// Seconds of each timed iteration. A rate over total() (all the work of all iterations over
// all their time) is what a run of that many iterations gets: the benchmarks report it as
// MLUPS. A rate over median() ignores the slow iterations (a page fault, a preempted
// thread): MLUPS_median.
struct Timings {
  std::vector<double> seconds;
  void add(double s) { seconds.push_back(s); }
  std::size_t size() const { return seconds.size(); }
  double total() const { return std::accumulate(seconds.begin(), seconds.end(), 0.0); }
  double median() const { return bench::median(seconds); }
};

// Registers the benchmarks for double, then float, and runs them with the usual flags.
template <typename Register>
int run_main(int argc, char** argv, Register&& register_all) {
  register_all.template operator()<double>("double");
  register_all.template operator()<float>("float");
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace lbstall::bench
