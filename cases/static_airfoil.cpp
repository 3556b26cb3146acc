// A NACA 4-digit airfoil at a fixed angle of attack in a free stream: the validation case
// of the airfoil geometry, the refined grid around it and the far field, and the steady or
// shedding reference the study's pitching runs start from.
//
// Lengths in chords c, velocities in U, time in c/U, Re = U c / nu, Ma = U / c_s. cl and cd
// in wind axes (lift normal to the free stream), cm about the quarter chord, nose-up
// positive, all over q c (q c^2 for cm) with q = rho U^2 / 2 (DESIGN.md §2). Snapshot
// coordinates are relative to the pivot (the quarter chord).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>


#include "cases/driver/airfoil.hpp"
#include "cases/driver/body_flow.hpp"
#include "cases/driver/body_output.hpp"
#include "cases/driver/checkpoint.hpp"
#include "cases/driver/cli.hpp"
#include "cases/driver/run_support.hpp"
#include "lbm/io/snapshot.hpp"

using namespace lbstall;

namespace {

struct Options : run::RunFlags {
  std::string naca = "0012";
  double alpha = 5;  // degrees
  double re = 1000, ma = 0.1;
  int cells_per_chord = 64;
  int levels = 4;
  double domain = 20;     // square side, chords
  double pad = 0.15;      // finest region beyond the airfoil, chords
  double margin = 0.5;    // each coarser region beyond the finer one, chords
  double sponge = 2;      // sponge width, chords
  std::string collision = "kbc";  // the operator that runs the study's Re (see body_flow.hpp)
  std::string real = LBSTALL_DEFAULT_REAL;
  double t_end = 20, sample_every = 0.02, snapshot_every = 0;
  bodyflow::SensorOptions sensors;
  bodyflow::NoseOptions nose{0, 0.1, 0.01, 0.0};  // no nose levels, no wake pad: the validation layout
};

// One run: the flow, the run file and the time loop's position, which with the flow and
// the snapshot list is what a checkpoint holds.
// The members are set up in the order they are declared (the flow and every check before the
// run file exists).
template <typename T>
struct StaticAirfoilRun {
  StaticAirfoilRun(const Options& o, const cli::Parser& cli, const bodyflow::Setup& setup, double steps_per_t)
      : o(o), cli(cli), steps_per_t(steps_per_t), flow(bodyflow::make_flow<T>(cli, setup, "--pad", "--cells-per-chord")),
        checkpoints(o.checkpoint, "static_airfoil", config, steps_per_t / per),
        surface(boundary::naca_surface(std::get<geometry::Naca4>(flow->body().shape()), o.sensors.surface_points)),
        snapshots(o.out, N, U, flow->body().pose().pivot) {
    if (const std::string why = bodyflow::sensor_zone_problem(*flow, surface, o.sensors.bef_xi, o.sensors.lesp_xi);
        !why.empty())
      cli.fail(o.nose.levels > 0 ? "--nose-xi" : "--pad", why);
  }

  const Options& o;
  const cli::Parser& cli;
  const double steps_per_t;
  std::unique_ptr<bodyflow::BodyFlow<T>> flow;
  const double N = double(o.cells_per_chord << o.nose.levels), U = o.ma * std::sqrt(d2q9::cs2), q = 0.5 * U * U * N;
  const int per = flow->fine_steps_per_advance();
  const long total = static_cast<long>(std::ceil(o.t_end * steps_per_t / per));
  const long sample = std::max<long>(1, std::lround(o.sample_every * steps_per_t / per));
  const long snap = o.snapshot_every > 0 ? std::max<long>(1, std::lround(o.snapshot_every * steps_per_t / per)) : 0;
  const std::string config = run::configuration(cli);
  run::Checkpointer checkpoints;
  const boundary::Surface surface;
  bodyflow::SnapshotWriter<T> snapshots;
  long k0 = 0;
  std::uint64_t samples = 0;
  std::unique_ptr<io::H5File> file;

  void save(io::StateWriter& w, long k) const {
    w.section("static_airfoil");
    flow->save_state(w);
    w.put(std::int64_t(k));
    w.put(samples);
    snapshots.save_state(w);
  }
  run::Resumed load(io::StateReader& in) {
    in.section("static_airfoil");
    flow->load_state(in);
    k0 = static_cast<long>(in.get<std::int64_t>());
    in.get(samples);
    snapshots.load_state(in);
    return run::Resumed{k0, samples, snapshots.count()};
  }

  // The run file, created or (restarting) continued, with its root attributes.
  void open_outputs() {
    file = run::open_run(cli, o.out, checkpoints, config, total, [&](io::StateReader& in) { return load(in); });
    if (o.checkpoint.restarting()) snapshots.write_sidecar();
    run::write_parameters(*file, cli, "static_airfoil");
    file->set_attribute("/", "tau_finest", 1 / flow->grid().relaxation(0).omega);
    file->set_attribute("/", "fine_steps_per_unit_time", steps_per_t);
  }
  void snapshot(double t) { snapshots.write(*file, *flow, surface, flow->measure(surface, U, N), t); }

