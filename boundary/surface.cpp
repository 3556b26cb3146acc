#include "boundary/surface.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <utility>
#include <cmath>
#include <numbers>

#include "lbm/collision.hpp"

namespace lbstall::boundary {
namespace {

// Arc lengths by the chord lengths of a fine subdivision between successive points
// (converges at second order; 16 sub-steps put it far below the point spacing's effect).
template <typename Position>
void fill_arc(std::vector<SurfacePoint>& pts, Position&& position) {
  constexpr int kSub = 16;
  pts[0].arc = 0;
  for (std::size_t k = 1; k < pts.size(); ++k) {
    double len = 0;
    geometry::Vec2 a = position(pts[k - 1].s);
    for (int j = 1; j <= kSub; ++j) {
      const geometry::Vec2 b = position(pts[k - 1].s + (pts[k].s - pts[k - 1].s) * j / kSub);
      len += std::hypot(b[0] - a[0], b[1] - a[1]);
      a = b;
    }
    pts[k].arc = pts[k - 1].arc + len;
  }
}

// C2 smooth step: 0 for x <= 0, 1 for x >= 1, 6x^5 - 15x^4 + 10x^3 between (zero first and
// second derivatives at both ends).
double smooth_step(double x) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  return x * x * x * (x * (6 * x - 15) + 10);
}

// Radial weight of a cell at distance r from the sample point, for a fit of radius R: the
// Gaussian of width R/2 the fit has always used, times a smooth cutoff over the last half
// cell, so that a cell crossing the fit radius enters or leaves with zero weight (the plain
// Gaussian still had exp(-4) = 1.8% of the centre's weight there, a step at every crossing).
double radial_weight(double r2, double R) {
  if (r2 >= R * R) return 0;
  const double r = std::sqrt(r2), h = 0.5 * R;
  return std::exp(-r2 / (h * h)) * smooth_step((R - r) / 0.5);
}

// Signed distance (cells) from p to the wall polyline through `pts` (ordered along the
// wall; `normal` orients it: positive on the fluid side). The closest point of a segment
// interior takes the segment's normal for the sign, a vertex the mean of its two
// segments'. Continuous in p and in the wall's pose; a single point gives the distance
// along `normal`'s half plane.
double signed_wall_distance(const std::vector<geometry::Vec2>& pts, const geometry::Vec2& normal,
                            const geometry::Vec2& p) {
  if (pts.size() < 2) {
    const double dx = p[0] - pts[0][0], dy = p[1] - pts[0][1];
    return dx * normal[0] + dy * normal[1];
  }
  double best = INFINITY, sign = 1;
  const std::size_t n = pts.size();
  auto seg_normal = [&](std::size_t k) {  // of segment k -> k + 1, on the side of `normal`
    const double ex = pts[k + 1][0] - pts[k][0], ey = pts[k + 1][1] - pts[k][1], e = std::hypot(ex, ey);
    geometry::Vec2 m{ey / e, -ex / e};
    if (m[0] * normal[0] + m[1] * normal[1] < 0) m = {-m[0], -m[1]};
    return m;
  };
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double ex = pts[k + 1][0] - pts[k][0], ey = pts[k + 1][1] - pts[k][1];
    const double e2 = ex * ex + ey * ey;
    const double dx = p[0] - pts[k][0], dy = p[1] - pts[k][1];
    const double u = std::clamp((dx * ex + dy * ey) / e2, 0.0, 1.0);
    const double rx = dx - u * ex, ry = dy - u * ey, d = std::hypot(rx, ry);
    if (d >= best) continue;
    best = d;
    geometry::Vec2 m = seg_normal(k);
    if (u == 0 && k > 0) {
      const geometry::Vec2 a = seg_normal(k - 1);
      m = {m[0] + a[0], m[1] + a[1]};
    } else if (u == 1 && k + 2 < n) {
      const geometry::Vec2 a = seg_normal(k + 1);
      m = {m[0] + a[0], m[1] + a[1]};
    }
    sign = rx * m[0] + ry * m[1] < 0 ? -1 : 1;
  }
  return sign * best;
}

}  // namespace

