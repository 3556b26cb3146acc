// Flow past a circular cylinder: the validation case of the curved moving walls.
//
// --setup channel: the 2D benchmark of Schäfer & Turek (1996, "Benchmark computations of
// laminar flow around a cylinder", Notes Numer. Fluid Mech. 52, 547): channel 22 D x 4.1 D
// between no-slip walls, cylinder centre 2 D from the inlet and 2 D from the lower wall,
// parabolic inflow of mean velocity U (maximum 1.5 U), pressure outflow. Re = U D / nu,
// cd = 2 F_x / (rho U^2 D), cl likewise, time in D / U, dp = (p(front) - p(back)) / (rho U^2)
// at 0.5 D before and behind the centre (the benchmark's points (0.15, 0.2), (0.25, 0.2)).
// Reference values: Re = 20 (steady) cd 5.57-5.59, cl 0.0104-0.0110, dp 2.93-2.94 (0.1172-
// 0.1176 in the benchmark's units, rho U^2 = 0.04); Re = 100 (periodic) cd_max 3.22-3.24,
// cl_max 0.99-1.01, St 0.295-0.305.
//
// --setup unconfined: a cylinder in an open domain (far-field velocity, pressure outflow,
// sponge layers), optionally refined around it, free stream U (or at rest with
// --freestream 0, where U is the oscillation's velocity amplitude).
//
// --motion fixed | rotating (surface speed --rotation-rate x U, counter-clockwise) |
// oscillating in-line, x(t) = x_c - A sin(2 pi f t).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>


#include "cases/driver/body_flow.hpp"
#include "cases/driver/body_output.hpp"
#include "cases/driver/checkpoint.hpp"
#include "cases/driver/cli.hpp"
#include "cases/driver/run_support.hpp"
#include "lbm/io/snapshot.hpp"

using namespace lbstall;

namespace {

struct Options : run::RunFlags {
  std::string setup = "channel";
  std::string motion = "fixed";
  double re = 20;
  int cells_per_diameter = 20;
  double u_lattice = 0.02;  // U in lattice units (finest level): Ma error in cd ~ 0.3% here
  double rotation_rate = 0.5;
  double amplitude = 0.2, frequency = 0.2, kc = 0;
  double freestream = 1;  // unconfined: U_inf / U
  double domain_x = 30, domain_y = 20, center_x = 10;
  int levels = 1;
  double refined_half = 1.5;  // unconfined: half-size of the finest region, in D
  int sponge_cells = 0;       // 0: 2 D of the coarsest level on the outflow, top and bottom
  std::string collision = "rr";
  std::string refill = "extrapolated";
  std::string real = LBSTALL_DEFAULT_REAL;
  double t_end = 10, sample_every = 0.05;
  double ramp = 2;  // inflow start-up time
  double kick = 0;  // unconfined: duration of a transverse far-field pulse (0: none)
  int surface_points = 256;
};

// Recirculation length behind a body whose rear surface is at (x_rear, y) (finest cells),
// along that line, in units of D: where u_x first turns from negative to positive (linear
// between samples 0.01 D apart); 0 without reversed flow, NaN if it has not reattached
// within 12 D. Read right, it is a steady-flow quantity.
template <typename T>
double recirculation_length(const bodyflow::BodyFlow<T>& flow, double x_rear, double y, double D) {
  double prev = NAN, xprev = 0;
  for (double x = x_rear + 0.02 * D; x < x_rear + 12 * D; x += 0.01 * D) {
    const double ux = flow.moments_at(x, y)[1];
    if (!std::isfinite(ux)) continue;
    if (!std::isfinite(prev) && ux >= 0) return 0;  // no reversed flow at the rear
    if (std::isfinite(prev) && prev < 0 && ux >= 0) return (xprev + (x - xprev) * (-prev) / (ux - prev) - x_rear) / D;
    prev = ux;
    xprev = x;
  }
  return std::isfinite(prev) && prev < 0 ? NAN : 0;  // reversed flow that does not reattach: no length
}

// Where the pressure probes sit (finest cells): the front and rear points of the surface
// on the axis through the centre, at height y_probe.
struct Probes {
  double dp_front, dp_back, y_probe;
};

// One run: the flow, the run file and the time loop's position, which with the flow is what
// a checkpoint holds (the run file holds only time series until the end).
// The members are set up in the order they are declared (the flow and every check before the
// run file exists).
template <typename T>
struct CylinderRun {
  CylinderRun(const Options& o, const cli::Parser& cli, const bodyflow::Setup& setup, double steps_per_t,
              const Probes& probes)
      : o(o), cli(cli), setup(setup), steps_per_t(steps_per_t), probes(probes),
        // The grid's own layout checks (level sizes, nesting margins) the checks in main()
        // do not foresee are --levels errors.
        flow(bodyflow::make_flow<T>(cli, setup, o.setup == "unconfined" ? "--refined-half" : "--cells-per-diameter",
                                    "--cells-per-diameter", "--levels")),
        checkpoints(o.checkpoint, "cylinder", config, steps_per_t / per) {}