  // The time series at output sample t: the loads, the sensors and the surface force; the
  // sensors' reading.
  bodyflow::SensorReading write_sample(double t, double cl, double cd, double cm) {
    const double a = o.alpha * std::numbers::pi / 180;
    file->append("/timeseries/t", t);
    file->append("/timeseries/alpha", o.alpha);
    file->append("/timeseries/cd", cd);
    file->append("/timeseries/cl", cl);
    file->append("/timeseries/cm", cm);
    // Body axes, for comparison with sources that report normal and chordwise forces.
    file->append("/timeseries/cn", cl * std::cos(a) + cd * std::sin(a));
    // The sensor and the surface force (pressure + friction), a check of the exchange.
    const bodyflow::SensorReading r = bodyflow::read_sensors(*flow, surface, o.sensors, U, N, o.re);
    const boundary::WallLoad F = boundary::surface_force(surface, r.values, N, flow->body_now_in_block().pose().pivot);
    file->append("/timeseries/lesp", r.lesp);
    file->append("/timeseries/bef", r.bef);
    file->append("/timeseries/bef_exact", r.bef_exact);
    file->append("/timeseries/cd_surface", F.fx / q);
    file->append("/timeseries/cl_surface", F.fy / q);
    file->append("/timeseries/cm_surface", -F.mz / (q * N));
    return r;
  }

