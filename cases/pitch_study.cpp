#include "cases/pitch_study.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <vector>


#include "cases/driver/airfoil.hpp"
#include "cases/driver/body_flow.hpp"
#include "cases/driver/body_output.hpp"
#include "cases/driver/checkpoint.hpp"
#include "cases/driver/cli.hpp"
#include "cases/driver/run_support.hpp"
#include "lbm/io/snapshot.hpp"

namespace lbstall::study {
namespace {

struct Options : run::RunFlags {
  std::string control = "none";
  std::string preset = "default";
  int cells_per_chord = 0, levels = 0;  // 0: the preset's
  bodyflow::NoseOptions nose;          // nose.levels -1: the preset's
  double domain = 0;
  std::string naca = "0012";
  double re = 2e5, ma = 0.1;
  std::string collision = "kbc";
  std::string real = LBSTALL_DEFAULT_REAL;
  double t_end = 0, sample_every = 0.01, snapshot_every = 0;
  double t_settle = 4;         // static run at alpha0 before t = 0
  double sensor_filter = 0.2;  // time constant of the causal filter the trackers see
  double wall_fade = bodyflow::kMovingWallFade;  // cells, boundary::Walls::fade
  bodyflow::SensorOptions sensors;
  std::string snapshot_alphas, snapshot_times;  // comma-separated lists
};

// Resolution presets: cells per chord on the airfoil's level and its levels (the coarsest
// then has 8 cells per chord), in a 40-chord domain (20 c each way, DESIGN.md §3), plus two
// nose levels round the swept leading edge: 512 / 1024 / 2048 cells per chord where the
// stall sensors read the flow (the leading-edge radius, 0.0158 c, is 8 / 16 / 32 cells).
struct Preset {
  const char* name;
  int cells_per_chord, levels, nose_levels;
};
constexpr Preset kPresets[] = {{"quick", 128, 5, 2}, {"default", 256, 6, 2}, {"fine", 512, 7, 2}};

// "10,12.5,15" -> {10, 12.5, 15}; false on anything else.
bool parse_list(const std::string& text, std::vector<double>& values) {
  values.clear();
  std::size_t begin = 0;
  while (begin <= text.size() && !text.empty()) {
    const std::size_t end = std::min(text.find(',', begin), text.size());
    double v;
    if (!cli::parse_double(text.substr(begin, end - begin), v)) return false;
    values.push_back(v);
    begin = end + 1;
  }
  return true;
}

// The body follows the controller's plan; the walls of a finest step are those at its
// half step (body_flow.hpp), between the controller's steps. settle_steps: the finest
// steps of settling before t = 0.
bodyflow::Setup with_controlled_motion(bodyflow::Setup setup, control::Controller& controller, double steps_per_t,
                                       double settle_steps) {
  const geometry::Pose rest = setup.body.pose();
  setup.motion = [&controller, rest, steps_per_t, settle_steps](double steps) {
    const control::PitchState c = controller.command((steps - settle_steps) / steps_per_t);
    geometry::Pose p = rest;
    p.alpha = c.alpha;
    p.alpha_dot = c.alpha_dot / steps_per_t;  // rad per finest step
    return p;
  };
  return setup;
}

constexpr double deg = 180 / 3.14159265358979323846;

// /events: the first firing of the controller, and every firing as arrays.
void write_events(io::H5File& file, const control::Controller& controller) {
  const control::ControlEvent e = controller.first_event();
  file.set_attribute("/events", "t_trigger", e.t_trigger);
  file.set_attribute("/events", "alpha_trigger", e.alpha_trigger * deg);
  file.set_attribute("/events", "t_end_control", e.t_end_control);
  file.set_attribute("/events", "count", static_cast<std::int64_t>(controller.events().size()));
  // Every firing (Case B re-arms): the same three per event, and the angle each blends to.
  // Without events the arrays are removed: a run file resumed from a checkpoint before
  // its first trigger must not keep the arrays of the run that was cut short.
  if (controller.events().empty()) {
    for (const char* name : {"t_trigger_all", "alpha_trigger_all", "t_end_control_all", "alpha_target_all"})
      file.remove_attribute("/events", name);
  } else {
    std::vector<double> tt, at, te, target;
    for (const control::ControlEvent& ev : controller.events()) {
      tt.push_back(ev.t_trigger);
      at.push_back(ev.alpha_trigger * deg);
      te.push_back(ev.t_end_control);
      target.push_back(controller.target_of(ev) * deg);
    }
    file.set_attribute("/events", "t_trigger_all", tt);
    file.set_attribute("/events", "alpha_trigger_all", at);
    file.set_attribute("/events", "t_end_control_all", te);
    file.set_attribute("/events", "alpha_target_all", target);
  }
}

// One run of the study: its layout, the flow, the controller and the run file, and the
// time loop's own state, which with the flow, the controller and the snapshot list is what
// a checkpoint holds. Loop steps k = -settle + 1 ... 0 settle the flow at alpha0, k = 1
// ... total are the run (t = k per / steps_per_t); k0 is the last step done.
// The members are set up in the order they are declared (the flow and every check before the
// run file exists).
template <typename T>
struct StudyRun {
  StudyRun(const Options& o, const cli::Parser& cli, const bodyflow::Setup& setup, const bodyflow::AirfoilSpec& spec,
           control::Controller& controller, const char* program, const std::vector<double>& snap_alphas,
           const std::vector<double>& snap_times)
      : o(o), cli(cli), spec(spec), controller(controller), program(program), snap_alphas(snap_alphas),
        snap_times(snap_times), rest(setup.body.pose()),
        flow(bodyflow::make_flow<T>(cli, with_controlled_motion(setup, controller, steps_per_t, settle_steps), "--domain",
                                    "--cells-per-chord")),
        checkpoints(o.checkpoint, program, config, steps_per_t / per),
        surface(boundary::naca_surface(std::get<geometry::Naca4>(flow->body().shape()), o.sensors.surface_points)),
        snapshots(o.out, N, U, rest.pivot) {
    if (const std::string why = bodyflow::sensor_zone_problem(*flow, surface, o.sensors.bef_xi, o.sensors.lesp_xi);
        !why.empty())
      cli.fail(spec.nose_levels > 0 ? "--nose-xi" : "--cells-per-chord", why);
  }

