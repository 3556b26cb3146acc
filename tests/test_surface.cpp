// Unit tests of the surface integrals (boundary/surface.hpp) on synthetic distributions
// with known integrals: the quadrature must reproduce them to its (second) order.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "boundary/surface.hpp"
#include "lbm/collision.hpp"

using namespace lbstall;
using boundary::Surface;

namespace {

const geometry::Naca4 kNaca("0012");

// Integral of y_t over [0, X], in closed form.
double thickness_integral(double X) {
  const double t = kNaca.thickness();
  return 5 * t *
         (0.2969 * 2.0 / 3.0 * std::pow(X, 1.5) - 0.1260 / 2 * X * X - 0.3516 / 3 * X * X * X +
          0.2843 / 4 * std::pow(X, 4) - 0.1036 / 5 * std::pow(X, 5));
}

// Arc length of the NACA surface within xi <= X, by 2e5 chords of the parametrization.
double arc_length(double X) {
  const double smax = std::sqrt(X);
  const int n = 200000;
  double len = 0;
  geometry::Vec2 a = kNaca.surface(-smax);
  for (int k = 1; k <= n; ++k) {
    const geometry::Vec2 b = kNaca.surface(-smax + 2 * smax * k / n);
    len += std::hypot(b[0] - a[0], b[1] - a[1]);
    a = b;
  }
  return len;
}

boundary::SurfaceValues values_of(const Surface& pts, double cp, double omega, double dpds) {
  boundary::SurfaceValues v;
  v.cp.assign(pts.size(), cp);
  v.omega.assign(pts.size(), omega);
  v.dpds.assign(pts.size(), dpds);
  v.rho.assign(pts.size(), 1.0);
  return v;
}

}  // namespace

TEST(Surface, NacaPointsClusterAtTheLeadingEdge) {
  const auto pts = boundary::naca_surface(kNaca, 512).points;
  int near = 0;
  for (const auto& p : pts) near += p.xi <= 0.05;
  std::printf("points within xi <= 0.05: %d of 512\n", near);
  EXPECT_GT(near, 100);  // the issue: well over 100 at the default count
  // Closed trailing edge: the first and last points coincide; normals are unit and outward.
  EXPECT_NEAR(pts.front().body[0], 1.0, 1e-12);
  EXPECT_NEAR(pts.front().body[1], pts.back().body[1], 1e-12);
  for (const auto& p : pts) EXPECT_NEAR(std::hypot(p.normal[0], p.normal[1]), 1.0, 1e-9);
  EXPECT_LT(pts[256].normal[0], -0.99);  // at the leading edge, pointing upstream
}

TEST(Surface, IntegralsOfSyntheticDistributionsConvergeAtSecondOrder) {
  // Constant Cp = 1 over xi <= 0.3: C_s = integral of n_x ds = -(y_upper - y_lower) =
  // -2 y_t(0.3). Cp = xi: -2 [0.3 y_t(0.3) - integral of y_t]. BEF with omega dp/ds = 1:
  // minus the arc length within xi <= 0.05. The first two errors must fall by > 3.4 per
  // doubling of the point count (second order: 4); the third, a constant integrand whose
  // cut the quadratic interpolation makes exact, must stay below 1e-6 (measured 2e-9 to
  // 6e-8, the arc lengths' own error).
  const double yt = kNaca.half_thickness(0.3);
  const double exact_const = -2 * yt, exact_linear = -2 * (0.3 * yt - thickness_integral(0.3));
  const double exact_bef = -arc_length(0.05);
  double prev[3] = {0, 0, 0};
  for (int count : {128, 256, 512, 1024}) {
    const auto pts = boundary::naca_surface(kNaca, count);
    std::vector<double> nx(pts.size()), xnx(pts.size());
    for (std::size_t k = 0; k < pts.size(); ++k) {
      nx[k] = pts.points[k].normal[0];
      xnx[k] = pts.points[k].xi * pts.points[k].normal[0];
    }
    const double e[3] = {std::abs(boundary::integrate_arc(pts, nx, 0.3) - exact_const),
                         std::abs(boundary::integrate_arc(pts, xnx, 0.3) - exact_linear),
                         std::abs(boundary::bef(pts, values_of(pts, 0, 1, 1), 0.05) - exact_bef)};
    std::printf("%4d points: errors %.2e %.2e %.2e\n", count, e[0], e[1], e[2]);
    for (int j = 0; j < 2; ++j) {
      if (prev[j] > 0) {
        EXPECT_GT(prev[j] / e[j], 3.4) << "integral " << j << " at " << count;
      }
      prev[j] = e[j];
    }
    EXPECT_LT(e[2], 1e-6) << count;
  }
  // LESP of constant Cp = -1: sqrt(2 y_t(0.3) / (2 pi)).
  const auto pts = boundary::naca_surface(kNaca, 1024);
  EXPECT_NEAR(boundary::lesp(pts, values_of(pts, -1, 0, 0), 0.3), std::sqrt(2 * yt / (2 * std::numbers::pi)), 1e-6);
}

