// A cylinder in a periodic box of fluid, at rest or moving, through cases/driver/body_flow.hpp:
// the drag histories the moving-body tests (test_moving_body.cpp and its validation twin)
// compare.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "cases/driver/body_flow.hpp"

namespace lbstall::testing {

// A cylinder of diameter d cells in a periodic box of fluid on the levels `rects` (finest
// first, the last the whole box), which starts in uniform motion at (ux, 0); the cylinder,
// centred at (x0, y0) finest cells, follows `motion` (null: at rest). Returns the force f_x
// per finest step, a mean over every `every` coarsest steps, for `steps` coarsest steps. The
// wall cells fade by `fade` cells (default as the study's moving walls do,
// bodyflow::kMovingWallFade), the body at rest too unless told otherwise.
inline std::vector<double> cylinder_drag(const std::vector<LevelRect>& rects, double d, double x0, double y0, double ux,
                                  CollisionKind kind, double tau, boundary::Refill refill,
                                  std::function<geometry::Pose(double)> motion, long steps, int every,
                                  double spreading = 20, double fade = bodyflow::kMovingWallFade) {
  bodyflow::Setup s;
  s.grid.rects = rects;
  s.grid.edge_x = s.grid.edge_y = Edge::periodic;
  s.grid.tau_finest = tau;
  s.grid.collision = kind;
  s.far.edges = {boundary::FarEdge::none, boundary::FarEdge::none, boundary::FarEdge::none, boundary::FarEdge::none};
  s.far.ux = ux;
  s.refill = refill;
  s.impulse_spreading_steps = spreading;
  s.wall_fade = fade;
  geometry::Pose pose;
  pose.pivot = {x0, y0};
  pose.pivot_xi = 0;
  pose.chord = d;
  s.body.set_pose(pose);
  if (motion) {
    // The poses of the run, for the levels the body must be on.
    for (long k = 0; k <= 64; ++k) s.swept.push_back(motion(double(steps) * (1 << (rects.size() - 1)) * k / 64));
  }
  s.motion = std::move(motion);
  bodyflow::BodyFlow<double> flow(s);
  std::vector<double> fx;
  for (long k = 1; k <= steps; ++k) {
    flow.advance();
    if (k % every == 0) fx.push_back(flow.take_interval().load.fx);
  }
  return fx;
}


// The Galilean pair of a periodic box (D = 20, U = 0.05, Re = 30, 240 x 120 cells): the
// cylinder at rest in a stream U (its wall cells fading by `fade_at_rest`) against the one
// moving at -U through fluid at rest (fading as the study's moving walls do). Returns the
// largest relative difference of their drags over windows of 0.5 D/U after the first D/U,
// printing each window.
inline double galilean_pair_difference(CollisionKind kind, double fade_at_rest) {
  const int d = 20, nx = 240, ny = 120;
  const double u = 0.05, tau = 0.6;
  const long steps = static_cast<long>(5 * d / u), window = static_cast<long>(0.5 * d / u);
  const auto fixed = cylinder_drag({LevelRect{0, 0, nx, ny}}, d, 60.3, 0.5 * ny + 0.2, u, kind, tau,
                                   boundary::Refill::extrapolated, nullptr, steps, window, 20, fade_at_rest);
  geometry::Pose start;
  start.pivot = {200.3, 0.5 * ny + 0.2};
  start.pivot_xi = 0;
  start.chord = d;
  auto moving = [start, u](double t) {
    geometry::Pose p = start;
    p.pivot[0] -= u * t;
    p.pivot_velocity = {-u, 0};
    return p;
  };
  const auto trans = cylinder_drag({LevelRect{0, 0, nx, ny}}, d, 200.3, 0.5 * ny + 0.2, 0, kind, tau,
                                   boundary::Refill::extrapolated, moving, steps, window);
  const double q = 0.5 * u * u * d;
  double worst = 0;
  for (std::size_t k = 2; k < fixed.size(); ++k) {
    const double rel = trans[k] / fixed[k] - 1;
    std::printf("%s (fade at rest %.2f): t = %.1f D/U, cd fixed %.4f, translating %.4f (%+.2f%%)\n", name(kind).data(),
                fade_at_rest, (k + 1) * 0.5, fixed[k] / q, trans[k] / q, 100 * rel);
    worst = std::max(worst, std::abs(rel));
  }
  return worst;
}

}  // namespace lbstall::testing
