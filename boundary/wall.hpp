// Curved, moving no-slip walls on one block: cell tags, link cuts, interpolated bounce-back
// with the moving-wall term, fresh-node refill, and the force and moment on the walls by
// Galilean-invariant momentum exchange.
//
// Per time step t -> t + 1, after the block's sweep (collide and stream):
//   1. every link (fluid node x_f, direction c_i into the solid, wall at x_f + q c_i) gets
//      the population that returns from the wall, f_opp(i)(x_f, t+1), by the linear
//      interpolated bounce-back of Bouzidi, Firdaouss & Lallemand (2001,
//      doi:10.1063/1.1399290) with the moving-wall term of Ladd (1994,
//      doi:10.1017/S0022112094001771) as written by Lallemand & Luo (2003,
//      doi:10.1016/S0021-9991(02)00022-0):
//        q <  1/2: f_opp(i) = 2q f*_i(x_f) + (1 - 2q) f*_i(x_f - c_i) - 2 w_i rho (c_i.u_w)/cs2
//        q >= 1/2: f_opp(i) = [f*_i(x_f) + (2q - 1) f*_opp(i)(x_f) - 2 w_i rho (c_i.u_w)/cs2] / (2q)
//      (the q < 1/2 form falls back to halfway bounce-back where x_f - c_i is not fluid);
//   2. the momentum the links carry into the walls is summed with the correction of Wen,
//      Zhang, Tsai, Tian & Fang (2014, doi:10.1016/j.jcp.2014.02.018), which measures
//      each population's momentum relative to the wall: per link
//        F += (c_i - u_w) f*_i(x_f) - (c_opp(i) - u_w) f_opp(i)(x_f, t+1)
//      with f - w_i for f (the rest state's part sums to zero over a closed wall, and
//      leaving it out keeps a piece of wall free of the rest pressure; wall.cpp);
//   3. the walls move to where they are during the next step: cells are re-tagged and the
//      links re-cut inside a box around the body; fluid cells the body now covers are
//      retired (their momentum goes to the body), solid cells it uncovers are refilled
//      (their new momentum is taken from it), both as in Wen et al. (2014); this part is
//      reported apart (StepExchange::transfer) so that callers can spread its impulses
//      (ImpulseSpreader).
// Fading (Walls::fade > 0). Without it a neighbour y of a cell x_s that the wall is about
// to cover pulls f_opp(i) streamed from x_s up to the step x_s turns solid, and from then
// on the bounce-back value of a link of q ~ 1: the two differ by the scheme's own O(dx)
// near-wall error, and the lattice state next to the wall jumps at every tag change (Case
// A at 256 cells per chord: the neighbour's density by ~0.7%, the LE sensors by 5-30%). With
// fading, every fluid cell x_s at a distance d < fade from the wall gives each fluid
// neighbour y = x_s - c_i the blend
//   f_opp(i)(y) = (1 - w) f*_opp(i)(x_s) + w B(q_v),   w = smoothstep(1 - d / fade),
// B the q >= 1/2 bounce-back above for a virtual link from y through x_s to the wall, q_v =
// 1 + (x_s's own q along c_i, or the distance along c_i to the wall's tangent line) in
// (1, 2]. As d -> 0, w -> 1 and q_v -> 1: the blend becomes the link y will have once x_s
// is solid, so the change of tag is continuous. (Rays along the wall get the same blend,
// with q_v -> 1 as well: on a convex wall their y may stay fluid when x_s turns solid;
// dropping them, or weighting grazing ones down, made the Case A sensors kink 2-4x more.)
// The momentum the blend takes from the fluid goes to the wall:
// F += w (c_i + u_w)(B - f*_opp(i)(x_s)).
// Refill (Caiazzo 2008, doi:10.1080/10618560802238275, "equilibrium plus non-equilibrium"
// of Lallemand & Luo 2003): the fresh cell gets the equilibrium at rho, u extrapolated
// linearly from the two fluid cells along the lattice direction closest to the wall
// normal, plus the non-equilibrium part of the nearer one. Refill::equilibrium uses the
// wall velocity and the neighbours' mean density without non-equilibrium; Refill::none
// leaves the cell as the sweep left it (for tests that show why refill is needed).
//
// Solid cells are swept with the fluid ones (no mask in the kernel); what they compute is
// never read by a fluid cell, since every population a fluid cell pulls from a solid cell
// is overwritten by step 1. (Nor by the grid's level coupling, whose stencils read fluid
// cells only, from solid_cells(): lbm/grid.hpp.) The walls are described at the half step
// (position and velocity at t + 1/2), which keeps the scheme second order in time for
// moving bodies. A body on several refinement levels has one WallBoundary per level, each
// in its level's own cells and steps (cases/driver/body_flow.hpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <string_view>
#include <vector>

