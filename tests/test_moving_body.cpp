// Physics tests of moving bodies (boundary/wall.hpp through cases/driver/body_flow.hpp): Galilean
// invariance of the moving-wall bounce-back and momentum exchange, and the smoothness of
// the force on a body that uncovers and covers cells (refill).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <vector>

#include "cases/driver/airfoil.hpp"
#include "cases/driver/body_flow.hpp"
#include "tests/moving_cylinder.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace lbstall;
using lbstall::testing::cylinder_drag;


TEST(MovingBody, TranslatingCylinderMatchesFixedCylinderInAStream) {
  // The same flow in two frames of a periodic box: a cylinder at rest in fluid that moves
  // at U, and a cylinder moving at -U through fluid at rest. D = 20, U = 0.05, Re = 30.
  // The drag histories, in windows of 0.5 D/U after the first D/U, agree within 1% (the
  // issue asks 2%; measured <= 0.64%, and 1.9-4.3% without the momentum of refilled and
  // retired cells, which this bound must catch). Both frames fade their wall cells
  // (Walls::fade), so that one wall treatment is compared with itself; the pair as the
  // cylinder binary runs it (the body at rest not fading) is the validation test
  // MovingBodyValidation.CylinderBinaryPairWithinTwoPercent. What differs between the
  // frames is the lattice's own velocity-dependent error (O(Ma^2) in the collision) and
  // the cells the moving body crosses (its refill impulses, averaged over each window).
  for (CollisionKind kind : {CollisionKind::rr, CollisionKind::kbc})
    EXPECT_LT(lbstall::testing::galilean_pair_difference(kind, bodyflow::kMovingWallFade), 0.01) << name(kind);
}

TEST(MovingBody, CylinderAcrossALevelInterfaceIsGalileanAndBetweenItsResolutions) {
  // A cylinder half inside a finer level (its upper half, the interface along its
  // diameter): D = 20 coarse cells, 40 fine, U = 0.05, Re = 30 (tau 0.6 coarse, 0.7 fine),
  // periodic box 240 x 120 coarse cells, the fine level a band 8 ... 232 x 60 ... 100 coarse
  // cells wide, so the interface cuts the body along the whole path of the moving frame.
  // The body lies on both levels (cases/driver/body_flow.hpp), the coupling reads fluid cells only
  // (lbm/grid.hpp), and each level reports the momentum exchange of its part of the wall.
  // 1. Galilean invariance across the interface: at rest in fluid moving at U, and moving at
  //    -U through fluid at rest, the drags in windows of 0.5 D/U after the first D/U agree
  //    within 1% (as the single-level test above; what differs between the frames is the
  //    same lattice error plus the cells the body crosses on both levels).
  // 2. Consistency: the drag of the half-refined cylinder at rest lies between those of
  //    the same cylinder on one level at 20 and at 40 cells per diameter (same Re), window
  //    by window after the first D/U, with 0.2% of their difference as slack for
  //    round-off-level ties (both single-level runs in the same box in diameters).
  const int dc = 20, nxc = 240, nyc = 120;
  const double u = 0.05, tau_c = 0.6, tau_f = 0.5 + 2 * (tau_c - 0.5);
  const long steps = static_cast<long>(5 * dc / u);  // coarse steps
  const int window = static_cast<int>(0.5 * dc / u);
  const std::vector<LevelRect> patch = {LevelRect{16, 120, 448, 80}, LevelRect{0, 0, nxc, nyc}};
  const double y0 = 120.2, q = 0.5 * u * u * (2 * dc);  // finest units
  const auto kind = CollisionKind::rr;
  const auto fixed = cylinder_drag(patch, 2 * dc, 120.6, y0, u, kind, tau_f, boundary::Refill::extrapolated, nullptr,
                                   steps, window);
  geometry::Pose start;
  start.pivot = {400.6, y0};
  start.pivot_xi = 0;
  start.chord = 2 * dc;
  auto moving = [start, u](double t) {
    geometry::Pose p = start;
    p.pivot[0] -= u * t;
    p.pivot_velocity = {-u, 0};
    return p;
  };
  const auto trans = cylinder_drag(patch, 2 * dc, 400.6, y0, 0, kind, tau_f, boundary::Refill::extrapolated, moving,
                                   steps, window);
  // One level each: coarse (D = 20, tau 0.6, every coarse step) and fine (D = 40, tau 0.7,
  // two steps per coarse step, so the same windows in D/U); drags per finest step of each,
  // made coefficients with their own q.
  const auto coarse = cylinder_drag({LevelRect{0, 0, nxc, nyc}}, dc, 60.3, 60.1, u, kind, tau_c,
                                    boundary::Refill::extrapolated, nullptr, steps, window);
  const auto fine = cylinder_drag({LevelRect{0, 0, 2 * nxc, 2 * nyc}}, 2 * dc, 120.6, 120.2, u, kind, tau_f,
                                  boundary::Refill::extrapolated, nullptr, 2 * steps, 2 * window);
  const double qc = 0.5 * u * u * dc;
  double worst = 0;
  int outside = 0;
  for (std::size_t k = 2; k < fixed.size(); ++k) {
    const double rel = trans[k] / fixed[k] - 1;
    const double a = coarse[k] / qc, b = fine[k] / q, lo = std::min(a, b), hi = std::max(a, b), slack = 0.002 * (hi - lo);
    const bool between = fixed[k] / q >= lo - slack && fixed[k] / q <= hi + slack;
    std::printf("t = %.1f D/U: cd half-refined at rest %.4f, moving %.4f (%+.2f%%); one level D = 20: %.4f, D = 40: "
                "%.4f%s\n",
                (k + 1) * 0.5, fixed[k] / q, trans[k] / q, 100 * rel, a, b, between ? "" : "  (not between)");
    worst = std::max(worst, std::abs(rel));
    outside += between ? 0 : 1;
  }
  EXPECT_LT(worst, 0.01);
  EXPECT_EQ(outside, 0);
}

