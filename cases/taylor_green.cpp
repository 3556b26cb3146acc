// taylor_green: the decaying Taylor-Green vortex on a doubly periodic lattice, the basic
// validation of the lbm/ core (collision operators, streaming, float storage). Writes the
// kinetic energy and the L2 velocity error against the analytic solution over time, and
// field snapshots with an XDMF sidecar. Units in the file: lengths in the box side L,
// velocities in U, time in L/U.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <memory>
#include <new>
#include <string>

#include "cases/driver/checkpoint.hpp"
#include "cases/driver/run_support.hpp"
#include "cases/taylor_green.hpp"
#include "lbm/io/snapshot.hpp"
#include "lbm/kernel.hpp"

using namespace lbstall;

namespace {

struct Options : run::RunFlags {
  int n = 128;
  double re = 100, ma = 0.1, tau = 0, t_end = 1, sample_every = 0.01, snapshot_every = 0.25;
  std::string collision = "bgk", real = LBSTALL_DEFAULT_REAL;
};

// One run: the lattice, the run file and the time loop's own state, which with the lattice
// is what a checkpoint holds.
// The members are set up in the order they are declared (the lattice and every check before the
// run file exists).
template <typename T>
struct TaylorGreenRun {
  TaylorGreenRun(const Options& o, const cli::Parser& cli, CollisionKind kind, double tau)
      : o(o), cli(cli), tau(tau), block(allocate()), relax{kind, 1 / tau},
        checkpoints(o.checkpoint, "taylor_green", config, steps_per_t) {}

  const Options& o;
  const cli::Parser& cli;
  const double tau;
  const taylor_green::Setup s{o.n, o.ma * std::sqrt(d2q9::cs2), tau};
  const double steps_per_t = o.n / s.u0;  // lattice steps per L/U
  const long total = std::lround(o.t_end * steps_per_t);
  const long sample = std::clamp(std::lround(std::min(o.sample_every * steps_per_t, 1e15)), 1L, total);
  // Snapshots evenly spaced over the run, the last one at t_end, at most one per step.
  const long snap_count =
      o.snapshot_every > 0 ? std::clamp(std::lround(std::min(o.t_end / o.snapshot_every, 1e15)), 1L, total) : 1;
  long snap_step(long k) const { return std::lround(double(k) * total / snap_count); }

  std::unique_ptr<Block<T>> block;
  Block<T>& b = *block;
  const Relaxation relax;
  const io::Scales scales{double(o.n), s.u0, 0, 0};
  std::vector<io::XdmfGrid> grids;
  int snapshots = 0;
  long next_snap = 1, first = 1;
  std::uint64_t samples = 0;
  taylor_green::Errors last{};
  const std::string xmf = std::filesystem::path(o.out).replace_extension(".xmf").string();
  const std::string config = run::configuration(cli);
  run::Checkpointer checkpoints;
  std::unique_ptr<io::H5File> file;

  // The lattice first: a size the machine cannot hold is a flag error, not a crash after
  // the output file exists.
  std::unique_ptr<Block<T>> allocate() const {
    run::require_memory(cli, "--n", 2 * population_bytes({LevelRect{0, 0, o.n, o.n}}, sizeof(T)));
    try {
      return std::make_unique<Block<T>>(o.n, o.n);
    } catch (const std::bad_alloc&) {
      cli.fail("--n", "a " + std::to_string(o.n) + "^2 lattice does not fit in memory");
    }
  }

  void save(io::StateWriter& w, long step) const {
    w.section("taylor_green");
    b.save_state(w);
    w.put(std::int64_t(step));
    w.put(std::int64_t(next_snap));
    w.put(std::int32_t(snapshots));
    w.put(samples);
    w.put(last);
    io::save_xdmf_grids(w, grids);
  }
  run::Resumed load(io::StateReader& in) {
    in.section("taylor_green");
    b.load_state(in);
    first = static_cast<long>(in.get<std::int64_t>()) + 1;
    next_snap = static_cast<long>(in.get<std::int64_t>());
    snapshots = in.get<std::int32_t>();
    in.get(samples);
    in.get(last);
    grids = io::load_xdmf_grids(in);
    return run::Resumed{first - 1, samples, snapshots};
  }