  const Options& o;
  const cli::Parser& cli;
  const bodyflow::Setup& setup;
  const double steps_per_t;
  const Probes probes;
  std::unique_ptr<bodyflow::BodyFlow<T>> flow;
  const bool channel = o.setup == "channel";
  const double D = o.cells_per_diameter, U = o.u_lattice, q = 0.5 * U * U * D;  // rho = 1
  const int per = flow->fine_steps_per_advance();
  const long total = static_cast<long>(std::ceil(o.t_end * steps_per_t / per));
  const long sample = std::max<long>(1, std::lround(o.sample_every * steps_per_t / per));
  const std::string config = run::configuration(cli);
  run::Checkpointer checkpoints;
  long k0 = 0;
  std::uint64_t samples = 0;
  const std::string xmf = std::filesystem::path(o.out).replace_extension(".xmf").string();
  std::unique_ptr<io::H5File> file;
  const boundary::Surface surface = boundary::circle_surface(geometry::Circle{0.5}, o.surface_points);

  void save(io::StateWriter& w, long k) const {
    w.section("cylinder");
    flow->save_state(w);
    w.put(std::int64_t(k));
    w.put(samples);
  }
  run::Resumed load(io::StateReader& in) {
    in.section("cylinder");
    flow->load_state(in);
    k0 = static_cast<long>(in.get<std::int64_t>());
    in.get(samples);
    return run::Resumed{k0, samples, 0};
  }

  // The run file, created or (restarting) continued, with its root attributes.
  void open_outputs() {
    file = run::open_run(cli, o.out, checkpoints, config, total, [&](io::StateReader& in) { return load(in); });
    // A sidecar is written only with a divergence snapshot, which the restart removed.
    if (o.checkpoint.restarting()) {
      std::error_code ignored;
      std::filesystem::remove(xmf, ignored);
    }
    run::write_parameters(*file, cli, "cylinder");
    file->set_attribute("/", "tau_finest", 1 / flow->grid().relaxation(0).omega);
    file->set_attribute("/", "fine_steps_per_unit_time", steps_per_t);
    file->create_group("/surface");
  }

  // The far field before a step: the channel's inflow ramp, the unconfined kick.
  void drive_far_field() {
    // Smooth start of the inflow, sin^2 over --ramp: an impulsive start rings the channel
    // with acoustic waves that its reflecting ends keep for tens of D/U.
    const double tr = flow->fine_steps() / steps_per_t / o.ramp;
    if (channel) flow->far_field().velocity_scale = o.ramp <= 0 || tr >= 1 ? 1 : std::pow(std::sin(0.5 * std::numbers::pi * tr), 2);
    // A transverse far-field pulse, 0.1 U sin(pi t / kick) for t < kick: it breaks the
    // mirror symmetry of the layout, which round-off alone takes ~200 D/U to break, so that
    // an unstable wake starts shedding within a few tens of D/U.
    if (!channel && o.kick > 0) {
      const double tk = flow->fine_steps() / steps_per_t / o.kick;
      flow->far_field().uy = tk < 1 ? 0.1 * U * std::sin(std::numbers::pi * tk) : 0.0;
    }
  }

