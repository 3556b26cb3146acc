// Static block-structured 2:1 refinement: levels l = 0 (finest) ... L-1 (coarsest), level l
// with spacing 2^l finest cells, each level one rectangular block nested inside the next
// coarser one, and the one time stepper that owns recursive sub-cycling (two level-l steps
// per level-(l+1) step) and the coarse<->fine coupling.
//
// Coupling: cell-centred grids (a coarse cell is exactly four fine cells, as in Rohde et
// al. 2006, doi:10.1002/fld.1140, and Schornbaum & Rüde 2016, doi:10.1137/15M1035240), with
// the transfer of Dupuis & Chopard (2003, doi:10.1103/PhysRevE.67.066707) and Lagrava et
// al. (2012, doi:10.1016/j.jcp.2012.03.015): equilibrium parts are copied, non-equilibrium
// parts rescaled by the ratio of tau*dt between the levels (acoustic scaling:
// tau_l - 1/2 = (tau_0 - 1/2)/2^l, so f_neq,c / f_neq,f = 2 tau_c / tau_f). Per coarse step:
//   1. restriction: one ring of coarse cells under the fine block, kRestrictionDepth cells
//      in from its edge, gets as pre-collision state the cubic interpolation of the 4x4
//      fine cells around its centre (rescaled);
//   2. the fine level does its first step (and recursively, its own finer levels);
//   3. the coarse level steps; the covered rings outside the restricted one evolve by
//      coarse dynamics, so the first of them is valid coarse data for the prolongation;
//   4. the fine ghost ring receives post-collision states built from bicubic (4x4
//      Lagrange) interpolation of coarse pre-collision states at t (after the fine step's first
//      half) and at t + 1/2 (quadratic in time through t - 1, t, t + 1), collided with the
//      fine operator;
//   5. the fine level does its second step.
// Bodies across an interface (Grid::set_body): the coupling reads fluid data only, with
// weights that are continuous in the wall's position, so that a moving wall changes what
// crosses the interface smoothly (a switch of stencil as a cell changes tag made the
// leading-edge sensors of a pitching airfoil step by several %). Each stencil cell s has a
// fluid weight phi_s: 0 in a solid, smoothstep(d / kWallRamp) at a distance d from the wall
// (1 from kWallRamp on). A transfer (a fine ghost from 4x4 coarse cells, a restricted coarse
// cell from 4x4 fine cells) with beta = min_s phi_s is
//   beta * (the cubic value) + (1 - beta) * sum_s a_s f_s / sum_s a_s,  a_s = (hat_s + eps) phi_s,
// hat_s the bilinear weight of s (the fallback: first order next to the wall, zeroth where
// one fluid cell is left; a small floor (grid.cpp) keeps every fluid cell of the
// stencil in, so the sum does not vanish while any is fluid). With no fluid cell in the stencil a ghost lies
// inside the body and keeps the cubic value (the fine walls' links overwrite what it
// streams into the fluid), and a restricted cell keeps its own state.
// Why this scheme: it needs no overlap beyond a few coarse rings, every level keeps the
// in-place AA kernel unchanged (coupling only sets post-collision states where the next
// streaming reads them, Block::set_post_collision), and it is second order in space and
// time. It is not exactly mass conservative (interpolation is not a flux balance); the
// drift is measured and bounded in tests/test_refinement.cpp.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "lbm/block.hpp"
#include "lbm/fields.hpp"
#include "lbm/kernel.hpp"

namespace lbstall {

// A level's rectangle in its own cell units, relative to the domain origin: cell (i, j) of
// level l covers finest cells [2^l (x0 + i), 2^l (x0 + i + 1)) along x, likewise along y.
struct LevelRect {
  int x0 = 0, y0 = 0, nx = 0, ny = 0;
};

struct GridSpec {
  std::vector<LevelRect> rects;  // [0] finest ... [L-1] coarsest (the whole domain)
  Edge edge_x = Edge::periodic, edge_y = Edge::periodic;  // of the coarsest level
  double tau_finest = 0.6;
  // Uniform body force on the finest level (lattice units); level l gets 2^l times it
  // (acoustic scaling: a lattice acceleration scales with dx).
  double force_x = 0, force_y = 0;
  CollisionKind collision = CollisionKind::bgk;
};

// Nested rectangles around a point. Lengths in any unit (chords); the finest level has
// cells_per_unit cells per unit; each coarser region is the finer one grown by `margin`
// units on every side; sizes and offsets of every level are rounded outward to multiples
// of `block` cells of that level. Throws std::invalid_argument naming the parameter.
struct NestedLayout {
  double domain_x = 40, domain_y = 40;      // outer domain
  double center_x = 20, center_y = 20;      // the point refined around
  double finest_half_x = 1, finest_half_y = 1;
  double margin = 1;
  int levels = 3;
  int cells_per_unit = 32;
  int block = 8;
};
std::vector<LevelRect> nested_rects(const NestedLayout& layout);

// Smallest distance, in coarse cells, between a level's rectangle and its coarser level's
// edges (and smallest size of a refined rectangle) that the coupling stencils need, and
// the most levels (2^l must stay an exact int).
// The coarse ring that receives the restricted fine solution lies kRestrictionDepth cells
// inside the covered region; the rings between it and the interface evolve by coarse
// dynamics. Restricting close to the interface closes a tight loop (fine edge ->
// restriction -> coarse -> prolongation -> fine edge) that feeds the fine edge's own
// transfer error back: measured on the Taylor-Green vortex at tau_f = 0.6 (BGK, 16 coarse
// cells per half wavelength), depth 1, 3, 4, 5, 6 gave 7e-4, 1.5e-4, 5.4e-5, 3.3e-5,
// 2.8e-5 against 2.1e-5 for the uniform coarse lattice, and two-level orders rose from
// 1.6 to 1.9-2.1. Depth 5 is the balance with the patch sizes it requires.
inline constexpr int kRestrictionDepth = 5;
inline constexpr int kMinNestingMargin = 4;
// A level that has both a coarser and a finer neighbour must keep its finer one this many
// of its cells from its edge, so that the fine cells its own restriction reads (cells
// 2 kRestrictionDepth - 1 ... 2 kRestrictionDepth + 2 from the edge) hold its solution,
// not coupling data.
inline constexpr int kMinMiddleMargin = 2 * kRestrictionDepth + 3;
inline constexpr int kMaxLevels = 16;
inline constexpr int kMinRefinedCells = 2 * (2 * kRestrictionDepth + 2);

// Memory the populations of a grid of these levels take (bytes per stored real `real`),
// ghosts and padding included to within a few %: for a case to check before allocating.
inline double population_bytes(const std::vector<LevelRect>& rects, std::size_t real) {
  double n = 0;
  for (const LevelRect& r : rects) n += (double(r.nx) + 16) * (double(r.ny) + 3) * 9;
  return n * double(real);
}

template <typename T>
class Grid {
 public:
  explicit Grid(const GridSpec& spec);
  ~Grid();
  Grid(const Grid&) = delete;
  Grid& operator=(const Grid&) = delete;