  const Options& o;
  const cli::Parser& cli;
  const bodyflow::AirfoilSpec& spec;
  control::Controller& controller;
  const char* program;
  const std::vector<double>& snap_alphas;
  const std::vector<double>& snap_times;
  const double N = bodyflow::finest_cells_per_chord(spec), U = bodyflow::lattice_velocity(spec), steps_per_t = N / U;
  const double q = 0.5 * U * U * N;
  const geometry::Pose rest;
  // The run starts from uniform flow; --t-settle c/U at rest at alpha0 come first, so that
  // t = 0 (the start of the motion) finds the flow about the static airfoil, as the paper's
  // runs start from the static solution, not from the impulsive start's transient.
  // Whole coarsest steps of settling, so that t = 0 falls on a step of every level and the
  // body's clock is the time series' clock.
  const int per = 1 << (bodyflow::total_levels(spec) - 1);
  const long settle = static_cast<long>(std::ceil(o.t_settle * steps_per_t / per));
  const double settle_steps = double(settle) * per;
  std::unique_ptr<bodyflow::BodyFlow<T>> flow;
  const long total = static_cast<long>(std::ceil(o.t_end * steps_per_t / per));
  const long sample = std::max<long>(1, std::lround(o.sample_every * steps_per_t / per));
  const long snap = o.snapshot_every > 0 ? std::max<long>(1, std::lround(o.snapshot_every * steps_per_t / per)) : 0;
  const std::string config = run::configuration(cli);
  run::Checkpointer checkpoints;
  long k0 = -settle;
  double lesp_f = 0, bef_f = 0, t_last = 0;
  std::uint64_t samples = 0;
  std::vector<char> alpha_taken = std::vector<char>(snap_alphas.size(), 0);
  std::vector<char> time_taken = std::vector<char>(snap_times.size(), 0);
  const boundary::Surface surface;
  bodyflow::SnapshotWriter<T> snapshots;
  std::unique_ptr<io::H5File> file;
  const double t_warm = controller.params().tracking.t_warm;