Surface naca_surface(const geometry::Naca4& naca, int count) {
  Surface surf;
  std::vector<SurfacePoint>& pts = surf.points;
  pts.resize(static_cast<std::size_t>(std::max(count, 3)));
  for (std::size_t k = 0; k < pts.size(); ++k) {
    SurfacePoint& p = pts[k];
    p.s = -1 + 2.0 * k / (pts.size() - 1);
    p.body = naca.surface(p.s);
    p.xi = p.body[0];
    p.normal = naca.normal(p.s);
    // The normal is the tangent turned counter-clockwise (geometry.cpp), so the tangent is
    // the normal turned clockwise.
    p.tangent = {p.normal[1], -p.normal[0]};
  }
  fill_arc(pts, [&](double s) { return naca.surface(s); });
  surf.length = pts.back().arc;
  return surf;
}

Surface circle_surface(const geometry::Circle& circle, int count) {
  Surface surf;
  std::vector<SurfacePoint>& pts = surf.points;
  pts.resize(static_cast<std::size_t>(std::max(count, 3)));
  const double r = circle.radius;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    SurfacePoint& p = pts[k];
    p.s = 2 * std::numbers::pi * k / pts.size();
    p.body = {r * std::cos(p.s), r * std::sin(p.s)};
    p.xi = p.body[0];
    p.normal = {std::cos(p.s), std::sin(p.s)};
    p.tangent = {-std::sin(p.s), std::cos(p.s)};
    p.arc = r * p.s;
  }
  surf.closed = true;
  surf.length = 2 * std::numbers::pi * r;
  return surf;
}