  // The time series at output sample t (the last one with the surface distributions).
  void write_sample(double t, const typename bodyflow::BodyFlow<T>::Interval& interval, bool last) {
    const auto& L = interval.load;
    const double cd = L.fx / q, cl = L.fy / q;
    file->append("/timeseries/t", t);
    file->append("/timeseries/cd", cd);
    file->append("/timeseries/cl", cl);
    // Moment about the centre over q D^2, counter-clockwise positive (a cylinder has no
    // nose to be up).
    file->append("/timeseries/cm", L.mz / (q * D));
    // Pressure + friction integrated over the reconstructed surface: a check of the exchange.
    const boundary::SurfaceValues sv = flow->measure(surface, U, D);
    const boundary::WallLoad F = boundary::surface_force(surface, sv, D, flow->body_now_in_block().pose().pivot);
    file->append("/timeseries/cd_surface", F.fx / q);
    file->append("/timeseries/cl_surface", F.fy / q);
    if (last) bodyflow::write_surface(*file, "/surface/000000", surface, sv, flow->body_now_in_block().pose(), D, t);
    if (setup.motion) {
      file->append("/timeseries/fresh_cells", interval.fresh);
      file->append("/timeseries/retired_cells", interval.retired);
    }
    if (channel)
      write_channel_pressure(sv);
    else
      write_upstream_pressure();
  }

  // The benchmark's pressure difference dp, and the former probe estimate of it.
  void write_channel_pressure(const boundary::SurfaceValues& sv) {
    const double dp_front = probes.dp_front, dp_back = probes.dp_back, y_probe = probes.y_probe;
    // The benchmark's points (0.15, 0.2) and (0.25, 0.2) are the front and rear
    // points of the surface: dp from the wall pressure the least-squares reconstruction
    // gives there (the points are uniform in angle from the rear; linear between them).
    auto cp_at = [&](double angle) {
      const double n = static_cast<double>(sv.cp.size()), kf = angle / (2 * std::numbers::pi) * n;
      const std::size_t k0 = static_cast<std::size_t>(std::floor(kf)) % sv.cp.size(), k1 = (k0 + 1) % sv.cp.size();
      const double a = kf - std::floor(kf);
      return (1 - a) * sv.cp[k0] + a * sv.cp[k1];
    };
    file->append("/timeseries/dp", 0.5 * (cp_at(std::numbers::pi) - cp_at(0)));  // cp is over rho U^2 / 2
    // The former estimate, kept for comparison: density extrapolated linearly from 1.5
    // and 2.5 cells out along the axis. It reads the cells next to the wall, where the
    // interpolated bounce-back leaves an operator-dependent density error: at D = 40,
    // U = 0.01 it gave 2.917 (rr) and 2.903 (bgk) against 2.936 and 2.935 from the fit.
    auto surface_rho = [&](double x, double dir) {
      return 2.5 * flow->density_at(x + 1.5 * dir, y_probe) - 1.5 * flow->density_at(x + 2.5 * dir, y_probe);
    };
    const double dp = d2q9::cs2 * (surface_rho(dp_front, -1) - surface_rho(dp_back, 1)) / (U * U);
    file->append("/timeseries/dp_probe", dp);
  }

  // Unconfined: the upstream reference pressure and the recirculation length.
  void write_upstream_pressure() {
    // The pressure upstream on the centre line, 0.5 D from the inflow edge, as a Cp
    // against the far-field density the outflow and the sponges impose: the reference
    // level of the surface Cp (which is against that density) in this finite domain.
    const double rho_up = flow->density_at(0.5 * D, probes.y_probe);
    file->append("/timeseries/cp_upstream", d2q9::cs2 * (rho_up - 1) / (0.5 * U * U));
    file->append("/timeseries/recirculation_length", recirculation_length(*flow, probes.dp_back, probes.y_probe, D));
  }

