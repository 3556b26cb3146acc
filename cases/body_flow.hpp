// A rigid body in a refined grid with a far field: what the cylinder, static-airfoil and
// study cases share. It wires boundary/ onto lbm/'s Grid through its step hook (walls on the
// finest level after each of its steps, the far field on the coarsest), moves the body
// along a prescribed motion, and accumulates the force and moment by momentum exchange.
//
// Units: lattice units of the finest level; lab coordinates in finest cells from the
// domain corner, so cell (i, j) of level 0 has its centre at (x0 + i + 1/2, y0 + j + 1/2).
// Time counts finest steps. The walls of step n -> n + 1 are the body's at t = n + 1/2.
#pragma once

#include <cmath>
#include <filesystem>
#include <memory>
#include <functional>
#include <stdexcept>
#include <algorithm>
#include <array>
#include <string>

#include "boundary/body.hpp"
#include "boundary/far_field.hpp"
#include "boundary/surface.hpp"
#include "boundary/wall.hpp"
#include "cases/cli.hpp"
#include "cases/run_support.hpp"
#include "lbm/fields.hpp"
#include "lbm/grid.hpp"
#include "lbm/io/hdf5_file.hpp"
#include "lbm/io/snapshot.hpp"

namespace lbstall::bodyflow {

// The fading of the study's moving walls (cells; boundary/wall.hpp).
inline constexpr double kMovingWallFade = 0.5;

struct Setup {
  GridSpec grid;
  boundary::FarField far;  // on the coarsest level
  boundary::Refill refill = boundary::Refill::extrapolated;
  geometry::RigidBody body{geometry::Circle{0.5}, geometry::Pose{}};  // its pose at t = 0
  // Pose at a time in finest steps; unset for a body at rest.
  std::function<geometry::Pose(double)> motion;
  // Cells the body must keep from the finest block's edges (body_clearance()).
  int margin_cells = 4;
  // Time constant (finest steps) over which the momentum of cells changing between solid
  // and fluid reaches the reported force (boundary::ImpulseSpreader); cases use the time
  // the reference flow needs to cross a cell, 1/U.
  double impulse_spreading_steps = 20;
  // Cells (distance to the wall) over which the body's cells fade out of, and into, their
  // neighbours' streaming as they turn solid or fluid (boundary::Walls::fade); 0: off. Cases
  // whose motion changes cells' tags set kMovingWallFade.
  double wall_fade = 0;
};

// Cells a body must keep from the finest block's edges: on a single level, the second node
// of every interpolated link and the wall-stress fit (4); under a coarser level also the
// fine cells the restriction reads (2 kRestrictionDepth - 1 ... 2 kRestrictionDepth + 2 from
// the edge), which must hold fluid, not the solid cells' own dynamics, plus those 4.
inline int body_clearance(int levels) { return levels > 1 ? 2 * kRestrictionDepth + 2 + 4 : 4; }

// The reason a setup is refused, for the cases to name the flag to blame.
struct SetupError : std::invalid_argument {
  enum class Kind { does_not_fit, no_links } kind;
  SetupError(Kind k, const std::string& what) : std::invalid_argument(what), kind(k) {}
};

// Whether body b lies inside the finest block of grid with `margin` cells to spare (cases
// check the extreme poses of a motion with it before running).
inline bool fits(const GridSpec& grid, const geometry::RigidBody& b, int margin) {
  const auto box = b.bounds();
  const LevelRect& r = grid.rects.front();
  return box[0] >= r.x0 + margin && box[1] >= r.y0 + margin && box[2] <= r.x0 + r.nx - margin &&
         box[3] <= r.y0 + r.ny - margin;
}

template <typename T>
class BodyFlow {
 public:
  explicit BodyFlow(const Setup& s)
      : setup_(s), grid_(s.grid), wall_(grid_.block(0).nx(), grid_.block(0).ny(), s.refill), body_(s.body) {
    spreader_.steps = s.impulse_spreading_steps;
    origin_x_ = grid_.rect(0).x0 + 0.5;
    origin_y_ = grid_.rect(0).y0 + 0.5;
    initialise_uniform();
    if (setup_.motion) body_.set_pose(setup_.motion(0.5));
    const int margin = std::max(s.margin_cells, body_clearance(grid_.levels()));
    if (!fits(s.grid, body_, margin))
      throw SetupError(SetupError::Kind::does_not_fit, "the body does not fit inside the finest level with " +
                                                           std::to_string(margin) + " cells to spare");
    wall_.place(walls_of(body_));
    if (wall_.links().empty())
      throw SetupError(SetupError::Kind::no_links, "too coarse: the body cuts no lattice link");
    grid_.set_step_hook([this](int l) { on_step(l); });
  }
  BodyFlow(const BodyFlow&) = delete;
  BodyFlow& operator=(const BodyFlow&) = delete;