template <typename T>
WallState reconstruct_wall(const Block<T>& b, const WallBoundary<T>& wall, const geometry::Vec2& xw,
                           const geometry::Vec2& n, const geometry::Vec2& uw,
                           const std::vector<WallPoint>& more_wall) {
  WallState w;
  w.x = xw[0];
  w.y = xw[1];
  const double R = kFitRadius, Rp = kPressureFitRadius, Rmax = std::max(R, Rp), fade = wall.walls().fade;
  // Local frame: tau along the wall, nu = (x - x_w).n into the fluid; lengths per R.
  const geometry::Vec2 t{-n[1], n[0]};
  // The wall near x_w as a polyline (x_w and the further wall points, in order along t):
  // what the cells' wall distances are measured to.
  std::vector<std::pair<double, geometry::Vec2>> order;
  order.reserve(more_wall.size() + 1);
  order.push_back({0.0, xw});
  for (const WallPoint& wp : more_wall)
    order.push_back({(wp.x[0] - xw[0]) * t[0] + (wp.x[1] - xw[1]) * t[1], wp.x});
  std::sort(order.begin(), order.end(), [](const auto& a, const auto& c) { return a.first < c.first; });
  std::vector<geometry::Vec2> line(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) line[k] = order[k].second;
  struct Node {
    double tau, nu, wu, wp, ux, uy, p;  // wu, wp: weights in the velocity and pressure fits
  };
  std::vector<Node> nodes;
  nodes.reserve(96);
  const int x0 = static_cast<int>(std::floor(xw[0] - Rmax)), x1 = static_cast<int>(std::ceil(xw[0] + Rmax));
  const int y0 = static_cast<int>(std::floor(xw[1] - Rmax)), y1 = static_cast<int>(std::ceil(xw[1] + Rmax));
  double wu_sum = 0, wp_sum = 0;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      if (!wall.fluid(x, y)) continue;
      const double dx = x - xw[0], dy = y - xw[1], r2 = dx * dx + dy * dy;
      const double wru = radial_weight(r2, R), wrp = radial_weight(r2, Rp);
      if (wru <= 0 && wrp <= 0) continue;
      // Weights vanish smoothly as the cell nears the wall (see the header): a cell that
      // turns fluid or solid does so with zero weight, and so does a cell across a thin
      // part of the body (the trailing edge), whose signed distance to this side is < 0.
      // Cells a moving wall fades out of the flow (Walls::fade) are out of the pressure fit
      // too: their density no longer feeds their neighbours (with them in, the pressure
      // drag of a translating cylinder was 23% above the fit without fading, without them
      // 2%). Their velocities stay in the velocity fit (leaving them out changed the
      // friction by 1%, tests/test_moving_body.cpp).
      const double d = signed_wall_distance(line, n, {double(x), double(y)});
      const double wu = wru * smooth_step((d - kVelocityRamp[0]) / (kVelocityRamp[1] - kVelocityRamp[0]));
      const double wp = wrp * smooth_step((d - fade - kPressureRamp[0]) / (kPressureRamp[1] - kPressureRamp[0]));
      if (wu <= 0 && wp <= 0) continue;
      T g[d2q9::Q];
      b.load(x, y, g);
      const auto m = cell_moments(g);
      const double rho = 1 + double(m.drho);
      nodes.push_back({(dx * t[0] + dy * t[1]) / R, (dx * n[0] + dy * n[1]) / R, wu, wp, m.jx / rho, m.jy / rho,
                       rho * d2q9::cs2});
      wu_sum += wu;
      wp_sum += wp;
    }
  const int m_fluid = static_cast<int>(nodes.size());
  // Further no-slip points of the wall nearby pin the fit's variation along the wall (their
  // weights depend only on the body-fixed spacing, not on the pose).
  for (const WallPoint& wp : more_wall) {
    const double dx = wp.x[0] - xw[0], dy = wp.x[1] - xw[1], r2 = dx * dx + dy * dy;
    const double wr = radial_weight(r2, R);
    if (wr <= 0 || r2 < 1e-12) continue;
    nodes.push_back({(dx * t[0] + dy * t[1]) / R, (dx * n[0] + dy * n[1]) / R, wr, 0, wp.u[0], wp.u[1], NAN});
  }
  const int m = static_cast<int>(nodes.size());
  w.nodes = m_fluid;
  // Too little fluid weight near the point (a sliver of fluid at the trailing edge): no state.
  if (m_fluid < 3 || wu_sum < 1e-3 || wp_sum < 1e-3) {
    w.nodes = 0;
    return w;
  }
  // Velocity: u - u_w(x_w) = c . [tau, nu, tau^2, tau nu, nu^2] (no constant: no slip).
  // Pressure: p = p_w + c . [tau, nu, tau^2, tau nu]: at most linear across the wall. (A
  // nu^2 term extrapolated a noisy curvature to the wall from cells a few cells out: the
  // leading-edge Cp overshot to 1.2-1.5 in the pitching run and LESP jumped more.)
  // Both always quadratic along the wall: a ridge row per quadratic coefficient (kRidge
  // times the total weight) keeps them determined, however little weight the cells carry,
  // with no switch of model as cells come and go. The ridge pulls the quadratic
  // coefficients to zero, so a field linear near the wall is still fitted exactly.
  constexpr int ku = 5, kp = 5, qu = 3, qp = 2;  // unknowns, and how many are quadratic
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m + qu, ku), P = Eigen::MatrixXd::Zero(m_fluid + qp, kp);
  Eigen::VectorXd bu = Eigen::VectorXd::Zero(m + qu), bv = Eigen::VectorXd::Zero(m + qu),
                  bp = Eigen::VectorXd::Zero(m_fluid + qp);
  for (int k = 0; k < m; ++k) {
    const Node& c = nodes[k];
    const double su = std::sqrt(c.wu);
    const double row[5] = {c.tau, c.nu, c.tau * c.tau, c.tau * c.nu, c.nu * c.nu};
    for (int j = 0; j < ku; ++j) A(k, j) = su * row[j];
    bu(k) = su * (c.ux - uw[0]);
    bv(k) = su * (c.uy - uw[1]);
    if (k >= m_fluid) continue;  // wall points constrain the velocity only
    const double sp = std::sqrt(c.wp);
    const double prow[5] = {1, c.tau, c.nu, c.tau * c.tau, c.tau * c.nu};
    for (int j = 0; j < kp; ++j) P(k, j) = sp * prow[j];
    bp(k) = sp * c.p;
  }
  const double lu = std::sqrt(kRidge * wu_sum), lp = std::sqrt(kRidge * wp_sum);
  for (int j = 0; j < qu; ++j) A(m + j, ku - qu + j) = lu;
  for (int j = 0; j < qp; ++j) P(m_fluid + j, kp - qp + j) = lp;
  const auto qa = A.colPivHouseholderQr();
  const auto qpr = P.colPivHouseholderQr();
  // Cells in a degenerate arrangement (collinear, say) determine no gradient: report none.
  if (qa.rank() < ku || qpr.rank() < kp) {
    w.nodes = 0;
    return w;
  }
  const Eigen::VectorXd cu = qa.solve(bu), cv = qa.solve(bv);
  const Eigen::VectorXd cp = qpr.solve(bp);
  // Local derivatives to the lab: d/dx_b = t_b d/dtau + n_b d/dnu; coefficients are per
  // (R cells)^k.
  const double J[2][2] = {{t[0], t[1]}, {n[0], n[1]}};  // J[i][b] = d(local_i)/d(x_b)
  auto grad = [&](double d_tau, double d_nu, double out[2]) {
    for (int c = 0; c < 2; ++c) out[c] = (J[0][c] * d_tau + J[1][c] * d_nu) / R;
  };
  grad(cu(0), cu(1), w.grad_u[0]);
  grad(cv(0), cv(1), w.grad_u[1]);
  w.p = cp(0);
  w.rho = w.p / d2q9::cs2;
  grad(cp(1), cp(2), w.grad_p);
  // Second derivatives in the local frame, to the lab: H_ab = J_ia J_jb h_ij.
  auto hessian = [&](const Eigen::VectorXd& c, double H[2][2]) {
    const double h[2][2] = {{2 * c(2), c(3)}, {c(3), 2 * c(4)}};
    for (int a = 0; a < 2; ++a)
      for (int e = 0; e < 2; ++e) {
        double s = 0;
        for (int i = 0; i < 2; ++i)
          for (int j = 0; j < 2; ++j) s += J[i][a] * J[j][e] * h[i][j];
        H[a][e] = s / (R * R);
      }
  };
  double Hu[2][2], Hv[2][2];
  hessian(cu, Hu);
  hessian(cv, Hv);
  // omega = dv/dx - du/dy.
  w.grad_omega[0] = Hv[0][0] - Hu[0][1];
  w.grad_omega[1] = Hv[0][1] - Hu[1][1];
  return w;
}

