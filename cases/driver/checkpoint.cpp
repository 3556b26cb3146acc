#include "cases/driver/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "cases/driver/run_support.hpp"

namespace lbstall::run {
namespace {

constexpr const char* kFormat = "lbstall checkpoint 1";

// Set by the handler (which may run on any thread), read by the loop: lock-free atomic.
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void on_stop_signal(int sig) {
  g_signal.store(sig, std::memory_order_relaxed);
  // The next one of the same kind is the default action: a user pressing ^C twice means it.
  std::signal(sig, SIG_DFL);
}

// FNV-1a, 64 bit: cheap, and any flipped or lost byte changes it.
std::string checksum(const std::vector<unsigned char>& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

// fsync of a file or a directory; false on failure.
bool sync_path(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  ::close(fd);
  return ok;
}

// Flags a restart may change, since they do not alter the run: threads (a run and its
// restarts are bitwise the same at 1 and 2 threads, and a checkpoint of one thread count
// restarted at another: tests/check_restart.sh), progress, the output's name and the
// checkpoint flags. Not --t-end: the snapshot schedule, the last sample and (Case A/B) the
// finest level's extent follow from it.
const std::set<std::string> kRestartFree = {"threads", "quiet", "out", "checkpoint-every", "checkpoint", "restart",
                                             "stop-at"};

// The same file, however spelled (the files need not exist yet).
bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  const auto ca = std::filesystem::weakly_canonical(a, ec);
  if (ec) return a == b;
  const auto cb = std::filesystem::weakly_canonical(b, ec);
  return ec ? a == b : ca == cb;
}

}  // namespace

void CheckpointOptions::add_flags(cli::Parser& cli, const char* time_unit) {
  const std::string u = time_unit;
  cli.group("Run");
  cli.option("checkpoint-every", every,
             "write a checkpoint every this much simulated time (" + u + "; 0: none, but SIGINT/SIGTERM still write one)");
  cli.option("checkpoint", path, "checkpoint file (default: the --out file's name with .checkpoint.h5)");
  cli.option("restart", restart, "continue the run of this checkpoint (same flags, same --t-end)");
  cli.option("stop-at", stop_at, "write a checkpoint and stop at this time (" + u + "; 0: run to --t-end)");
}

void require_writable_path(const cli::Parser& cli, const std::string& flag, const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) cli.fail(flag, "'" + path + "' is a directory");
  const std::filesystem::path dir = std::filesystem::absolute(path, ec).parent_path();
  if (ec || !std::filesystem::is_directory(dir, ec) || ::access(dir.c_str(), W_OK) != 0)
    cli.fail(flag, "cannot write into '" + dir.string() + "'");
}

void CheckpointOptions::check(const cli::Parser& cli, double t_end, const std::string& out) {
  if (!(every >= 0 && every <= 1e9)) cli.fail("--checkpoint-every", "must be in [0, 1e9]");
  if (!(stop_at >= 0 && stop_at <= 1e9)) cli.fail("--stop-at", "must be in [0, 1e9]");
  if (stop_at > 0 && stop_at >= t_end) cli.fail("--stop-at", "must be before --t-end");
  const bool beside_out = path.empty();  // then its folder is --out's, which check_run_flags checks
  if (beside_out) path = std::filesystem::path(out).replace_extension(".checkpoint.h5").string();
  if (std::filesystem::path(path).extension() == ".tmp") cli.fail("--checkpoint", "must not end in .tmp (the partial file's name)");
  const std::string sidecar = std::filesystem::path(out).replace_extension(".xmf").string();
  for (const std::string& mine : {path, path + ".tmp"})
    if (same_file(mine, out) || same_file(mine, sidecar))
      cli.fail("--checkpoint", "must differ from --out and its sidecar (also as '" + mine + "')");
  if (std::filesystem::path(path).extension() == ".xmf") cli.fail("--checkpoint", "must not end in .xmf (the sidecar's name)");
  // Where the checkpoint goes must be writable now, not first found out at the first
  // checkpoint, hours into the run.
  if (!beside_out) require_writable_path(cli, "--checkpoint", path);
  if (restarting()) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(restart, ec)) cli.fail("--restart", "no such file '" + restart + "'");
    if (same_file(restart, out)) cli.fail("--restart", "is the run file (--out), not a checkpoint");
  }
}