  // One coarsest-level step (2^(L-1) finest steps).
  void advance() { grid_.advance(); }

  // The mean force and moment per finest step (about the pivot) since the last call, and
  // the cells refilled and retired meanwhile. A mean over the whole output interval, not
  // the last step's value: single steps carry the impulses of cells changing between
  // solid and fluid (each moves one cell's momentum rho u_w), and sampling them at a fixed
  // interval aliases with the period at which the body crosses cells.
  struct Interval {
    boundary::WallLoad load;
    int fresh = 0, retired = 0;
    long steps = 0;
  };
  Interval take_interval() {
    Interval r{{sum_.fx / steps_in_sum_, sum_.fy / steps_in_sum_, sum_.mz / steps_in_sum_}, fresh_, retired_,
               steps_in_sum_};
    sum_ = boundary::WallLoad{};
    steps_in_sum_ = 0;
    fresh_ = retired_ = 0;
    return r;
  }

  Grid<T>& grid() { return grid_; }
  boundary::FarField& far_field() { return setup_.far; }
  const Grid<T>& grid() const { return grid_; }
  const boundary::WallBoundary<T>& wall() const { return wall_; }
  const geometry::RigidBody& body() const { return body_; }  // walls of the last step
  long fine_steps() const { return fine_steps_; }
  int fine_steps_per_advance() const { return 1 << (grid_.levels() - 1); }
  // Cell updates per finest step: level l updates its cells every 2^l finest steps.
  double cell_updates_per_fine_step() const {
    double n = 0;
    const auto cells = grid_.cells_per_level();
    for (int l = 0; l < grid_.levels(); ++l) n += double(cells[l]) / (1 << l);
    return n;
  }

  // The body where it is now (after fine_steps() steps), in the finest block's cell
  // coordinates: what the surface sensor reads the flow at. (body() holds the walls of the
  // coming step, half a step later.)
  geometry::RigidBody body_now_in_block() const {
    geometry::RigidBody b = body_;
    geometry::Pose p = setup_.motion ? setup_.motion(double(fine_steps_)) : body_.pose();
    p.pivot = {p.pivot[0] - origin_x_, p.pivot[1] - origin_y_};
    b.set_pose(p);
    return b;
  }

  // Checkpoints between two advance() calls: the grid, the walls, the body's pose, the
  // step counters and the force sums not yet taken, so that a loaded flow continues
  // bitwise as the saved one would (tests/check_restart.sh).
  void save_state(io::StateWriter& out) const {
    out.section("body flow");
    grid_.save_state(out);
    out.put(body_.pose());  // before the walls: loading them needs their functions
    wall_.save_state(out);
    out.put(std::int64_t(fine_steps_));
    out.put(std::int64_t(steps_in_sum_));
    out.put(std::int32_t(fresh_));
    out.put(std::int32_t(retired_));
    out.put(sum_);
    out.put(spreader_.held);
    out.put(setup_.far.velocity_scale);
  }
  void load_state(io::StateReader& in) {
    in.section("body flow");
    grid_.load_state(in);
    body_.set_pose(in.get<geometry::Pose>());
    wall_.load_state(in, walls_of(body_));
    fine_steps_ = static_cast<long>(in.get<std::int64_t>());
    steps_in_sum_ = static_cast<long>(in.get<std::int64_t>());
    fresh_ = in.get<std::int32_t>();
    retired_ = in.get<std::int32_t>();
    in.get(sum_);
    in.get(spreader_.held);
    in.get(setup_.far.velocity_scale);
  }