TEST(Surface, ClosedForceIntegralOfACircle) {
  // Pressure p = x on a circle of radius 1/2 (traction -p n): F_x = -(area) = -pi/4, F_y = 0;
  // a uniform pressure gives no force. The closed trapezoid on a circle is spectrally
  // accurate for these smooth periodic integrands: 1e-12.
  const auto pts = boundary::circle_surface(geometry::Circle{0.5}, 64);
  boundary::SurfaceValues v;
  for (const auto& p : pts.points) {
    v.x.push_back(p.body[0]);
    v.y.push_back(p.body[1]);
    v.traction_x.push_back(-p.body[0] * p.normal[0]);
    v.traction_y.push_back(-p.body[0] * p.normal[1]);
  }
  const boundary::WallLoad f = boundary::surface_force(pts, v, 1.0, {0, 0});
  EXPECT_NEAR(f.fx, -std::numbers::pi / 4, 1e-12);
  EXPECT_NEAR(f.fy, 0, 1e-12);
  EXPECT_NEAR(f.mz, 0, 1e-12);
}

TEST(Surface, ReconstructionOfARigidRotationWithAPressureGradient) {
  // Fluid in rigid rotation with a rotating cylinder (Omega_z = 0.002 per step, so alpha_dot
  // = -Omega_z) and a uniform pressure gradient G: the fit is exact for these linear
  // fields, so at every point omega_w = omega_lab - 2 Omega_z = 0 (the airfoil frame), cf =
  // 0, cp = G.(x_w - c)/q and dp/ds = G.t, with t rotated into the lab by the pose (alpha =
  // 0.3). Round-off bound 1e-9 on the nondimensional values (of order 1-10).
  const int n = 48;
  const double cx = 24.3, cy = 23.7, d = 16, omega = 0.002, gx = 2e-4, gy = -1e-4, u_ref = 0.05;
  Block<double> b(n, n);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double rx = x - cx, ry = y - cy;
      const double p = d2q9::cs2 + gx * rx + gy * ry;
      double g[d2q9::Q];
      equilibrium(p / d2q9::cs2 - 1, -omega * ry, omega * rx, g);
      b.store(x, y, g);
    }
  geometry::Pose pose;
  pose.pivot = {cx, cy};
  pose.pivot_xi = 0;
  pose.chord = d;
  pose.alpha = 0.3;
  pose.alpha_dot = -omega;
  const geometry::RigidBody body(geometry::Circle{0.5}, pose);
  boundary::WallBoundary<double> wall(n, n);
  boundary::Walls walls;
  walls.level = [&](double x, double y) { return body.level(x, y); };
  walls.velocity = [&](double x, double y) { return body.velocity(x, y); };
  wall.place(walls);
  const Surface surface = boundary::circle_surface(geometry::Circle{0.5}, 64);
  const boundary::FlowScales sc{0.1, u_ref, 1.0, d};
  const boundary::SurfaceValues v = boundary::measure_surface(b, wall, body, surface, sc);
  const double q = 0.5 * u_ref * u_ref, ca = std::cos(pose.alpha), sa = std::sin(pose.alpha);
  for (std::size_t k = 0; k < surface.size(); ++k) {
    const auto& pt = surface.points[k];
    const double tx = ca * pt.tangent[0] + sa * pt.tangent[1], ty = -sa * pt.tangent[0] + ca * pt.tangent[1];
    EXPECT_NEAR(v.omega[k], 0, 1e-9) << k;
    EXPECT_NEAR(v.cf[k], 0, 1e-9) << k;
    EXPECT_NEAR(v.cp[k], (gx * (v.x[k] - cx) + gy * (v.y[k] - cy)) / q, 1e-9) << k;
    EXPECT_NEAR(v.dpds[k], (gx * tx + gy * ty) * d / (u_ref * u_ref), 1e-9) << k;
  }
}

