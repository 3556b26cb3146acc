// Link cuts: for every fluid node next to a body and every lattice direction that enters
// it, the fraction q in (0, 1] of the link at which the exact surface lies, found by
// root-finding on the body's continuous level-set function (not a staircase, not a
// polyline). Links are plain data, rebuilt whenever the body moves (WallBoundary cuts
// them; this header holds the data types and the root finder).
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "lbm/d2q9.hpp"

namespace lbstall::links {

struct Link {
  int x = 0, y = 0;             // fluid node (block cell coordinates)
  std::uint8_t i = 0;           // direction from the fluid node into the solid
  std::uint8_t unused[7] = {};  // the padding before q, named and zeroed: checkpoints hold every byte
  double q = 0;                 // surface at (x, y) + q c_i, q in (0, 1]
};
static_assert(sizeof(Link) == 24, "Link has padding a checkpoint would write uninitialised");

// The root of phi on [a, b] with phi(a) = fa > 0 >= phi(b) = fb, by the Illinois variant
// of regula falsi (Dowell & Jarratt 1971, doi:10.1007/BF01934364): superlinear, always
// bracketed. Stops when the bracket is below tol.
template <typename Phi>
double root_in(Phi&& phi, double a, double b, double fa, double fb, double tol = 1e-13) {
  int side = 0;
  for (int it = 0; it < 100 && b - a > tol; ++it) {
    const double c = (a * fb - b * fa) / (fb - fa);
    const double fc = phi(c);
    if (fc > 0) {
      a = c;
      fa = fc;
      if (side == -1) fb *= 0.5;
      side = -1;
    } else {
      b = c;
      fb = fc;
      if (fc == 0) return c;
      if (side == 1) fa *= 0.5;
      side = 1;
    }
  }
  return 0.5 * (a + b);
}

// The root of phi on [0, 1] with phi(0) = f0 > 0 >= phi(1) = f1.
template <typename Phi>
double root_on_link(Phi&& phi, double f0, double f1, double tol = 1e-13) {
  return root_in(phi, 0.0, 1.0, f0, f1, tol);
}

// A rectangle of nodes [x0, x1) x [y0, y1).
struct Box {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};

}  // namespace lbstall::links