  // Divergence check (DESIGN.md §5) over every level's own cells (not covered by a finer
  // level, not solid): the first unstable cell of the finest level that has one, with its
  // position in finest lab cells.
  struct Divergence {
    Instability cell;
    int level = 0;
    double x = 0, y = 0;
  };
  Divergence check_stability(const StabilityLimits& limits = {}) const {
    for (int l = 0; l < grid_.levels(); ++l) {
      const Instability bad = find_instability_where(grid_.block(l), limits, [&](int x, int y) {
        return grid_.covered(l, x, y) || (l == 0 && !wall_.fluid(x, y));
      });
      if (bad.found) {
        const double h = 1 << l;
        return {bad, l, h * (grid_.rect(l).x0 + bad.x + 0.5), h * (grid_.rect(l).y0 + bad.y + 0.5)};
      }
    }
    return {};
  }

  // Wall pressure, shear and vorticity at the surface's points now (boundary/surface.hpp).
  boundary::SurfaceValues measure(const boundary::Surface& surface, double u_ref, double length) const {
    const boundary::FlowScales sc{d2q9::viscosity(1 / grid_.relaxation(0).omega), u_ref, 1.0, length};
    return boundary::measure_surface(grid_.block(0), wall_, body_now_in_block(), surface, sc);
  }

  // Density at a lab point (finest cells), bilinear between the cell centres of the finest
  // level whose solution holds the point; NaN where one of them is solid.
  double density_at(double X, double Y) const {
    for (int l = 0; l < grid_.levels(); ++l) {
      const LevelRect& r = grid_.rect(l);
      const double h = 1 << l;
      const double u = X / h - r.x0 - 0.5, v = Y / h - r.y0 - 0.5;
      const int i = static_cast<int>(std::floor(u)), j = static_cast<int>(std::floor(v));
      if (i < 0 || j < 0 || i + 1 >= r.nx || j + 1 >= r.ny) continue;
      if (grid_.covered(l, i, j) || grid_.covered(l, i + 1, j + 1) || grid_.covered(l, i + 1, j) ||
          grid_.covered(l, i, j + 1))
        continue;
      if (l == 0 && !(wall_.fluid(i, j) && wall_.fluid(i + 1, j) && wall_.fluid(i, j + 1) && wall_.fluid(i + 1, j + 1)))
        return NAN;
      const double a = u - i, b = v - j;
      auto rho = [&](int x, int y) {
        T g[d2q9::Q];
        grid_.block(l).load(x, y, g);
        return 1 + double(cell_moments(g).drho);
      };
      return (1 - a) * (1 - b) * rho(i, j) + a * (1 - b) * rho(i + 1, j) + (1 - a) * b * rho(i, j + 1) +
             a * b * rho(i + 1, j + 1);
    }
    return NAN;
  }

 private:
  boundary::Walls walls_of(const geometry::RigidBody& b) const {
    boundary::Walls w;
    const double ox = origin_x_, oy = origin_y_;
    w.level = [b, ox, oy](double x, double y) { return b.level(x + ox, y + oy); };
    w.velocity = [b, ox, oy](double x, double y) { return b.velocity(x + ox, y + oy); };
    const geometry::Vec2 p = b.pose().pivot;
    w.moment_centers = {{p[0] - ox, p[1] - oy}};
    const auto box = b.bounds();
    // A point of the body moves by |v_pivot| + |alpha_dot| r per step, r at most the
    // distance from the pivot to the farthest corner of the body's box.
    const double r = std::max(std::hypot(std::max(std::abs(box[0] - p[0]), std::abs(box[2] - p[0])),
                                          std::max(std::abs(box[1] - p[1]), std::abs(box[3] - p[1]))), 0.0);
    w.max_step_displacement = std::hypot(b.pose().pivot_velocity[0], b.pose().pivot_velocity[1]) +
                              std::abs(b.pose().alpha_dot) * r;
    w.fade = setup_.wall_fade;
    w.box = {static_cast<int>(std::floor(box[0] - ox)) - 1, static_cast<int>(std::floor(box[1] - oy)) - 1,
             static_cast<int>(std::ceil(box[2] - ox)) + 2, static_cast<int>(std::ceil(box[3] - oy)) + 2};
    return w;
  }

