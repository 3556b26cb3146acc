#include "boundary/geometry.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace lbstall::geometry {

Vec2 Pose::to_lab(const Vec2& b) const {
  // Rotate by -alpha about the pivot (nose-up alpha lifts the LE, which lies upstream).
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  const double dx = (b[0] - pivot_xi) * chord, dy = b[1] * chord;
  return {pivot[0] + ca * dx + sa * dy, pivot[1] - sa * dx + ca * dy};
}

Vec2 Pose::to_body(const Vec2& p) const {
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  const double dx = p[0] - pivot[0], dy = p[1] - pivot[1];
  return {pivot_xi + (ca * dx - sa * dy) / chord, (sa * dx + ca * dy) / chord};
}


Naca4::Naca4(const char* digits) {
  if (!digits || std::strlen(digits) != 4) throw std::invalid_argument("naca: expected four digits");
  for (int k = 0; k < 4; ++k)
    if (!std::isdigit(static_cast<unsigned char>(digits[k])))
      throw std::invalid_argument(std::string("naca: '") + digits + "' is not four digits");
  m_ = (digits[0] - '0') / 100.0;
  p_ = (digits[1] - '0') / 10.0;
  t_ = ((digits[2] - '0') * 10 + (digits[3] - '0')) / 100.0;
  if (t_ <= 0) throw std::invalid_argument(std::string("naca: '") + digits + "' has zero thickness");
  if (m_ > 0 && p_ <= 0) throw std::invalid_argument(std::string("naca: '") + digits + "' has camber but no position");
}




Vec2 Naca4::surface(double s) const {
  const double x = s * s;
  // sign(s) * y_t(s^2) is smooth through the LE: y_t ~ sqrt(x) = |s|.
  return {x, camber(x) + (s >= 0 ? 1 : -1) * half_thickness(x)};
}

Vec2 Naca4::normal(double s) const {
  // Tangent by central differences of the smooth parametrization, rotated outward.
  const double h = 1e-6;
  const Vec2 a = surface(std::clamp(s - h, -1.0, 1.0)), b = surface(std::clamp(s + h, -1.0, 1.0));
  const double tx = b[0] - a[0], ty = b[1] - a[1], n = std::hypot(tx, ty);
  // The parameter runs lower TE -> LE -> upper TE, so the body lies to the right of the
  // tangent and the outward normal is the tangent turned counter-clockwise: at the LE the
  // tangent points up (+y) and the normal to -x.
  return {-ty / n, tx / n};
}

double Naca4::closest(const Vec2& b, double& signed_distance) const {
  auto d2 = [&](double s) {
    const Vec2 q = surface(s);
    return (q[0] - b[0]) * (q[0] - b[0]) + (q[1] - b[1]) * (q[1] - b[1]);
  };
  constexpr int kSamples = 400;
  double best = -1, best_d = INFINITY;
  for (int k = 0; k <= kSamples; ++k) {
    const double s = -1 + 2.0 * k / kSamples;
    const double d = d2(s);
    if (d < best_d) best_d = d, best = s;
  }
  double lo = std::max(-1.0, best - 2.0 / kSamples), hi = std::min(1.0, best + 2.0 / kSamples);
  const double g = (std::sqrt(5.0) - 1) / 2;
  for (int it = 0; it < 80; ++it) {
    const double a = hi - g * (hi - lo), c = lo + g * (hi - lo);
    if (d2(a) < d2(c))
      hi = c;
    else
      lo = a;
  }
  const double s = 0.5 * (lo + hi);
  signed_distance = std::sqrt(d2(s)) * (level(b) < 0 ? -1 : 1);
  return s;
}

}  // namespace lbstall::geometry