  // The run file, created or (restarting) continued, with its root attributes; a new run
  // starts from the analytic field, with its first sample and snapshot.
  void open_outputs() {
    file = run::open_run(cli, o.out, checkpoints, config, total, [&](io::StateReader& in) { return load(in); });
    run::write_parameters(*file, cli, "taylor_green");
    file->set_attribute("/", "tau_lattice", tau);
    file->set_attribute("/", "nu_lattice", s.nu());
    file->set_attribute("/", "u_lattice", s.u0);
    file->set_attribute("/", "re_effective", s.u0 * o.n / s.nu());
    file->set_attribute("/", "steps", static_cast<std::int64_t>(total));
    if (first == 1) {
      taylor_green::initialise(b, s);
      write_sample(0);
      write_snap(0);
    } else {
      io::write_xdmf(xmf, o.out, grids);
    }
  }

  taylor_green::Errors write_sample(long step) {
    const double t = step / steps_per_t;
    const Fields f = fields(b);
    const auto e = taylor_green::errors(s, f, step);
    const double e_ref = 0.5 * s.u0 * s.u0 * o.n * o.n / 2;  // energy of the initial field
    file->append("/timeseries/t", t);
    file->append("/timeseries/kinetic_energy", e.kinetic_energy / e_ref);
    file->append("/timeseries/kinetic_energy_analytic", e.energy_analytic / e_ref);
    file->append("/timeseries/l2_error", e.l2_velocity);
    ++samples;
    return e;
  }
  void write_snap(long step) {
    grids.push_back(io::write_snapshot(*file, io::snapshot_group(snapshots++), b, step / steps_per_t, scales));
    io::write_xdmf(xmf, o.out, grids);
    file->flush();
  }

  // The divergence check after `step`: if a cell is unstable, says so, records it and
  // writes a last snapshot; true then.
  bool diverged(long step) {
    const Instability bad = find_instability_where(b, StabilityLimits{}, [](int, int) { return false; });
    if (!bad.found) return false;
    std::fprintf(stderr, "taylor_green: diverged at t = %.6g (step %ld): %s at cell (%d, %d), rho %.4g, |u| %.4g; file kept, with a last snapshot\n",
                 step / steps_per_t, step, bad.what, bad.x, bad.y, bad.rho, bad.speed);
    file->set_attribute("/", "diverged_at", step / steps_per_t);
    write_snap(step);
    return true;
  }

  // The steps, samples, snapshots and checkpoints; the exit code.
  int step_loop() {
    run::catch_stop_signals();
    run::Progress progress(total, double(o.n) * o.n, o.quiet, 2.0, first - 1);
    // The divergence check reads every cell once; every 64 steps it costs ~1.5% of a run.
    constexpr long kCheckEvery = 64;
    for (long step = first; step <= total; ++step) {
      lbstall::step(b, relax);
      if ((step % kCheckEvery == 0 || step == total) && diverged(step)) return 3;
      if (step % sample == 0 || step == total) {
        last = write_sample(step);
        file->flush();
      }
      if (step == snap_step(next_snap)) {
        write_snap(step);
        ++next_snap;
      }
      char note[64];
      std::snprintf(note, sizeof note, "L2 error %.3e", last.l2_velocity);
      progress.update(step, step / steps_per_t, o.t_end, note);
      if (const int code = checkpoints.after_step(step, total, step / steps_per_t, *file,
                                                  [&](io::StateWriter& w) { save(w, step); });
          code >= 0)
        return code;
    }
    progress.finish(o.t_end);
    write_summary();
    return 0;
  }

