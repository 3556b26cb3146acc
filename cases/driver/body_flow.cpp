#include "cases/driver/body_flow.hpp"

namespace lbstall::bodyflow {

bool fits(const GridSpec& grid, const geometry::RigidBody& b, int margin) {
  const auto box = b.bounds();
  const LevelRect& r = grid.rects.front();
  return box[0] >= r.x0 + margin && box[1] >= r.y0 + margin && box[2] <= r.x0 + r.nx - margin &&
         box[3] <= r.y0 + r.ny - margin;
}

double finest_tau(double nu, CollisionKind collision) {
  const double tau = d2q9::tau_of_viscosity(nu);
  if (!(tau > 0.5 + 1e-6)) throw std::invalid_argument("--re: too large for this resolution (tau rounds to 1/2)");
  if (collision == CollisionKind::bgk && tau < 0.51)
    throw std::invalid_argument("--re: too large for BGK at this resolution (tau < 0.51); use rr or kbc");
  return tau;
}

}  // namespace lbstall::bodyflow
