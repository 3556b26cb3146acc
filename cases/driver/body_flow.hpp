// The body-in-a-grid driver: a rigid body in a refined grid with a far field, what the
// cylinder, static-airfoil and study cases share (the airfoils' layout and sensors are in
// airfoil.hpp, the snapshots in body_output.hpp). It wires boundary/ onto lbm/'s Grid
// through its step hook (walls on the finest level after each of its steps, the far field
// on the coarsest), moves the body along a prescribed motion, and accumulates the force and
// moment by momentum exchange.
//
// Units: lattice units of the finest level; lab coordinates in finest cells from the
// domain corner, so cell (i, j) of level 0 has its centre at (x0 + i + 1/2, y0 + j + 1/2).
// Time counts finest steps. The walls of step n -> n + 1 are the body's at t = n + 1/2.
#pragma once

#include <cmath>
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
#include "cases/driver/cli.hpp"
#include "cases/driver/run_support.hpp"
#include "lbm/fields.hpp"
#include "lbm/grid.hpp"
#include "lbm/io/hdf5_file.hpp"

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
  // Cells (of the coarsest level) the body must keep from the domain's edges; at least
  // kDomainClearance.
  int margin_cells = 4;
  // Time constant (steps of each level) over which the momentum of cells changing between
  // solid and fluid reaches the reported force (boundary::ImpulseSpreader); cases use the
  // time the reference flow needs to cross a cell, 1/U (the same on every level).
  double impulse_spreading_steps = 20;
  // Cells (distance to the wall) over which the body's cells fade out of, and into, their
  // neighbours' streaming as they turn solid or fluid (boundary::Walls::fade); 0: off. Cases
  // whose motion changes cells' tags set kMovingWallFade.
  double wall_fade = 0;
  // Poses (finest cells, as `body`) the body takes during the run: a sample of its motion
  // that includes its extremes. Which levels hold the body, and which level each surface
  // point is read on, follow from them (BodyFlow). Empty: the first step's pose only.
  std::vector<geometry::Pose> swept;
};

// Cells a body must keep from the edges of the domain (the coarsest level), in that level's
// cells: the second node of every interpolated link and the wall-stress fit.
inline constexpr int kDomainClearance = 4;
// Covered rings of a coarse level that the coupling reads or evolves (the restriction ring
// kRestrictionDepth cells in, the coarse-dynamics rings outside it, one more for links): a
// body that comes this close to a finer level's edge, from inside it, is on the coarse
// level too.
inline constexpr int kCoupledDepth = kRestrictionDepth + 2;
// Cells a wall-stress fit keeps from its level's edge (beyond the fit radius): the ghosts
// and the first ring hold coupling data.
inline constexpr int kFitEdgeCells = 2;

// Cells a body must keep from the finest block's edges in the layouts that keep it inside
// the finest level (the airfoil cases without a nose patch, the cylinder): on a single
// level the second node of every link and the fit (4); under a coarser level the fine cells
// the restriction reads too. A body may cross an interface (the coupling reads fluid cells
// only), but a finer level then has to cover what is measured there.
inline int body_clearance(int levels) { return levels > 1 ? 2 * kRestrictionDepth + 2 + 4 : 4; }

// The reason a setup is refused, for the cases to name the flag to blame.
struct SetupError : std::invalid_argument {
  enum class Kind { does_not_fit, no_links } kind;
  SetupError(Kind k, const std::string& what) : std::invalid_argument(what), kind(k) {}
};

// Whether body b lies inside the finest block of grid with `margin` cells to spare (cases
// check the extreme poses of a motion with it before running).
bool fits(const GridSpec& grid, const geometry::RigidBody& b, int margin);