  void initialise_uniform() {
    T g[d2q9::Q];
    equilibrium(T(setup_.far.rho - 1), T(setup_.far.ux), T(setup_.far.uy), g);
    for (int l = 0; l < grid_.levels(); ++l) {
      Block<T>& b = grid_.block(l);
      for (int y = 0; y < b.ny(); ++y)
        for (int x = 0; x < b.nx(); ++x) b.store(x, y, g);
    }
  }

  void on_step(int l) {
    if (l == 0) {
      ++fine_steps_;
      ++steps_in_sum_;
      const boundary::StepExchange* ex;
      if (setup_.motion) {
        body_.set_pose(setup_.motion(fine_steps_ + 0.5));
        const boundary::Walls next = walls_of(body_);
        ex = &wall_.finish_step(grid_.block(0), &next);
      } else {
        ex = &wall_.finish_step(grid_.block(0), nullptr);
      }
      const boundary::WallLoad moved = spreader_.push(ex->transfer[0]);
      sum_.fx += ex->loads[0].fx + moved.fx;
      sum_.fy += ex->loads[0].fy + moved.fy;
      sum_.mz += ex->loads[0].mz + moved.mz;
      fresh_ += ex->fresh;
      retired_ += ex->retired;
    }
    if (l == grid_.levels() - 1) boundary::apply_far_field(grid_.block(l), setup_.far, grid_.relaxation(l).omega);
  }

