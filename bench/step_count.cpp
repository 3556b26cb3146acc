// step_count: the study step for an instruction count (bench/callgrind_step.sh). Builds
// the study grid as bench_body's airfoil256nose2 does (Case A's default layout,
// bench/study_grid.hpp: 256 cells per chord, six levels plus --nose-levels, KBC, the
// airfoil pitching up at Case A's rate with its walls fading), runs two coarse steps to
// warm up, then --steps coarse steps in measured_steps(). Under callgrind the
// instrumentation is on for those only (valgrind's client requests; callgrind_step.sh runs
// it with --instr-atstart=no, or, in a build without valgrind/callgrind.h, collects inside
// measured_steps() with --toggle-collect). Prints the layout and, run natively, the wall
// time per coarse step (informative only).
#ifdef LBSTALL_HAVE_CALLGRIND_H
#include <valgrind/callgrind.h>
#else
#define CALLGRIND_START_INSTRUMENTATION
#define CALLGRIND_STOP_INSTRUMENTATION
#endif
#ifdef _OPENMP
#include <omp.h>
#endif

#include <chrono>
#include <cstdio>
#include <exception>
#include <string>

#include "bench/study_grid.hpp"
#include "cases/driver/airfoil.hpp"
#include "cases/driver/body_flow.hpp"
#include "cases/driver/cli.hpp"

using namespace lbstall;

namespace {

template <typename T>
[[gnu::noinline]] void measured_steps(bodyflow::BodyFlow<T>& flow, int steps) {
  CALLGRIND_START_INSTRUMENTATION;
  for (int k = 0; k < steps; ++k) flow.advance();
  CALLGRIND_STOP_INSTRUMENTATION;
}

template <typename T>
int run_case(const std::string& real, int nose_levels, int steps) {
  constexpr int kWarmup = 2;
  const bodyflow::AirfoilSpec spec = bench::case_a_spec(nose_levels);
  bodyflow::Setup s = bench::case_a_setup(spec);
  const double fine_steps = double((kWarmup + steps) << (bodyflow::total_levels(spec) - 1));
  s.motion = bench::pitch_up(s, spec, fine_steps);
  bodyflow::BodyFlow<T> flow(s);
  for (int k = 0; k < kWarmup; ++k) flow.advance();
  const auto t0 = std::chrono::steady_clock::now();
  measured_steps(flow, steps);
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  long cells = 0;
  for (long c : flow.grid().cells_per_level()) cells += c;
  const double updates = flow.cell_updates_per_fine_step() * flow.fine_steps_per_advance();
  int threads = 1;
#ifdef _OPENMP
  threads = omp_get_max_threads();
#endif
  std::printf("step_count: case_a default layout, nose_levels %d, %s, KBC, pitching; %d levels, %ld cells, "
              "%.0f cell updates and %d finest steps per coarse step; %d measured coarse steps after %d warm-up; "
              "%d thread(s), %.3f s per coarse step (wall time, not a benchmark)\n",
              nose_levels, real.c_str(), flow.grid().levels(), cells, updates, flow.fine_steps_per_advance(), steps,
              kWarmup, threads, dt / steps);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string real = "double";
  int nose_levels = 2, steps = 2;
  cli::Parser cli("step_count",
                  "The study step (Case A's default layout, pitching, KBC) for an instruction count:\n"
                  "2 warm-up coarse steps, then --steps coarse steps with callgrind's instrumentation on\n"
                  "(bench/callgrind_step.sh runs it).");
  cli.option("real", real, "stored real type: float | double");
  cli.option("nose-levels", nose_levels, "nose levels round the swept leading edge, [0, 5] (Case A's default: 2)");
  cli.option("steps", steps, "measured coarse steps, [1, 1000]");
  cli.parse(argc, argv);
  if (real != "float" && real != "double") cli.fail("--real", "must be float or double, got '" + real + "'");
  if (nose_levels < 0 || nose_levels > bodyflow::kMaxNoseLevels) cli.fail("--nose-levels", "must be in [0, 5]");
  if (steps < 1 || steps > 1000) cli.fail("--steps", "must be in [1, 1000]");
  try {
    return real == "float" ? run_case<float>(real, nose_levels, steps) : run_case<double>(real, nose_levels, steps);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "step_count: %s\n", e.what());
    return 2;
  }
}