geometry::Vec2 viscous_traction(const WallState& w, const geometry::Vec2& n, double mu) {
  const auto& G = w.grad_u;
  const double sxx = 2 * mu * G[0][0], syy = 2 * mu * G[1][1], sxy = mu * (G[0][1] + G[1][0]);
  return {sxx * n[0] + sxy * n[1], sxy * n[0] + syy * n[1]};
}

template <typename T>
SurfaceValues measure_surface(const Block<T>& b, const WallBoundary<T>& wall, const geometry::RigidBody& body,
                              const Surface& surface, const FlowScales& sc, const std::vector<std::uint8_t>* only) {
  const std::vector<SurfacePoint>& points = surface.points;
  const std::size_t n = points.size();
  SurfaceValues v;
  for (auto* f : {&v.x, &v.y, &v.cp, &v.cf, &v.omega, &v.dpds, &v.domega_dn, &v.rho, &v.traction_x, &v.traction_y})
    f->assign(n, NAN);
  const geometry::Pose& pose = body.pose();
  const double ca = std::cos(pose.alpha), sa = std::sin(pose.alpha);
  const double omega_z = -pose.alpha_dot;
  const double q = 0.5 * sc.rho * sc.u * sc.u, mu = sc.rho * sc.nu, p_inf = sc.rho * d2q9::cs2;
  std::vector<geometry::Vec2> lab(n);
  for (std::size_t k = 0; k < n; ++k) lab[k] = pose.to_lab(points[k].body);
#pragma omp parallel for schedule(dynamic, 16)
  for (std::ptrdiff_t k = 0; k < static_cast<std::ptrdiff_t>(n); ++k) {
    if (only && !(*only)[k]) continue;
    const SurfacePoint& pt = points[k];
    const geometry::Vec2 xw = lab[k];
    // Neighbouring sample points, at least half a cell apart, as further no-slip data within
    // the fit radius (walking along the surface both ways).
    std::vector<WallPoint> more;
    // A closed surface's walk wraps round its first point. The points out to the pressure
    // fit's radius and a little beyond also give the cells' wall distances.
    const std::ptrdiff_t np = static_cast<std::ptrdiff_t>(n);
    for (int dir : {-1, 1}) {
      geometry::Vec2 last = xw;
      for (std::ptrdiff_t i = 1; i < np; ++i) {
        std::ptrdiff_t j = k + dir * i;
        if (surface.closed) j = (j % np + np) % np;
        if (j < 0 || j >= np) break;
        const geometry::Vec2& p = lab[j];
        if (std::hypot(p[0] - xw[0], p[1] - xw[1]) > kPressureFitRadius + 1.5) break;
        if (std::hypot(p[0] - last[0], p[1] - last[1]) < 0.5) continue;
        more.push_back({p, body.velocity(p[0], p[1])});
        last = p;
      }
    }
    // Body-frame directions to the lab: the rotation of to_lab.
    auto rotate = [&](const geometry::Vec2& d) { return geometry::Vec2{ca * d[0] + sa * d[1], -sa * d[0] + ca * d[1]}; };
    const geometry::Vec2 nl = rotate(pt.normal), tl = rotate(pt.tangent);
    const WallState w = reconstruct_wall(b, wall, xw, nl, body.velocity(xw[0], xw[1]), more);
    v.x[k] = xw[0];
    v.y[k] = xw[1];
    if (w.nodes == 0) continue;
    const auto& G = w.grad_u;
    const geometry::Vec2 tr = viscous_traction(w, nl, mu);
    const double trx = tr[0], try_ = tr[1];
    const double tau = trx * tl[0] + try_ * tl[1];
    const double omega_rel = (G[1][0] - G[0][1]) - 2 * omega_z;
    const double dpds = w.grad_p[0] * tl[0] + w.grad_p[1] * tl[1];
    const double domega_dn = w.grad_omega[0] * nl[0] + w.grad_omega[1] * nl[1];
    v.cp[k] = (w.p - p_inf) / q;
    v.cf[k] = tau / q;
    v.omega[k] = omega_rel * sc.length / sc.u;
    v.dpds[k] = dpds * sc.length / (sc.rho * sc.u * sc.u);
    v.domega_dn[k] = domega_dn * sc.length * sc.length / sc.u;
    v.rho[k] = w.rho / sc.rho;
    v.traction_x[k] = -(w.p - p_inf) * nl[0] + trx;
    v.traction_y[k] = -(w.p - p_inf) * nl[1] + try_;
  }
  return v;
}