std::string configuration(const cli::Parser& cli) {
  std::string text;
  for (const auto& [name, value] : cli.values())
    if (!kRestartFree.count(name)) text += "--" + name + " " + value + "\n";
  return text;
}

namespace {
// A positive time in loop steps (at least one), 0 for 0 (never).
long loop_steps(double t, double steps_per_unit_time) {
  return t > 0 ? std::max(1L, std::lround(std::min(t * steps_per_unit_time, 1e15))) : 0L;
}
}  // namespace

Checkpointer::Checkpointer(const CheckpointOptions& o, std::string program, std::string configuration,
                           double steps_per_unit_time)
    : o_(o), program_(std::move(program)), configuration_(std::move(configuration)), file_(o.path),
      every_(loop_steps(o.every, steps_per_unit_time)), stop_step_(loop_steps(o.stop_at, steps_per_unit_time)) {}

void Checkpointer::check_resume(const cli::Parser& cli, long k, long last) const {
  if (k >= last) cli.fail("--t-end", "the checkpoint is at its end already: nothing left to run");
  if (stop_step_ != 0 && stop_step_ <= k) cli.fail("--stop-at", "the checkpoint is at or past it already");
}

bool Checkpointer::due(long k) const {
  return (every_ > 0 && k % every_ == 0) || (stop_step_ > 0 && k == stop_step_) || stop_signal() != 0;
}

bool Checkpointer::stop(long k) const { return (stop_step_ > 0 && k == stop_step_) || stop_signal() != 0; }

void Checkpointer::write(double t, const std::function<void(io::StateWriter&)>& fill) const {
  io::StateWriter w;
  fill(w);
  const std::string tmp = file_ + ".tmp";
  try {
    {
      io::H5File f(tmp);
      f.set_attribute("/", "format", std::string(kFormat));
      f.set_attribute("/", "case", program_);
      f.set_attribute("/", "code_version", std::string(code_version()));
      f.set_attribute("/", "configuration", configuration_);
      f.set_attribute("/", "t", t);
      f.set_attribute("/", "checksum", checksum(w.bytes()));
      f.write_bytes("/state", w.bytes());
      f.close();  // throws if the last writes fail: then the old checkpoint stays
    }
    // On disk before it replaces the last good one, and the rename on disk after it.
    if (!sync_path(tmp, false)) throw std::runtime_error("cannot sync '" + tmp + "'");
    std::filesystem::rename(tmp, file_);
    const std::filesystem::path dir = std::filesystem::absolute(file_).parent_path();
    sync_path(dir.string(), true);
  } catch (const std::exception& e) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    std::fprintf(stderr, "%s: --checkpoint: cannot write '%s' (%s); the last checkpoint is kept\n", program_.c_str(),
                 file_.c_str(), e.what());
    std::exit(2);
  }
}

int Checkpointer::after_step(long k, long last, double t, io::H5File& run_file,
                             const std::function<void(io::StateWriter&)>& fill) const {
  if (!due(k) || k >= last) return -1;
  run_file.sync();  // the checkpoint must never be ahead of the run file on disk
  write(t, fill);
  return stop(k) ? stopped(t) : -1;
}

int Checkpointer::stopped(double t) const {
  const int sig = stop_signal();
  std::fprintf(stderr, "%s: %s at t = %.6g; checkpoint '%s' written; continue with the same flags and --restart %s\n",
               program_.c_str(), sig == SIGINT ? "interrupted (SIGINT)" : sig == SIGTERM ? "terminated (SIGTERM)" : "stopped (--stop-at)",
               t, file_.c_str(), file_.c_str());
  return sig ? 128 + sig : 0;
}

