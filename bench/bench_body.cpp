// Cost of a body on the finest level: the study's grid (NACA 0012, 256 cells per chord,
// six levels, KBC, Re = 2e5) stepped bare, with the airfoil at rest, and pitching at the
// Case A rate (links re-cut, cells re-tagged and refilled every finest step), on two
// layouts:
//   airfoil256/...      pitching_study_spec(): a 16-chord domain, the finest level over 4 to
//                       28 deg, no nose levels, no wall fading (the stability test's grid);
//   airfoil256nose2/... Case A's default layout (bench/study_grid.hpp: case_a --preset
//                       default, a 40-chord domain, two nose levels, 1024 cells per chord at
//                       the nose, moving walls fading).
// Counters: MLUPS, the cell updates of all levels of all timed coarse steps over the sum of
// their times (wall-time rate); MLUPS_median, the same from the median coarse step;
// body_fraction, the share of the run time that the body adds to the bare grid of the same
// layout, real type and threads (from the median times of the same run).
// Also what a long run adds (cases/driver/checkpoint.hpp): the divergence check of every level
// (done once per output sample) as a fraction of a coarse step (medians), and a checkpoint's
// state image and its HDF5 write.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

#include "bench/bench_util.hpp"
#include "bench/study_grid.hpp"
#include "cases/driver/airfoil.hpp"
#include "cases/driver/body_flow.hpp"

using namespace lbstall;

namespace {

enum class Body { none, fixed, pitching };
const char* name(Body b) { return b == Body::none ? "grid_only" : b == Body::fixed ? "fixed" : "pitching"; }

bodyflow::Setup study_setup() { return bodyflow::airfoil_setup(bodyflow::pitching_study_spec()); }

enum class Layout { study256, case_a_nose2 };
const char* name(Layout l) { return l == Layout::study256 ? "airfoil256" : "airfoil256nose2"; }
bodyflow::AirfoilSpec spec_of(Layout l) {
  return l == Layout::study256 ? bodyflow::pitching_study_spec() : bench::case_a_spec(2);
}
bodyflow::Setup setup_of(Layout l) {
  return l == Layout::study256 ? study_setup() : bench::case_a_setup(spec_of(l));
}

constexpr int kWarmup = 2, kIterations = 12;

// Median seconds per coarse step of each layout and variant, for the fraction (filled as
// they run; each real type and thread count runs grid_only first).
double median_seconds[2][3] = {};

template <typename T>
void run(benchmark::State& state, Layout layout, Body body, int threads) {
  bench::set_threads(threads);
  bodyflow::Setup s = setup_of(layout);
  const bodyflow::AirfoilSpec spec = spec_of(layout);
  if (body == Body::pitching) {
    const double fine_steps = double((kWarmup + kIterations) << (bodyflow::total_levels(spec) - 1));
    try {
      s.motion = bench::pitch_up(s, spec, fine_steps);
    } catch (const std::invalid_argument& e) {
      state.SkipWithError(e.what());
      return;
    }
  }
  std::unique_ptr<Grid<T>> bare;
  std::unique_ptr<bodyflow::BodyFlow<T>> flow;
  double cells = 0;
  if (body == Body::none) {
    bare = std::make_unique<Grid<T>>(s.grid);
    const auto c = bare->cells_per_level();
    for (std::size_t l = 0; l < c.size(); ++l) cells += double(c[l]) * (1 << (c.size() - 1 - l));
  } else {
    flow = std::make_unique<bodyflow::BodyFlow<T>>(s);
    cells = flow->cell_updates_per_fine_step() * flow->fine_steps_per_advance();
  }
  auto advance = [&] { bare ? bare->advance() : flow->advance(); };
  for (int k = 0; k < kWarmup; ++k) advance();
  bench::Timings times;
  for (auto _ : state) {
    const auto t0 = bench::Clock::now();
    advance();
    times.add(bench::seconds_since(t0));
  }
  const double med = times.median();
  double* medians = median_seconds[static_cast<int>(layout)];
  medians[static_cast<int>(body)] = med;
  state.counters["MLUPS"] = cells * double(times.size()) / times.total() / 1e6;
  state.counters["MLUPS_median"] = cells / med / 1e6;
  if (body != Body::none && medians[0] > 0) state.counters["body_fraction"] = 1 - medians[0] / med;
}

// The divergence check and a checkpoint of the pitching flow, against its coarse step.
template <typename T>
void run_safety(benchmark::State& state, bool checkpoint, int threads) {
  bench::set_threads(threads);
  bodyflow::Setup s = study_setup();
  bodyflow::BodyFlow<T> flow(s);
  for (int k = 0; k < 2; ++k) flow.advance();
  std::vector<double> step_times, times;
  for (int k = 0; k < 4; ++k) {
    const auto t0 = bench::Clock::now();
    flow.advance();
    step_times.push_back(bench::seconds_since(t0));
  }
  const std::string path = "/tmp/lbstall_bench_checkpoint.h5";
  double bytes = 0;
  for (auto _ : state) {
    const auto t0 = bench::Clock::now();
    if (checkpoint) {
      io::StateWriter w;
      flow.save_state(w);
      io::H5File f(path);
      f.write_bytes("/state", w.bytes());
      f.flush();
      bytes = double(w.bytes().size());
    } else {
      benchmark::DoNotOptimize(flow.check_stability().cell.found);
    }
    times.push_back(bench::seconds_since(t0));
  }
  std::remove(path.c_str());
  state.counters["fraction_of_coarse_step"] = bench::median(times) / bench::median(step_times);
  if (checkpoint) state.counters["MB"] = bytes / 1e6;
}

}  // namespace

int main(int argc, char** argv) {
  return bench::run_main(argc, argv, []<typename T>(const char* real) {
    for (Layout layout : {Layout::study256, Layout::case_a_nose2})
      for (int threads : {1, 2})
        for (Body b : {Body::none, Body::fixed, Body::pitching}) {
          const std::string nm =
              std::string(name(layout)) + "/" + name(b) + "/" + real + "/threads:" + std::to_string(threads);
          benchmark::RegisterBenchmark(nm.c_str(), [=](benchmark::State& st) { run<T>(st, layout, b, threads); })
              ->Iterations(kIterations)
              ->Unit(benchmark::kMillisecond);
        }
    for (bool checkpoint : {false, true}) {
      const std::string nm = std::string("airfoil256/") + (checkpoint ? "checkpoint" : "stability_check") + "/" + real +
                             "/threads:2";
      benchmark::RegisterBenchmark(nm.c_str(), [=](benchmark::State& st) { run_safety<T>(st, checkpoint, 2); })
          ->Iterations(checkpoint ? 3 : 12)
          ->Unit(benchmark::kMillisecond);
    }
  });
}