  // The steps, output samples, snapshots and checkpoints; the exit code.
  int step_loop() {
    run::catch_stop_signals();
    run::Progress progress(total * per, flow->cell_updates_per_fine_step(), o.quiet, 2.0, k0 * per);
    for (long k = k0 + 1; k <= total; ++k) {
      flow->advance();
      const double t = flow->fine_steps() / steps_per_t;
      if (k % sample == 0 || k == total) {
        const auto L = flow->take_interval().load;
        // The stream is along +x, so wind axes are the lab axes; nose-up is clockwise (-z).
        const double cd = L.fx / q, cl = L.fy / q, cm = -L.mz / (q * N);
        const bodyflow::SensorReading r = write_sample(t, cl, cd, cm);
        const double lesp = r.lesp, bef = r.bef;
        ++samples;
        if (bodyflow::report_divergence(*file, "static_airfoil", *flow, t, N, "c", U, std::isfinite(cd + cl + cm),
                                        samples % bodyflow::kCellCheckSamples == 0)) {
          snapshot(t);
          return 3;
        }
        char note[128];
        std::snprintf(note, sizeof note, "cl %.4f cd %.4f cm %+.4f LESP %.4f BEF %+.4f", cl, cd, cm, lesp, bef);
        progress.update(k * per, t, o.t_end, note);
        file->flush();
      }
      if ((snap && k % snap == 0) || k == total) snapshot(t);
      if (const int code = checkpoints.after_step(k, total, t, *file, [&](io::StateWriter& w) { save(w, k); }); code >= 0)
        return code;
    }
    progress.finish(o.t_end);
    file->flush();
    return 0;
  }
};

template <typename T>
int run(const Options& o, const cli::Parser& cli, const bodyflow::Setup& setup, double steps_per_t) {
  StaticAirfoilRun<T> airfoil(o, cli, setup, steps_per_t);
  airfoil.open_outputs();
  return airfoil.step_loop();
}

void add_flags(cli::Parser& cli, Options& o) {
  cli.group("Flow");
  cli.option("naca", o.naca, "NACA 4-digit section");
  cli.option("alpha", o.alpha, "angle of attack in degrees, (-90, 90)");
  cli.option("re", o.re, "Reynolds number U c / nu (> 0)");
  cli.option("ma", o.ma, "Mach number U / c_s, (0, 0.3)");
  cli.group("Resolution");
  cli.option("cells-per-chord", o.cells_per_chord, "cells per chord on the airfoil's level (>= 16)");
  cli.option("levels", o.levels, "levels from the airfoil's outwards, [1, 8]");
  o.nose.add_flags(cli, "finer levels round the leading edge, each 2x finer, [0, 5] (0: none)");
  cli.option("domain", o.domain, "side of the square domain in chords (the pivot at its centre)");
  cli.option("pad", o.pad, "the airfoil's level beyond the airfoil, chords");
  cli.option("level-margin", o.margin, "each coarser region beyond the finer one, chords");
  cli.option("sponge", o.sponge, "sponge width on the outflow, top and bottom, chords (0: none)");
  cli.group("Numerics");
  cli.option("collision", o.collision, "collision operator: bgk | rr | kbc");
  cli.option("real", o.real, "stored real type: float | double");
  cli.group("Run");
  cli.option("t-end", o.t_end, "end time in c/U (> 0)");
  cli.group("Output");
  cli.option("sample-every", o.sample_every, "time-series interval in c/U (> 0)");
  cli.option("snapshot-every", o.snapshot_every, "snapshot and surface interval in c/U (0: the last only)");
  o.sensors.add_flags(cli);
  o.add_run_flags(cli, "c/U");
}

// The checks of the flags (exit 2 naming the flag); the collision operator they select.
CollisionKind check_flags(const cli::Parser& cli, const Options& o) {
  if (!(std::abs(o.alpha) < 90)) cli.fail("--alpha", "must be in (-90, 90) degrees");
  if (!(o.re > 0)) cli.fail("--re", "must be > 0");
  if (!(o.ma > 0 && o.ma < 0.3)) cli.fail("--ma", "must be in (0, 0.3): the lattice is weakly compressible");
  if (o.cells_per_chord < 16) cli.fail("--cells-per-chord", "must be at least 16");
  if (o.cells_per_chord > 8192) cli.fail("--cells-per-chord", "must be at most 8192");
  if (o.levels < 1 || o.levels > 8) cli.fail("--levels", "must be in [1, 8]");
  if (!(o.domain >= 3 && o.domain <= 1000)) cli.fail("--domain", "must be in [3, 1000] chords");
  if (!(o.pad > 0 && o.pad <= 5)) cli.fail("--pad", "must be in (0, 5] chords");
  if (!(o.margin > 0 && o.margin <= 20)) cli.fail("--level-margin", "must be in (0, 20] chords");
  if (!(o.sponge >= 0 && o.sponge < 0.25 * o.domain)) cli.fail("--sponge", "must be in [0, domain/4)");
  CollisionKind kind;
  if (!parse_collision(o.collision, kind)) cli.fail("--collision", "must be bgk, rr or kbc, got '" + o.collision + "'");
  if (o.real != "float" && o.real != "double") cli.fail("--real", "must be float or double, got '" + o.real + "'");
  if (!(o.t_end > 0)) cli.fail("--t-end", "must be > 0");
  if (o.t_end * (o.cells_per_chord << std::clamp(o.nose.levels, 0, bodyflow::kMaxNoseLevels)) / (o.ma * std::sqrt(d2q9::cs2)) > 1e12) cli.fail("--t-end", "more than 1e12 lattice steps");
  if (!(o.sample_every > 0 && o.sample_every <= o.t_end)) cli.fail("--sample-every", "must be in (0, --t-end]");
  if (!(o.snapshot_every >= 0 && o.snapshot_every <= o.t_end)) cli.fail("--snapshot-every", "must be in [0, --t-end]");
  o.sensors.check(cli);
  o.nose.check(cli, o.sensors, false);
  if ((o.cells_per_chord << o.nose.levels) > 16384) cli.fail("--nose-levels", "more than 16384 cells per chord at the nose");
  return kind;
}

// The airfoil's layout from the flags.
bodyflow::AirfoilSpec make_spec(const Options& o, CollisionKind kind) {
  bodyflow::AirfoilSpec spec;
  spec.naca = o.naca;
  spec.alpha_min = spec.alpha_max = o.alpha * std::numbers::pi / 180;
  spec.re = o.re;
  spec.ma = o.ma;
  spec.cells_per_chord = o.cells_per_chord;
  spec.levels = o.levels;
  o.nose.apply(spec, 0);
  spec.domain = o.domain;
  spec.pad = o.pad;
  spec.margin = o.margin;
  spec.sponge = o.sponge;
  spec.collision = kind;
  return spec;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  o.out = "static_airfoil.h5";
  cli::Parser cli("static_airfoil",
                  "A NACA 4-digit airfoil at a fixed angle of attack in a free stream, on nested refined\n"
                  "levels with a far field (velocity inflow, pressure outflow, sponges). Writes /timeseries\n"
                  "(t, alpha, cd, cl, cm, cn, lesp, bef, bef_exact, and the surface-integrated cd, cl, cm),\n"
                  "surface distributions (/surface) and vorticity snapshots (HDF5 + XDMF). Lengths in chords,\n"
                  "time in c/U, Re = U c / nu, Ma = U / c_s.");
  add_flags(cli, o);
  cli.parse(argc, argv);
  const CollisionKind kind = check_flags(cli, o);
  o.check_run_flags(cli, o.t_end);

  const bodyflow::AirfoilSpec spec = make_spec(o, kind);
  bodyflow::Setup s;
  try {
    s = bodyflow::airfoil_setup(spec);
  } catch (const std::invalid_argument& e) {
    cli.fail_from(e, "--levels");
  }
  const double steps_per_t = bodyflow::finest_cells_per_chord(spec) / bodyflow::lattice_velocity(spec);
  return run::guarded("static_airfoil", [&] {
    return o.real == "float" ? run<float>(o, cli, s, steps_per_t) : run<double>(o, cli, s, steps_per_t);
  });
}