#include "boundary/body.hpp"
#include "boundary/geometry.hpp"
#include "boundary/links.hpp"
#include "lbm/block.hpp"
#include "lbm/io/state.hpp"

namespace lbstall::boundary {

enum class CellTag : std::uint8_t { fluid, solid };

enum class Refill : std::uint8_t { none, equilibrium, extrapolated };
std::optional<Refill> parse_refill(std::string_view s);
std::string_view name(Refill r);

// The walls at one instant, in the block's cell coordinates (cell (x, y) at (x, y)).
struct Walls {
  // A rigid body (shape and pose in the block's cells): when set, the level set and the
  // wall velocity are its own, evaluated inline (static dispatch on the shape, no indirect
  // call per point: link cuts evaluate them ~10^5 times per step), and `level`, `velocity`
  // are not used. Otherwise the two functions describe the walls (tests, shapes of any kind).
  std::optional<geometry::RigidBody> body;
  std::function<double(double, double)> level;             // < 0 inside a solid
  std::function<geometry::Vec2(double, double)> velocity;  // wall velocity (lattice units)
  double level_at(double x, double y) const { return body ? body->level(x, y) : level(x, y); }
  geometry::Vec2 velocity_at(double x, double y) const { return body ? body->velocity(x, y) : velocity(x, y); }
  // Optional: which of `parts` bodies a wall point belongs to (0 if unset), and the point
  // each part's moment is taken about.
  std::function<int(double, double)> part;
  std::vector<geometry::Vec2> moment_centers{{0.0, 0.0}};
  // Nodes that can be solid or next to a solid; everything outside is fluid. Clipped to the
  // block. Default: the whole block.
  links::Box box{-1000000000, -1000000000, 1000000000, 1000000000};
  // Largest distance (cells) any wall point moves in one step. Below 1/2, a moved wall
  // re-classifies only the cells near its previous links; unknown (the default): the box.
  double max_step_displacement = INFINITY;
  // Fading (cells; 0: off): a fluid cell closer than this to the wall fades out of its
  // neighbours' streaming as the wall approaches it, and back in as the wall recedes, so
  // that a cell changing between solid and fluid does so with no weight (see "Fading" in
  // the notes at the top of this file). Meant for walls whose cells change tag; a static
  // wall, or a circle turning about its centre, gains nothing from it.
  double fade = 0;
};

// Force (lattice momentum per step) and moment (about the part's centre, z component) that
// the fluid exerts on one part during a step.
struct WallLoad {
  double fx = 0, fy = 0, mz = 0;
};

struct StepExchange {
  std::vector<WallLoad> loads;     // one per part: the links' momentum exchange
  std::vector<WallLoad> transfer;  // one per part: momentum of the cells refilled and retired
  int fresh = 0, retired = 0;      // cells refilled and retired by the move
};

// Spreads the momentum of cells changing between solid and fluid over a few steps. Each
// such cell moves its whole momentum rho u in one step, so the step's force carries
// impulses of rho |u_w| that no physical force has (they are an artefact of the cells being
// whole); their integral is needed (without them a cylinder translating through fluid at
// rest has 2-4% less drag than the same cylinder at rest in a stream, tests/
// test_moving_body.cpp), their timing is noise. The spreader releases a fixed fraction
// 1/steps of what it holds each step, so every impulse is passed on in full, as an
// exponential of time constant `steps` (choose about the time the body needs to cross a
// cell, 1/|u_w|).
struct ImpulseSpreader {
  double steps = 1;
  WallLoad held;
  WallLoad push(const WallLoad& impulse) {
    held.fx += impulse.fx;
    held.fy += impulse.fy;
    held.mz += impulse.mz;
    const double r = 1 / std::max(1.0, steps);
    const WallLoad out{r * held.fx, r * held.fy, r * held.mz};
    held.fx -= out.fx;
    held.fy -= out.fy;
    held.mz -= out.mz;
    return out;
  }
};

template <typename T>
class WallBoundary {
 public:
  WallBoundary(int nx, int ny, Refill refill = Refill::extrapolated);

  // Puts the walls where they are during the first step (before any sweep): tags, links.
  void place(const Walls& walls);

  // After a sweep of `b` that streamed across the walls as placed: bounce-back on every
  // link and momentum exchange; then, if `next` is given, the move to the walls of the
  // coming step (re-tagging, re-cutting, retiring, refilling). Static walls pass nullptr.
  const StepExchange& finish_step(Block<T>& b, const Walls* next);

