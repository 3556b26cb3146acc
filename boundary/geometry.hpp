// boundary/: bodies in the flow and the boundary conditions they impose — geometry (NACA
// 4-digit, circle), link cuts, and (to come) interpolated moving-wall bounce-back, refill,
// momentum-exchange forces and far field. It knows lattices but not cases.
//
// This header: analytic body shapes in their own frame and the body pose in the lab.
// Body frame: xi from the leading edge (LE) along the chord (length c = 1 unit of the
// frame), eta normal to it; lab frame: x downstream, y up. alpha > 0 is nose-up, so the
// body's angular velocity is Omega_z = -alpha_dot (DESIGN.md §2).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

namespace lbstall::geometry {

using Vec2 = std::array<double, 2>;

// Where the body is: the pivot (lab coordinates, in lattice cells or any length unit),
// the pivot's position on the chord (body frame), the pitch angle and its rate (rad, rad
// per unit time), and the chord length in lab units.
struct Pose {
  Vec2 pivot{0, 0};
  double pivot_xi = 0.25;
  double alpha = 0, alpha_dot = 0;
  double chord = 1;
  Vec2 pivot_velocity{0, 0};  // translation of the pivot (lab units per unit time)

  Vec2 to_lab(const Vec2& body) const;   // body frame (chords) -> lab
  Vec2 to_body(const Vec2& lab) const;   // lab -> body frame (chords)
  // Velocity of the rigid body at a lab point: the pivot's velocity plus Omega x r, with
  // Omega_z = -alpha_dot.
  Vec2 velocity(const Vec2& lab) const;
};

// NACA 4-digit section "mpxx" (m: camber in % chord, p: its position in tenths, xx:
// thickness in %), closed trailing edge (-0.1036 x^4), Abbott & von Doenhoff (1959). The
// thickness is laid off vertically from the camber line: exact for the symmetric sections
// the study uses; cambered ones differ from the standard perpendicular construction by
// O(m t).
class Naca4 {
 public:
  // Throws std::invalid_argument for anything but four digits with a non-zero thickness.
  explicit Naca4(const char* digits);
  double thickness() const { return t_; }
  double max_camber() const { return m_; }
  // Half-thickness y_t(xi) for xi in [0, 1].
  double half_thickness(double xi) const;
  double camber(double xi) const;
  // A continuous level-set function of the body frame: negative inside, zero on the
  // surface, positive outside (not a true distance; it is what link cuts root-find).
  double level(const Vec2& body) const;
  // Surface point of parameter s in [-1, 1]: xi = s^2, upper surface for s > 0, lower for
  // s < 0; s^2 clusters points at the leading edge where the curvature is.
  Vec2 surface(double s) const;
  // Outward unit normal at parameter s.
  Vec2 normal(double s) const;
  // Closest surface parameter to a body-frame point, and the signed distance to it
  // (negative inside), by sampling then golden-section refinement.
  double closest(const Vec2& body, double& signed_distance) const;

 private:
  double m_, p_, t_;
};

// Circle of radius r about the origin of its frame.
struct Circle {
  double radius = 0.5;
  double level(const Vec2& p) const;
};

// Inline: the level set and the rigid-body velocity are evaluated at every link cut and
// band cell of every step (boundary/body.hpp), where a call per point would dominate.
inline Vec2 Pose::velocity(const Vec2& p) const {
  const double omega = -alpha_dot;
  return {pivot_velocity[0] - omega * (p[1] - pivot[1]), pivot_velocity[1] + omega * (p[0] - pivot[0])};
}

inline double Naca4::half_thickness(double xi) const {
  const double x = std::clamp(xi, 0.0, 1.0);
  return 5 * t_ * (0.2969 * std::sqrt(x) - 0.1260 * x - 0.3516 * x * x + 0.2843 * x * x * x - 0.1036 * x * x * x * x);
}

inline double Naca4::camber(double xi) const {
  if (m_ == 0) return 0;
  const double x = std::clamp(xi, 0.0, 1.0);
  return x < p_ ? m_ / (p_ * p_) * (2 * p_ * x - x * x) : m_ / ((1 - p_) * (1 - p_)) * (1 - 2 * p_ + 2 * p_ * x - x * x);
}

inline double Naca4::level(const Vec2& b) const {
  // Within the chord: distance from the camber line minus the half thickness (a vertical
  // measure; exact for the symmetric sections up to the slope). Beyond the ends: distance
  // to the nose or tail point. Continuous because y_t(0) = y_t(1) = 0 (closed TE). (A plain
  // square root, not std::hypot: no overflow is possible at these magnitudes, and hypot's
  // extra care costs 5x.)
  if (b[0] < 0) {
    const double dy = b[1] - camber(0);
    return std::sqrt(b[0] * b[0] + dy * dy);
  }
  if (b[0] > 1) {
    const double dx = b[0] - 1, dy = b[1] - camber(1);
    return std::sqrt(dx * dx + dy * dy);
  }
  return std::abs(b[1] - camber(b[0])) - half_thickness(b[0]);
}

inline double Circle::level(const Vec2& p) const { return std::sqrt(p[0] * p[0] + p[1] * p[1]) - radius; }

}  // namespace lbstall::geometry