// A body on every refinement level it touches. Level l (spacing h = 2^l finest cells) has
// its own walls, in its own cells and steps: its step n runs from finest time n h to (n+1) h
// and its walls are the body's at (n + 1/2) h, so each level bounces back, fades, retires
// and refills with the pose of its own half step. Lattice velocities are the same on every
// level (acoustic scaling), so the wall velocity is too. Each level reports the momentum
// exchange of the part of the wall it owns (ownership(): the levels' parts tile the wall;
// WallBoundary::set_ownership), and one level-l step's momentum, h^2 times its lattice value in finest
// units (cells are h^2 finest cells), enters the sum of the output interval, whose mean is
// per finest step; moments, taken about the pivot in level cells, get h^3. A level holds
// the body when one of its poses (Setup::swept) reaches the level's own cells or the
// covered rings its coupling reads (kCoupledDepth); deeper under a finer level it is not
// needed, since no fluid cell ever reads those coarse cells.
// The surface sensors read each sample point on the finest level whose cells hold its fit
// (the fit radius and kFitEdgeCells inside the level's edge) at every swept pose: a point's
// level is fixed for the run, so no sensor jumps as the body moves across a level's edge.
template <typename T>
class BodyFlow {
 public:
  explicit BodyFlow(const Setup& s) : setup_(s), grid_(s.grid), body_(s.body) {
    initialise_uniform();
    if (setup_.motion) body_.set_pose(setup_.motion(0.5));
    swept_ = s.swept;
    swept_.push_back(body_.pose());
    swept_box_ = {INFINITY, INFINITY, -INFINITY, -INFINITY};
    for (const geometry::Pose& p : swept_) {
      const auto b = box_at(p);
      swept_box_ = {std::min(swept_box_[0], b[0]), std::min(swept_box_[1], b[1]), std::max(swept_box_[2], b[2]),
                    std::max(swept_box_[3], b[3])};
    }
    const LevelRect& top = grid_.rect(grid_.levels() - 1);
    const double H = 1 << (grid_.levels() - 1), m = H * std::max(s.margin_cells, kDomainClearance);
    for (const geometry::Pose& p : swept_) {
      const auto box = box_at(p);
      if (!(box[0] >= H * top.x0 + m && box[1] >= H * top.y0 + m && box[2] <= H * (top.x0 + top.nx) - m &&
            box[3] <= H * (top.y0 + top.ny) - m))
        throw SetupError(SetupError::Kind::does_not_fit, "the body leaves the domain (or comes within " +
                                                             std::to_string(kDomainClearance) + " cells of its edge)");
    }
    levels_.resize(grid_.levels());
    for (int l = 0; l < grid_.levels(); ++l) {
      if (!touches(l)) continue;
      const Block<T>& b = grid_.block(l);
      levels_[l] = std::make_unique<LevelWall>(b.nx(), b.ny(), s.refill, body_);
      LevelWall& lw = *levels_[l];
      // Level l's first step spans finest time [0, h]: its walls are the body's at h/2.
      if (setup_.motion) lw.body.set_pose(setup_.motion(0.5 * (1 << l)));
      lw.spreader.steps = s.impulse_spreading_steps;
      lw.wall.set_ownership(ownership(l));
      lw.wall.place(walls_of(lw.body, l));
      grid_.set_body(l, lw.wall.solid_cells(), lw.wall.near_wall_cells(), [this, l](double x, double y) { return wall_distance(l, x, y); });
      links_ += lw.wall.links().size();
    }
    if (links_ == 0) throw SetupError(SetupError::Kind::no_links, "too coarse: the body cuts no lattice link");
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
  // The walls of level l (has_wall(l) must hold): the finest level that has any by default.
  bool has_wall(int l) const { return l >= 0 && l < grid_.levels() && levels_[l] != nullptr; }
  const boundary::WallBoundary<T>& wall(int l = -1) const { return levels_.at(l < 0 ? finest_wall() : l)->wall; }
  int finest_wall() const {
    for (int l = 0; l < grid_.levels(); ++l)
      if (levels_[l]) return l;
    return -1;
  }
  // Walls of the last step of the finest level that has the body, in lab finest cells.
  const geometry::RigidBody& body() const { return levels_[finest_wall()]->body; }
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
  geometry::RigidBody body_now_in_block() const { return body_now_in_level(0); }
  // The same in level l's cells and steps.
  geometry::RigidBody body_now_in_level(int l) const {
    geometry::RigidBody b = body_;
    b.set_pose(to_level(setup_.motion ? setup_.motion(double(fine_steps_)) : body_.pose(), l));
    return b;
  }

  // Checkpoints between two advance() calls: the grid, each level's walls and pose, the
  // step counters and the force sums not yet taken, so that a loaded flow continues
  // bitwise as the saved one would (tests/check_restart.sh).
  void save_state(io::StateWriter& out) const {
    out.section("body flow");
    grid_.save_state(out);
    for (const auto& lw : levels_) {
      if (!lw) continue;
      out.put(lw->body.pose());  // before the walls: loading them needs their functions
      lw->wall.save_state(out);
      out.put(std::int64_t(lw->steps));
      out.put(lw->spreader.held);
    }
    out.put(std::int64_t(fine_steps_));
    out.put(std::int64_t(steps_in_sum_));
    out.put(std::int32_t(fresh_));
    out.put(std::int32_t(retired_));
    out.put(sum_);
    out.put(setup_.far.velocity_scale);
  }
  void load_state(io::StateReader& in) {
    in.section("body flow");
    grid_.load_state(in);
    for (int l = 0; l < grid_.levels(); ++l) {
      if (!levels_[l]) continue;
      LevelWall& lw = *levels_[l];
      lw.body.set_pose(in.get<geometry::Pose>());
      lw.wall.load_state(in, walls_of(lw.body, l));
      lw.steps = static_cast<long>(in.get<std::int64_t>());
      in.get(lw.spreader.held);
    }
    body_.set_pose(body().pose());
    fine_steps_ = static_cast<long>(in.get<std::int64_t>());
    steps_in_sum_ = static_cast<long>(in.get<std::int64_t>());
    fresh_ = in.get<std::int32_t>();
    retired_ = in.get<std::int32_t>();
    in.get(sum_);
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
        return grid_.covered(l, x, y) || (levels_[l] && !levels_[l]->wall.fluid(x, y));
      });
      if (bad.found) {
        const double h = 1 << l;
        return {bad, l, h * (grid_.rect(l).x0 + bad.x + 0.5), h * (grid_.rect(l).y0 + bad.y + 0.5)};
      }
    }
    return {};
  }

  // The level each point of `surface` is read on (see the class notes): the finest level
  // with walls whose cells hold the point's fit at every swept pose; -1 where none does.
  std::vector<int> surface_levels(const boundary::Surface& surface) const {
    std::vector<int> level(surface.size(), -1);
    const double reach = std::max(boundary::kFitRadius, boundary::kPressureFitRadius) + kFitEdgeCells;
    for (std::size_t k = 0; k < surface.size(); ++k)
      for (int l = 0; l < grid_.levels() && level[k] < 0; ++l) {
        if (!levels_[l]) continue;
        const LevelRect& r = grid_.rect(l);
        const double h = 1 << l, m = reach * h;
        bool inside = true;
        for (const geometry::Pose& p : swept_) {
          const geometry::Vec2 x = p.to_lab(surface.points[k].body);
          inside = inside && x[0] >= h * r.x0 + m && x[0] <= h * (r.x0 + r.nx) - m && x[1] >= h * r.y0 + m &&
                   x[1] <= h * (r.y0 + r.ny) - m;
        }
        if (inside) level[k] = l;
      }
    return level;
  }

  // Wall pressure, shear and vorticity at the surface's points now (boundary/surface.hpp),
  // each read on its level (surface_levels); positions in the finest block's cells.
  boundary::SurfaceValues measure(const boundary::Surface& surface, double u_ref, double length) const {
    if (cached_points_ != surface.points.data() || cached_levels_.size() != surface.size()) {
      cached_levels_ = surface_levels(surface);
      cached_points_ = surface.points.data();
    }
    boundary::SurfaceValues all;
    const std::size_t n = surface.size();
    for (auto* f : {&all.x, &all.y, &all.cp, &all.cf, &all.omega, &all.dpds, &all.domega_dn, &all.rho,
                    &all.traction_x, &all.traction_y})
      f->assign(n, NAN);
    const geometry::Vec2 pivot0 = body_now_in_block().pose().pivot;
    for (int l = 0; l < grid_.levels(); ++l) {
      std::vector<std::uint8_t> here(n, 0);
      bool any = false;
      for (std::size_t k = 0; k < n; ++k) any |= (here[k] = cached_levels_[k] == l) != 0;
      if (!any) continue;
      const double h = 1 << l;
      const boundary::FlowScales sc{d2q9::viscosity(1 / grid_.relaxation(l).omega), u_ref, 1.0, length / h};
      const geometry::RigidBody b = body_now_in_level(l);
      const boundary::SurfaceValues v = boundary::measure_surface(grid_.block(l), levels_[l]->wall, b, surface, sc, &here);
      // Level cells to the finest block's: about the pivot, scaled by h. Lattice pressures
      // and viscous tractions are the same on every level (acoustic scaling), and the
      // nondimensional values are.
      const geometry::Vec2 pl = b.pose().pivot;
      for (std::size_t k = 0; k < n; ++k) {
        if (!here[k]) continue;
        all.x[k] = pivot0[0] + h * (v.x[k] - pl[0]);
        all.y[k] = pivot0[1] + h * (v.y[k] - pl[1]);
        all.cp[k] = v.cp[k];
        all.cf[k] = v.cf[k];
        all.omega[k] = v.omega[k];
        all.dpds[k] = v.dpds[k];
        all.domega_dn[k] = v.domega_dn[k];
        all.rho[k] = v.rho[k];
        all.traction_x[k] = v.traction_x[k];
        all.traction_y[k] = v.traction_y[k];
      }
    }
    return all;
  }

  // 1 for fluid, 0 for solid per level (empty where the level has no walls): the snapshots' masks.
  std::vector<std::vector<double>> fluid_masks() const {
    std::vector<std::vector<double>> m(grid_.levels());
    for (int l = 0; l < grid_.levels(); ++l)
      if (levels_[l]) m[l] = levels_[l]->wall.fluid_mask();
    return m;
  }

  // Density at a lab point (finest cells), bilinear between the cell centres of the finest
  // level whose solution holds the point; NaN where one of them is solid.
  double density_at(double X, double Y) const { return moments_at(X, Y)[0]; }

  // Density and velocity (lattice units of the finest level: the same on every level under
  // acoustic scaling) at a lab point, as density_at; all NaN where a stencil cell is solid.
  std::array<double, 3> moments_at(double X, double Y) const {
    for (int l = 0; l < grid_.levels(); ++l) {
      const LevelRect& r = grid_.rect(l);
      const double h = 1 << l;
      const double u = X / h - r.x0 - 0.5, v = Y / h - r.y0 - 0.5;
      const int i = static_cast<int>(std::floor(u)), j = static_cast<int>(std::floor(v));
      if (i < 0 || j < 0 || i + 1 >= r.nx || j + 1 >= r.ny) continue;
      if (grid_.covered(l, i, j) || grid_.covered(l, i + 1, j + 1) || grid_.covered(l, i + 1, j) ||
          grid_.covered(l, i, j + 1))
        continue;
      if (const auto& lw = levels_[l];
          lw && !(lw->wall.fluid(i, j) && lw->wall.fluid(i + 1, j) && lw->wall.fluid(i, j + 1) && lw->wall.fluid(i + 1, j + 1)))
        return {NAN, NAN, NAN};
      const double a = u - i, b = v - j;
      std::array<double, 3> out{0, 0, 0};
      auto add = [&](int x, int y, double w) {
        T g[d2q9::Q];
        grid_.block(l).load(x, y, g);
        const auto m = cell_moments(g);
        const double rho = 1 + double(m.drho);
        out[0] += w * rho;
        out[1] += w * double(m.jx) / rho;
        out[2] += w * double(m.jy) / rho;
      };
      add(i, j, (1 - a) * (1 - b));
      add(i + 1, j, a * (1 - b));
      add(i, j + 1, (1 - a) * b);
      add(i + 1, j + 1, a * b);
      return out;
    }
    return {NAN, NAN, NAN};
  }

 private:
  struct LevelWall {
    LevelWall(int nx, int ny, boundary::Refill refill, const geometry::RigidBody& b) : wall(nx, ny, refill), body(b) {}
    boundary::WallBoundary<T> wall;
    geometry::RigidBody body;  // lab pose of the level's coming step
    boundary::ImpulseSpreader spreader;
    long steps = 0;
  };

  // A lab pose (finest cells and steps) in level l's block cells and steps.
  geometry::Pose to_level(geometry::Pose p, int l) const {
    const double h = 1 << l;
    p.pivot = {p.pivot[0] / h - grid_.rect(l).x0 - 0.5, p.pivot[1] / h - grid_.rect(l).y0 - 0.5};
    p.chord /= h;
    p.alpha_dot *= h;  // rad per level step; pivot velocities (cells per step) are unchanged
    return p;
  }
  std::array<double, 4> box_at(const geometry::Pose& p) const {
    geometry::RigidBody b = body_;
    b.set_pose(p);
    return b.bounds();
  }
  // The part of the wall level l reports (class notes): its rectangle less kOwnEdge of its
  // cells at its edge (not on the coarsest level), where its links are not all there (their
  // fluid nodes would be ghosts), less the part its finer level reports. The levels' parts
  // tile the wall, so the momentum of each piece of it is counted once.
  typename boundary::WallBoundary<T>::Ownership ownership(int l) const {
    constexpr double kOwnEdge = 2;
    typename boundary::WallBoundary<T>::Ownership o;
    const LevelRect& r = grid_.rect(l);
    if (l + 1 < grid_.levels()) o = {kOwnEdge - 0.5, kOwnEdge - 0.5, r.nx - 0.5 - kOwnEdge, r.ny - 0.5 - kOwnEdge};
    if (l > 0 && levels_[l - 1]) {
      // The finer level's part, in this level's cells (its cell i spans [i - 1/2, i + 1/2]).
      const LevelRect& f = grid_.rect(l - 1);
      const double a = f.x0 / 2 - r.x0 - 0.5, b = f.y0 / 2 - r.y0 - 0.5, e = kOwnEdge / 2;
      o.hx0 = a + e, o.hy0 = b + e, o.hx1 = a + f.nx / 2 - e, o.hy1 = b + f.ny / 2 - e;
    }
    return o;
  }

  // Signed distance (level-l cells, > 0 in the fluid) from a point to the walls level l
  // has now, for the coupling's fluid weights: the level function over its gradient.
  double wall_distance(int l, double x, double y) const {
    const boundary::Walls& w = levels_[l]->wall.walls();
    const double gx = w.level_at(x + 0.5, y) - w.level_at(x - 0.5, y), gy = w.level_at(x, y + 0.5) - w.level_at(x, y - 0.5);
    const double g = std::sqrt(gx * gx + gy * gy);  // not hypot: 5x dearer, no overflow here
    return g > 0 ? w.level_at(x, y) / g : w.level_at(x, y);
  }

  // Whether level l must hold the body (class notes).
  bool touches(int l) const {
    const LevelRect& r = grid_.rect(l);
    const double h = 1 << l;
    for (const geometry::Pose& p : swept_) {
      const auto box = box_at(p);
      const double g = 2 * h;  // links and the band reach two cells beyond the body
      const double x0 = box[0] - g, y0 = box[1] - g, x1 = box[2] + g, y1 = box[3] + g;
      if (x1 <= h * r.x0 || x0 >= h * (r.x0 + r.nx) || y1 <= h * r.y0 || y0 >= h * (r.y0 + r.ny)) continue;
      if (l == 0) return true;
      const LevelRect& f = grid_.rect(l - 1);
      const double d = kCoupledDepth * h;  // the covered rings the coupling reads
      const bool deep = x0 >= h * (f.x0 / 2) + d && y0 >= h * (f.y0 / 2) + d && x1 <= h * ((f.x0 + f.nx) / 2) - d &&
                        y1 <= h * ((f.y0 + f.ny) / 2) - d;
      if (!deep) return true;
    }
    return false;
  }

  boundary::Walls walls_of(const geometry::RigidBody& lab, int l) const {
    geometry::RigidBody b = lab;
    b.set_pose(to_level(lab.pose(), l));
    boundary::Walls w;
    w.body = b;
    const geometry::Vec2 p = b.pose().pivot;
    w.moment_centers = {{p[0], p[1]}};
    const auto box = b.bounds();
    // A point of the body moves by |v_pivot| + |alpha_dot| r per step, r at most the
    // distance from the pivot to the farthest corner of the body's box.
    const double r = std::max(std::hypot(std::max(std::abs(box[0] - p[0]), std::abs(box[2] - p[0])),
                                          std::max(std::abs(box[1] - p[1]), std::abs(box[3] - p[1]))), 0.0);
    w.max_step_displacement = std::hypot(b.pose().pivot_velocity[0], b.pose().pivot_velocity[1]) +
                              std::abs(b.pose().alpha_dot) * r;
    w.fade = setup_.wall_fade;
    w.box = {static_cast<int>(std::floor(box[0])) - 1, static_cast<int>(std::floor(box[1])) - 1,
             static_cast<int>(std::ceil(box[2])) + 2, static_cast<int>(std::ceil(box[3])) + 2};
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
    }
    if (LevelWall* lw = levels_[l].get()) {
      const double h = 1 << l;
      ++lw->steps;
      const boundary::StepExchange* ex;
      if (setup_.motion) {
        lw->body.set_pose(setup_.motion((double(lw->steps) + 0.5) * h));
        const boundary::Walls next = walls_of(lw->body, l);
        ex = &lw->wall.finish_step(grid_.block(l), &next);
      } else {
        ex = &lw->wall.finish_step(grid_.block(l), nullptr);
      }
      if (l == finest_wall()) {
        body_.set_pose(lw->body.pose());
        // The levels holding the body were chosen for the poses of Setup::swept.
        const auto b = body_.bounds();
        constexpr double kSlack = 1;  // finest cells
        if (b[0] < swept_box_[0] - kSlack || b[1] < swept_box_[1] - kSlack || b[2] > swept_box_[2] + kSlack ||
            b[3] > swept_box_[3] + kSlack)
          throw std::logic_error("the body left the region its refinement levels were chosen for (Setup::swept)");
      }
      const boundary::WallLoad moved = lw->spreader.push(ex->transfer[0]);
      const double fs = h * h, ms = h * h * h;  // level momentum and moment in finest units
      sum_.fx += fs * (ex->loads[0].fx + moved.fx);
      sum_.fy += fs * (ex->loads[0].fy + moved.fy);
      sum_.mz += ms * (ex->loads[0].mz + moved.mz);
      fresh_ += ex->fresh;
      retired_ += ex->retired;
    }
    if (l == grid_.levels() - 1) boundary::apply_far_field(grid_.block(l), setup_.far, grid_.relaxation(l).omega);
  }

  Setup setup_;
  Grid<T> grid_;
  std::vector<std::unique_ptr<LevelWall>> levels_;  // null where a level has no walls
  geometry::RigidBody body_;                        // shape, and the finest walls' pose
  std::vector<geometry::Pose> swept_;
  std::array<double, 4> swept_box_{};  // the union of their boxes, finest cells
  std::size_t links_ = 0;
  long fine_steps_ = 0;
  long steps_in_sum_ = 0;
  int fresh_ = 0, retired_ = 0;
  boundary::WallLoad sum_;
  mutable const boundary::SurfacePoint* cached_points_ = nullptr;
  mutable std::vector<int> cached_levels_;
};

