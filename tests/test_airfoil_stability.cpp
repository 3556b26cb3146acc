// Stability of the moving airfoil at the study's conditions: a NACA 0012 pitching up at
// the Case A rate (DESIGN.md §1: alpha = 4 deg + a0 t_r ln cosh(t / t_r), a0 = 0.05, t_r =
// 0.5) at Re = 2e5, M = 0.1, 256 cells per chord on the finest level (tau_f - 1/2 = 2.2e-4,
// six levels), in single precision as the study runs, to t = 8.5 (alpha = 27.4 deg): no
// NaN, the lift finite throughout, the density within what the flow's pressures allow
// (below) and the sensors smooth, in stall too. With KBC, the airfoil
// default: measured density in [0.938, 1.006] on the finest level at the end, |cl| up to
// 2.27 (after 4 c/U at rest at alpha0, then the motion), and the sensors' smoothness
// below. RR diverges here (NaN at t = 1.7, alpha = 7.9 deg): its regularization keeps no
// entropic stabilisation for the under-resolved shear layers at tau this close to 1/2.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "cases/driver/airfoil.hpp"
#include "cases/driver/body_flow.hpp"

#include <vector>

using namespace lbstall;

TEST(AirfoilStability, CaseAPitchUpAtRe2e5Runs) {
  // As the study runs it (cases/pitch_study.cpp): 4 c/U at rest at alpha0 first, which lets
  // the start's acoustic waves leave, then the motion from t = 0.
  const double deg = std::numbers::pi / 180, a0 = 4 * deg, rate = 0.05, tr = 0.5, t_end = 8.5, t_settle = 4;
  bodyflow::AirfoilSpec spec = bodyflow::pitching_study_spec();
  spec.collision = CollisionKind::kbc;
  bodyflow::Setup s = bodyflow::airfoil_setup(spec);
  s.wall_fade = bodyflow::kMovingWallFade;  // as the study runs it
  const double N = spec.cells_per_chord, U = bodyflow::lattice_velocity(spec), steps_per_t = N / U;
  const geometry::Pose start = s.body.pose();
  s.motion = [=](double steps) {
    const double t = std::max(0.0, steps / steps_per_t - t_settle);
    geometry::Pose p = start;
    p.alpha = a0 + rate * tr * std::log(std::cosh(t / tr));
    p.alpha_dot = rate * std::tanh(t / tr) / steps_per_t;  // rad per finest step
    return p;
  };
  bodyflow::BodyFlow<float> flow(s);
  const long advances = static_cast<long>((t_settle + t_end) * steps_per_t / flow.fine_steps_per_advance());
  const double q = 0.5 * U * U * N;
  const boundary::Surface surface = boundary::naca_surface(geometry::Naca4("0012"), 512);
  double cl_max = 0;
  std::vector<double> ts, lesp, bef;
  for (long k = 1; k <= advances; ++k) {
    flow.advance();
    // The sensor at every coarse step (0.0072 c/U), as a controller would read it.
    const boundary::SurfaceValues sv = flow.measure(surface, U, N);
    ts.push_back(flow.fine_steps() / steps_per_t - t_settle);
    lesp.push_back(boundary::lesp(surface, sv));
    bef.push_back(std::abs(boundary::bef(surface, sv)));
    if (k % 20 && k != advances) continue;
    const auto L = flow.take_interval().load;
    const double t = flow.fine_steps() / steps_per_t - t_settle, cl = L.fy / q;
    ASSERT_TRUE(std::isfinite(cl)) << "t = " << t;
    cl_max = std::max(cl_max, std::abs(cl));
    if (k % 200 == 0)
      std::printf("t = %.2f alpha = %.2f deg cl = %.3f LESP %.4f |BEF| %.3f\n", t, flow.body().pose().alpha / deg, cl,
                  lesp.back(), bef.back());
  }
  // Sensor smoothness (the issue: no jumps above 1% of the value between samples). Per
  // window of 2 c/U, the largest step between successive samples relative to the value,
  // and the largest second difference (what the step has beyond the local trend: a jump
  // shows in it whole, a smooth change hardly). Before the wall cells faded (Walls::fade
  // = 0, `--wall-fade 0`) the sensors jumped at every tag change next to the leading edge:
  // this test (without the settling then) measured steps LESP 17.9, 5.8, 8.8, 10.5% and
  // |BEF| 29.7, 22.5, 17.6, 17.8%. With fading (1/2 cell), measured here: steps LESP 1.1,
  // 0.6, 2.6, 2.6% and |BEF| 3.4, 3.1, 3.6, 6.6%, second differences LESP 1.4, 0.5, 1.5,
  // 2.7% and |BEF| 2.8, 1.5, 1.9, 4.5% (case_a itself, sampled alike: steps <= 2.9% /
  // 3.9%, second differences <= 2.1% / 5.2%). The steps left are mostly the sensors' own
  // rate of change at this sampling (|BEF| moves by half its value within 0.2 c/U); the 1%
  // of the issue is met by LESP before stall only. Bounds, for the windows before stall (t
  // < 6, alpha < 20 deg; past it the leading-edge suction collapses and sheds, and the
  // last window has its own bounds): steps 5%, second differences 4%, which every one of
  // those windows failed without fading. In stall (t in [6, 8]) the sensors move fast and
  // the flow is sensitive to round-off, so the bounds there only catch the jumps fading
  // removed, with room for the realization: without fading the steps there were LESP 10.5%
  // and |BEF| 17.8%; with it, in two realizations, LESP 2.6 / 4.8% and |BEF| 6.6 / 4.8%,
  // second differences LESP 2.7 / 3.1% and |BEF| 4.5 / 3.6%. Bounds: steps LESP 9%, |BEF|
  // 12% (below the jumps, about 1.8x the largest realization), second differences 8% (the
  // same factor; their values without fading in stall were not recorded).
  for (double t0 : {0.5, 2.0, 4.0, 6.0}) {
    double jl = 0, jb = 0, kl = 0, kb = 0;
    for (std::size_t k = 1; k < ts.size(); ++k) {
      if (ts[k] < t0 || ts[k] > t0 + 2) continue;
      jl = std::max(jl, std::abs(lesp[k] - lesp[k - 1]) / lesp[k - 1]);
      jb = std::max(jb, std::abs(bef[k] - bef[k - 1]) / bef[k - 1]);
      if (k + 1 < ts.size()) {
        kl = std::max(kl, std::abs(lesp[k + 1] - 2 * lesp[k] + lesp[k - 1]) / lesp[k]);
        kb = std::max(kb, std::abs(bef[k + 1] - 2 * bef[k] + bef[k - 1]) / bef[k]);
      }
    }
    std::printf("t in [%.1f, %.1f]: largest step LESP %.3f%%, |BEF| %.3f%%; largest second difference LESP %.3f%%, "
                "|BEF| %.3f%%\n", t0, t0 + 2, 100 * jl, 100 * jb, 100 * kl, 100 * kb);
    const bool stall = t0 >= 6;
    EXPECT_LT(jl, stall ? 0.09 : 0.05) << "t0 = " << t0;
    EXPECT_LT(jb, stall ? 0.12 : 0.05) << "t0 = " << t0;
    EXPECT_LT(kl, stall ? 0.08 : 0.04) << "t0 = " << t0;
    EXPECT_LT(kb, stall ? 0.08 : 0.04) << "t0 = " << t0;
  }
  std::printf("reached alpha = %.2f deg, max |cl| = %.3f\n", flow.body().pose().alpha / deg, cl_max);
  // Density bounds: 1 -+ 0.15, where the local Mach number reaches 0.55 (Bernoulli, with p =
  // rho c_s^2: 1 - rho = (Ma_local^2 - M^2) / 2), the limit of the weakly compressible
  // lattice (its error grows as Ma^3); the start's acoustic waves (at most rho c_s dU = M =
  // 0.1, Joukowsky) stay inside too. Measured in three realizations (rounding changes):
  // [0.938, 1.006], [0.912, 1.010] and, over the fluid cells of every level, [0.907,
  // 1.016] (the lowest in the dynamic-stall vortex's core on the finest level, Cp -18.7).
  // The divergence check's (0.5, 2) is a blow-up detector, not a physics bound.
  const double rho_lo = 0.85, rho_hi = 1.15;
  for (int l = 0; l < flow.grid().levels(); ++l) {
    const Totals tot = totals(flow.grid().block(l));
    EXPECT_TRUE(std::isfinite(tot.mass)) << "level " << l;
    const Block<float>& b = flow.grid().block(l);
    double lo = 10, hi = 0;
    for (int y = 0; y < b.ny(); ++y)
      for (int x = 0; x < b.nx(); ++x) {
        if (flow.has_wall(l) && !flow.wall(l).fluid(x, y)) continue;
        float g[d2q9::Q];
        b.load(x, y, g);
        const double rho = 1 + cell_moments(g).drho;
        lo = std::min(lo, rho);
        hi = std::max(hi, rho);
      }
    std::printf("level %d: density in [%.4f, %.4f]\n", l, lo, hi);
    EXPECT_GT(lo, rho_lo) << "level " << l;
    EXPECT_LT(hi, rho_hi) << "level " << l;
  }
}
