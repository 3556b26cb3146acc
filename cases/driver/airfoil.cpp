#include "cases/driver/airfoil.hpp"

#include <array>
#include <stdexcept>

namespace lbstall::bodyflow {

AirfoilSpec pitching_study_spec() {
  constexpr double deg = 3.14159265358979323846 / 180;
  AirfoilSpec a;
  a.alpha_min = 4 * deg;
  a.alpha_max = 28 * deg;
  a.re = 2e5;
  a.ma = 0.1;
  a.cells_per_chord = 256;
  a.levels = 6;
  a.domain = 16;
  a.pad = 0.08;
  a.margin = 0.25;
  return a;
}

namespace {

// Level rectangles start and end on multiples of kAlign cells of their level.
constexpr int kAlign = 8;

// The checks of the nose patch and wake flags airfoil_setup needs before it lays anything out.
void check_spec(const AirfoilSpec& a) {
  if (a.nose_levels < 0 || a.nose_levels > kMaxNoseLevels) throw std::invalid_argument("--nose-levels: must be in [0, 5]");
  if (a.nose_levels > 0 && !(a.nose_xi > 0 && a.nose_xi <= 0.5))
    throw std::invalid_argument("--nose-xi: must be in (0, 0.5] chords");
  if (a.nose_levels > 0 && !(a.nose_pad >= 0 && a.nose_pad <= 0.5))
    throw std::invalid_argument("--nose-pad: must be in [0, 0.5] chords");
  if (!(a.wake >= 0 && a.wake <= 5)) throw std::invalid_argument("--wake: must be in [0, 5] chords");
}

// The swept regions (finest cells): the union of the body's boxes over the angle range,
// and of its nose xi <= nose_xi.
struct Swept {
  std::array<double, 4> box, nose;
};

// The airfoil of `a` (s.body, left at alpha_min, its pivot at the domain's centre) and its
// poses over the angle range (s.swept); Nf: finest cells per chord.
Swept sweep_airfoil(const AirfoilSpec& a, double Nf, Setup& s) {
  try {
    s.body = geometry::RigidBody(geometry::Naca4(a.naca.c_str()), geometry::Pose{});
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--naca: ") + e.what());
  }
  const auto& naca = std::get<geometry::Naca4>(s.body.shape());
  geometry::Pose pose;
  pose.pivot = {0.5 * a.domain * Nf, 0.5 * a.domain * Nf};
  pose.chord = Nf;
  std::array<double, 4> box{INFINITY, INFINITY, -INFINITY, -INFINITY}, nose = box;
  auto grow = [](std::array<double, 4>& b, const geometry::Vec2& p) {
    b = {std::min(b[0], p[0]), std::min(b[1], p[1]), std::max(b[2], p[0]), std::max(b[3], p[1])};
  };
  constexpr int kAngles = 32, kNosePoints = 64;
  for (int j = 0; j <= kAngles; ++j) {
    pose.alpha = a.alpha_min + (a.alpha_max - a.alpha_min) * j / kAngles;
    s.body.set_pose(pose);
    s.swept.push_back(pose);
    const auto b = s.body.bounds();
    grow(box, {b[0], b[1]});
    grow(box, {b[2], b[3]});
    const double sn = std::sqrt(a.nose_xi);
    for (int m = -kNosePoints; m <= kNosePoints; ++m) grow(nose, pose.to_lab(naca.surface(sn * m / kNosePoints)));
  }
  pose.alpha = a.alpha_min;
  s.body.set_pose(pose);
  return {box, nose};
}

// Nose levels j = 0 ... k-1 (cells 2^j finest cells), each in its own cells, the finest
// round the nose box plus the pad (at least the fit's reach and the clearance of a
// level's edge), each coarser one kMinMiddleMargin of its cells beyond the finer: appended
// to rects. Returns the last nose level's extent {lo_x, lo_y, hi_x, hi_y} in finest cells
// (zeros without nose levels).
std::array<double, 4> add_nose_levels(const AirfoilSpec& a, const std::array<double, 4>& nose, double Nf,
                                      std::vector<LevelRect>& rects) {
  const int k = a.nose_levels;
  auto floor_to = [](double v, int m) { return static_cast<int>(std::floor(v / m)) * m; };
  auto ceil_to = [](double v, int m) { return static_cast<int>(std::ceil(v / m)) * m; };
  double lo_x = 0, lo_y = 0, hi_x = 0, hi_y = 0;  // the last nose level, finest cells
  for (int j = 0; j < k; ++j) {
    const double h = 1 << j;
    double x0, y0, x1, y1;  // in level-j cells
    if (j == 0) {
      const double p = std::max(a.nose_pad * Nf, boundary::kPressureFitRadius + kFitEdgeCells + 4.0);
      x0 = nose[0] - p, y0 = nose[1] - p, x1 = nose[2] + p, y1 = nose[3] + p;
    } else {
      x0 = lo_x / h - kMinMiddleMargin, y0 = lo_y / h - kMinMiddleMargin;
      x1 = hi_x / h + kMinMiddleMargin, y1 = hi_y / h + kMinMiddleMargin;
    }
    LevelRect r;
    r.x0 = floor_to(x0, kAlign);
    r.y0 = floor_to(y0, kAlign);
    r.nx = ceil_to(x1, kAlign) - r.x0;
    r.ny = ceil_to(y1, kAlign) - r.y0;
    rects.push_back(r);
    lo_x = h * r.x0, lo_y = h * r.y0, hi_x = h * (r.x0 + r.nx), hi_y = h * (r.y0 + r.ny);
  }
  return {lo_x, lo_y, hi_x, hi_y};
}

// The body level and the coarser ones, appended to rects: the swept body plus the pad and
// the wake, and the nose levels (extent `last_nose`, finest cells) with kMinMiddleMargin of
// its cells to spare; then checks that the nose levels sit inside it.
void add_body_levels(const AirfoilSpec& a, const std::array<double, 4>& box, const std::array<double, 4>& last_nose,
                     double Nf, std::vector<LevelRect>& rects) {
  const int k = a.nose_levels;
  const double lo_x = last_nose[0], lo_y = last_nose[1], hi_x = last_nose[2], hi_y = last_nose[3];
  const double hb = 1 << k;
  const double pad = std::max(a.pad * Nf, (body_clearance(a.levels) + 2) * hb);
  std::array<double, 4> body_box{box[0] - pad, box[1] - pad, box[2] + pad + a.wake * Nf, box[3] + pad};
  if (k > 0) {
    const double m = (kMinMiddleMargin + kAlign) * hb;
    body_box = {std::min(body_box[0], lo_x - m), std::min(body_box[1], lo_y - m), std::max(body_box[2], hi_x + m),
                std::max(body_box[3], hi_y + m)};
  }
  NestedLayout L;
  L.domain_x = L.domain_y = a.domain;
  L.center_x = 0.5 * (body_box[0] + body_box[2]) / Nf;
  L.center_y = 0.5 * (body_box[1] + body_box[3]) / Nf;
  L.finest_half_x = 0.5 * (body_box[2] - body_box[0]) / Nf;
  L.finest_half_y = 0.5 * (body_box[3] - body_box[1]) / Nf;
  L.margin = a.margin;
  L.levels = a.levels;
  L.cells_per_unit = a.cells_per_chord;
  try {
    for (const LevelRect& r : nested_rects(L)) rects.push_back(r);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--levels: ") + e.what());
  }
  if (k > 0) {
    // The nose levels must sit inside the body level (it was grown to hold them; a domain
    // too small for it clips it).
    const LevelRect &f = rects[k - 1], &c = rects[k];
    if (f.x0 / 2 - c.x0 < kMinMiddleMargin || f.y0 / 2 - c.y0 < kMinMiddleMargin ||
        c.x0 + c.nx - (f.x0 + f.nx) / 2 < kMinMiddleMargin || c.y0 + c.ny - (f.y0 + f.ny) / 2 < kMinMiddleMargin)
      throw std::invalid_argument("--nose-xi: the nose patch leaves the airfoil's level");
  }
}

// The sponge width in coarsest cells (--sponge chords), checked against the room the
// refined levels leave in the domain; Nb: cells per chord on the body level.
int sponge_cells(const AirfoilSpec& a, const std::vector<LevelRect>& rects, double Nb) {
  const int levels = total_levels(a);
  const int coarse = 1 << (a.levels - 1), sponge = static_cast<int>(std::lround(a.sponge * Nb / coarse));
  if (levels > 1) {
    const LevelRect& top = rects.back();
    const LevelRect& next = rects[levels - 2];
    if (next.x0 / 2 < sponge + kMinNestingMargin || next.y0 / 2 < sponge + kMinNestingMargin ||
        (next.x0 + next.nx) / 2 > top.nx - sponge - kMinNestingMargin ||
        (next.y0 + next.ny) / 2 > top.ny - sponge - kMinNestingMargin)
      throw std::invalid_argument("--domain: too small for the refined levels and the sponges");
  }
  return sponge;
}

}  // namespace

Setup airfoil_setup(const AirfoilSpec& a) {
  check_spec(a);
  const double Nb = a.cells_per_chord, Nf = finest_cells_per_chord(a), U = lattice_velocity(a);
  const double tau = finest_tau(U * Nf / a.re, a.collision);
  Setup s;
  const Swept swept = sweep_airfoil(a, Nf, s);
  std::vector<LevelRect> rects;
  const std::array<double, 4> last_nose = add_nose_levels(a, swept.nose, Nf, rects);
  add_body_levels(a, swept.box, last_nose, Nf, rects);
  const int sponge = sponge_cells(a, rects, Nb);
  s.grid.rects = rects;
  s.grid.edge_x = s.grid.edge_y = Edge::open;
  s.grid.tau_finest = tau;
  s.grid.collision = a.collision;
  s.far.ux = U;
  s.far.sponge_width = {0, sponge, sponge, sponge};
  s.impulse_spreading_steps = 1 / U;
  return s;
}

}  // namespace lbstall::bodyflow
