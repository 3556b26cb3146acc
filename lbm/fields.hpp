// Macroscopic fields of a block: density, velocity, vorticity and the viscous stress,
// read through the parity-aware accessor so they are valid after any step.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "lbm/block.hpp"
#include "lbm/collision.hpp"

namespace lbstall {

// Row-major nx*ny arrays in lattice units (velocity in lattice speed, vorticity per step).
struct Fields {
  int nx = 0, ny = 0;
  std::vector<double> rho, ux, uy;
  double at(const std::vector<double>& f, int x, int y) const {
    return f[static_cast<std::size_t>(y) * nx + x];
  }
};

template <typename T>
Fields fields(const Block<T>& b);

// w = d(uy)/dx - d(ux)/dy by second-order central differences, periodic where the block is,
// one-sided second-order at non-periodic edges.
std::vector<double> vorticity(const Fields& f, bool periodic_x, bool periodic_y);

// Deviatoric viscous stress sigma_ab = -(1 - omega/2) Pi^neq_ab of the current
// populations of one cell (lattice units; Kruger et al. 2017, "The Lattice Boltzmann
// Method", §4.3), for BGK-like relaxation of the second moments at rate omega.
struct Stress {
  double xx, yy, xy;
};
template <typename T>
Stress viscous_stress(const Block<T>& b, int x, int y, double omega);

// Totals over the interior: mass sum(rho) and momentum sum(rho u), accumulated in double.
struct Totals {
  double mass, px, py;
};
// The same over the cells where skip(x, y) is false.
template <typename T, typename Skip>
Totals totals_where(const Block<T>& b, Skip&& skip) {
  double mass = 0, px = 0, py = 0;
#pragma omp parallel for schedule(static) reduction(+ : mass, px, py)
  for (int y = 0; y < b.ny(); ++y)
    for (int x = 0; x < b.nx(); ++x) {
      if (skip(x, y)) continue;
      T g[d2q9::Q];
      b.load(x, y, g);
      const auto m = cell_moments(g);
      mass += 1.0 + double(m.drho);
      px += double(m.jx);
      py += double(m.jy);
    }
  return {mass, px, py};
}
template <typename T>
Totals totals(const Block<T>& b) {
  return totals_where(b, [](int, int) { return false; });
}

// Divergence check (DESIGN.md §5): the first cell, in row order, whose state is not a
// physical one: a NaN or infinity, a density outside (rho_min, rho_max), or a speed above
// max_speed (a Mach limit: the lattice's equilibrium is only valid for |u| << c_s). Cells
// where skip(x, y) is true (solid, covered) are not checked. One pass over the block, like
// totals(): cheap if done every few hundred cell updates of it.
struct Instability {
  bool found = false;
  int x = 0, y = 0;
  double rho = 0, speed = 0;
  const char* what = "";
};
struct StabilityLimits {
  double rho_min = 0.5, rho_max = 2.0;
  double max_speed = 0.4;  // lattice units: Mach 0.69
};

template <typename T, typename Skip>
Instability find_instability_where(const Block<T>& b, const StabilityLimits& lim, Skip&& skip) {
  // Density and speed of a cell; unstable unless both are in range (NaN is unstable: it
  // fails every comparison).
  auto state = [&b](int x, int y, double& rho, double& speed) {
    T g[d2q9::Q];
    b.load(x, y, g);
    const auto m = cell_moments(g);
    rho = 1.0 + double(m.drho);
    speed = std::hypot(double(m.jx), double(m.jy)) / std::abs(rho);
  };
  auto stable = [&lim](double rho, double speed) {
    return rho > lim.rho_min && rho < lim.rho_max && speed <= lim.max_speed;
  };
  int first_row = b.ny();
#pragma omp parallel for schedule(static) reduction(min : first_row)
  for (int y = 0; y < b.ny(); ++y)
    for (int x = 0; x < b.nx(); ++x) {
      double rho, speed;
      if (skip(x, y)) continue;
      state(x, y, rho, speed);
      if (!stable(rho, speed)) {
        first_row = std::min(first_row, y);
        break;
      }
    }
  // The first unstable cell of that row, and why.
  for (int x = 0; first_row < b.ny() && x < b.nx(); ++x) {
    double rho, speed;
    if (skip(x, first_row)) continue;
    state(x, first_row, rho, speed);
    if (stable(rho, speed)) continue;
    const char* what = !std::isfinite(rho) || !std::isfinite(speed) ? "not a number"
                       : !(rho > lim.rho_min && rho < lim.rho_max) ? "density out of bounds"
                                                                     : "speed above the Mach limit";
    return {true, x, first_row, rho, speed, what};
  }
  return {};
}

}  // namespace lbstall
