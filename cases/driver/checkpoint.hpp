// Long runs survive (DESIGN.md §5): checkpoints, restart, and a clean stop on SIGINT /
// SIGTERM, shared by every case binary.
//
// A checkpoint is an HDF5 file holding one state image (lbm/io/state.hpp: populations of
// every level, walls, body, controller, the time loop's position and what the run file
// holds so far) with the case, the code version, the run's configuration and a checksum
// as attributes. It is written under a temporary name, synced, and renamed over the last
// one: a crash while writing leaves the previous checkpoint intact. A restart rebuilds
// the run from the same flags, loads the image and continues the run file where the
// checkpoint left it (time series cut to its length, later snapshots removed), so that
// the restarted run's file is bitwise the uninterrupted run's (tests/check_restart.sh).
// Settling phases before t = 0 (Case A/B) are loop steps like the others (k <= 0).
#pragma once

#include <csignal>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cases/driver/cli.hpp"
#include "lbm/io/hdf5_file.hpp"
#include "lbm/io/state.hpp"

namespace lbstall::run {

struct CheckpointOptions {
  double every = 0;     // --checkpoint-every, simulated time; 0: none (SIGINT/SIGTERM still write one)
  std::string path;     // --checkpoint; "": the run file's name with .checkpoint.h5
  std::string restart;  // --restart FILE
  double stop_at = 0;   // --stop-at: checkpoint and stop there (a queue's time slice); 0: never

  void add_flags(cli::Parser& cli, const char* time_unit);
  // Checks the flags against the run's end time and output path (exit 2 naming the flag).
  void check(const cli::Parser& cli, double t_end, const std::string& out);
  bool restarting() const { return !restart.empty(); }
};

// Exits 2 naming `flag` unless a file can be created at `path` now: not a directory, in a
// folder that exists and is writable (found out before the run, not at its first write).
void require_writable_path(const cli::Parser& cli, const std::string& flag, const std::string& path);

// The run's configuration as text: every flag and its value except those a restart may
// change (end time, threads, progress, the checkpoint flags themselves, the output file).
std::string configuration(const cli::Parser& cli);

// What a case's loop calls: when to checkpoint, the signal flag, writing and reading.
class Checkpointer {
 public:
  // steps_per_unit_time: the loop's steps per unit of simulated time (coarsest steps for
  // refined grids), which turns --checkpoint-every and --stop-at into loop steps.
  Checkpointer(const CheckpointOptions& o, std::string program, std::string configuration,
               double steps_per_unit_time);

  // After step k of the loop: true if a checkpoint is due (interval, --stop-at, or a
  // signal arrived).
  bool due(long k) const;
  // True if the loop must end after this checkpoint (--stop-at or a signal).
  bool stop(long k) const;
  // Writes the checkpoint of simulated time t with the state `fill` writes. Exits 2 with a
  // message naming --checkpoint if the file cannot be written.
  void write(double t, const std::function<void(io::StateWriter&)>& fill) const;
  // What a loop calls after step k (time t) of a run ending at step `last`: if a
  // checkpoint is due, syncs the run file and writes one with `fill`; the exit code if the
  // run stops here (stopped()), else -1.
  int after_step(long k, long last, double t, io::H5File& run_file,
                 const std::function<void(io::StateWriter&)>& fill) const;
  // The exit code after stop(): 0 for --stop-at, 128 + signal number for a signal, with a
  // message on stderr saying how to continue.
  int stopped(double t) const;

  // The state image of --restart, checked against this run (case, code version,
  // configuration, checksum); exits 2 naming --restart on any mismatch or damage.
  std::vector<unsigned char> read_restart(const cli::Parser& cli) const;
  bool restarting() const { return o_.restarting(); }
  // After loading a checkpoint of loop step k, in a run that ends at step `last`: exit 2
  // naming --t-end or --stop-at if nothing is left to run or the stop is behind.
  void check_resume(const cli::Parser& cli, long k, long last) const;
  const std::string& file() const { return file_; }

 private:
  CheckpointOptions o_;
  std::string program_, configuration_, file_;
  long every_, stop_step_;
};

// Loads a state image (from Checkpointer::read_restart, called before the run file is
// reopened, so that a bad checkpoint leaves it untouched) with `load`, which reads what
// the case's checkpoints write; an image of another layout exits 2 naming --restart, with
// `hint` (what may have changed) appended.
void restore(const std::vector<unsigned char>& image, const cli::Parser& cli,
             const std::function<void(io::StateReader&)>& load, const std::string& hint = "");

// Where a loaded checkpoint leaves the loop and its run file.
struct Resumed {
  long step = 0;               // the loop step the checkpoint was written after
  std::uint64_t samples = 0;   // /timeseries length then
  int snapshots = 0;           // /snapshots/N, /surface/N with N below this then
};

// The run file of a case: created; or, with --restart, the checkpoint read and loaded by
// `load` (which returns where it leaves the run) and checked against this run before the
// file is reopened and cut back to it (resume_run_file). Nothing is touched if the
// checkpoint is bad. last_step: the loop's last step (--t-end).
std::unique_ptr<io::H5File> open_run(const cli::Parser& cli, const std::string& out, const Checkpointer& checkpoints,
                                     const std::string& configuration, long last_step,
                                     const std::function<Resumed(io::StateReader&)>& load, const std::string& hint = "");

// SIGINT and SIGTERM set a flag (the first one: a second one kills as usual) that
// Checkpointer::due() reads; 0 until one arrives.
void catch_stop_signals();
int stop_signal();

// Continues a run file from a checkpoint: every /timeseries dataset cut to `samples`
// values, /snapshots/N and /surface/N with N >= snapshots removed; exits 2 naming --out if
// the file is not the run the checkpoint belongs to (another configuration, fewer samples).
void resume_run_file(const cli::Parser& cli, io::H5File& file, const std::string& configuration,
                     std::uint64_t samples, int snapshots);

}  // namespace lbstall::run
