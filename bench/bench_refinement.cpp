// Google Benchmark of the refined-grid time stepper: a 3-level hierarchy of about 1.1e6
// cells (finest 1024 x 640, then 640 x 448 and 448 x 352, each nested with 64-cell
// margins), one coarse step per iteration. Counters:
//   MLUPS           cell updates per second over all levels (level l updates 2^(2-l) times
//                   per coarse step), wall-time rate: the updates of all timed coarse steps
//                   over the sum of their times;
//   MLUPS_median    the same from the median time of a coarse step;
//   solution_MLUPS  the wall-time rate counting only cells not covered by a finer level;
//   coupling_fraction  (median time of a coarse step - median time of the same sweeps on
//                   stand-alone blocks) / the latter: what restriction, prolongation and
//                   sub-cycling bookkeeping add, measured interleaved in the same run.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "bench/bench_util.hpp"
#include "lbm/grid.hpp"

using namespace lbstall;

namespace {

using bench::Clock;

GridSpec hierarchy(CollisionKind kind) {
  GridSpec s;
  s.rects = {LevelRect{192, 128, 1024, 640}, LevelRect{32, 32, 640, 448}, LevelRect{0, 0, 448, 352}};
  s.tau_finest = 0.55;
  s.collision = kind;
  return s;
}

template <typename T>
void fill(Block<T>& b) {
  for (int y = 0; y < b.ny(); ++y)
    for (int x = 0; x < b.nx(); ++x) {
      T g[d2q9::Q];
      equilibrium(T(0), T(0.05 * std::sin(0.01 * y)), T(0.02 * std::cos(0.013 * x)), g);
      b.store(x, y, g);
    }
}

template <typename T>
void run(benchmark::State& state, CollisionKind kind, int threads) {
  bench::set_threads(threads);
  Grid<T> grid(hierarchy(kind));
  for (int l = 0; l < grid.levels(); ++l) fill(grid.block(l));
  // The same blocks stand-alone: the sweeps without any coupling.
  std::vector<std::unique_ptr<Block<T>>> alone;
  for (int l = 0; l < grid.levels(); ++l) {
    alone.push_back(std::make_unique<Block<T>>(grid.rect(l).nx, grid.rect(l).ny));
    fill(*alone.back());
  }
  const int top = grid.levels() - 1;
  double updates = 0, solution = 0;
  const auto cells = grid.cells_per_level(), uncovered = grid.uncovered_cells_per_level();
  for (int l = 0; l <= top; ++l) {
    updates += double(cells[l]) * (1 << (top - l));
    solution += double(uncovered[l]) * (1 << (top - l));
  }
  // The stand-alone sweeps in the stepper's recursive order (fine, coarse, fine), so both
  // see the same sequence of memory streams.
  std::function<void(int)> sweep_in_grid_order = [&](int l) {
    if (l > 0) sweep_in_grid_order(l - 1);
    step(*alone[l], grid.relaxation(l));
    if (l > 0) sweep_in_grid_order(l - 1);
  };
  bench::Timings steps, sweeps;
  for (auto _ : state) {
    auto t0 = Clock::now();
    grid.advance();
    steps.add(bench::seconds_since(t0));
    state.PauseTiming();
    t0 = Clock::now();
    sweep_in_grid_order(top);
    sweeps.add(bench::seconds_since(t0));
    state.ResumeTiming();
  }
  const double n = double(steps.size()), total = steps.total(), t = steps.median(), ts = sweeps.median();
  state.counters["MLUPS"] = n * updates / total / 1e6;
  state.counters["MLUPS_median"] = updates / t / 1e6;
  state.counters["solution_MLUPS"] = n * solution / total / 1e6;
  state.counters["coupling_fraction"] = (t - ts) / ts;
  state.counters["cells"] = double(cells[0] + cells[1] + cells[2]);
}

template <typename T>
void register_all(const char* real) {
  for (CollisionKind kind : {CollisionKind::bgk, CollisionKind::rr, CollisionKind::kbc})
    for (int threads : {1, 2}) {
      const std::string nm = std::string("refined3/") + std::string(name(kind)) + "/" + real + "/threads:" +
                             std::to_string(threads);
      benchmark::RegisterBenchmark(nm.c_str(), [=](benchmark::State& s) { run<T>(s, kind, threads); })
          ->Unit(benchmark::kMillisecond);
    }
}

}  // namespace

int main(int argc, char** argv) {
  return bench::run_main(argc, argv, []<typename T>(const char* real) { register_all<T>(real); });
}
