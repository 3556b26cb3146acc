// The far field of the airfoil cases (boundary/far_field.hpp) against what an open boundary
// must do: let an acoustic pulse leave the domain with little reflected, and hold the
// pressure level p_inf. The layout is the study's outermost block (cases/driver/airfoil.cpp,
// airfoil_setup): a stream U = M c_s, M = 0.1, entering through a velocity edge on the left,
// leaving through a pressure edge on the right, velocity edges at the bottom and top, and
// sponges of a quadratic ramp on the right, bottom and top (none upstream).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "boundary/far_field.hpp"
#include "lbm/collision.hpp"
#include "lbm/fields.hpp"
#include "lbm/grid.hpp"

using namespace lbstall;

namespace {

constexpr int kN = 160;  // cells per side
constexpr double kU = 0.1 / 1.7320508075688772;  // M = 0.1
constexpr double kCs = 0.5773502691896258;
constexpr double kPulse = 1e-3, kWidth = 8;  // Gaussian density pulse: amplitude, 1/e radius (cells)
constexpr int kInset = 36;  // the window compared: cells at least this far from every edge (beyond the widest sponge)

// A Gaussian density pulse at the centre of an n x n block of the stream, at rest relative
// to it (u = U); tau = 0.51, so that the pulse's amplitude goes to the boundaries, not to
// viscosity.
std::unique_ptr<Grid<double>> pulse_grid(int n) {
  GridSpec spec;
  spec.rects = {LevelRect{0, 0, n, n}};
  spec.edge_x = spec.edge_y = Edge::open;
  spec.tau_finest = 0.51;
  spec.collision = CollisionKind::kbc;
  auto grid = std::make_unique<Grid<double>>(spec);
  Block<double>& b = grid->block(0);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double r2 = std::pow(x - 0.5 * n, 2) + std::pow(y - 0.5 * n, 2);
      double g[d2q9::Q];
      equilibrium(kPulse * std::exp(-r2 / (kWidth * kWidth)), kU, 0.0, g);
      b.store(x, y, g);
    }
  return grid;
}

double density(const Block<double>& b, int x, int y) {
  double g[d2q9::Q];
  b.load(x, y, g);
  return 1 + cell_moments(g).drho;
}

struct PulseResult {
  double peak = 0;       // largest |rho - 1| of the reference on the window's border: the wave leaving
  double reflected = 0;  // largest |rho - rho_reference| in the window
  double level = 0;      // mean rho - 1 over the window at the end
};

// The pulse on a kN^2 block with the far field `far`, against the same pulse on a block 3x
// wider (its far field the same), whose edges are so far that nothing they reflect reaches
// the window within the run: the difference in the window is what the near edges reflect.
// The run lasts until the wave has crossed the domain twice upstream (c_s - U).
PulseResult run_pulse(const boundary::FarField& far) {
  auto test = pulse_grid(kN), reference = pulse_grid(3 * kN);
  const double omega = test->relaxation(0).omega;
  test->set_step_hook([&](int) { boundary::apply_far_field(test->block(0), far, omega); });
  reference->set_step_hook([&](int) { boundary::apply_far_field(reference->block(0), far, omega); });
  // The edges' ghosts hold the stream before the first step too (a block starts at rest).
  boundary::apply_far_field(test->block(0), far, omega);
  boundary::apply_far_field(reference->block(0), far, omega);
  // Earliest return of a reflection from the reference's edges into the window: out at
  // c_s - U to the upstream edge (1.5 kN away), back at c_s + U over 1.5 kN - the window's
  // half width; the run ends before it.
  const int steps = static_cast<int>(2 * kN / (kCs - kU));
  const double first_echo = 1.5 * kN / (kCs - kU) + (1.5 * kN - 0.5 * kN) / (kCs + kU);
  EXPECT_LT(steps, first_echo);
  PulseResult res;
  for (int t = 1; t <= steps; ++t) {
    test->advance();
    reference->advance();
    double sum = 0;
    for (int y = kInset; y < kN - kInset; ++y)
      for (int x = kInset; x < kN - kInset; ++x) {
        const double r = density(test->block(0), x, y), r_ref = density(reference->block(0), x + kN, y + kN);
        const bool border = x == kInset || y == kInset || x == kN - kInset - 1 || y == kN - kInset - 1;
        if (border) res.peak = std::max(res.peak, std::abs(r_ref - 1));
        res.reflected = std::max(res.reflected, std::abs(r - r_ref));
        sum += r - 1;
      }
    if (t == steps) res.level = sum / double((kN - 2 * kInset) * (kN - 2 * kInset));
  }
  return res;
}