  void write_summary() const {
    if (!o.quiet)
      std::fprintf(stderr, "final L2 velocity error %.4e, E/E_analytic %.6f -> %s\n", last.l2_velocity,
                   last.kinetic_energy / last.energy_analytic, o.out.c_str());
  }
};

template <typename T>
int run(const Options& o, const cli::Parser& cli, CollisionKind kind, double tau) {
  TaylorGreenRun<T> tg(o, cli, kind, tau);
  tg.open_outputs();
  return tg.step_loop();
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  o.out = "taylor_green.h5";
  cli::Parser cli("taylor_green",
                  "Decaying Taylor-Green vortex on an N x N periodic D2Q9 lattice; writes energy and\n"
                  "L2 error vs the analytic solution (/timeseries) and field snapshots to HDF5 + XDMF.\n"
                  "Time in L/U (L the box side), Re = U L / nu, Ma = U / c_s.");
  cli.group("Resolution");
  cli.option("n", o.n, "lattice cells per side N (>= 8)");
  cli.group("Flow");
  cli.option("re", o.re, "Reynolds number U L / nu (> 0); with --tau, replaced by the Re it implies");
  cli.option("ma", o.ma, "Mach number U / c_s, in (0, 0.3)");
  cli.option("tau", o.tau, "relaxation time (> 0.5); 0 = derive it from --re");
  cli.group("Numerics");
  cli.option("collision", o.collision, "collision operator: bgk | rr | kbc");
  cli.option("real", o.real, "stored real type: float | double");
  cli.group("Run");
  cli.option("t-end", o.t_end, "end time in L/U (> 0)");
  cli.group("Output");
  cli.option("sample-every", o.sample_every, "time-series interval in L/U (> 0)");
  cli.option("snapshot-every", o.snapshot_every, "field-snapshot interval in L/U (0 or longer than the run: first and last only)");
  o.add_run_flags(cli, "L/U");
  cli.parse(argc, argv);

  if (o.n < 8) cli.fail("--n", "must be at least 8, got " + std::to_string(o.n));
  if (o.n > 16384) cli.fail("--n", "must be at most 16384 (19 GB in double), got " + std::to_string(o.n));
  if (!(o.ma > 0 && o.ma < 0.3)) cli.fail("--ma", "must be in (0, 0.3): the lattice is weakly compressible");
  CollisionKind kind;
  if (!parse_collision(o.collision, kind)) cli.fail("--collision", "must be bgk, rr or kbc, got '" + o.collision + "'");
  if (o.real != "float" && o.real != "double") cli.fail("--real", "must be float or double, got '" + o.real + "'");
  double tau = o.tau;
  if (!(o.re > 0)) cli.fail("--re", "must be > 0");
  if (o.tau == 0) {
    tau = d2q9::tau_of_viscosity(o.ma * std::sqrt(d2q9::cs2) * o.n / o.re);
    if (!(tau > 0.5)) cli.fail("--re", "too large: tau rounds to 1/2 (zero viscosity)");
  } else if (!(o.tau > 0.5)) {
    cli.fail("--tau", "must be > 0.5 (tau <= 1/2 means zero or negative viscosity)");
  } else if (!(o.tau <= 10)) {
    cli.fail("--tau", "must be <= 10 (beyond, the lattice's viscosity error dominates: Re = U N / nu < 1 anyway)");
  } else {
    // --tau sets the viscosity; record the Reynolds number it implies.
    o.re = o.ma * std::sqrt(d2q9::cs2) * o.n / d2q9::viscosity(o.tau);
  }
  if (!(o.t_end > 0)) cli.fail("--t-end", "must be > 0");
  {
    const double steps = o.t_end * o.n / (o.ma * std::sqrt(d2q9::cs2));
    if (steps < 1) cli.fail("--t-end", "shorter than one lattice step");
    if (steps > 1e12) cli.fail("--t-end", "more than 1e12 lattice steps");
  }
  if (!(o.sample_every > 0 && o.sample_every <= o.t_end)) cli.fail("--sample-every", "must be in (0, --t-end]");
  // Longer than the run: the first and the last snapshot only, as 0.
  if (!(o.snapshot_every >= 0 && o.snapshot_every <= 1e9)) cli.fail("--snapshot-every", "must be in [0, 1e9]");
  o.check_run_flags(cli, o.t_end);

  return run::guarded("taylor_green", [&] {
    return o.real == "float" ? run<float>(o, cli, kind, tau) : run<double>(o, cli, kind, tau);
  });
}