  // The last state for inspection after a divergence: every level, solid cells masked,
  // lengths in D.
  void write_last_snapshot(double t) {
    const std::vector<std::vector<double>> fluid = flow->fluid_masks();
    const auto grids = io::write_grid_snapshot(*file, io::snapshot_group(0), flow->grid(), t, io::Scales{D, U, 0, 0}, &fluid);
    io::write_xdmf(xmf, o.out, grids);
    file->flush();
  }

  // The steps, output samples and checkpoints; the exit code.
  int step_loop() {
    run::catch_stop_signals();
    run::Progress progress(total * per, flow->cell_updates_per_fine_step(), o.quiet, 2.0, k0 * per);
    for (long k = k0 + 1; k <= total; ++k) {
      drive_far_field();
      flow->advance();
      if (k % sample == 0 || k == total) {
        const double t = flow->fine_steps() / steps_per_t;
        const auto interval = flow->take_interval();
        const double cd = interval.load.fx / q, cl = interval.load.fy / q;
        write_sample(t, interval, k == total);
        ++samples;
        if (bodyflow::report_divergence(*file, "cylinder", *flow, t, D, "D", U, std::isfinite(cd + cl),
                                        samples % bodyflow::kCellCheckSamples == 0)) {
          write_last_snapshot(t);
          return 3;
        }
        char note[96];
        std::snprintf(note, sizeof note, "cd %.4f cl %+.4f", cd, cl);
        progress.update(k * per, t, o.t_end, note);
        file->flush();
      }
      const double t = flow->fine_steps() / steps_per_t;
      if (const int code = checkpoints.after_step(k, total, t, *file, [&](io::StateWriter& w) { save(w, k); }); code >= 0)
        return code;
    }
    progress.finish(o.t_end);
    return 0;
  }
};

template <typename T>
int run(const Options& o, const cli::Parser& cli, const bodyflow::Setup& setup, double steps_per_t,
        const Probes& probes) {
  CylinderRun<T> cylinder(o, cli, setup, steps_per_t, probes);
  cylinder.open_outputs();
  return cylinder.step_loop();
}

void add_flags(cli::Parser& cli, Options& o) {
  cli.group("Flow");
  cli.option("setup", o.setup, "channel | unconfined");
  cli.group("Motion");
  cli.option("motion", o.motion, "fixed | rotating | oscillating | translating (upstream at U, for --freestream 0)");
  cli.group("Flow");
  cli.option("re", o.re, "Reynolds number U D / nu (> 0)");
  cli.group("Resolution");
  cli.option("cells-per-diameter", o.cells_per_diameter, "cells per D on the finest level (channel: a multiple of 10)");
  cli.option("u-lattice", o.u_lattice, "U in lattice units, (0, 0.15]");
  cli.group("Motion");
  cli.option("rotation-rate", o.rotation_rate, "rotating: surface speed / U");
  cli.option("amplitude", o.amplitude, "oscillating: amplitude A / D");
  cli.option("frequency", o.frequency, "oscillating: frequency f D / U");
  cli.option("kc", o.kc, "oscillating: Keulegan-Carpenter number 2 pi A / D; > 0 sets A = KC D/(2 pi), f = U/(KC D)");
  cli.group("Flow");
  cli.option("freestream", o.freestream, "unconfined: free-stream speed / U (0: fluid at rest)");
  cli.group("Resolution");
  cli.option("domain-x", o.domain_x, "unconfined: domain length in D");
  cli.option("domain-y", o.domain_y, "unconfined: domain height in D");
  cli.option("center-x", o.center_x, "unconfined: cylinder centre from the inlet, in D");
  cli.option("levels", o.levels, "grid levels (1: uniform; unconfined only above 1)");
  cli.option("refined-half", o.refined_half, "unconfined: half-size of the finest region, in D");
  cli.option("sponge-cells", o.sponge_cells, "unconfined: sponge width in coarsest cells (0: 2 D)");
  cli.group("Numerics");
  cli.option("collision", o.collision, "collision operator: bgk | rr | kbc");
  cli.option("refill", o.refill, "fresh-cell refill: extrapolated | equilibrium | none");
  cli.option("real", o.real, "stored real type: float | double");
  cli.group("Run");
  cli.option("t-end", o.t_end, "end time in D/U (> 0)");
  cli.group("Flow");
  cli.option("ramp", o.ramp, "channel: start-up time of the inflow, in D/U (>= 0; sin^2 ramp; unconfined runs start from uniform flow)");
  cli.option("kick", o.kick, "unconfined: duration (D/U) of a transverse far-field pulse 0.1 U sin(pi t/kick) that starts shedding early (0: none)");
  cli.group("Output");
  cli.option("sample-every", o.sample_every, "time-series interval in D/U (> 0)");
  cli.option("surface-points", o.surface_points, "surface sample points (uniform in angle), >= 16");
  o.add_run_flags(cli, "D/U");
}

// The checks of the flags (exit 2 naming the flag); --kc sets --amplitude and --frequency.
// The collision operator and the refill they select.
void check_flags(const cli::Parser& cli, Options& o, CollisionKind& kind, boundary::Refill& refill_kind) {
  const bool channel = o.setup == "channel";
  if (!channel && o.setup != "unconfined") cli.fail("--setup", "must be channel or unconfined, got '" + o.setup + "'");
  if (o.motion != "fixed" && o.motion != "rotating" && o.motion != "oscillating" && o.motion != "translating")
    cli.fail("--motion", "must be fixed, rotating, oscillating or translating, got '" + o.motion + "'");
  if (!(o.re > 0)) cli.fail("--re", "must be > 0");
  if (o.cells_per_diameter < 4) cli.fail("--cells-per-diameter", "must be at least 4");
  if (o.cells_per_diameter > 2000) cli.fail("--cells-per-diameter", "must be at most 2000");
  if (channel && o.cells_per_diameter % 10)
    cli.fail("--cells-per-diameter", "must be a multiple of 10 in the channel (its height is 4.1 D)");
  if (!(o.u_lattice > 0 && o.u_lattice <= 0.15)) cli.fail("--u-lattice", "must be in (0, 0.15]");
  if (!(std::abs(o.rotation_rate) <= 2)) cli.fail("--rotation-rate", "must be within [-2, 2]");
  if (o.motion == "rotating" && std::abs(o.rotation_rate) * o.u_lattice > 0.15)
    cli.fail("--rotation-rate", "the surface moves faster than 0.15 lattice units per step (lower --u-lattice)");
  if (o.kc < 0 || !std::isfinite(o.kc)) cli.fail("--kc", "must be >= 0");
  if (o.kc > 0 && (o.amplitude != Options{}.amplitude || o.frequency != Options{}.frequency))
    cli.fail("--kc", "sets --amplitude and --frequency: give either --kc or those two");
  if (o.kc > 0) {
    o.amplitude = o.kc / (2 * std::numbers::pi);
    o.frequency = 1 / o.kc;
  }
  if (!(o.amplitude >= 0)) cli.fail("--amplitude", "must be >= 0");
  if (!(o.frequency > 0)) cli.fail("--frequency", "must be > 0");
  // The oscillation resolved in time and slower than the lattice allows (|u| <= 0.15,
  // the bound of --u-lattice): peak body speed 2 pi f A U in lattice units.
  if (o.motion == "oscillating") {
    if (o.frequency * o.u_lattice / o.cells_per_diameter > 0.01)
      cli.fail("--frequency", "fewer than 100 lattice steps per period at this resolution");
    if (2 * std::numbers::pi * o.frequency * o.amplitude * o.u_lattice > 0.15)
      cli.fail("--amplitude", "the oscillating body moves faster than 0.15 lattice units per step");
  }
  if (!(o.freestream >= 0 && o.freestream <= 2)) cli.fail("--freestream", "must be in [0, 2]");
  if (channel && o.freestream != 1) cli.fail("--freestream", "applies to the unconfined setup only");
  if (!(o.domain_x >= 4 && o.domain_x <= 1000)) cli.fail("--domain-x", "must be in [4, 1000] D");
  if (!(o.domain_y >= 4 && o.domain_y <= 1000)) cli.fail("--domain-y", "must be in [4, 1000] D");
  if (o.levels < 1 || o.levels > 8) cli.fail("--levels", "must be in [1, 8]");
  if (channel && o.levels != 1) cli.fail("--levels", "the channel runs on one uniform level");
  if (!(o.refined_half >= 1)) cli.fail("--refined-half", "must be >= 1 D");
  if (!channel && !(2 * o.refined_half < std::min(o.domain_x, o.domain_y)))
    cli.fail("--refined-half", "the finest region must be smaller than the domain");
  if (o.sponge_cells < 0 || o.sponge_cells > 100000) cli.fail("--sponge-cells", "must be in [0, 100000]");
  if (!parse_collision(o.collision, kind)) cli.fail("--collision", "must be bgk, rr or kbc, got '" + o.collision + "'");
  const auto refill = boundary::parse_refill(o.refill);
  if (!refill) cli.fail("--refill", "must be extrapolated, equilibrium or none, got '" + o.refill + "'");
  refill_kind = *refill;
  if (o.real != "float" && o.real != "double") cli.fail("--real", "must be float or double, got '" + o.real + "'");
  if (!(o.t_end > 0)) cli.fail("--t-end", "must be > 0");
  if (o.t_end * o.cells_per_diameter / o.u_lattice > 1e12) cli.fail("--t-end", "more than 1e12 lattice steps");
  if (!(o.sample_every > 0 && o.sample_every <= o.t_end)) cli.fail("--sample-every", "must be in (0, --t-end]");
  if (!(o.ramp >= 0 && o.ramp <= 1e6)) cli.fail("--ramp", "must be in [0, 1e6]");
  if (channel && !(o.ramp < o.t_end)) cli.fail("--ramp", "must be shorter than the run (--t-end)");
  if (!(o.kick >= 0 && o.kick <= 1e6)) cli.fail("--kick", "must be in [0, 1e6]");
  if (channel && o.kick > 0) cli.fail("--kick", "applies to the unconfined setup only");
  if (o.kick > 0 && o.freestream == 0) cli.fail("--kick", "needs a free stream (--freestream > 0)");
  if (o.surface_points < 16 || o.surface_points > 100000) cli.fail("--surface-points", "must be in [16, 100000]");
}

// The channel of the benchmark: one level between no-slip walls, parabolic inflow,
// pressure outflow behind a sponge; the cylinder's centre (finest cells).
geometry::Vec2 channel_layout(const Options& o, bodyflow::Setup& s) {
  const double D = o.cells_per_diameter, U = o.u_lattice;
  const int nx = 22 * o.cells_per_diameter, ny = 41 * o.cells_per_diameter / 10;
  s.grid.rects = {LevelRect{0, 0, nx, ny}};
  s.grid.edge_x = Edge::open;
  s.grid.edge_y = Edge::wall;
  s.far.edges = {boundary::FarEdge::velocity, boundary::FarEdge::pressure, boundary::FarEdge::none,
                 boundary::FarEdge::none};
  const double H = ny, umax = 1.5 * U;
  // Parabolic inflow between the walls at y = 0 and H (cell coordinate s: centre s + 1/2).
  s.far.profile = [H, umax](boundary::Side, double sy) {
    const double y = std::clamp(sy + 0.5, 0.0, H);
    return geometry::Vec2{4 * umax * y * (H - y) / (H * H), 0.0};
  };
  // Outflow sponge over the last 2 D, relaxing to the developed profile the flow has
  // there: it absorbs the channel's quarter-wave acoustic mode (velocity inlet, pressure
  // outlet; period 4 L / c_s), which otherwise rings for hundreds of D/U.
  s.far.sponge_width = {0, 2 * o.cells_per_diameter, 0, 0};
  s.far.sponge_velocity = [H, umax](double, double y) {
    const double yy = y + 0.5;
    return geometry::Vec2{4 * umax * yy * (H - yy) / (H * H), 0.0};
  };
  return {2 * D, 2 * D};
}

// The unconfined cylinder: nested levels round it, far-field velocity u_inf, pressure
// outflow, sponges on the outflow, top and bottom; its centre (finest cells). Exits 2
// naming the flag when the levels, the sponges or the cylinder do not fit.
geometry::Vec2 unconfined_layout(const Options& o, const cli::Parser& cli, bodyflow::Setup& s, double u_inf) {
  const double D = o.cells_per_diameter;
  NestedLayout L;
  L.domain_x = o.domain_x;
  L.domain_y = o.domain_y;
  L.center_x = o.center_x;
  L.center_y = 0.5 * o.domain_y;
  L.finest_half_x = L.finest_half_y = o.refined_half + (o.motion == "oscillating" ? o.amplitude : 0);
  L.margin = 1;
  L.levels = o.levels;
  L.cells_per_unit = o.cells_per_diameter;
  try {
    s.grid.rects = nested_rects(L);
  } catch (const std::invalid_argument& e) {
    cli.fail("--levels", e.what());
  }
  s.grid.edge_x = s.grid.edge_y = Edge::open;
  s.far.ux = u_inf;
  const int coarse = 1 << (o.levels - 1);
  const int sponge = o.sponge_cells > 0 ? o.sponge_cells : std::max(4, static_cast<int>(2 * D / coarse));
  s.far.sponge_width = {0, sponge, sponge, sponge};
  {
    const LevelRect& outer = s.grid.rects.back();
    if (!(sponge < outer.nx && 2 * sponge < outer.ny))
      cli.fail(o.sponge_cells > 0 ? "--sponge-cells" : "--domain-y", "the sponges leave no room for the flow");
  }
  const double cx = o.center_x * D;
  const double cy = 0.5 * o.domain_y * D;
  const LevelRect& top = s.grid.rects.back();
  auto clear = [&](double amplitude) {
    const double reach = (0.5 + amplitude) * D + 2.0 * coarse;
    return cx - reach >= 0 && cy - reach >= sponge * coarse && cx + reach <= (top.nx - sponge) * coarse &&
           cy + reach <= (top.ny - sponge) * coarse;
  };
  if (!clear(0)) cli.fail("--center-x", "the cylinder does not fit the domain clear of the sponges");
  if (o.motion == "oscillating" && !clear(o.amplitude))
    cli.fail("--amplitude", "the oscillation takes the cylinder out of the domain or into a sponge");
  return {cx, cy};
}

// The body's motion from its pose at rest for --motion (s.motion, the poses it sweeps and
// the wall fading); exits 2 naming the flag when it takes the cylinder out of the finest
// level.
void add_motion(const Options& o, const cli::Parser& cli, bodyflow::Setup& s, const geometry::Pose& pose,
                double steps_per_t) {
  const double D = o.cells_per_diameter, U = o.u_lattice;
  if (o.motion == "rotating") {
    const double rate = -2 * o.rotation_rate * U / D;  // alpha_dot = -Omega_z
    s.motion = [pose, rate](double t) {
      geometry::Pose p = pose;
      p.alpha = rate * t;
      p.alpha_dot = rate;
      return p;
    };
  } else if (o.motion == "translating") {
    // Upstream at U from x_c: the Galilean-invariance counterpart of a fixed cylinder.
    const double u = U;
    if (!bodyflow::fits(s.grid, [&] {
          geometry::RigidBody b(geometry::Circle{0.5}, pose);
          geometry::Pose p = pose;
          p.pivot[0] -= u * o.t_end * steps_per_t;
          b.set_pose(p);
          return b;
        }(), bodyflow::body_clearance(o.levels)))
      cli.fail("--t-end", "the translating cylinder leaves the finest level before it");
    s.motion = [pose, u](double t) {
      geometry::Pose p = pose;
      p.pivot[0] = pose.pivot[0] - u * t;
      p.pivot_velocity = {-u, 0};
      return p;
    };
    s.swept = {s.motion(0), s.motion(o.t_end * steps_per_t)};
    s.wall_fade = bodyflow::kMovingWallFade;
  } else if (o.motion == "oscillating") {
    const double A = o.amplitude * D, w = 2 * std::numbers::pi * o.frequency / steps_per_t;
    for (double side : {-1.0, 1.0}) {
      geometry::Pose p = pose;
      p.pivot[0] += side * A;
      if (!bodyflow::fits(s.grid, geometry::RigidBody(geometry::Circle{0.5}, p), bodyflow::body_clearance(o.levels)))
        cli.fail("--amplitude", "the oscillation takes the cylinder out of the finest level");
    }
    s.motion = [pose, A, w](double t) {
      geometry::Pose p = pose;
      p.pivot[0] = pose.pivot[0] - A * std::sin(w * t);
      p.pivot_velocity = {-A * w * std::cos(w * t), 0};
      return p;
    };
    for (double side : {-1.0, 1.0}) {
      geometry::Pose p = pose;
      p.pivot[0] += side * A;
      s.swept.push_back(p);
    }
    s.wall_fade = bodyflow::kMovingWallFade;
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  o.out = "cylinder.h5";
  cli::Parser cli("cylinder",
                  "Flow past a circular cylinder, fixed, rotating or oscillating in-line: the Schäfer-Turek\n"
                  "channel benchmark or an unconfined cylinder. Writes /timeseries (t, cd, cl, and dp in\n"
                  "the channel; cp_upstream and recirculation_length unconfined) and cm (moment about the\n"
                  "centre over q D^2, counter-clockwise) to HDF5.\n"
                  "Lengths in D, velocities in U, time in D/U, Re = U D / nu, with\n"
                  "U the mean inflow velocity in the channel and the free stream when unconfined. Also the\n"
                  "surface-integrated cd, cl (pressure + friction) and the last surface distributions\n"
                  "(/surface/000000: angle s from the rear, counter-clockwise; cp, cf, omega_w, dpds).");
  add_flags(cli, o);
  cli.parse(argc, argv);

  const bool channel = o.setup == "channel";
  CollisionKind kind;
  boundary::Refill refill;
  check_flags(cli, o, kind, refill);
  o.check_run_flags(cli, o.t_end);

  const double D = o.cells_per_diameter, U = o.u_lattice;
  double tau = 0;
  try {
    tau = bodyflow::finest_tau(U * D / o.re, kind);
  } catch (const std::invalid_argument& e) {
    cli.fail_from(e, "--re");
  }
  const double steps_per_t = D / U;  // finest steps per D/U

  bodyflow::Setup s;
  s.grid.tau_finest = tau;
  s.grid.collision = kind;
  s.refill = refill;
  s.impulse_spreading_steps = 1 / U;
  const double u_inf = channel ? 0 : o.freestream * U;
  const geometry::Vec2 centre = channel ? channel_layout(o, s) : unconfined_layout(o, cli, s, u_inf);
  const double cx = centre[0], cy = centre[1];
  s.far.rho = 1;
  geometry::Pose pose;
  pose.pivot = {cx, cy};
  pose.pivot_xi = 0;
  pose.chord = D;
  s.body.set_pose(pose);
  add_motion(o, cli, s, pose, steps_per_t);
  const Probes probes{cx - 0.5 * D, cx + 0.5 * D, cy};
  return run::guarded("cylinder", [&] {
    return o.real == "float" ? run<float>(o, cli, s, steps_per_t, probes) : run<double>(o, cli, s, steps_per_t, probes);
  });
}
