#include "cases/driver/run_support.hpp"

#include "cases/driver/checkpoint.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace lbstall::run {

void RunFlags::add_run_flags(cli::Parser& cli, const char* time_unit) {
  cli.group("Output");
  cli.option("out", out, "output HDF5 file (an .xmf sidecar beside it lists its snapshots for ParaView)");
  cli.group("Run");
  cli.option("threads", threads, "OpenMP threads (0 = all cores)");
  cli.flag("quiet", quiet, "no progress line");
  checkpoint.add_flags(cli, time_unit);
}

namespace {
// --out: a file name (not the sidecar's), in a folder that exists and is writable, checked
// with the other flags (so that --write-config writes a run that can start).
void check_output_path(const cli::Parser& cli, const std::string& path) {
  if (path.empty()) cli.fail("--out", "must not be empty");
  // The XDMF sidecar takes the run file's name with .xmf: a run file named so would be
  // overwritten by its own sidecar.
  if (std::filesystem::path(path).extension() == ".xmf") cli.fail("--out", "must not end in .xmf (the sidecar's name)");
  require_writable_path(cli, "--out", path);
}
}  // namespace

void RunFlags::check_run_flags(const cli::Parser& cli, double t_end) {
  check_output_path(cli, out);
  if (threads < 0 || threads > 4096) cli.fail("--threads", "must be in [0, 4096]");
  checkpoint.check(cli, t_end, out);
#ifdef _OPENMP
  // More threads than cores spin-wait on each other at every barrier of the sweeps. The
  // runtime reads its wait policy (OMP_WAIT_POLICY) when it loads, before main (libgomp's
  // initialize_env is a constructor), so it cannot be made passive here: cap at the cores
  // this process may use. The flag's value is kept as given (the run file records it).
  const int cores = omp_get_num_procs();
  int use = threads;
  if (threads > cores) {
    cli.warn("--threads", std::to_string(threads) + " is more than the " + std::to_string(cores) +
                              " cores (omp_get_num_procs); using " + std::to_string(cores) +
                              " (more would spin-wait oversubscribed)");
    use = cores;
  }
  if (use > 0) omp_set_num_threads(use);
#else
  if (threads > 1) cli.fail("--threads", "this build has no OpenMP (LBSTALL_OPENMP=OFF)");
#endif
}

const char* code_version() { return LBSTALL_VERSION_STRING; }

std::unique_ptr<io::H5File> open_output(const cli::Parser& cli, const std::string& path, bool continuing) {
  check_output_path(cli, path);
  try {
    return std::make_unique<io::H5File>(path, continuing ? io::H5File::Mode::append : io::H5File::Mode::create);
  } catch (const std::exception& e) {
    cli.fail("--out", e.what());
  }
}

void write_parameters(io::H5File& file, const cli::Parser& cli, const std::string& case_name) {
  file.set_attribute("/", "case", case_name);
  file.set_attribute("/", "code_version", std::string(code_version()));
  file.set_attribute("/", "configuration", configuration(cli));
  // The options as --write-config writes them: postproc/run_config.py RUN.h5 > RUN.toml,
  // and `BINARY --config RUN.toml` repeats the run.
  const auto config = cli.config_text();
  file.set_attribute("/", "config_toml", config.problem.empty() ? config.text : kNotAConfig + config.problem + "\n");
  for (const auto& [name, text] : cli.values()) {
    double v;
    if (!cli.is_text(name) && cli::parse_double(text, v))
      file.set_attribute("/", name, v);
    else
      file.set_attribute("/", name, text);
  }
}

void require_memory(const cli::Parser& cli, const std::string& flag, double bytes) {
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  double kb = 0;
  while (meminfo >> key >> kb) {
    if (key == "MemAvailable:") {
      if (bytes > 1024 * kb) {
        char text[160];
        std::snprintf(text, sizeof text, "the run needs about %.1f GB of memory, %.1f GB are available", bytes / 1e9,
                      1024 * kb / 1e9);
        cli.fail(flag, text);
      }
      return;
    }
    meminfo.ignore(256, '\n');
  }
}

int guarded(const char* program, const std::function<int()>& body) {
  try {
    return body();
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "%s: out of memory during the run; the run file keeps what was written up to its last flush\n", program);
  } catch (const std::runtime_error& e) {
    // What the file layer throws (lbm/io): the disk, not the physics.
    std::fprintf(stderr, "%s: --out: %s (disk full or removed?); the run file keeps what was written up to its last flush\n",
                 program, e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: internal error: %s; the run file keeps what was written up to its last flush\n", program,
                 e.what());
  }
  return 2;
}

Progress::Progress(long total_steps, double cells_per_step, bool quiet, double interval_s, long first_step)
    : total_(total_steps), cells_(cells_per_step), quiet_(quiet), interval_(interval_s),
      start_(Clock::now()), last_(start_), first_(first_step), last_step_(first_step) {}

void Progress::update(long step, double t, double t_end, const std::string& note) {
  if (quiet_) return;
  const auto now = Clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (since < interval_) return;
  const double mlups = (step - last_step_) * cells_ / since / 1e6;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double left = step > first_ ? elapsed * double(total_ - step) / double(step - first_) : 0;
  std::fprintf(stderr, "t = %.4g / %.4g%s%s | %.0f MLUPS | %.0f s left\n", t, t_end,
               note.empty() ? "" : " | ", note.c_str(), mlups, left);
  last_ = now;
  last_step_ = step;
}

void Progress::finish(double t) {
  if (quiet_) return;
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  std::fprintf(stderr, "done: t = %.4g after %.1f s (%.0f MLUPS average)\n", t, elapsed,
               double(total_ - first_) * cells_ / std::max(elapsed, 1e-9) / 1e6);
}

}  // namespace lbstall::run