TEST(MovingBody, LevelCouplingReadsFluidCellsOnly) {
  // A cylinder (D = 40 fine cells) at rest in a stream, half inside a finer level, as in
  // the test above, with every solid cell of both levels set to NaN at the start. Solid
  // cells are swept with the fluid, but no fluid cell may ever read one: the walls
  // overwrite every population a fluid cell pulls from a solid cell (boundary/wall.hpp),
  // and the coupling's stencils must weigh solid cells by exactly zero (lbm/grid.hpp). A
  // stencil that read one (the plain cubic transfer did) spreads the NaN into the fluid
  // within a coarse step. After 200 coarse steps every fluid cell of both levels is finite.
  bodyflow::Setup s;
  s.grid.rects = {LevelRect{16, 120, 448, 80}, LevelRect{0, 0, 240, 120}};
  s.grid.edge_x = s.grid.edge_y = Edge::periodic;
  s.grid.tau_finest = 0.7;
  s.grid.collision = CollisionKind::rr;
  s.far.edges = {boundary::FarEdge::none, boundary::FarEdge::none, boundary::FarEdge::none, boundary::FarEdge::none};
  s.far.ux = 0.05;
  geometry::Pose pose;
  pose.pivot = {120.6, 120.2};
  pose.pivot_xi = 0;
  pose.chord = 40;
  s.body.set_pose(pose);
  bodyflow::BodyFlow<double> flow(s);
  ASSERT_TRUE(flow.has_wall(0) && flow.has_wall(1));
  auto for_cells = [&](auto&& fn) {
    for (int l = 0; l < 2; ++l) {
      Block<double>& b = flow.grid().block(l);
      for (int y = 0; y < b.ny(); ++y)
        for (int x = 0; x < b.nx(); ++x) fn(l, b, x, y, flow.wall(l).fluid(x, y));
    }
  };
  int poisoned = 0;
  for_cells([&](int, Block<double>& b, int x, int y, bool fluid) {
    if (fluid) return;
    double g[d2q9::Q];
    for (double& v : g) v = NAN;
    b.store(x, y, g);
    ++poisoned;
  });
  ASSERT_GT(poisoned, 600);  // pi 20^2 fine + pi 10^2 coarse cells, each about half
  for (int k = 0; k < 200; ++k) flow.advance();
  int bad = 0;
  for_cells([&](int, Block<double>& b, int x, int y, bool fluid) {
    if (!fluid) return;
    double g[d2q9::Q];
    b.load(x, y, g);
    for (double v : g) bad += std::isfinite(v) ? 0 : 1;
  });
  EXPECT_EQ(bad, 0);
  EXPECT_TRUE(std::isfinite(flow.take_interval().load.fx));
}