double integrate_arc(const Surface& surface, const std::vector<double>& f, double xi_max) {
  const std::vector<SurfacePoint>& pts = surface.points;
  const std::size_t n = pts.size();
  auto wrap = [&](std::ptrdiff_t k) { return static_cast<std::size_t>((k + std::ptrdiff_t(n)) % std::ptrdiff_t(n)); };
  double sum = 0;
  const std::size_t intervals = surface.closed ? n : n - 1;
  for (std::size_t k = 0; k < intervals; ++k) {
    const std::size_t j = wrap(std::ptrdiff_t(k) + 1);
    const double xa = pts[k].xi, xb = pts[j].xi, fa = f[k], fb = f[j];
    const double len = j == 0 ? surface.length - pts[k].arc : pts[j].arc - pts[k].arc;
    const bool ina = xa <= xi_max, inb = xb <= xi_max;
    if (ina && inb) {
      sum += 0.5 * (fa + fb) * len;
    } else if (ina != inb) {
      // xi(t) and arc(t) through this interval (t in [0, 1]) and one neighbour point,
      // quadratic: a linear cut errs by O(h) of the interval's length near the LE, where
      // the arc length per unit s changes by ~2% across an interval.
      const bool before = surface.closed || k > 0;
      const std::size_t m = before ? wrap(std::ptrdiff_t(k) - 1) : wrap(std::ptrdiff_t(j) + 1);
      // Lagrange coefficients through t = -1 (or 2), 0, 1 of values (vm, va, vb).
      auto quad = [&](double vm, double va, double vb, double& c1, double& c2) {
        if (before) {
          c1 = 0.5 * (vb - vm);
          c2 = 0.5 * (vb - 2 * va + vm);
        } else {
          c2 = 0.5 * (vm - 2 * vb + va);
          c1 = vb - va - c2;
        }
      };
      double c1, c2, a1, a2;
      quad(pts[m].xi, xa, xb, c1, c2);
      // Arc of the neighbour relative to point k (across the closing interval if need be).
      const double am = before ? -(k == 0 ? surface.length - pts[m].arc : pts[k].arc - pts[m].arc)
                               : pts[m].arc - pts[k].arc;
      quad(am, 0.0, len, a1, a2);
      const double c0 = xa - xi_max;
      double t = -c0 / (xb - xa);  // linear guess, refined by Newton on the quadratic
      for (int it = 0; it < 8; ++it) t -= (c0 + c1 * t + c2 * t * t) / (c1 + 2 * c2 * t);
      t = std::clamp(t, 0.0, 1.0);
      const double cut = a1 * t + a2 * t * t;  // arc from point k to the cut
      const double fc = fa + t * (fb - fa);
      sum += ina ? 0.5 * (fa + fc) * cut : 0.5 * (fc + fb) * (len - cut);
    }
  }
  return sum;
}