// The finest level's relaxation time for lattice viscosity nu, or std::invalid_argument
// naming --re where it leaves the operator's stable range (tau -> 1/2; BGK below 0.51).
double finest_tau(double nu, CollisionKind collision);

// The divergence check of a body-flow case at an output sample (DESIGN.md §5): if a cell
// of any level is unstable or the loads are not finite, says so on stderr (the time, the
// level and the place from the body's pivot in units of `length`, named `unit`: x/c, y/c
// for the airfoils, x/D, y/D for the cylinder), records /divergence (t, what, and for an
// unstable cell: level, x, y, unit) in the run file and returns true; the caller then writes
// its last snapshot and exits 3.
// The cell check reads every level once, ~4% of a coarse step of the study's grid
// (bench_body, airfoil256/stability_check): the cases do it every kCellCheckSamples output
// samples (< 1% of a run), and check the loads' finiteness at every one.
inline constexpr int kCellCheckSamples = 4;
template <typename T>
bool report_divergence(io::H5File& file, const char* program, const BodyFlow<T>& flow, double t, double length,
                       const char* unit, double u_ref, bool loads_finite, bool check_cells) {
  const auto bad = check_cells || !loads_finite ? flow.check_stability() : typename BodyFlow<T>::Divergence{};
  if (!bad.cell.found && loads_finite) return false;
  const geometry::Vec2 c = flow.body().pose().pivot;
  const double x = (bad.x - c[0]) / length, y = (bad.y - c[1]) / length;
  if (bad.cell.found)
    std::fprintf(stderr,
                 "%s: diverged at t = %.6g: %s on level %d at x/%s = %+.4f, y/%s = %+.4f from the pivot (rho %.4g, "
                 "|u|/U %.4g); file kept up to here, with a last snapshot\n",
                 program, t, bad.cell.what, bad.level, unit, x, unit, y, bad.cell.rho, bad.cell.speed / u_ref);
  else
    std::fprintf(stderr, "%s: diverged (the loads are not finite) at t = %.6g; file kept up to here, with a last snapshot\n",
                 program, t);
  file.set_attribute("/divergence", "t", t);
  file.set_attribute("/divergence", "what", std::string(bad.cell.found ? bad.cell.what : "loads not finite"));
  if (bad.cell.found) {
    file.set_attribute("/divergence", "level", static_cast<std::int64_t>(bad.level));
    file.set_attribute("/divergence", "x", x);
    file.set_attribute("/divergence", "y", y);
    file.set_attribute("/divergence", "unit", std::string(unit));
  }
  return true;
}

// Builds the flow of a case, or exits 2 naming `fit_flag` when the body does not fit or the
// grid's own layout checks refuse the levels, and `resolution_flag` when it cuts no link or
// the grid does not fit in memory.
template <typename T, typename Cli>
std::unique_ptr<BodyFlow<T>> make_flow(const Cli& cli, const Setup& setup, const char* fit_flag,
                                       const char* resolution_flag, const char* layout_flag = nullptr) {
  // The populations, the walls' per-cell arrays (~60 bytes a cell, on every level the body
  // may be on: counted on all of them) and a checkpoint's copy of both.
  double wall_cells = 0;
  for (const LevelRect& r : setup.grid.rects) wall_cells += double(r.nx) * r.ny;
  run::require_memory(cli, resolution_flag, 2 * (population_bytes(setup.grid.rects, sizeof(T)) + 60.0 * wall_cells));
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

}  // namespace lbstall::bodyflow