namespace {

// Root-mean-square of the part of x above `cutoff` cycles per sample (DFT), relative to
// the rms of the whole signal (mean removed).
double high_frequency_fraction(const std::vector<double>& x, double cutoff) {
  const std::size_t n = x.size();
  double mean = 0;
  for (double v : x) mean += v / n;
  double hi = 0, all = 0;
  for (std::size_t k = 1; k <= n / 2; ++k) {
    std::complex<double> s = 0;
    for (std::size_t j = 0; j < n; ++j) s += (x[j] - mean) * std::polar(1.0, -2 * std::numbers::pi * double(k * j) / n);
    const double p = std::norm(s);
    all += p;
    if (double(k) / n > cutoff) hi += p;
  }
  return std::sqrt(hi / all);
}

}  // namespace

TEST(MovingBody, OscillatingCylinderForceStaysSmooth) {
  // A cylinder oscillating in-line in fluid at rest (KC = 5, Re = 100, D = 20, periodic
  // box), force sampled every 4 steps over the second period. The content above 60 times
  // the oscillation frequency (periods under 33 steps; the box's acoustic modes lie below
  // 10 f) is what cells changing between solid and fluid put there: each moves one cell's
  // momentum rho u_w in one step. Bound: 10% of the force's rms. Measured (the cylinder's
  // wall cells fade, Walls::fade = 1/2): 0.041-0.043 with the impulses spread over 1/u_max
  // = 20 steps (ImpulseSpreader), 0.275 without, for every refill (before fading:
  // 0.046-0.047 and 0.28-0.29).
  //
  // What refill does not decide here, measured: extrapolated, equilibrium and no refill
  // give the same high-frequency content and the same Galilean-invariance error (within
  // 0.8% of the fixed cylinder). Solid cells are swept with the fluid (wall.hpp), fed by
  // the fluid cells around them, so a cell the body uncovers already holds a state close
  // to the flow beside the wall, unlike solvers that freeze solid cells, where a fresh
  // cell would start from stale data. The refill is kept for what it is designed for:
  // the extrapolated state is consistent with the neighbouring flow by construction.
  const int d = 20, nx = 200, ny = 120;
  const double umax = 0.05, kc = 5, re = 100;
  const double amp = kc * d / (2 * std::numbers::pi), period = kc * d / umax, w = 2 * std::numbers::pi / period;
  const double tau = d2q9::tau_of_viscosity(umax * d / re);
  geometry::Pose start;
  start.pivot = {100.3, 0.5 * ny + 0.2};
  start.pivot_xi = 0;
  start.chord = d;
  auto motion = [start, amp, w](double t) {
    geometry::Pose p = start;
    p.pivot[0] = start.pivot[0] - amp * std::sin(w * t);
    p.pivot_velocity = {-amp * w * std::cos(w * t), 0};
    return p;
  };
  const int every = 4;
  const long steps = static_cast<long>(2 * period);
  const double f = every / period;  // oscillation frequency, cycles per sample
  for (auto refill : {boundary::Refill::extrapolated, boundary::Refill::equilibrium, boundary::Refill::none})
    for (double spreading : {1.0, 1 / umax}) {
      auto fx = cylinder_drag({LevelRect{0, 0, nx, ny}}, d, start.pivot[0], start.pivot[1], 0, CollisionKind::rr, tau,
                              refill, motion, steps, every, spreading);
      fx.erase(fx.begin(), fx.begin() + fx.size() / 2);  // the second period
      const double hf = high_frequency_fraction(fx, 60 * f);
      std::printf("refill %s, impulses spread over %g steps: content above 60 f %.4f (above 10 f %.4f)\n",
                  name(refill).data(), spreading, hf, high_frequency_fraction(fx, 10 * f));
      if (spreading > 1)
        EXPECT_LT(hf, 0.1) << name(refill);
      else
        EXPECT_GT(hf, 0.2) << name(refill) << ": the unspread impulses should exceed the bound";
    }
}