std::vector<unsigned char> Checkpointer::read_restart(const cli::Parser& cli) const {
  const std::string& path = o_.restart;
  try {
    io::H5File f(path, io::H5File::Mode::read);
    std::string format, kase, version, config, sum;
    if (!f.get_attribute("/", "format", format) || format != kFormat)
      cli.fail("--restart", "'" + path + "' is not an lbstall checkpoint");
    f.get_attribute("/", "case", kase);
    if (kase != program_) cli.fail("--restart", "'" + path + "' is a checkpoint of " + kase + ", not of " + program_);
    f.get_attribute("/", "code_version", version);
    if (version != code_version())
      cli.fail("--restart", "'" + path + "' was written by lbstall " + version + ", this is " + code_version() +
                                " (a restart is exact only with the same binary)");
    f.get_attribute("/", "configuration", config);
    if (config != configuration_) {
      // Name the first flag that differs.
      std::size_t a = 0;
      while (a < config.size() && a < configuration_.size() && config[a] == configuration_[a]) ++a;
      const std::size_t line = configuration_.rfind('\n', a == 0 ? 0 : a - 1);
      const std::size_t start = line == std::string::npos || a == 0 ? 0 : line + 1;
      const std::string mine = configuration_.substr(start, configuration_.find('\n', start) - start);
      cli.fail("--restart", "'" + path + "' is from another configuration (first difference at '" + mine +
                                "'); restart with the flags of the checkpointed run");
    }
    std::vector<unsigned char> state = f.read_bytes("/state");
    if (!f.get_attribute("/", "checksum", sum) || sum != checksum(state))
      cli.fail("--restart", "'" + path + "' is damaged (checksum mismatch)");
    return state;
  } catch (const std::exception& e) {
    cli.fail("--restart", std::string("cannot read checkpoint: ") + e.what());
  }
}

void restore(const std::vector<unsigned char>& image, const cli::Parser& cli,
             const std::function<void(io::StateReader&)>& load, const std::string& hint) {
  try {
    io::StateReader in(image);
    load(in);
    in.finish();
  } catch (const io::StateError& e) {
    cli.fail("--restart", e.what() + hint);
  }
}

std::unique_ptr<io::H5File> open_run(const cli::Parser& cli, const std::string& out, const Checkpointer& checkpoints,
                                     const std::string& configuration, long last_step,
                                     const std::function<Resumed(io::StateReader&)>& load, const std::string& hint) {
  // Every case's checks have passed where --write-config writes the options and stops:
  // here, before any output (and, restarting, once the checkpoint is read and matches).
  if (!checkpoints.restarting()) {
    cli.write_config_if_asked();
    return open_output(cli, out);
  }
  Resumed at;
  restore(checkpoints.read_restart(cli), cli, [&](io::StateReader& in) { at = load(in); }, hint);
  checkpoints.check_resume(cli, at.step, last_step);
  cli.write_config_if_asked();
  auto file = open_output(cli, out, true);
  resume_run_file(cli, *file, configuration, at.samples, at.snapshots);
  return file;
}

void catch_stop_signals() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

int stop_signal() { return g_signal.load(std::memory_order_relaxed); }

void resume_run_file(const cli::Parser& cli, io::H5File& file, const std::string& configuration,
                     std::uint64_t samples, int snapshots) {
  try {
    std::string config;
    if (!file.get_attribute("/", "configuration", config) || config != configuration)
      cli.fail("--out", "'" + file.filename() + "' is not the run file of this checkpoint (another configuration)");
    for (const std::string& name : file.children("/timeseries")) {
      const std::string path = "/timeseries/" + name;
      const std::size_t n = file.read(path).size();
      if (n < samples)
        cli.fail("--out", "'" + file.filename() + "' holds " + std::to_string(n) + " samples of " + name +
                              ", the checkpoint " + std::to_string(samples) + ": not this run's file");
      file.truncate(path, samples);
    }
    // A divergence recorded after the checkpoint is not this run's any more.
    if (file.exists("/divergence")) file.remove("/divergence");
    file.remove_attribute("/", "diverged_at");
    for (const char* group : {"/snapshots", "/surface"})
      for (const std::string& name : file.children(group)) {
        char* end = nullptr;
        const long index = std::strtol(name.c_str(), &end, 10);
        if (end && *end == '\0' && index >= snapshots) file.remove(std::string(group) + "/" + name);
      }
    file.flush();
  } catch (const std::exception& e) {
    cli.fail("--out", std::string("cannot continue the run file: ") + e.what());
  }
}

}  // namespace lbstall::run