  Setup setup_;
  Grid<T> grid_;
  boundary::WallBoundary<T> wall_;
  geometry::RigidBody body_;
  double origin_x_ = 0, origin_y_ = 0;
  long fine_steps_ = 0;
  long steps_in_sum_ = 0;
  int fresh_ = 0, retired_ = 0;
  boundary::WallLoad sum_;
  boundary::ImpulseSpreader spreader_;
};

// Writes surface distributions as group `group` (DESIGN.md §6: s, xi, x, y, cp, cf, omega_w,
// dpds, plus rho_w and domega_dn), positions in units of `length` cells relative to the
// body's pivot, with the attributes t and alpha (degrees).
inline void write_surface(io::H5File& file, const std::string& group, const boundary::Surface& surface,
                          const boundary::SurfaceValues& v, const geometry::Pose& pose_in_block, double length,
                          double t) {
  const std::size_t n = surface.size();
  std::vector<double> s(n), xi(n), x(n), y(n);
  for (std::size_t k = 0; k < n; ++k) {
    s[k] = surface.points[k].s;
    xi[k] = surface.points[k].xi;
    x[k] = (v.x[k] - pose_in_block.pivot[0]) / length;
    y[k] = (v.y[k] - pose_in_block.pivot[1]) / length;
  }
  file.create_group(group);
  file.write(group + "/s", s);
  file.write(group + "/xi", xi);
  file.write(group + "/x", x);
  file.write(group + "/y", y);
  file.write(group + "/cp", v.cp);
  file.write(group + "/cf", v.cf);
  file.write(group + "/omega_w", v.omega);
  file.write(group + "/dpds", v.dpds);
  file.write(group + "/rho_w", v.rho);
  file.write(group + "/domega_dn", v.domega_dn);
  file.set_attribute(group, "t", t);
  file.set_attribute(group, "alpha", pose_in_block.alpha * 180 / 3.14159265358979323846);
}

// The finest level's relaxation time for lattice viscosity nu, or std::invalid_argument
// naming --re where it leaves the operator's stable range (tau -> 1/2; BGK below 0.51).
inline double finest_tau(double nu, CollisionKind collision) {
  const double tau = d2q9::tau_of_viscosity(nu);
  if (!(tau > 0.5 + 1e-6)) throw std::invalid_argument("--re: too large for this resolution (tau rounds to 1/2)");
  if (collision == CollisionKind::bgk && tau < 0.51)
    throw std::invalid_argument("--re: too large for BGK at this resolution (tau < 0.51); use rr or kbc");
  return tau;
}

// The stall sensors of an airfoil case: their flags, and one reading of them.
struct SensorOptions {
  int surface_points = 512;
  double lesp_xi = 0.3, bef_xi = 0.05;
  void add_flags(cli::Parser& cli) {
    cli.option("surface-points", surface_points, "surface sample points (uniform in s, xi = s^2), >= 64");
    cli.option("lesp-xi", lesp_xi, "LESP integrates xi <= this (chords), (0, 1]");
    cli.option("bef-xi", bef_xi, "BEF integrates xi <= this (chords), (0, 1]");
  }
  void check(const cli::Parser& cli) const {
    if (surface_points < 64 || surface_points > 100000) cli.fail("--surface-points", "must be in [64, 100000]");
    if (!(lesp_xi > 0 && lesp_xi <= 1)) cli.fail("--lesp-xi", "must be in (0, 1]");
    if (!(bef_xi > 0 && bef_xi <= 1)) cli.fail("--bef-xi", "must be in (0, 1]");
  }
};

struct SensorReading {
  boundary::SurfaceValues values;
  double lesp, bef, bef_exact;
};

// The sensors now, for a flow at Reynolds number `re` (u_ref, length: the scales).
template <typename T>
SensorReading read_sensors(const BodyFlow<T>& flow, const boundary::Surface& surface, const SensorOptions& o,
                           double u_ref, double length, double re) {
  SensorReading r{flow.measure(surface, u_ref, length), 0, 0, 0};
  r.lesp = boundary::lesp(surface, r.values, o.lesp_xi);
  r.bef = boundary::bef(surface, r.values, o.bef_xi);
  r.bef_exact = boundary::bef_exact(surface, r.values, re, o.bef_xi);
  return r;
}

// Numbered field snapshots of every level (solid cells masked) with the surface
// distributions of the same instant (/snapshots/N, /surface/N) and the XDMF sidecar beside
// the run file; lengths in `length` cells relative to `pivot` (finest lab cells).
template <typename T>
class SnapshotWriter {
 public:
  SnapshotWriter(const std::string& h5_path, double length, double u_ref, geometry::Vec2 pivot)
      : h5_(h5_path), xmf_(std::filesystem::path(h5_path).replace_extension(".xmf").string()),
        length_(length), scales_{length, u_ref, -pivot[0] / length, -pivot[1] / length} {}
  // Checkpoints: how many snapshots the file holds and the sidecar's list of them. Loading
  // touches no file; write_sidecar() rewrites the sidecar once the run file is cut back.
  int count() const { return count_; }
  void save_state(io::StateWriter& out) const {
    out.put(std::int32_t(count_));
    io::save_xdmf_grids(out, grids_);
  }
  void load_state(io::StateReader& in) {
    count_ = in.get<std::int32_t>();
    grids_ = io::load_xdmf_grids(in);
  }
  void write_sidecar() const { io::write_xdmf(xmf_, h5_, grids_); }
  void write(io::H5File& file, const BodyFlow<T>& flow, const boundary::Surface& surface,
             const boundary::SurfaceValues& sv, double t) {
    const geometry::RigidBody now = flow.body_now_in_block();
    const std::string group = io::snapshot_group(count_);
    write_surface(file, "/surface/" + group.substr(std::string("/snapshots/").size()), surface, sv, now.pose(),
                  length_, t);
    const std::vector<double> fluid = flow.wall().fluid_mask();
    for (auto& g : io::write_grid_snapshot(file, group, flow.grid(), t, scales_, &fluid)) grids_.push_back(g);
    file.set_attribute(group, "alpha", now.pose().alpha * 180 / 3.14159265358979323846);
    ++count_;
    write_sidecar();
    file.flush();
  }