  int levels() const { return static_cast<int>(levels_.size()); }
  Block<T>& block(int l) { return *levels_[l].block; }
  const Block<T>& block(int l) const { return *levels_[l].block; }
  const LevelRect& rect(int l) const { return levels_[l].rect; }
  const Relaxation& relaxation(int l) const { return levels_[l].relax; }

  // True where cell (x, y) of level l lies under the next finer level (its data there is
  // a coupling helper, not the solution).
  bool covered(int l, int x, int y) const;

  // One step of the coarsest level: 2^(L-1) steps of the finest.
  void advance();
  // Called with the level index right after every step of that level (its sweep and its
  // periodic/wall edges), before any coupling reads it: where boundary conditions of the
  // level's own cells go (bodies on the finest level, the far field on the coarsest).
  // One call per level step, never per cell.
  void set_step_hook(std::function<void(int level)> hook) { hook_ = std::move(hook); }
  long coarse_steps() const { return coarse_steps_; }

  // A body on level l: which of its cells are solid (nx * ny bytes, row-major over the
  // level's interior cells, non-zero where solid: boundary::WallBoundary's tags, owned and
  // kept current by the caller's step hook) and the signed distance to the wall (level-l
  // cells, > 0 in the fluid) at a cell centre (x, y), which the coupling evaluates only at
  // its stencil cells within two cells of a solid one. The coupling stencils then read
  // fluid cells only (see the notes at the top). nullptr: the level has no solid cells.
  // `near` (nx * ny bytes, kept current like `solid`): non-zero at least at every fluid
  // cell within two cells of a solid one; the distance is evaluated there only.
  void set_body(int l, const std::uint8_t* solid, const std::uint8_t* near,
                std::function<double(double, double)> distance) {
    levels_[l].solid = solid;
    levels_[l].near = near;
    levels_[l].distance = std::move(distance);
  }

  // Checkpoints, between two advance() calls: every level's populations and the coupling
  // state that outlives a coarse step (the previous coarse time levels), so that a loaded
  // grid continues bitwise as the saved one would. Loading refuses another layout.
  void save_state(io::StateWriter& out) const;
  void load_state(io::StateReader& in);

  // Mass and momentum over all levels, each cell counted once (covered cells skipped),
  // weighted by its area in finest cells.
  Totals totals() const;
  // Cells each level updates per own step, and how many of them are uncovered.
  std::vector<long> cells_per_level() const;
  std::vector<long> uncovered_cells_per_level() const;

 private:
  struct Interface;  // between level l (coarse) and l - 1 (fine)
  struct Level {
    LevelRect rect;
    Relaxation relax;
    std::unique_ptr<Block<T>> block;
    std::unique_ptr<Interface> fine;  // coupling to level l - 1, null on level 0
    const std::uint8_t* solid = nullptr;  // set_body
    const std::uint8_t* near = nullptr;
    std::function<double(double, double)> distance;
  };
  bool solid(int l, int x, int y) const {
    const Level& lev = levels_[l];
    return lev.solid && lev.solid[static_cast<std::size_t>(y) * lev.rect.nx + x] != 0;
  }
  float fluid_weight(int l, int x, int y) const;
  void weigh_taps(int l, std::vector<float>& phi);
  void advance(int l);
  void step_level(int l);
  void restrict_to_coarse(int l);
  void gather_coarse(int l, std::vector<T>& buffer);
  void prolong_to_fine(int l, bool half_step);

  std::vector<Level> levels_;
  std::function<void(int)> hook_;
  long coarse_steps_ = 0;
  bool started_ = false;
};

extern template class Grid<float>;
extern template class Grid<double>;

}  // namespace lbstall