  // The run file, created or (restarting) continued, with its root attributes and /events.
  void open_outputs() {
    file = run::open_run(cli, o.out, checkpoints, config, total, [&](io::StateReader& in) { return load(in); },
                         " (Case A/B size the finest level for the angles up to --t-end: restart with the original --t-end)");
    if (o.checkpoint.restarting()) snapshots.write_sidecar();
    run::write_parameters(*file, cli, program);
    file->set_attribute("/", "tau_finest", 1 / flow->grid().relaxation(0).omega);
    file->set_attribute("/", "fine_steps_per_unit_time", steps_per_t);
    file->set_attribute("/", "cells_per_chord_used", static_cast<std::int64_t>(spec.cells_per_chord));
    file->set_attribute("/", "levels_used", static_cast<std::int64_t>(spec.levels));
    file->set_attribute("/", "nose_levels_used", static_cast<std::int64_t>(spec.nose_levels));
    file->set_attribute("/", "finest_cells_per_chord", static_cast<std::int64_t>(N));
    file->set_attribute("/", "domain_used", spec.domain);
    file->set_attribute("/", "sample_interval_used", sample * per / steps_per_t);
    file->create_group("/events");
  }

  run::Resumed load(io::StateReader& in) {
    in.section("pitch study");
    flow->load_state(in);
    controller.load_state(in);
    k0 = static_cast<long>(in.get<std::int64_t>());
    in.get(lesp_f);
    in.get(bef_f);
    in.get(t_last);
    in.get(samples);
    in.get_exact(alpha_taken, alpha_taken.size(), "the --snapshot-alphas marks");
    in.get_exact(time_taken, time_taken.size(), "the --snapshot-times marks");
    snapshots.load_state(in);
    return run::Resumed{k0, samples, snapshots.count()};
  }
  void save(io::StateWriter& w, long k) const {
    w.section("pitch study");
    flow->save_state(w);
    controller.save_state(w);
    w.put(std::int64_t(k));
    w.put(lesp_f);
    w.put(bef_f);
    w.put(t_last);
    w.put(samples);
    w.put(alpha_taken);
    w.put(time_taken);
    snapshots.save_state(w);
  }
  int checkpoint_after(long k, double t) {
    return checkpoints.after_step(k, total, t, *file, [&](io::StateWriter& w) { save(w, k); });
  }

  // The time series at output sample t: the commanded motion, the loads, the sensors and
  // the controller's state.
  void append_sample(double t, const control::PitchState& cmd, double cl, double cd, double cm,
                     const bodyflow::SensorReading& r) {
    file->append("/timeseries/t", t);
    file->append("/timeseries/alpha", cmd.alpha * deg);
    file->append("/timeseries/alpha_dot", cmd.alpha_dot);
    file->append("/timeseries/alpha_ddot", cmd.alpha_ddot);
    file->append("/timeseries/cl", cl);
    file->append("/timeseries/cd", cd);
    file->append("/timeseries/cm", cm);
    file->append("/timeseries/lesp", r.lesp);
    file->append("/timeseries/bef", r.bef);
    file->append("/timeseries/bef_exact", r.bef_exact);
    file->append("/timeseries/lesp_filtered", lesp_f);
    file->append("/timeseries/bef_filtered", bef_f);
    // Before the warm-up the trackers hold a placeholder reference: no sigma to report.
    file->append("/timeseries/sigma_lesp", t < t_warm ? NAN : controller.sigma_lesp());
    file->append("/timeseries/sigma_bef", t < t_warm ? NAN : controller.sigma_bef());
    file->append("/timeseries/control_state", static_cast<double>(controller.state()));
  }

  // Snapshots: at the interval, when alpha first passes each listed angle (rising), at
  // each listed time, at every trigger instant (fired), and at the end.
  bool snapshot_due(long k, double t, const control::PitchState& cmd, bool fired) {
    bool take = (snap && k % snap == 0) || k == total || fired;
    for (std::size_t j = 0; j < snap_alphas.size(); ++j)
      if (!alpha_taken[j] && cmd.alpha * deg >= snap_alphas[j]) {
        alpha_taken[j] = 1;
        take = true;
      }
    for (std::size_t j = 0; j < snap_times.size(); ++j)
      if (!time_taken[j] && t >= snap_times[j]) {
        time_taken[j] = 1;
        take = true;
      }
    return take;
  }

