// A rigid body in the lab: a shape of its own frame (NACA 4-digit or circle) and its pose,
// with the level set and the rigid-body velocity at lab points that link cuts and the
// moving-wall bounce-back evaluate thousands of times per step (the rotation is cached).
#pragma once

#include <array>
#include <cmath>
#include <variant>

#include "boundary/geometry.hpp"

namespace lbstall::geometry {

class RigidBody {
 public:
  using Shape = std::variant<Naca4, Circle>;

  // For a circle the pose's chord is the reference length its radius is measured in (a
  // diameter with radius 0.5) and pivot_xi should be 0 (the centre).
  RigidBody(Shape shape, const Pose& pose) : shape_(std::move(shape)) { set_pose(pose); }

  void set_pose(const Pose& p) {
    pose_ = p;
    ca_ = std::cos(p.alpha);
    sa_ = std::sin(p.alpha);
    inv_chord_ = 1 / p.chord;
  }
  const Pose& pose() const { return pose_; }
  const Shape& shape() const { return shape_; }

  // Level set at a lab point, in lab length units: negative inside, zero on the surface.
  double level(double x, double y) const {
    const double dx = x - pose_.pivot[0], dy = y - pose_.pivot[1];
    // Times 1/chord, not over it: two divisions were a third of an evaluation's latency.
    const Vec2 b{pose_.pivot_xi + (ca_ * dx - sa_ * dy) * inv_chord_, (sa_ * dx + ca_ * dy) * inv_chord_};
    if (const auto* n = std::get_if<Naca4>(&shape_)) return n->level(b) * pose_.chord;
    return std::get<Circle>(shape_).level(b) * pose_.chord;
  }
  Vec2 velocity(double x, double y) const { return pose_.velocity({x, y}); }

  // A lab-frame box {xmin, ymin, xmax, ymax} that contains the body: the rotated corners
  // of its body-frame box.
  std::array<double, 4> bounds() const {
    double b0, b1, e0, e1;  // body-frame box [b0, b1] x [e0, e1]
    if (const auto* n = std::get_if<Naca4>(&shape_)) {
      const double h = 0.5 * n->thickness() + n->max_camber() + 1e-3;
      b0 = 0, b1 = 1, e0 = -h, e1 = h;
    } else {
      const double r = std::get<Circle>(shape_).radius;
      b0 = -r, b1 = r, e0 = -r, e1 = r;
    }
    std::array<double, 4> box{INFINITY, INFINITY, -INFINITY, -INFINITY};
    for (double xi : {b0, b1})
      for (double eta : {e0, e1}) {
        const Vec2 p = pose_.to_lab({xi, eta});
        box[0] = std::min(box[0], p[0]);
        box[1] = std::min(box[1], p[1]);
        box[2] = std::max(box[2], p[0]);
        box[3] = std::max(box[3], p[1]);
      }
    return box;
  }

 private:
  Shape shape_;
  Pose pose_;
  double ca_ = 1, sa_ = 0, inv_chord_ = 1;
};

}  // namespace lbstall::geometry