double lesp(const Surface& surface, const SurfaceValues& v, double xi_max) {
  std::vector<double> f(surface.size());
  for (std::size_t k = 0; k < f.size(); ++k) f[k] = v.cp[k] * surface.points[k].normal[0];
  return std::sqrt(std::abs(integrate_arc(surface, f, xi_max)) / (2 * std::numbers::pi));
}

double bef(const Surface& surface, const SurfaceValues& v, double xi_max) {
  std::vector<double> f(surface.size());
  for (std::size_t k = 0; k < f.size(); ++k) f[k] = -v.omega[k] * v.dpds[k] / v.rho[k];
  return integrate_arc(surface, f, xi_max);
}

double bef_exact(const Surface& surface, const SurfaceValues& v, double re, double xi_max) {
  std::vector<double> f(surface.size());
  for (std::size_t k = 0; k < f.size(); ++k) f[k] = v.omega[k] * v.domega_dn[k] / re;
  return integrate_arc(surface, f, xi_max);
}

WallLoad surface_force(const Surface& surface, const SurfaceValues& v, double length, const geometry::Vec2& centre) {
  const std::size_t n = surface.size();
  std::vector<double> fx(n), fy(n), mz(n);
  for (std::size_t k = 0; k < n; ++k) {
    fx[k] = v.traction_x[k] * length;  // per body unit of arc
    fy[k] = v.traction_y[k] * length;
    mz[k] = (v.x[k] - centre[0]) * fy[k] - (v.y[k] - centre[1]) * fx[k];
  }
  return {integrate_arc(surface, fx), integrate_arc(surface, fy), integrate_arc(surface, mz)};
}

template WallState reconstruct_wall(const Block<float>&, const WallBoundary<float>&, const geometry::Vec2&,
                                    const geometry::Vec2&, const geometry::Vec2&, const std::vector<WallPoint>&);
template WallState reconstruct_wall(const Block<double>&, const WallBoundary<double>&, const geometry::Vec2&,
                                    const geometry::Vec2&, const geometry::Vec2&, const std::vector<WallPoint>&);
template SurfaceValues measure_surface(const Block<float>&, const WallBoundary<float>&, const geometry::RigidBody&,
                                       const Surface&, const FlowScales&, const std::vector<std::uint8_t>*);
template SurfaceValues measure_surface(const Block<double>&, const WallBoundary<double>&, const geometry::RigidBody&,
                                       const Surface&, const FlowScales&, const std::vector<std::uint8_t>*);

}  // namespace lbstall::boundary