  // The sensors and the controller, every coarsest step (what a controller sampling at
  // that rate would see), the output samples, snapshots and checkpoints; the exit code.
  int step_loop() {
    run::catch_stop_signals();
    if (!o.quiet && k0 < 0) std::fprintf(stderr, "%s: settling %.3g c/U at alpha0\n", program, -k0 * per / steps_per_t);
    write_events(*file, controller);
    run::Progress progress((total + settle) * per, flow->cell_updates_per_fine_step(), o.quiet, 2.0, (k0 + settle) * per);
    for (long k = k0 + 1; k <= total; ++k) {
      flow->advance();
      const double t = k * per / steps_per_t;
      if (k <= 0) {
        // Settling: nothing sampled; its loads are not the run's.
        if (k == 0) flow->take_interval();
        progress.update((k + settle) * per, t, o.t_end, "settling at alpha0");
        if (const int code = checkpoint_after(k, t); code >= 0) return code;
        continue;
      }
      const bodyflow::SensorReading r = bodyflow::read_sensors(*flow, surface, o.sensors, U, N, o.re);
      const boundary::SurfaceValues& sv = r.values;
      const double lesp = r.lesp, bef = r.bef;
      // The trackers see the sensors through a causal first-order filter: the raw signals
      // jump by 5-30% between coarse steps as cells change between solid and fluid
      // (tests/test_airfoil_stability.cpp), which a 5% threshold would take for stall.
      const double a = o.sensor_filter > 0 ? std::min(1.0, (t - t_last) / o.sensor_filter) : 1.0;
      lesp_f = k == 1 ? lesp : lesp_f + a * (lesp - lesp_f);
      bef_f = k == 1 ? bef : bef_f + a * (bef - bef_f);
      t_last = t;
      const std::size_t fired = controller.events().size();
      const control::PitchState cmd = controller.step(t, lesp_f, bef_f);
      if (controller.events().size() != fired) {
        write_events(*file, controller);
        if (!o.quiet)
          std::fprintf(stderr, "%s: control fires at t = %.4f, alpha = %.3f deg (%s)\n", program, t, cmd.alpha * deg,
                       o.control.c_str());
      }
      if (k % sample == 0 || k == total) {
        const auto L = flow->take_interval().load;
        const double cd = L.fx / q, cl = L.fy / q, cm = -L.mz / (q * N);
        append_sample(t, cmd, cl, cd, cm, r);
        ++samples;
        // The divergence check (every level's cells every kCellCheckSamples output samples)
        // and the loads' and sensors' own NaN at every one.
        if (bodyflow::report_divergence(*file, program, *flow, t, N, "c", U, std::isfinite(cd + cl + cm + lesp + bef),
                                        samples % bodyflow::kCellCheckSamples == 0)) {
          snapshots.write(*file, *flow, surface, sv, t);
          return 3;
        }
        char note[128];
        std::snprintf(note, sizeof note, "alpha %.2f deg | cl %.3f | LESP %.4f | BEF %+.1f | %s", cmd.alpha * deg, cl,
                      lesp, bef, std::string(control::name(controller.state())).c_str());
        progress.update((k + settle) * per, t, o.t_end, note);
        file->flush();
      }
      if (snapshot_due(k, t, cmd, controller.events().size() != fired)) snapshots.write(*file, *flow, surface, sv, t);
      if (const int code = checkpoint_after(k, t); code >= 0) return code;
    }
    progress.finish(o.t_end);
    file->flush();
    return 0;
  }
};

template <typename T>
int run(const Options& o, const cli::Parser& cli, const bodyflow::Setup& setup, const bodyflow::AirfoilSpec& spec,
        control::Controller& controller, const char* program, const std::vector<double>& snap_alphas,
        const std::vector<double>& snap_times) {
  StudyRun<T> study(o, cli, setup, spec, controller, program, snap_alphas, snap_times);
  study.open_outputs();
  return study.step_loop();
}

void add_flags(cli::Parser& cli, Options& o, control::MotionParams& motion, control::ControllerParams& ctl,
               bool case_b) {
  cli.group("Control");
  cli.option("control", o.control, "which criterion triggers control: none | bef | lesp");
  cli.group("Resolution");
  cli.option("preset", o.preset,
             "resolution: quick (128 cells/c on the airfoil, 5 levels, 2 nose levels: 512 at the nose) | default "
             "(256, 6, 2: 1024) | fine (512, 7, 2: 2048)");
  cli.option("cells-per-chord", o.cells_per_chord, "cells per chord on the airfoil's level (0: the preset's)");
  cli.option("levels", o.levels, "levels from the airfoil's outwards (0: the preset's)");
  o.nose.add_flags(cli, "finer levels round the swept leading edge, each 2x finer, [0, 5] (-1: the preset's; 0: none)");
  cli.option("domain", o.domain, "side of the square domain in chords (0: 40)");
  cli.group("Flow");
  cli.option("naca", o.naca, "symmetric NACA 4-digit section (00xx)");
  cli.option("re", o.re, "Reynolds number U c / nu (> 0)");
  cli.option("ma", o.ma, "Mach number U / c_s, (0, 0.3)");
  cli.group("Numerics");
  cli.option("collision", o.collision, "collision operator: kbc | rr | bgk");
  cli.option("real", o.real, "stored real type: float | double");
  cli.group("Motion");
  cli.option("alpha0", motion.alpha0_deg, "angle at t = 0, degrees");
  cli.option("t-ramp", motion.t_ramp, "tanh start time scale t_r");
  if (case_b) {
    cli.option("amplitude", motion.amplitude_deg, "amplitude A of the modulated sinusoid, degrees");
    cli.option("omega", motion.omega, "angular frequency, rad per unit t");
    cli.option("t-center", motion.t_center, "centre t_c of the Gaussian envelope");
    cli.option("t-width", motion.t_width, "width t_w of the Gaussian envelope");
  } else {
    cli.option("pitch-rate", motion.pitch_rate, "final pitch rate alpha_dot_0, rad per unit t");
  }
  cli.group("Control");
  cli.option("sigma-ctrl", ctl.tracking.sigma_ctrl, "trigger threshold on sigma, in (-1, 0)");
  cli.option("t-warm", ctl.tracking.t_warm, "warm-up before the references track, >= 0");
  cli.option("alpha-target", ctl.alpha_target_deg,
             "angle control blends to, degrees, [0, 90): a magnitude, signed as alpha at the trigger");
  cli.option("blend-time", ctl.blend_time, "t*_end - t*, > 0");
  if (case_b) {
    cli.option("resume-length", ctl.resume_length, "logistic resumption length L, > 0");
    cli.option("resume-epsilon", ctl.resume_epsilon, "logistic start value eps, in (0, 0.5)");
  }
  cli.group("Run");
  cli.option("t-end", o.t_end, "end time in c/U (> 0)");
  cli.option("t-settle", o.t_settle, "static run at alpha0 before t = 0, c/U (>= 0; not in the output)");
  cli.group("Output");
  cli.option("sample-every", o.sample_every, "time-series interval in c/U (> 0; the controller steps every coarsest step)");
  cli.option("snapshot-every", o.snapshot_every, "field and surface snapshot interval in c/U (0: the last only)");
  cli.group("Control");
  cli.option("sensor-filter", o.sensor_filter, "time constant (c/U) of the causal filter between sensors and trackers, >= 0 (0: raw)");
  cli.group("Numerics");
  cli.option("wall-fade", o.wall_fade, "cells near the moving wall that fade out of (into) the flow before they turn solid (fluid), [0, 0.5] (0: off)");
  cli.group("Output");
  cli.option("snapshot-alphas", o.snapshot_alphas, "also snapshot when alpha first rises past each of these angles (deg, comma-separated)");
  cli.option("snapshot-times", o.snapshot_times, "also snapshot at these times (c/U, comma-separated)");
  o.sensors.add_flags(cli);
  o.add_run_flags(cli, "c/U");
}

// The checks of the flags on their own (exit 2 naming the flag); the preset and the
// collision operator they select.
const Preset& check_flags(const cli::Parser& cli, const Options& o, CollisionKind& kind) {
  const Preset* preset = nullptr;
  for (const Preset& p : kPresets)
    if (o.preset == p.name) preset = &p;
  if (!preset) cli.fail("--preset", "must be quick, default or fine, got '" + o.preset + "'");
  if (o.cells_per_chord != 0 && (o.cells_per_chord < 16 || o.cells_per_chord > 8192))
    cli.fail("--cells-per-chord", "must be 0 or in [16, 8192]");
  if (o.levels != 0 && (o.levels < 1 || o.levels > 10)) cli.fail("--levels", "must be 0 or in [1, 10]");

  if (o.domain != 0 && !(o.domain >= 4 && o.domain <= 1000)) cli.fail("--domain", "must be 0 or in [4, 1000] chords");
  if (o.naca.size() != 4 || o.naca.substr(0, 2) != "00")
    cli.fail("--naca", "must be a symmetric 4-digit section 00xx, got '" + o.naca + "'");
  if (!(o.re > 0)) cli.fail("--re", "must be > 0");
  if (!(o.ma > 0 && o.ma < 0.3)) cli.fail("--ma", "must be in (0, 0.3): the lattice is weakly compressible");
  if (!parse_collision(o.collision, kind)) cli.fail("--collision", "must be kbc, rr or bgk, got '" + o.collision + "'");
  if (o.real != "float" && o.real != "double") cli.fail("--real", "must be float or double, got '" + o.real + "'");
  if (!(o.t_end > 0)) cli.fail("--t-end", "must be > 0");
  if (!(o.t_settle >= 0 && o.t_settle <= 100)) cli.fail("--t-settle", "must be in [0, 100] c/U");
  if (!(o.sensor_filter >= 0 && o.sensor_filter <= 10)) cli.fail("--sensor-filter", "must be in [0, 10] c/U");
  if (!(o.wall_fade >= 0 && o.wall_fade <= 0.5)) cli.fail("--wall-fade", "must be in [0, 0.5] cells");
  if (!(o.sample_every > 0 && o.sample_every <= o.t_end)) cli.fail("--sample-every", "must be in (0, --t-end]");
  if (!(o.snapshot_every >= 0 && o.snapshot_every <= o.t_end)) cli.fail("--snapshot-every", "must be in [0, --t-end]");
  o.sensors.check(cli);
  o.nose.check(cli, o.sensors, true);
  return *preset;
}

// The airfoil's layout: the preset's resolution where the flags leave it, and a finest
// level that covers every angle the run can take (exit 2 naming the flag to blame).
bodyflow::AirfoilSpec make_spec(const cli::Parser& cli, const Options& o, const Preset* preset, CollisionKind kind,
                                const control::PrescribedMotion& prescribed, const control::ControllerParams& ctl,
                                bool case_b) {
  bodyflow::AirfoilSpec spec;
  spec.naca = o.naca;
  spec.re = o.re;
  spec.ma = o.ma;
  spec.cells_per_chord = o.cells_per_chord ? o.cells_per_chord : preset->cells_per_chord;
  spec.levels = o.levels ? o.levels : preset->levels;
  o.nose.apply(spec, preset->nose_levels);
  if (bodyflow::finest_cells_per_chord(spec) > 16384)
    cli.fail("--nose-levels", "more than 16384 cells per chord at the nose");
  spec.domain = o.domain ? o.domain : 40;
  spec.pad = 0.08;
  spec.margin = 0.25;
  spec.collision = kind;
  // The finest level covers every angle the run can take: the prescribed motion's range
  // over the run and the control target, which takes the sign of alpha at the trigger
  // (DESIGN.md §2): +|target| if the motion has alpha >= 0 anywhere, -|target| if it has
  // alpha < 0 (the commanded alpha stays between the two, so a motion that is never
  // negative never fires at alpha < 0: Case A's level is what it was).
  // Sampled at least every 0.01 c/U (the motions vary on >= 1/omega >= 0.2 c/U).
  spec.alpha_min = std::numeric_limits<double>::infinity();
  spec.alpha_max = -spec.alpha_min;
  double rate_max = 0;
  const long angle_samples = std::clamp(static_cast<long>(std::ceil(o.t_end / 0.01)), 4000L, 1000000L);
  for (long k = 0; k <= angle_samples; ++k) {
    const control::PitchState p = prescribed.at(o.t_end * double(k) / double(angle_samples));
    spec.alpha_min = std::min(spec.alpha_min, p.alpha);
    spec.alpha_max = std::max(spec.alpha_max, p.alpha);
    rate_max = std::max(rate_max, std::abs(p.alpha_dot));
  }
  const double target = std::abs(ctl.alpha_target_deg) * control::kRadPerDegree;
  if (spec.alpha_max >= 0) {
    spec.alpha_min = std::min(spec.alpha_min, target);
    spec.alpha_max = std::max(spec.alpha_max, target);
  }
  if (spec.alpha_min < 0) {
    spec.alpha_min = std::min(spec.alpha_min, -target);
    spec.alpha_max = std::max(spec.alpha_max, -target);
  }
  // The trailing edge, 0.75 c from the pivot, must stay well below the lattice's speed
  // limit: 1.5 rad per c/U moves it at 1.1 U (the paper's rates: 0.05 and 0.17).
  if (!(rate_max <= 1.5))
    cli.fail(case_b ? "--omega" : "--pitch-rate",
             "the motion pitches faster than 1.5 rad per c/U" + std::string(case_b ? " (amplitude x omega)" : ""));
  if (spec.cells_per_chord / (1 << (spec.levels - 1)) < 2)
    cli.fail("--levels", "too many for the resolution: the coarsest level would have < 2 cells per chord");
  return spec;
}

}  // namespace

int run_pitch_study(int argc, char** argv, const StudyDefaults& d) {
  Options o;
  o.t_end = d.t_end;
  o.out = std::string(d.program) + ".h5";
  control::MotionParams motion = d.motion;
  control::ControllerParams ctl = d.controller;
  const bool case_b = motion.kind == control::MotionKind::gaussian_sine;
  cli::Parser cli(d.program, d.summary);
  add_flags(cli, o, motion, ctl, case_b);
  cli.parse(argc, argv);

  CollisionKind kind;
  const Preset& preset = check_flags(cli, o, kind);
  o.check_run_flags(cli, o.t_end);
  std::vector<double> snap_alphas, snap_times;
  if (!parse_list(o.snapshot_alphas, snap_alphas)) cli.fail("--snapshot-alphas", "must be numbers separated by commas");
  if (!parse_list(o.snapshot_times, snap_times)) cli.fail("--snapshot-times", "must be numbers separated by commas");
  try {
    ctl.mode = control::parse_control_mode(o.control);
  } catch (const std::invalid_argument& e) {
    cli.fail_from(e, "--help");
  }
  if (ctl.tracking.t_warm >= o.t_end) cli.fail("--t-warm", "must be shorter than the run (--t-end)");
  std::unique_ptr<control::PrescribedMotion> prescribed;
  std::unique_ptr<control::Controller> controller;
  try {
    prescribed = std::make_unique<control::PrescribedMotion>(motion);
    controller = std::make_unique<control::Controller>(ctl, *prescribed);
  } catch (const std::invalid_argument& e) {
    cli.fail_from(e, "--help");
  }

  const bodyflow::AirfoilSpec spec = make_spec(cli, o, &preset, kind, *prescribed, ctl, case_b);
  bodyflow::Setup setup;
  try {
    setup = bodyflow::airfoil_setup(spec);
  } catch (const std::invalid_argument& e) {
    cli.fail_from(e, "--help");
  }
  setup.wall_fade = o.wall_fade;
  {
    const double steps = o.t_end * bodyflow::finest_cells_per_chord(spec) / bodyflow::lattice_velocity(spec);
    if (steps > 1e12) cli.fail("--t-end", "more than 1e12 lattice steps");
  }
  geometry::Pose pose = setup.body.pose();
  pose.alpha = prescribed->at(0).alpha;
  setup.body.set_pose(pose);
  return run::guarded(d.program, [&] {
    return o.real == "float" ? run<float>(o, cli, setup, spec, *controller, d.program, snap_alphas, snap_times)
                             : run<double>(o, cli, setup, spec, *controller, d.program, snap_alphas, snap_times);
  });
}

}  // namespace lbstall::study
