// cases/driver/: the run machinery the case binaries share, so that a case is its set-up
// and its time loop: the flag parser (cli.hpp), the run file, its parameters and the
// progress line (this header), checkpoints, restart and a clean stop on signals
// (checkpoint.hpp), the body-in-a-grid driver that wires boundary/ onto lbm/'s refined grid
// (body_flow.hpp) with its snapshots (body_output.hpp), and the airfoil cases' layout and
// stall sensors (airfoil.hpp). It knows no particular case: the cases in cases/ compose it.
//
// This header: what every case binary does around its time loop: open the run file before
// any work (so an unwritable path is a clean error), record the code version and every
// parameter as root attributes, and report progress on stderr.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include "cases/driver/checkpoint.hpp"
#include "cases/driver/cli.hpp"
#include "lbm/io/hdf5_file.hpp"

namespace lbstall::run {

// The flags every case binary has: its run file, threads, progress and checkpoints. A
// case's Options derive from it.
struct RunFlags {
  std::string out;
  int threads = 0;
  bool quiet = false;
  CheckpointOptions checkpoint;
  void add_run_flags(cli::Parser& cli, const char* time_unit);
  // Checks them against the run's end time (exit 2 naming the flag) and sets the OpenMP
  // thread count.
  void check_run_flags(const cli::Parser& cli, double t_end);
};

// The code version compiled in (project version + git describe).
const char* code_version();

// Creates the run file (or, continuing a restarted run, reopens it) or exits 2 with
// "--out: cannot create ..." naming the path.
std::unique_ptr<io::H5File> open_output(const cli::Parser& cli, const std::string& path, bool continuing = false);

// Root attributes: case name, code version, every flag (numbers as float64, text options
// and switches as text), the configuration a restart must match (cases/driver/checkpoint.hpp),
// and the options as a config file (config_toml).
// (A run whose options a config file cannot hold, a '#' in --out say, gets kNotAConfig and
// the reason instead.)
void write_parameters(io::H5File& file, const cli::Parser& cli, const std::string& case_name);
inline constexpr const char* kNotAConfig = "# not a config file: ";

// Exits 2 naming `flag` if a run needing about `bytes` of memory would not fit in what the
// machine has available now (/proc/meminfo MemAvailable): allocations of Linux succeed
// beyond it and the kernel kills the process when the pages are touched, which is no
// error message. Checked before any allocation; silent where /proc/meminfo is missing.
void require_memory(const cli::Parser& cli, const std::string& flag, double bytes);

// Runs a case's time loop; an exception escaping it (the run file's disk full or gone,
// memory exhausted) is one line on stderr and exit code 2, never an abort: the run file
// keeps what its last flush wrote (lbm/io/hdf5_file.hpp), and the last checkpoint stays.
int guarded(const char* program, const std::function<int()>& body);

// A progress line at most every `interval` seconds: simulated time, a case-specific note,
// the step rate in MLUPS and the estimated time left. Silent when quiet.
class Progress {
 public:
  // first_step: where a restarted run starts counting.
  Progress(long total_steps, double cells_per_step, bool quiet, double interval_s = 2.0, long first_step = 0);
  void update(long step, double t, double t_end, const std::string& note = "");
  void finish(double t);

 private:
  using Clock = std::chrono::steady_clock;
  long total_;
  double cells_;
  bool quiet_;
  double interval_;
  Clock::time_point start_, last_;
  long first_, last_step_;
};

}  // namespace lbstall::run