boundary::FarField study_far_field(int sponge, bool upstream_sponge) {
  boundary::FarField far;  // velocity left, pressure right, velocity bottom and top
  far.ux = kU;
  far.sponge_width = {upstream_sponge ? sponge : 0, sponge, sponge, sponge};
  return far;
}

}  // namespace

TEST(FarField, AcousticPulseLeavesAndThePressureLevelHolds) {
  // A Gaussian pulse (radius 8 cells, 1e-3) in the stream leaves a 160^2 block; the window
  // (36 cells in from every edge, beyond the widest sponge) is compared with the same pulse in a block 3x wider
  // (above). Reflection R: the largest difference there against the largest amplitude of
  // the wave crossing the window's border. Measured (this test): edges alone R = 0.84 (a
  // velocity edge is a rigid wall to a pressure wave), the study's far field (sponges of
  // 16 cells, the airfoil cases' 2 chords of coarsest cells, on the right, bottom and top;
  // none upstream) 0.52, with a sponge upstream too 0.33, and 32 cells on every side 0.15.
  // Pressure level: at the end, with sponges, the window's mean density offset is < 1e-6
  // (3.3e-7, 4.1e-7, 2.7e-8) against the 2.6e-5 the pulse's mass would give spread over it
  // (most of it has left through the pressure edge, as it must: nothing else lets mass out at a fixed far-field density).
  // Bounds, from what an open boundary must do rather than from these numbers: no edge may
  // amplify a wave (R <= 1.1 for the edges alone); sponges must absorb, more the wider they
  // are (R strictly falling 0 -> 16 -> 16 + upstream -> 32 cells); a sponge four pulse
  // diameters wide on every side must take most of the wave (R < 0.25, Israeli & Orszag
  // 1981, doi:10.1016/0021-9991(81)90225-8: such a ramped layer's reflection falls with its
  // width in wavelengths); the level < 10% of the spread mass. Before the corner fix in
  // boundary/far_field.cpp a uniform stream alone put 2.4e-3 (edges) and 5e-4 (sponges) of
  // density into the window, 6-25 times the pulse's wave, which these bounds catch.
  const double spread_mass = 3.141592653589793 * kWidth * kWidth * kPulse / std::pow(kN - 2 * kInset, 2);
  struct Case {
    int sponge;
    bool upstream;
  };
  double last = 1e9;
  for (Case c : {Case{0, false}, Case{16, false}, Case{16, true}, Case{32, true}}) {
    const PulseResult r = run_pulse(study_far_field(c.sponge, c.upstream));
    const double R = r.reflected / r.peak;
    std::printf("sponge %d cells%s: wave on the border %.3e, reflected %.3e (R = %.3f), level %.2e (spread mass %.2e)\n",
                c.sponge, c.upstream ? " (upstream too)" : "", r.peak, r.reflected, R, r.level, spread_mass);
    if (c.sponge == 0) {
      EXPECT_LT(R, 1.1);
    }
    EXPECT_LT(R, last) << c.sponge << (c.upstream ? " with upstream" : "");
    if (c.sponge == 32) {
      EXPECT_LT(R, 0.25);
    }
    // Edges alone leave the reflected waves in the window at the end (its level -1.3e-5 is
    // theirs); the level is the pressure edge's where the sponges have taken the waves.
    if (c.sponge > 0) {
      EXPECT_LT(std::abs(r.level), 0.1 * spread_mass) << c.sponge;
    }
    last = R;
  }
}