 private:
  std::string h5_, xmf_;
  double length_;
  io::Scales scales_;
  std::vector<io::XdmfGrid> grids_;
  int count_ = 0;
};

// The divergence check of a body-flow case at an output sample (DESIGN.md §5): if a cell
// of any level is unstable or the loads are not finite, says so on stderr (the time, the
// level and the place in units of `length` from the body's pivot), records /divergence in
// the run file and returns true; the caller then writes its last snapshot and exits 3.
// The cell check reads every level once, ~4% of a coarse step of the study's grid
// (bench_body, airfoil256/stability_check): the cases do it every kCellCheckSamples output
// samples (< 1% of a run), and check the loads' finiteness at every one.
inline constexpr int kCellCheckSamples = 4;
template <typename T>
bool report_divergence(io::H5File& file, const char* program, const BodyFlow<T>& flow, double t, double length,
                       double u_ref, bool loads_finite, bool check_cells) {
  const auto bad = check_cells || !loads_finite ? flow.check_stability() : typename BodyFlow<T>::Divergence{};
  if (!bad.cell.found && loads_finite) return false;
  const geometry::Vec2 c = flow.body().pose().pivot;
  const double x = (bad.x - c[0]) / length, y = (bad.y - c[1]) / length;
  if (bad.cell.found)
    std::fprintf(stderr,
                 "%s: diverged at t = %.6g: %s on level %d at x = %+.4f, y = %+.4f from the pivot (rho %.4g, |u|/U "
                 "%.4g); file kept up to here, with a last snapshot\n",
                 program, t, bad.cell.what, bad.level, x, y, bad.cell.rho, bad.cell.speed / u_ref);
  else
    std::fprintf(stderr, "%s: diverged (the loads are not finite) at t = %.6g; file kept up to here, with a last snapshot\n",
                 program, t);
  file.set_attribute("/divergence", "t", t);
  file.set_attribute("/divergence", "what", std::string(bad.cell.found ? bad.cell.what : "loads not finite"));
  if (bad.cell.found) {
    file.set_attribute("/divergence", "level", static_cast<std::int64_t>(bad.level));
    file.set_attribute("/divergence", "x", x);
    file.set_attribute("/divergence", "y", y);
  }
  return true;
}

// Builds the flow of a case, or exits 2 naming `fit_flag` when the body does not fit or the
// grid's own layout checks refuse the levels, and `resolution_flag` when it cuts no link or
// the grid does not fit in memory.
template <typename T, typename Cli>
std::unique_ptr<BodyFlow<T>> make_flow(const Cli& cli, const Setup& setup, const char* fit_flag,
                                       const char* resolution_flag, const char* layout_flag = nullptr) {
  // The populations, the walls' per-cell arrays of the finest level (~60 bytes a cell) and
  // a checkpoint's copy of both.
  const LevelRect& fine = setup.grid.rects.front();
  run::require_memory(cli, resolution_flag,
                      2 * (population_bytes(setup.grid.rects, sizeof(T)) + 60.0 * fine.nx * double(fine.ny)));
  try {
    return std::make_unique<BodyFlow<T>>(setup);
  } catch (const SetupError& e) {
    cli.fail(e.kind == SetupError::Kind::does_not_fit ? fit_flag : resolution_flag, e.what());
  } catch (const std::bad_alloc&) {
    cli.fail(resolution_flag, "the grid does not fit in memory");
  } catch (const std::length_error&) {
    cli.fail(resolution_flag, "the grid does not fit in memory");
  } catch (const std::invalid_argument& e) {
    // Level sizes and nesting margins (lbm/grid.cpp) the case's checks did not foresee.
    cli.fail(layout_flag ? layout_flag : fit_flag, std::string("the refined levels do not fit (") + e.what() + ")");
  }
}

// An airfoil in a free stream along +x on nested levels refined around it: the layout the
// airfoil cases share. The finest level covers the airfoil at every angle in
// [alpha_min, alpha_max] (the swept region of a pitching run) plus `pad`; each coarser
// level adds `margin`; the pivot sits at the centre of a square domain; sponges line the
// outflow, top and bottom. Lengths in chords, angles in radians. Throws
// std::invalid_argument starting with the name of the flag to blame.
struct AirfoilSpec {
  std::string naca = "0012";
  double alpha_min = 0, alpha_max = 0;
  double re = 1000, ma = 0.1;
  int cells_per_chord = 64;
  int levels = 4;
  double domain = 20, pad = 0.15, margin = 0.5, sponge = 2;  // pad: at least body_clearance + 2 cells
  // KBC: the only operator that runs the study's conditions (tests/test_airfoil_stability.cpp).
  CollisionKind collision = CollisionKind::kbc;
};

// The study's airfoil (DESIGN.md §1: NACA 0012, Re = 2e5, M = 0.1) on the grid the stability
// test and the body benchmark use: 256 cells per chord, six levels, the finest level over
// the Case A sweep from 4 to 28 deg, a 16-chord domain.
inline AirfoilSpec pitching_study_spec() {
  constexpr double deg = 3.14159265358979323846 / 180;
  AirfoilSpec a;
  a.alpha_min = 4 * deg;
  a.alpha_max = 28 * deg;
  a.re = 2e5;
  a.ma = 0.1;
  a.cells_per_chord = 256;
  a.levels = 6;
  a.domain = 16;
  a.pad = 0.08;
  a.margin = 0.25;
  return a;
}

inline double lattice_velocity(const AirfoilSpec& a) { return a.ma * std::sqrt(d2q9::cs2); }

inline Setup airfoil_setup(const AirfoilSpec& a) {
  const double N = a.cells_per_chord, U = lattice_velocity(a);
  const double tau = finest_tau(U * N / a.re, a.collision);
  Setup s;
  try {
    s.body = geometry::RigidBody(geometry::Naca4(a.naca.c_str()), geometry::Pose{});
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--naca: ") + e.what());
  }
  geometry::Pose pose;
  pose.pivot = {0.5 * a.domain * N, 0.5 * a.domain * N};
  pose.chord = N;
  // The swept region: the union of the body's boxes over the angle range.
  std::array<double, 4> box{INFINITY, INFINITY, -INFINITY, -INFINITY};
  constexpr int kAngles = 32;
  for (int k = 0; k <= kAngles; ++k) {
    pose.alpha = a.alpha_min + (a.alpha_max - a.alpha_min) * k / kAngles;
    s.body.set_pose(pose);
    const auto b = s.body.bounds();
    box = {std::min(box[0], b[0]), std::min(box[1], b[1]), std::max(box[2], b[2]), std::max(box[3], b[3])};
  }
  pose.alpha = a.alpha_min;
  s.body.set_pose(pose);
  NestedLayout L;
  L.domain_x = L.domain_y = a.domain;
  L.center_x = 0.5 * (box[0] + box[2]) / N;
  L.center_y = 0.5 * (box[1] + box[3]) / N;
  // The pad is at least the body's clearance from the finest edge, plus two cells.
  const double pad = std::max(a.pad, (body_clearance(a.levels) + 2) / N);
  L.finest_half_x = 0.5 * (box[2] - box[0]) / N + pad;
  L.finest_half_y = 0.5 * (box[3] - box[1]) / N + pad;
  L.margin = a.margin;
  L.levels = a.levels;
  L.cells_per_unit = a.cells_per_chord;
  try {
    s.grid.rects = nested_rects(L);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--levels: ") + e.what());
  }
  const int coarse = 1 << (a.levels - 1), sponge = static_cast<int>(std::lround(a.sponge * N / coarse));
  if (a.levels > 1) {
    const LevelRect& top = s.grid.rects.back();
    const LevelRect& next = s.grid.rects[a.levels - 2];
    if (next.x0 / 2 < sponge + kMinNestingMargin || next.y0 / 2 < sponge + kMinNestingMargin ||
        (next.x0 + next.nx) / 2 > top.nx - sponge - kMinNestingMargin ||
        (next.y0 + next.ny) / 2 > top.ny - sponge - kMinNestingMargin)
      throw std::invalid_argument("--domain: too small for the refined levels and the sponges");
  }
  s.grid.edge_x = s.grid.edge_y = Edge::open;
  s.grid.tau_finest = tau;
  s.grid.collision = a.collision;
  s.far.ux = U;
  s.far.sponge_width = {0, sponge, sponge, sponge};
  s.impulse_spreading_steps = 1 / U;
  return s;
}

}  // namespace lbstall::bodyflow