namespace {

// The largest second difference |x[k+1] - 2 x[k] + x[k-1]|: a jump of the signal shows in
// it whole, a smooth change (the start's acoustic waves, periods of hundreds of samples)
// hardly at all.
double largest_kink(const std::vector<double>& x) {
  double worst = 0;
  for (std::size_t k = 1; k + 1 < x.size(); ++k) worst = std::max(worst, std::abs(x[k + 1] - 2 * x[k] + x[k - 1]));
  return worst;
}

}  // namespace

TEST(MovingBody, FadingMakesTheSurfacePressureContinuousAsCellsChange) {
  // A cylinder (D = 20 cells) accelerating smoothly to u = 0.02 (tanh, 500 steps) through
  // fluid at rest (Re = 40, periodic box), sampled every 2 steps over D/u steps after 2 D/u:
  // the front stagnation pressure (less the surface mean, which the box's acoustic waves
  // move as a whole) and the pressure drag coefficient. What changes between samples is
  // the smooth evolution of the flow and the lattice's response to cells turning solid
  // ahead of the body and fluid behind it (a cell crossing every 1/u = 50 steps on the
  // axis); the largest second difference tells the two apart (a jump shows in it whole).
  // Measured, largest kink of front cp / pressure cd: 0.596 / 0.107 without fading
  // (Walls::fade = 0), 0.042 / 0.017 with the study's fading (1/2 cell). Bound: fading
  // removes at least 3/4 of each.
  //
  // What fading costs, measured: the momentum-exchange drag is unchanged (1.958 / 1.959),
  // but the reconstructed surface force falls short of it by 7.5% (D = 20; 0.8% without
  // fading) and 2.8% (D = 40; 0.2%): a first-order bias, mostly in the friction. The
  // fading links themselves carry -5.6% of the drag at D = 20 and +0.6% at D = 40, so it
  // is the flow beside the fading layer, which the wall-stress fit reads, that differs.
  // Bounded here at 10%. The static walls of the validation cases do not fade.
  const int d = 20, nx = 240, ny = 120;
  const double u = 0.02, re = 40, tau = d2q9::tau_of_viscosity(u * d / re), ramp = 500;
  const long start_steps = static_cast<long>(2 * d / u), steps = start_steps + static_cast<long>(d / u);
  const boundary::Surface surface = boundary::circle_surface(geometry::Circle{0.5}, 128);
  const double ds = std::numbers::pi / surface.size();  // arc per point, in diameters
  const double q = 0.5 * u * u * d;
  double kinks[2][2] = {}, exchange_cd[2] = {}, surface_cd[2] = {};
  for (const int fading : {0, 1}) {
    bodyflow::Setup s;
    s.grid.rects = {LevelRect{0, 0, nx, ny}};
    s.grid.edge_x = s.grid.edge_y = Edge::periodic;
    s.grid.tau_finest = tau;
    s.grid.collision = CollisionKind::rr;
    s.far.edges = {boundary::FarEdge::none, boundary::FarEdge::none, boundary::FarEdge::none, boundary::FarEdge::none};
    s.wall_fade = fading ? bodyflow::kMovingWallFade : 0.0;
    geometry::Pose start;
    start.pivot = {200.3, 0.5 * ny + 0.2};
    start.pivot_xi = 0;
    start.chord = d;
    s.body.set_pose(start);
    s.motion = [start, u, ramp](double t) {
      geometry::Pose p = start;
      p.pivot[0] -= u * ramp * std::log(std::cosh(t / ramp));
      p.pivot_velocity = {-u * std::tanh(t / ramp), 0};
      return p;
    };
    s.swept = {s.motion(0), s.motion(double(steps))};
    bodyflow::BodyFlow<double> flow(s);
    std::vector<double> front, drag;
    for (long k = 1; k <= steps; ++k) {
      flow.advance();
      if (k == start_steps) flow.take_interval();
      if (k <= start_steps || k % 2) continue;
      const boundary::SurfaceValues sv = flow.measure(surface, u, d);  // cp against u^2 / 2
      double mean = 0, cd = 0;
      for (std::size_t j = 0; j < surface.size(); ++j) {
        mean += sv.cp[j] / surface.size();
        cd -= sv.cp[j] * surface.points[j].normal[0] * ds;
      }
      front.push_back(sv.cp[surface.size() / 2] - mean);  // theta = pi, the front
      drag.push_back(cd);
      surface_cd[fading] += boundary::surface_force(surface, sv, d, {0, 0}).fx / q;
    }
    // The body moves along -x: its drag points along +x.
    exchange_cd[fading] = flow.take_interval().load.fx / q;
    surface_cd[fading] /= double(front.size());
    kinks[fading][0] = largest_kink(front);
    kinks[fading][1] = largest_kink(drag);
    std::printf("fade %.1f cells: front cp - mean %.4f, largest kink %.4f; pressure cd %.4f, largest kink %.4f; "
                "mean cd by momentum exchange %.4f, of the surface %.4f\n",
                s.wall_fade, front.back(), kinks[fading][0], drag.back(), kinks[fading][1], exchange_cd[fading],
                surface_cd[fading]);
  }
  for (int k = 0; k < 2; ++k) EXPECT_LT(kinks[1][k], 0.25 * kinks[0][k]) << (k ? "pressure cd" : "front cp");
  EXPECT_LT(std::abs(surface_cd[1] / exchange_cd[1] - 1), 0.1);
  EXPECT_LT(std::abs(surface_cd[0] / exchange_cd[0] - 1), 0.02);
}

