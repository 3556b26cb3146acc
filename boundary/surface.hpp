// Wall-stress reconstruction on a body's surface: wall pressure, wall shear and wall
// vorticity at surface sample points from the nearby fluid cells, the surface
// distributions Cp, Cf, omega_w, dp/ds, and what the study's sensors integrate from them:
// the leading-edge suction parameter (LESP) and the boundary enstrophy flux (BEF), plus the
// pressure-and-friction force as a check of the momentum exchange (DESIGN.md §2).
//
// Reconstruction (per sample point x_w with outward normal n, local coordinates tau along
// the wall and nu = (x - x_w).n): weighted least-squares fits (Eigen) over nearby fluid cells
//   u(x) - u_w(x_w) = A (x - x_w) + quadratic terms   (no constant: no slip is exact),
//   p(x)            = p_w + b.(x - x_w) + c tau^2 + e tau nu   (at most linear in nu);
// wall points near x_w (other sample points, at least half a cell apart) join the velocity
// fit as further no-slip data, which pins its variation along a curved wall. The velocity
// gradient at the wall is A, its second derivatives give the wall vorticity gradient, p_w
// and b the wall pressure and its tangential derivative. The wall velocity honoured is the
// rigid body's at x_w.
// Weights: a cell's weight is a Gaussian in its distance r from x_w, cut off smoothly at
// the fit radius (kFitRadius for the velocity, kPressureFitRadius for the pressure), times
// a smooth ramp in its signed distance d to the wall (measured to the polyline of the
// nearby sample points): 0 at d <= ramp[0], 1 at d >= ramp[1]. Every weight is therefore a
// continuous function of the body pose: a cell that turns fluid or solid, or crosses a fit
// radius, does so with zero weight, and the fits carry no switch of model (see the ridge in
// surface.cpp). With the former step weights (Gaussian cut at R, every fluid cell in) the
// BEF of a static airfoil in a smooth synthetic field changed by 0.13-0.16% between poses
// whether 0.02 or 0.005 deg apart, a discontinuity; now by 0.045% and 0.0115%, O(step)
// (tests/test_surface.cpp). Most of the sensors' jumps on a moving body were not the
// reconstruction's, though: the lattice's own near-wall state jumped. When a cell next to
// a moving wall was retired or refilled, its neighbour's density could jump by 0.7% (Cp by
// ~1.4 at the leading edge, Case A at 256 cells per chord) and stay there until the next
// change. The walls' fading (boundary/wall.hpp) makes that change continuous (Case A's
// raw LESP and |BEF| then step by at most 1-4% between coarse steps before stall, against
// 5-30%); the pressure fit leaves the fading cells out. Tried earlier against the jumps
// (pitching run, t in [2, 3]): keeping the first cell layer out of the pressure fit (ramp
// from 0.5 to 1.5 cells) with a 5.5-cell pressure radius halved the largest LESP jump (7.6
// -> 2.6%) but not BEF's (~20%), and biased the static airfoil's surface drag 3.3% from
// the momentum exchange (Re 1000, 256 cells per chord; the check allows 2%): not kept.
// Why a velocity fit rather than the cells' own non-equilibrium stress extrapolated to the
// wall: on the circular Couette flow the stress extrapolation converged at order 1.0-1.4
// (1.0% error at 32 cells across the gap) against 1.5-1.9 (0.7%) for the fit, which also
// gives the pressure and vorticity gradients. Neither is second order: the lattice's own
// near-wall velocity error (O(dx^2), but varying with the link fractions q from cell to
// cell) divided by the cell size is an O(dx) floor on any wall gradient.
//
// Orientation. The surface parameter s increases along the tangent t; for the NACA points
// s runs from the lower trailing edge through the leading edge to the upper one, which
// goes clockwise round the body, with n pointing out of it (into the fluid). Then the
// relative wall vorticity omega_w = omega_lab - 2 Omega_z equals -tau_w / mu, with
// tau_w = t.sigma.n the tangential viscous traction (positive when the flow next to the
// wall runs along +t), and nu d(omega)/dn = -(1/rho) dp/ds on a resting wall (the wall
// limit of the momentum equation; Lighthill 1963, in Rosenhead (ed.), Laminar Boundary
// Layers, OUP), so the two forms of the BEF agree there.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "boundary/body.hpp"
#include "boundary/wall.hpp"
#include "lbm/block.hpp"