namespace {

// A smooth synthetic flow fixed to a NACA 0012 at rest at angle alpha (deg) on a 256 cell
// chord: a stream along the chord through a wall layer of thickness delta = 2 cells, u =
// U (1 - exp(-d/delta)) e_xi (d the distance to the surface; no slip), and a pressure with a
// leading-edge suction peak, Cp = -3 exp(-|x_b - x_s|^2 / sigma^2) + 0.5 (xi - 0.3) (x_b
// body coordinates, x_s = (0.01, 0.012), sigma = 0.03 c). Returns LESP, BEF and the exact
// LESP of the field (its Cp at the sample points).
struct SweepResult {
  double lesp, bef, lesp_exact;
};
SweepResult synthetic_airfoil_sensors(double alpha_deg) {
  const double chord = 256, U = 0.0577, q = 0.5 * U * U, delta = 0.75, sigma = 0.03;
  const int nx = 330, ny = 160;
  geometry::Pose pose;
  pose.pivot = {100.37, 80.21};
  pose.pivot_xi = 0.25;
  pose.chord = chord;
  pose.alpha = alpha_deg * std::numbers::pi / 180;
  const geometry::RigidBody body(kNaca, pose);
  auto cp_field = [&](const geometry::Vec2& xb) {
    const double ex = xb[0] - 0.01, ey = xb[1] - 0.012;
    return -3 * std::exp(-(ex * ex + ey * ey) / (sigma * sigma)) + 0.5 * (xb[0] - 0.3);
  };
  const double ca = std::cos(pose.alpha), sa = std::sin(pose.alpha);
  Block<double> b(nx, ny);
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      const geometry::Vec2 xb = pose.to_body({double(x), double(y)});
      double f = 1;
      // The exact distance where the wall layer is felt (the level set is no distance).
      if (body.level(x, y) < 12) {
        double sd;
        kNaca.closest(xb, sd);
        f = sd > 0 ? 1 - std::exp(-sd * chord / delta) : 0;
      }
      const double p = d2q9::cs2 + q * cp_field(xb);
      double g[d2q9::Q];
      equilibrium(p / d2q9::cs2 - 1, U * f * ca, -U * f * sa, g);
      b.store(x, y, g);
    }
  boundary::WallBoundary<double> wall(nx, ny);
  boundary::Walls walls;
  walls.level = [&](double x, double y) { return body.level(x, y); };
  walls.velocity = [&](double x, double y) { return body.velocity(x, y); };
  wall.place(walls);
  const Surface surface = boundary::naca_surface(kNaca, 512);
  const boundary::FlowScales sc{0.1, U, 1.0, chord};
  const boundary::SurfaceValues v = boundary::measure_surface(b, wall, body, surface, sc);
  boundary::SurfaceValues exact = v;
  for (std::size_t k = 0; k < surface.size(); ++k) exact.cp[k] = cp_field(surface.points[k].body);
  return {boundary::lesp(surface, v), boundary::bef(surface, v), boundary::lesp(surface, exact)};
}

}  // namespace

TEST(Surface, SensorsAreContinuousInTheBodyPose) {
  // The body at rest at alpha = 10.000, 10.005, ..., 10.100 deg in the same body-fixed
  // smooth field (wall layer 0.75 cells thick, as thin as the study's leading-edge boundary
  // layer): the exact sensors do not depend on alpha; the reconstructed ones do only through
  // where the cells lie relative to the wall. Two checks:
  // 1. The bound. A step of 0.02 deg moves the leading edge by 0.022 cells relative
  //    to the lattice, about what it moves in one coarse step (one sensor sample) of the
  //    Case A pitch-up at 256 cells per chord (0.023 cells), so the steps between poses
  //    0.02 deg apart must stay below 1% of the value.
  // 2. Continuity. A reconstruction continuous in the pose changes by O(step): quartering
  //    the step must shrink the largest change about 4x (asserted: > 2.5x). A cell entering
  //    or leaving a fit with finite weight gives a change independent of the step. Measured
  //    (largest BEF change at 0.02 / 0.005 deg): 0.045% / 0.0115%, ratio 3.9; with the former
  //    weights (a Gaussian cut at R, every fluid cell in at full weight) 0.128% / 0.155%,
  //    ratio 0.8, which fails. LESP changes by 0.003% here (0.013% formerly).
  // LESP against the field's own (exact, from its Cp at the sample points): within 1.5%
  // (measured +0.37%; +0.01% formerly).
  std::vector<double> l, bf;
  for (int k = 0; k <= 20; ++k) {
    const double alpha = 10 + 0.005 * k;
    const SweepResult r = synthetic_airfoil_sensors(alpha);
    if (k % 4 == 0) std::printf("alpha %.3f: LESP %.6f (exact %.6f), BEF %.4f\n", alpha, r.lesp, r.lesp_exact, r.bef);
    EXPECT_NEAR(r.lesp / r.lesp_exact, 1, 0.015) << alpha;
    l.push_back(r.lesp);
    bf.push_back(r.bef);
  }
  auto largest_step = [](const std::vector<double>& v, int stride) {
    double m = 0;
    for (std::size_t k = stride; k < v.size(); k += stride) m = std::max(m, std::abs(v[k] / v[k - stride] - 1));
    return m;
  };
  const double l_coarse = largest_step(l, 4), b_coarse = largest_step(bf, 4), b_fine = largest_step(bf, 1);
  std::printf("largest change between poses 0.02 deg apart: LESP %.4f%%, BEF %.4f%%; 0.005 deg apart: BEF %.4f%%\n",
              100 * l_coarse, 100 * b_coarse, 100 * b_fine);
  EXPECT_LT(l_coarse, 0.01);
  EXPECT_LT(b_coarse, 0.01);
  EXPECT_GT(b_coarse / b_fine, 2.5);
}
