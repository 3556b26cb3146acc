// Cost of a body on the finest level: the study's grid (NACA 0012, 256 cells per chord,
// six levels, KBC, Re = 2e5) stepped bare, with the airfoil at rest, and pitching at the
// Case A rate (links re-cut, cells re-tagged and refilled every finest step). Counters:
// MLUPS (cell updates of all levels per second) and body_fraction, the share of the
// run time that the body adds to the bare grid (from the median times of the same run).
// Also what a long run adds (cases/checkpoint.hpp): the divergence check of every level
// (done once per output sample) as a fraction of a coarse step, and a checkpoint's state
// image and its HDF5 write.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>

#include "bench/bench_util.hpp"
#include "cases/body_flow.hpp"

using namespace lbstall;

namespace {

enum class Body { none, fixed, pitching };
const char* name(Body b) { return b == Body::none ? "grid_only" : b == Body::fixed ? "fixed" : "pitching"; }

bodyflow::Setup study_setup() { return bodyflow::airfoil_setup(bodyflow::pitching_study_spec()); }

// Median seconds per coarse step of each variant, for the fraction (filled as they run).
double median_seconds[3] = {0, 0, 0};

template <typename T>
void run(benchmark::State& state, Body body, int threads) {
  bench::set_threads(threads);
  bodyflow::Setup s = study_setup();
  const bodyflow::AirfoilSpec spec = bodyflow::pitching_study_spec();
  const double steps_per_t = spec.cells_per_chord / bodyflow::lattice_velocity(spec);
  if (body == Body::pitching) {
    const geometry::Pose start = s.body.pose();
    // A pitch rate of 0.05 rad per c/U, about 12 deg into the motion.
    s.motion = [start, steps_per_t](double steps) {
      geometry::Pose p = start;
      p.alpha = start.alpha + 0.14 + 0.05 * steps / steps_per_t;
      p.alpha_dot = 0.05 / steps_per_t;
      return p;
    };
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
  for (int k = 0; k < 2; ++k) advance();  // warm up
  std::vector<double> times;
  for (auto _ : state) {
    const auto t0 = bench::Clock::now();
    advance();
    times.push_back(bench::seconds_since(t0));
  }
  const double med = bench::median(times);
  median_seconds[static_cast<int>(body)] = med;
  state.counters["MLUPS"] = cells / med / 1e6;
  if (body != Body::none && median_seconds[0] > 0)
    state.counters["body_fraction"] = 1 - median_seconds[0] / med;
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
    for (int threads : {1, 2})
      for (Body b : {Body::none, Body::fixed, Body::pitching}) {
        const std::string nm = std::string("airfoil256/") + name(b) + "/" + real + "/threads:" + std::to_string(threads);
        benchmark::RegisterBenchmark(nm.c_str(), [=](benchmark::State& st) { run<T>(st, b, threads); })
            ->Iterations(12)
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