namespace lbstall::boundary {

// The fits (cells; see the reconstruction notes above).
inline constexpr double kFitRadius = 3.5;          // velocity fit radius
inline constexpr double kPressureFitRadius = 3.5;  // pressure fit radius (may exceed kFitRadius)
// Wall distances (cells) over which a cell's weight rises from 0 to 1, velocity and pressure.
inline constexpr double kVelocityRamp[2] = {0.0, 0.5};
inline constexpr double kPressureRamp[2] = {0.0, 0.5};
inline constexpr double kRidge = 1e-4;  // on the quadratic coefficients, per unit total weight

// A point of a body's surface, in its body frame (lengths in its reference length).
struct SurfacePoint {
  double s = 0;             // shape parameter (NACA: xi = s^2, upper surface s > 0)
  double xi = 0;            // chordwise position from the leading edge (NACA), x (circle)
  geometry::Vec2 body{0, 0};     // position
  geometry::Vec2 normal{0, 0};   // outward unit normal
  geometry::Vec2 tangent{0, 0};  // unit tangent, direction of increasing s
  double arc = 0;           // arc length from the first point
};

// The sample points of a surface, in order of s, and its length; a closed surface's last
// interval runs from the last point back to the first.
struct Surface {
  std::vector<SurfacePoint> points;
  bool closed = false;
  double length = 0;  // total arc length (body units)
  std::size_t size() const { return points.size(); }
};

// `count` NACA points uniform in s over [-1, 1]: xi = s^2 puts a fraction sqrt(xi_max) of
// them on each side within xi <= xi_max (count 512: 114 within 0.05 c). The first and the
// last point are both the (closed) trailing edge.
Surface naca_surface(const geometry::Naca4& naca, int count);
// `count` points of a circle, angle theta = 2 pi k / count counter-clockwise from +x (the
// rear for a stream along +x); s = theta. Closed.
Surface circle_surface(const geometry::Circle& circle, int count);

// What the fit gives at one point (lattice units of the block).
struct WallState {
  double x = 0, y = 0;        // position (block cells)
  double p = 0, rho = 1;      // wall pressure rho cs2 and density
  double grad_u[2][2] = {};   // du_a/dx_b of the lab velocity
  double grad_p[2] = {};
  double grad_omega[2] = {};  // of the lab vorticity
  int nodes = 0;              // fluid cells in the fit (0: none, the state is empty)
};

// A point of the wall and its velocity (block cells, lattice units).
struct WallPoint {
  geometry::Vec2 x, u;
};

template <typename T>
WallState reconstruct_wall(const Block<T>& b, const WallBoundary<T>& wall, const geometry::Vec2& xw,
                           const geometry::Vec2& n, const geometry::Vec2& uw,
                           const std::vector<WallPoint>& more_wall = {});

// Viscous traction sigma.n at the wall, sigma = mu (G + G^T) with G the fitted velocity
// gradient (a rigid rotation of the wall contributes none).
geometry::Vec2 viscous_traction(const WallState& w, const geometry::Vec2& n, double mu);

// Reference scales that make the distributions nondimensional.
struct FlowScales {
  double nu = 0;           // kinematic viscosity (lattice)
  double u = 1, rho = 1;   // free-stream speed and density (lattice)
  double length = 1;       // reference length (chord, diameter) in cells
};

// Distributions over the sample points, nondimensional: cp = (p - p_inf)/q, cf = tau_w/q
// (q = rho U^2 / 2), omega = omega_w L/U in the airfoil frame, dpds = (dp/ds) L/(rho U^2),
// domega_dn = (d omega/dn) L^2/U, rho_w / rho_inf, and lab positions (cells) with the
// pressure-plus-viscous traction (lattice units) for the force integral.
struct SurfaceValues {
  std::vector<double> x, y, cp, cf, omega, dpds, domega_dn, rho;
  std::vector<double> traction_x, traction_y;
};

// Reconstructs every point of `points` for `body` (its pose in block coordinates); with
// `only`, just the points where it is non-zero (the others stay NaN): a body on several
// refinement levels reads each point on its own level (cases/driver/body_flow.hpp).
template <typename T>
SurfaceValues measure_surface(const Block<T>& b, const WallBoundary<T>& wall, const geometry::RigidBody& body,
                              const Surface& surface, const FlowScales& scales,
                              const std::vector<std::uint8_t>* only = nullptr);

// Integral of f over the arc (trapezoid between successive points) where xi <= xi_max;
// an interval that crosses xi_max is cut where the quadratic through it and its neighbour
// reaches xi_max (exact for the NACA points, where xi = s^2), its length and f taken
// linearly to the cut. Second order in the point spacing.
double integrate_arc(const Surface& surface, const std::vector<double>& f, double xi_max = INFINITY);

// LESP = sqrt(|C_s| / (2 pi)), C_s = integral of Cp (n . e_xi) ds / c over xi <= xi_max.
double lesp(const Surface& surface, const SurfaceValues& v, double xi_max = 0.3);
// Signed BEF = -integral of omega_w (rho_inf / rho_w) dp_w/ds ds over xi <= xi_max (in U^3/c).
double bef(const Surface& surface, const SurfaceValues& v, double xi_max = 0.05);
// The exact form (1/Re) integral of omega d(omega)/dn ds over the same region.
double bef_exact(const Surface& surface, const SurfaceValues& v, double re, double xi_max = 0.05);

// Pressure-plus-friction force (lattice units, per unit span) and moment about `centre`
// (block cells), integrated round the whole surface; `length` converts body units of arc
// to cells.
WallLoad surface_force(const Surface& surface, const SurfaceValues& v, double length, const geometry::Vec2& centre);

}  // namespace lbstall::boundary