TEST(MovingBody, PitchingAirfoilIsBitwiseTheSameAtAnyThreadCount) {
  // A NACA 0012 pitching fast enough to change cells' tags every few steps (its trailing
  // edge moves ~0.05 cells per finest step), with fading, on the two levels that hold it
  // (a nose level, crossed by the body, over the body level): every
  // population of every level and every load after 16 coarse steps must be the same bits at
  // 1 and 2 OpenMP threads. Link cuts, fading links and the band are built in parallel but
  // joined in the serial order (boundary/wall.cpp, collect_in_order), and the loads are
  // summed in link order, so there is no thread-dependent rounding anywhere; restarts can
  // then continue bitwise at another thread count.
#ifndef _OPENMP
  GTEST_SKIP() << "a build without OpenMP has one thread only";
#else
  constexpr double deg = std::numbers::pi / 180;
  bodyflow::AirfoilSpec a;
  a.alpha_min = 8 * deg;
  a.alpha_max = 14 * deg;
  a.re = 2000;
  a.cells_per_chord = 48;
  a.levels = 3;
  a.nose_levels = 1;
  a.domain = 12;
  bodyflow::Setup s = bodyflow::airfoil_setup(a);
  s.wall_fade = bodyflow::kMovingWallFade;
  const geometry::Pose start = s.body.pose();
  const double te_arm = 0.75 * start.chord;  // pivot at the quarter chord
  const double rate = 0.05 / te_arm;         // rad per finest step
  s.motion = [start, rate](double steps) {
    geometry::Pose p = start;
    p.alpha = start.alpha + rate * steps;
    p.alpha_dot = rate;
    return p;
  };
  auto run = [&](int threads, std::vector<double>& state, std::vector<double>& loads) {
    omp_set_num_threads(threads);
    bodyflow::BodyFlow<double> flow(s);
    for (int k = 0; k < 16; ++k) {
      flow.advance();
      const auto in = flow.take_interval();
      loads.insert(loads.end(), {in.load.fx, in.load.fy, in.load.mz});
    }
    for (int l = 0; l < flow.grid().levels(); ++l) {
      const Block<double>& b = flow.grid().block(l);
      for (int y = 0; y < b.ny(); ++y)
        for (int x = 0; x < b.nx(); ++x) {
          double g[d2q9::Q];
          b.load(x, y, g);
          state.insert(state.end(), g, g + d2q9::Q);
        }
    }
    return flow.has_wall(0) && flow.has_wall(1);
  };
  std::vector<double> state1, loads1, state2, loads2;
  const int saved = omp_get_max_threads();
  ASSERT_TRUE(run(1, state1, loads1)) << "the body should be on the nose level and the body level";
  ASSERT_TRUE(run(2, state2, loads2));
  omp_set_num_threads(saved);
  ASSERT_EQ(state1.size(), state2.size());
  EXPECT_EQ(std::memcmp(state1.data(), state2.data(), state1.size() * sizeof(double)), 0);
  ASSERT_EQ(loads1.size(), loads2.size());
  EXPECT_EQ(std::memcmp(loads1.data(), loads2.data(), loads1.size() * sizeof(double)), 0);
  EXPECT_TRUE(std::isfinite(loads1.back()));
#endif
}