  CellTag tag(int x, int y) const { return tags_[static_cast<std::size_t>(y) * nx_ + x]; }
  // The tags as bytes (0 fluid, 1 solid), row-major: what lbm's Grid::set_solid_cells reads.
  const std::uint8_t* solid_cells() const { return reinterpret_cast<const std::uint8_t*>(tags_.data()); }
  // 1 where a cell lies within two cells of a link's fluid cell (the band), else 0,
  // row-major like solid_cells(): every fluid cell within two cells of a solid one is
  // marked (the cell between them is solid or has a link), so the coupling reads its
  // fluid weights' "near a wall" from here instead of searching 5 x 5 neighbours.
  const std::uint8_t* near_wall_cells() const { return in_band_.data(); }
  // The part of the wall whose momentum this block reports (a body on several refinement
  // levels, each counting its own part so that the levels' sum counts every piece of wall
  // once): links whose wall point x_f + q c_i, and retired or refilled cells whose centre,
  // lies inside `inside` and not inside `hole` (block cell coordinates; the default counts
  // everything). Links outside are still bounced back, cells still retired and refilled.
  struct Ownership {
    double x0 = -INFINITY, y0 = -INFINITY, x1 = INFINITY, y1 = INFINITY;  // inside
    double hx0 = 0, hy0 = 0, hx1 = 0, hy1 = 0;                            // hole (empty)
    bool owns(double x, double y) const {
      return x >= x0 && x < x1 && y >= y0 && y < y1 && !(x >= hx0 && x < hx1 && y >= hy0 && y < hy1);
    }
  };
  void set_ownership(const Ownership& o) { own_ = o; }
  bool fluid(int x, int y) const {
    return x >= 0 && x < nx_ && y >= 0 && y < ny_ && tag(x, y) == CellTag::fluid;
  }
  const std::vector<links::Link>& links() const { return links_; }
  const StepExchange& last_exchange() const { return exchange_; }
  const Walls& walls() const { return walls_; }  // as last placed
  // 1 for fluid, 0 for solid, row-major: the `mask` of field snapshots.
  std::vector<double> fluid_mask() const;
  Refill refill() const { return refill_; }

  // Checkpoints between two steps: tags, links, the cached level values and the last cuts
  // (which warm-start the next ones, so they decide the next q to the last bit). The Walls
  // themselves are functions: the loader passes those of the saved instant.
  void save_state(io::StateWriter& out) const;
  void load_state(io::StateReader& in, const Walls& placed);

 private:
  // Tags and links for `walls`; with a block (not on the first placement) also retires and
  // refills the cells whose tag changed.
  void classify(const Walls& walls, Block<T>* b);
  void sample(const Walls& walls, const std::vector<std::int32_t>& cells);  // phi_ at cells
  // The level value of this step at any cell (ghosts too): sampled, or evaluated (not
  // cached, so that parallel link cuts only read shared state).
  double sampled_phi(const Walls& walls, int x, int y) const;
  void rebuild_band();
  void index_link_cells();  // link_cells_ from links_
  void forget_band();       // band_ emptied, its marks cleared
  void build_fade_links(const Walls& walls);
  void bounce_back(Block<T>& b);
  void refill_cell(Block<T>& b, int x, int y, const Walls& walls, WallLoad& load, const geometry::Vec2& centre);

  int nx_, ny_;
  Refill refill_;
  std::vector<CellTag> tags_;
  std::vector<links::Link> links_;
  std::vector<int> link_part_;
  std::vector<std::uint32_t> link_cells_;  // index of each link cell's first link (consecutive)
  // Fading links (see "Fading" at the top): fluid node, direction into the fading cell,
  // q_v in (1, 2], blend weight, part.
  std::vector<links::Link> fade_links_;
  std::vector<double> fade_weight_;
  std::vector<int> fade_part_;
  std::vector<T> fade_returning_;
  std::vector<T> returning_;  // bounce-back results, written after all are computed
  std::vector<double> exchange_fx_, exchange_fy_;  // each link's momentum exchange, summed after
  std::vector<std::uint8_t> is_fresh_;
  // Level values cached per step (valid where phi_stamp_ == stamp_), and the band of cells
  // re-classified each step (in_band_ marks its members: near_wall_cells()).
  std::vector<double> phi_;
  std::vector<std::uint32_t> phi_stamp_;
  std::vector<std::uint8_t> in_band_;
  std::uint32_t stamp_ = 0;
  std::vector<std::int32_t> band_;
  // The cuts of each (cell, direction - 1) in the last two steps it was cut (-1: none),
  // and the stamp_ of the last: the warm starts of the next cut (classify).
  struct CutHistory {
    double last = -1, before = -1;
    std::uint32_t stamp = 0, unused = 0;  // no padding: the state image holds every byte
  };
  std::vector<CutHistory> cut_history_;
  links::Box box_{0, 0, 0, 0};
  Ownership own_;
  Walls walls_;  // as placed
  StepExchange exchange_;
};

extern template class WallBoundary<float>;
extern template class WallBoundary<double>;

}  // namespace lbstall::boundary
