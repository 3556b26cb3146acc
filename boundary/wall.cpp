#include "boundary/wall.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <stdexcept>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "lbm/collision.hpp"

namespace lbstall::boundary {

// Link fractions to 1e-10 of a cell: far below every other error of the scheme, and a few
// iterations fewer than round-off.
constexpr double kLinkTolerance = 1e-10;

std::optional<Refill> parse_refill(std::string_view s) {
  if (s == "none") return Refill::none;
  if (s == "equilibrium") return Refill::equilibrium;
  if (s == "extrapolated") return Refill::extrapolated;
  return std::nullopt;
}

std::string_view name(Refill r) {
  switch (r) {
    case Refill::none: return "none";
    case Refill::equilibrium: return "equilibrium";
    case Refill::extrapolated: return "extrapolated";
  }
  return "?";
}

template <typename T>
WallBoundary<T>::WallBoundary(int nx, int ny, Refill refill)
    : nx_(nx), ny_(ny), refill_(refill), tags_(static_cast<std::size_t>(nx) * ny, CellTag::fluid),
      is_fresh_(tags_.size(), 0), phi_(tags_.size(), 0.0), phi_stamp_(tags_.size(), 0u), in_band_(tags_.size(), 0),
      cut_history_(tags_.size() * 8) {
  if (nx < 3 || ny < 3) throw std::invalid_argument("WallBoundary: block too small");
}

template <typename T>
void WallBoundary<T>::place(const Walls& walls) {
  std::fill(tags_.begin(), tags_.end(), CellTag::fluid);
  forget_band();
  classify(walls, nullptr);
}

template <typename T>
std::vector<double> WallBoundary<T>::fluid_mask() const {
  std::vector<double> m(tags_.size());
  for (std::size_t k = 0; k < m.size(); ++k) m[k] = tags_[k] == CellTag::fluid ? 1.0 : 0.0;
  return m;
}

namespace {

int part_of(const Walls& w, double x, double y) {
  if (!w.part) return 0;
  const int p = w.part(x, y);
  return std::clamp(p, 0, static_cast<int>(w.moment_centers.size()) - 1);
}

void add_load(WallLoad& load, const geometry::Vec2& centre, double x, double y, double fx, double fy) {
  load.fx += fx;
  load.fy += fy;
  load.mz += (x - centre[0]) * fy - (y - centre[1]) * fx;
}

template <typename T>
void momentum(const T (&g)[d2q9::Q], double& jx, double& jy) {
  jx = jy = 0;
  for (int i = 1; i < d2q9::Q; ++i) {
    jx += d2q9::cx[i] * double(g[i]);
    jy += d2q9::cy[i] * double(g[i]);
  }
}

// The population that returns to node (x, y) from the wall at (x, y) + q c_i (Bouzidi et
// al. 2001 with the moving-wall term, as in the notes of wall.hpp), and what it needs for
// the momentum exchange. `fluid_behind` tells whether (x, y) - c_i is fluid (for q < 1/2).
struct Bounce {
  double back = 0, out = 0;  // returning f_opp(i)(x, t+1) and departing f*_i(x), shifted
  geometry::Vec2 uw{0, 0};   // wall velocity at the cut
};

// The density of node (x, y) after its collision (what the moving-wall term weighs).
template <typename T>
double post_collision_density(const Block<T>& b, int x, int y) {
  double rho = 1;
  for (int j = 0; j < d2q9::Q; ++j) rho += double(b.post_collision(x, y, j));
  return rho;
}

template <typename T>
Bounce bounce(const Block<T>& b, const Walls& walls, int x, int y, int i, double q, bool fluid_behind, double rho) {
  using namespace d2q9;
  Bounce r;
  r.uw = walls.velocity_at(x + q * cx[i], y + q * cy[i]);
  const double moving = 2 * w[i] * rho * (cx[i] * r.uw[0] + cy[i] * r.uw[1]) / cs2;
  r.out = double(b.post_collision(x, y, i));
  if (q < 0.5)
    r.back = fluid_behind ? 2 * q * r.out + (1 - 2 * q) * double(b.post_collision(x - cx[i], y - cy[i], i)) - moving
                          : r.out - moving;
  else
    r.back = (r.out + (2 * q - 1) * double(b.post_collision(x, y, opposite[i])) - moving) / (2 * q);
  return r;
}

// Runs item(k, out) for k in [0, n), split into contiguous chunks over the OpenMP threads,
// each appending to its own list, and joins the lists in chunk order: the result is the
// serial one, element for element, at any thread count (restarts stay bitwise).
template <typename Item, typename Fn>
void collect_in_order(std::ptrdiff_t n, std::vector<Item>& out, Fn&& item) {
  out.clear();
  int threads = 1;
#ifdef _OPENMP
  constexpr std::ptrdiff_t kSerialBelow = 64;  // cells: fewer are not worth a thread team
  if (n >= kSerialBelow && !omp_in_parallel()) threads = omp_get_max_threads();
#endif
  if (threads == 1) {
    for (std::ptrdiff_t k = 0; k < n; ++k) item(k, out);
    return;
  }
  std::vector<std::vector<Item>> parts(threads);
#pragma omp parallel num_threads(threads)
  {
#ifdef _OPENMP
    const int t = omp_get_thread_num(), team = omp_get_num_threads();
#else
    const int t = 0, team = 1;
#endif
    for (std::ptrdiff_t k = n * t / team; k < n * (t + 1) / team; ++k) item(k, parts[t]);
  }
  for (const auto& part : parts) out.insert(out.end(), part.begin(), part.end());
}

// The gradient of the walls' level function at a node (central differences over one cell).
geometry::Vec2 level_gradient(const Walls& walls, int x, int y) {
  return {walls.level_at(x + 0.5, y) - walls.level_at(x - 0.5, y), walls.level_at(x, y + 0.5) - walls.level_at(x, y - 0.5)};
}

}  // namespace

template <typename T>
void WallBoundary<T>::bounce_back(Block<T>& b) {
  using namespace d2q9;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(links_.size());
  const std::ptrdiff_t nf = static_cast<std::ptrdiff_t>(fade_links_.size());
  const std::ptrdiff_t cells = static_cast<std::ptrdiff_t>(link_cells_.size());
  returning_.resize(links_.size());
  fade_returning_.resize(fade_links_.size());
  exchange_fx_.resize(links_.size() + fade_links_.size());
  exchange_fy_.resize(exchange_fx_.size());
  double* fx = exchange_fx_.data();
  double* fy = exchange_fy_.data();
  // All returning populations are computed before any is written: reads and writes of
  // different links may touch the same slots (see block.hpp on what lies where).
#pragma omp parallel
  {
#pragma omp for schedule(static) nowait
    // Over link cells (their links are consecutive): one density per cell, not per link.
    for (std::ptrdiff_t c = 0; c < cells; ++c) {
      const std::size_t first = link_cells_[c];
      const std::size_t end = c + 1 < cells ? link_cells_[c + 1] : links_.size();
      const double rho = post_collision_density(b, links_[first].x, links_[first].y);
      for (std::size_t k = first; k < end; ++k) {
      const links::Link& L = links_[k];
      const Bounce r = bounce(b, walls_, L.x, L.y, L.i, L.q, fluid(L.x - cx[L.i], L.y - cy[L.i]), rho);
      returning_[k] = static_cast<T>(r.back);
      // Populations are stored shifted (g = f - w). The rest state's part of the exchange,
      // 2 w_i c_i per link (the u_w terms cancel), sums to zero over a closed wall, so it is
      // left out: then a part of a wall (a body on several refinement levels, each level
      // counting the links of its own cells) carries the gauge pressure p - p_0 only, not
      // p_0 = 1/3 over an open piece of wall, which cost O(1) in cd where the levels' parts
      // do not tile the wall exactly.
      const double f_out = r.out, f_in = double(returning_[k]);
      fx[k] = (cx[L.i] - r.uw[0]) * f_out + (cx[L.i] + r.uw[0]) * f_in;
      fy[k] = (cy[L.i] - r.uw[1]) * f_out + (cy[L.i] + r.uw[1]) * f_in;
      }
    }
#pragma omp for schedule(static)
    for (std::ptrdiff_t k = 0; k < nf; ++k) {
      const links::Link& L = fade_links_[k];
      const Bounce r = bounce(b, walls_, L.x, L.y, L.i, L.q, true, post_collision_density(b, L.x, L.y));
      const double streamed = double(b.incoming(L.x, L.y, opposite[L.i])), a = fade_weight_[k];
      fade_returning_[k] = static_cast<T>((1 - a) * streamed + a * r.back);
      // What the blend adds to the fluid's momentum, the wall loses (the shift cancels).
      const double added = double(fade_returning_[k]) - streamed;
      fx[n + k] = (cx[L.i] + r.uw[0]) * added;
      fy[n + k] = (cy[L.i] + r.uw[1]) * added;
    }
  }
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    const links::Link& L = links_[k];
    b.incoming(L.x, L.y, opposite[L.i]) = returning_[k];
    if (!own_.owns(L.x + L.q * cx[L.i], L.y + L.q * cy[L.i])) continue;
    const int p = link_part_[k];
    add_load(exchange_.loads[p], walls_.moment_centers[p], L.x + L.q * cx[L.i], L.y + L.q * cy[L.i], fx[k], fy[k]);
  }
  for (std::ptrdiff_t k = 0; k < nf; ++k) {
    const links::Link& L = fade_links_[k];
    b.incoming(L.x, L.y, opposite[L.i]) = fade_returning_[k];
    if (!own_.owns(L.x + L.q * cx[L.i], L.y + L.q * cy[L.i])) continue;
    const int p = fade_part_[k];
    add_load(exchange_.loads[p], walls_.moment_centers[p], L.x + L.q * cx[L.i], L.y + L.q * cy[L.i], fx[n + k],
             fy[n + k]);
  }
}

template <typename T>
void WallBoundary<T>::build_fade_links(const Walls& walls) {
  fade_links_.clear();
  fade_weight_.clear();
  fade_part_.clear();
  if (!(walls.fade > 0)) return;
  // Only a cell with links can be closer than half a cell to the wall (its axis neighbour
  // nearest the wall's normal is then across it), hence fade <= 1/2 (classify checks).
  // Links of one cell are consecutive: one item per link cell (link_cells_), in parallel.
  struct Fading {
    links::Link link;
    double weight;
    int part;
  };
  std::vector<Fading> found;
  collect_in_order(static_cast<std::ptrdiff_t>(link_cells_.size()), found, [&](std::ptrdiff_t c, std::vector<Fading>& out) {
    const std::size_t first = link_cells_[c], last = c + 1 < static_cast<std::ptrdiff_t>(link_cells_.size()) ? link_cells_[c + 1] : links_.size();
    const int x = links_[first].x, y = links_[first].y;
    double own_q[d2q9::Q] = {};
    for (std::size_t k = first; k < last; ++k) own_q[links_[k].i] = links_[k].q;
    const geometry::Vec2 g = level_gradient(walls, x, y);
    const double gn = std::sqrt(g[0] * g[0] + g[1] * g[1]);  // not hypot: 5x dearer, no overflow here
    if (!(gn > 0)) return;
    const double d = phi_[static_cast<std::size_t>(y) * nx_ + x] / gn;  // distance to the wall (cells)
    if (!(d < walls.fade)) return;
    const double s = 1 - d / walls.fade, weight = s * s * (3 - 2 * s);
    for (int i = 1; i < d2q9::Q; ++i) {
      const int fx = x - d2q9::cx[i], fy = y - d2q9::cy[i];
      if (!fluid(fx, fy)) continue;
      // Not across a part of the body thinner than a link (the trailing edge): there the
      // two cells lie on opposite sides and the ray from one through the other meets no
      // wall of the fading cell's side.
      bool across = false;
      for (const double t : {0.25, 0.5, 0.75})
        across = across || !(walls.level_at(fx + t * d2q9::cx[i], fy + t * d2q9::cy[i]) > 0);
      if (across) continue;
      // Beyond the fading cell the ray meets the wall at its own cut; else (a ray at a
      // grazing angle, or along the wall) where it meets the wall's tangent line, taken
      // as approached at no less than fade/2 per link so that the cut still tends to the
      // fading cell as d -> 0 (whichever ray y keeps once x_s is solid has q -> 1 then),
      // at most one link further.
      const double approach = -(d2q9::cx[i] * g[0] + d2q9::cy[i] * g[1]) / gn;
      const double beyond = own_q[i] > 0 ? own_q[i] : std::min(1.0, d / std::max(approach, 0.5 * walls.fade));
      const double q = 1 + beyond;
      out.push_back({{.x = fx, .y = fy, .i = static_cast<std::uint8_t>(i), .q = q}, weight, part_of(walls, fx + q * d2q9::cx[i], fy + q * d2q9::cy[i])});
    }
  });
  for (const Fading& f : found) {
    fade_links_.push_back(f.link);
    fade_weight_.push_back(f.weight);
    fade_part_.push_back(f.part);
  }
}

template <typename T>
const StepExchange& WallBoundary<T>::finish_step(Block<T>& b, const Walls* next) {
  exchange_.loads.assign(walls_.moment_centers.size(), WallLoad{});
  exchange_.transfer.assign(walls_.moment_centers.size(), WallLoad{});
  exchange_.fresh = exchange_.retired = 0;
  bounce_back(b);
  if (next) {
    // The move: re-tag and re-cut, then retire and refill (classify does both).
    classify(*next, &b);
  }
  return exchange_;
}

template <typename T>
void WallBoundary<T>::sample(const Walls& walls, const std::vector<std::int32_t>& cells) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(cells.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    const std::int32_t c = cells[k];
    phi_[c] = walls.level_at(double(c % nx_), double(c / nx_));
    phi_stamp_[c] = stamp_;
  }
}

template <typename T>
double WallBoundary<T>::sampled_phi(const Walls& walls, int x, int y) const {
  if (x < 0 || x >= nx_ || y < 0 || y >= ny_) return walls.level_at(x, y);
  const std::size_t c = static_cast<std::size_t>(y) * nx_ + x;
  return phi_stamp_[c] == stamp_ ? phi_[c] : walls.level_at(x, y);
}

template <typename T>
void WallBoundary<T>::classify(const Walls& walls, Block<T>* b) {
  const bool first = b == nullptr;
  if (!(walls.fade >= 0 && walls.fade <= 0.5)) throw std::invalid_argument("Walls: fade must be in [0, 1/2] cells");
  // Nodes that may change tag. A body that moves less than half a cell per step can only
  // change cells within two cells of its last links (band_); otherwise, or on the first
  // placement, every node of the walls' box grown by two, and of the previous box.
  links::Box box{std::max(walls.box.x0 - 2, 0), std::max(walls.box.y0 - 2, 0), std::min(walls.box.x1 + 2, nx_),
                 std::min(walls.box.y1 + 2, ny_)};
  if (box.x1 <= box.x0 || box.y1 <= box.y0) box = links::Box{0, 0, 0, 0};
  if (++stamp_ == 0) {  // the stamp wrapped: forget every cached value and cut history
    std::fill(phi_stamp_.begin(), phi_stamp_.end(), 0u);
    std::fill(cut_history_.begin(), cut_history_.end(), CutHistory{});
    stamp_ = 2;  // so that no history stamp (0) reads as the previous step's
  }
  const bool banded = !first && !band_.empty() && walls.max_step_displacement < 0.5;
  std::vector<std::int32_t> cells;
  if (banded) {
    cells = band_;
  } else {
    links::Box scan = box;
    if (!first && box_.x1 > box_.x0)
      scan = links::Box{std::min(box.x0, box_.x0), std::min(box.y0, box_.y0), std::max(box.x1, box_.x1),
                        std::max(box.y1, box_.y1)};
    cells.reserve(static_cast<std::size_t>(scan.x1 - scan.x0) * std::max(0, scan.y1 - scan.y0));
    for (int y = scan.y0; y < scan.y1; ++y)
      for (int x = scan.x0; x < scan.x1; ++x) cells.push_back(y * nx_ + x);
  }
  sample(walls, cells);
  if (banded) {
    // A tag may only change where every neighbour was sampled too; if the body moved
    // further than the band allows, classify the whole box instead.
    for (const std::int32_t c : cells) {
      if ((phi_[c] > 0) == (tags_[c] == CellTag::fluid)) continue;
      const int x = c % nx_, y = c / nx_;
      for (int i = 1; i < d2q9::Q; ++i) {
        const int nx = x + d2q9::cx[i], ny = y + d2q9::cy[i];
        if (nx >= 0 && nx < nx_ && ny >= 0 && ny < ny_ && phi_stamp_[ny * nx_ + nx] != stamp_) {
          forget_band();
          classify(walls, b);
          return;
        }
      }
    }
  }
  std::vector<std::pair<int, int>> fresh;
  std::vector<WallLoad>& loads = exchange_.transfer;
  loads.resize(std::max(loads.size(), walls.moment_centers.size()));
  for (const std::int32_t c : cells) {
    const int x = c % nx_, y = c / nx_;
    const CellTag now = phi_[c] > 0 ? CellTag::fluid : CellTag::solid;
    CellTag& was = tags_[c];
    if (!first && now != was) {
      if (now == CellTag::solid) {
        // Retired: the body takes the cell's momentum.
        T g[d2q9::Q];
        b->load(x, y, g);
        double jx, jy;
        momentum(g, jx, jy);
        const int p = part_of(walls, x, y);
        if (own_.owns(x, y)) add_load(loads[p], walls.moment_centers[p], x, y, jx, jy);
        ++exchange_.retired;
      } else {
        fresh.emplace_back(x, y);
      }
    }
    was = now;
  }
  // Links of the fluid cells among them (no other cell can have one), cut in parallel
  // (each cell's cuts depend on that cell alone; collect_in_order keeps the serial order).
  collect_in_order(static_cast<std::ptrdiff_t>(cells.size()), links_, [&](std::ptrdiff_t k, std::vector<links::Link>& out) {
    const std::int32_t c = cells[k];
    if (tags_[c] != CellTag::fluid) return;
    const int x = c % nx_, y = c / nx_;
    const double f0 = phi_[c];
    for (int i = 1; i < d2q9::Q; ++i) {
      const int cx = d2q9::cx[i], cy = d2q9::cy[i];
      const int sx = x + cx, sy = y + cy;
      const bool inside = sx >= 0 && sx < nx_ && sy >= 0 && sy < ny_;
      if (inside && tags_[sy * nx_ + sx] == CellTag::fluid) continue;
      const double f1 = sampled_phi(walls, sx, sy);
      if (f1 > 0) continue;
      auto along = [&](double t) { return walls.level_at(x + t * cx, y + t * cy); };
      // Warm starts. A wall moving smoothly moves each cut smoothly: the cut extrapolated
      // from the last two steps is within ~|q''| ~ 1e-6 of the root, and a secant through it
      // and a point 1e-6 beyond lands within ~1e-12; one more evaluation confirms it (to
      // first order, a quarter of the tolerance: the secant's slope is exact to ~1e-6).
      // Three evaluations per cut where the bracketed search below takes five or six (a
      // pitching airfoil: ~5e4 cuts per coarse step). Else, within a step the cut moves by
      // at most the wall's displacement along the link, so bracket the root around last
      // step's q when that bracket holds (two evaluations, then a few iterations on a nearly
      // linear function instead of ~10); else the whole link.
      CutHistory& h = cut_history_[static_cast<std::size_t>(c) * 8 + (i - 1)];
      const bool recent = h.stamp + 1 == stamp_;  // cut in the previous step
      const double reach = 1.5 * walls.max_step_displacement / (cx != 0 && cy != 0 ? std::sqrt(2.0) : 1.0) + 1e-9;
      double q = -1;
      if (recent && h.before > 0 && std::isfinite(walls.max_step_displacement)) {
        const double x0 = 2 * h.last - h.before;
        if (x0 > 0 && x0 < 1) {
          constexpr double kSecantStep = 1e-6;
          const double f_0 = along(x0);
          const double x1 = f_0 > 0 ? std::min(1.0, x0 + kSecantStep) : std::max(0.0, x0 - kSecantStep);
          const double f_1 = along(x1);
          if (f_1 != f_0) {
            const double s = x1 - f_1 * (x1 - x0) / (f_1 - f_0);
            if (s > 0 && s <= 1 && std::abs(s - h.last) <= reach &&
                4 * std::abs(along(s)) * std::abs(x1 - x0) <= kLinkTolerance * std::abs(f_1 - f_0))
              q = s;
          }
        }
      }
      if (q < 0 && h.last > 0 && std::isfinite(walls.max_step_displacement)) {
        const double a = std::max(0.0, h.last - reach), bq = std::min(1.0, h.last + reach);
        const double fa = a == 0 ? f0 : along(a), fb = bq == 1 ? f1 : along(bq);
        if (fa > 0 && fb <= 0) q = links::root_in(along, a, bq, fa, fb, kLinkTolerance);
      }
      if (q < 0) q = links::root_on_link(along, f0, f1, kLinkTolerance);
      q = q > 0 ? q : 1e-12;
      h.before = recent ? h.last : -1;
      h.last = q;
      h.stamp = stamp_;
      out.push_back({.x = x, .y = y, .i = static_cast<std::uint8_t>(i), .q = q});
    }
  });
  index_link_cells();
  link_part_.resize(links_.size());
  const std::ptrdiff_t nl = static_cast<std::ptrdiff_t>(links_.size());
#pragma omp parallel for schedule(static) if (nl > 1024)
  for (std::ptrdiff_t k = 0; k < nl; ++k) {
    const links::Link& L = links_[k];
    link_part_[k] = part_of(walls, L.x + L.q * d2q9::cx[L.i], L.y + L.q * d2q9::cy[L.i]);
  }
  build_fade_links(walls);
  rebuild_band();
  box_ = box;
  walls_ = walls;
  if (fresh.empty()) return;
  // Fresh cells are refilled from fluid neighbours that are not fresh themselves.
  for (const auto& [x, y] : fresh) is_fresh_[static_cast<std::size_t>(y) * nx_ + x] = 1;
  for (const auto& [x, y] : fresh) {
    const int p = part_of(walls, x, y);
    refill_cell(*b, x, y, walls, loads[p], walls.moment_centers[p]);
    ++exchange_.fresh;
  }
  for (const auto& [x, y] : fresh) is_fresh_[static_cast<std::size_t>(y) * nx_ + x] = 0;
}

template <typename T>
void WallBoundary<T>::forget_band() {
  for (const std::int32_t c : band_) in_band_[c] = 0;
  band_.clear();
}

template <typename T>
void WallBoundary<T>::index_link_cells() {
  link_cells_.clear();
  for (std::size_t k = 0; k < links_.size(); ++k)
    if (k == 0 || links_[k].x != links_[k - 1].x || links_[k].y != links_[k - 1].y)
      link_cells_.push_back(static_cast<std::uint32_t>(k));
}

template <typename T>
void WallBoundary<T>::rebuild_band() {
  // Every cell within two cells (Chebyshev) of a link's fluid cell: where the surface may
  // be after a step of less than half a cell, with the neighbours its links need. Marked
  // in parallel, then gathered row by row over the link cells' box: the band comes out in
  // row-major order whatever the thread count. The marks stay (near_wall_cells()) until
  // the next band replaces them.
  constexpr int kReach = 2;
  forget_band();
  if (link_cells_.empty()) return;
  int x0 = nx_, y0 = ny_, x1 = -1, y1 = -1;
  for (const std::uint32_t k : link_cells_) {
    x0 = std::min(x0, links_[k].x), x1 = std::max(x1, links_[k].x);
    y0 = std::min(y0, links_[k].y), y1 = std::max(y1, links_[k].y);
  }
  x0 = std::max(x0 - kReach, 0), y0 = std::max(y0 - kReach, 0);
  x1 = std::min(x1 + kReach, nx_ - 1), y1 = std::min(y1 + kReach, ny_ - 1);
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(link_cells_.size());
#pragma omp parallel for schedule(static) if (n > 256)
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    const links::Link& L = links_[link_cells_[k]];
    for (int y = std::max(L.y - kReach, 0); y <= std::min(L.y + kReach, ny_ - 1); ++y)
      for (int x = std::max(L.x - kReach, 0); x <= std::min(L.x + kReach, nx_ - 1); ++x)
        std::atomic_ref<std::uint8_t>(in_band_[static_cast<std::size_t>(y) * nx_ + x]).store(1, std::memory_order_relaxed);
  }
  // The band is a thin strip in its box: skip eight unmarked cells at a time.
  for (int y = y0; y <= y1; ++y) {
    const std::int32_t row = y * nx_;
    int x = x0;
    for (; x + 8 <= x1 + 1; x += 8) {
      std::uint64_t word;
      std::memcpy(&word, &in_band_[row + x], sizeof word);
      if (word == 0) continue;
      for (int k = 0; k < 8; ++k)
        if (in_band_[row + x + k]) band_.push_back(row + x + k);
    }
    for (; x <= x1; ++x)
      if (in_band_[row + x]) band_.push_back(row + x);
  }
}

template <typename T>
void WallBoundary<T>::refill_cell(Block<T>& b, int x, int y, const Walls& walls, WallLoad& load,
                                  const geometry::Vec2& centre) {
  using namespace d2q9;
  auto source = [&](int sx, int sy) {
    return fluid(sx, sy) && !is_fresh_[static_cast<std::size_t>(sy) * nx_ + sx];
  };
  T g[Q];
  if (refill_ != Refill::none) {
    // Wall normal from the level set (points into the fluid).
    const geometry::Vec2 normal = level_gradient(walls, x, y);
    const double nx = normal[0], ny = normal[1];
    int best = -1;
    double best_cos = -2, rho_sum = 0;
    int sources = 0;
    for (int k = 1; k < Q; ++k) {
      if (!source(x + cx[k], y + cy[k])) continue;
      T gk[Q];
      b.load(x + cx[k], y + cy[k], gk);
      rho_sum += 1 + double(cell_moments(gk).drho);
      ++sources;
      const double c = (cx[k] * nx + cy[k] * ny) / std::hypot(double(cx[k]), double(cy[k]));
      if (c > best_cos) best_cos = c, best = k;
    }
    if (best < 0) {
      const geometry::Vec2 u = walls.velocity_at(x, y);
      equilibrium(T(0), T(u[0]), T(u[1]), g);
    } else if (refill_ == Refill::equilibrium) {
      const geometry::Vec2 u = walls.velocity_at(x, y);
      equilibrium(T(rho_sum / sources - 1), T(u[0]), T(u[1]), g);
    } else {
      const int x1 = x + cx[best], y1 = y + cy[best], x2 = x1 + cx[best], y2 = y1 + cy[best];
      T g1[Q];
      b.load(x1, y1, g1);
      const auto m1 = cell_moments(g1);
      double drho = m1.drho, ux = m1.jx / (1 + double(m1.drho)), uy = m1.jy / (1 + double(m1.drho));
      if (source(x2, y2)) {
        T g2[Q];
        b.load(x2, y2, g2);
        const auto m2 = cell_moments(g2);
        drho = 2 * drho - m2.drho;
        ux = 2 * ux - m2.jx / (1 + double(m2.drho));
        uy = 2 * uy - m2.jy / (1 + double(m2.drho));
      }
      T eq1[Q];
      equilibrium(m1.drho, T(m1.jx / (1 + m1.drho)), T(m1.jy / (1 + m1.drho)), eq1);
      equilibrium(T(drho), T(ux), T(uy), g);
      for (int i = 0; i < Q; ++i) g[i] += g1[i] - eq1[i];
    }
    b.store(x, y, g);
  }
  // The fluid's new momentum in the cell came from the body.
  if (!own_.owns(x, y)) return;
  b.load(x, y, g);
  double jx, jy;
  momentum(g, jx, jy);
  add_load(load, centre, x, y, -jx, -jy);
}

template <typename T>
void WallBoundary<T>::save_state(io::StateWriter& out) const {
  out.section("walls");
  out.put(std::int32_t(nx_));
  out.put(std::int32_t(ny_));
  out.put(tags_);
  out.put(links_);
  out.put(link_part_);
  out.put(fade_links_);
  out.put(fade_weight_);
  out.put(fade_part_);
  out.put(is_fresh_);
  out.put(phi_);
  out.put(phi_stamp_);
  out.put(stamp_);
  out.put(band_);
  out.put(cut_history_);
  out.put(box_);
}

template <typename T>
void WallBoundary<T>::load_state(io::StateReader& in, const Walls& placed) {
  in.section("walls");
  if (in.get<std::int32_t>() != nx_ || in.get<std::int32_t>() != ny_)
    throw io::StateError("state image: walls of another block size");
  const std::size_t cells = static_cast<std::size_t>(nx_) * ny_;
  in.get_exact(tags_, cells, "the cell tags");
  in.get(links_);
  in.get(link_part_);
  in.get(fade_links_);
  in.get(fade_weight_);
  in.get(fade_part_);
  in.get_exact(is_fresh_, cells, "the fresh-cell marks");
  in.get_exact(phi_, cells, "the level values");
  in.get_exact(phi_stamp_, cells, "the level stamps");
  in.get(stamp_);
  in.get(band_);
  std::fill(in_band_.begin(), in_band_.end(), 0);
  in.get_exact(cut_history_, 8 * cells, "the last cuts");
  in.get(box_);
  if (link_part_.size() != links_.size() || fade_weight_.size() != fade_links_.size() ||
      fade_part_.size() != fade_links_.size())
    throw io::StateError("state image: inconsistent wall data");
  for (const auto* set : {&links_, &fade_links_})
    for (const links::Link& L : *set)
      if (L.x < 0 || L.x >= nx_ || L.y < 0 || L.y >= ny_ || L.i < 1 || L.i >= d2q9::Q)
        throw io::StateError("state image: a wall link outside the block");
  const int parts = static_cast<int>(placed.moment_centers.size());
  for (const auto* set : {&link_part_, &fade_part_})
    for (const int p : *set)
      if (p < 0 || p >= parts) throw io::StateError("state image: a wall link of an unknown part");
  for (std::size_t k = 0; k < fade_links_.size(); ++k)
    if (!(fade_links_[k].q > 1 && fade_links_[k].q <= 2 && fade_weight_[k] >= 0 && fade_weight_[k] <= 1))
      throw io::StateError("state image: a fading link out of range");
  for (const std::int32_t c : band_)
    if (c < 0 || static_cast<std::size_t>(c) >= phi_.size()) throw io::StateError("state image: a wall cell outside the block");
  for (const std::int32_t c : band_) in_band_[c] = 1;
  index_link_cells();
  walls_ = placed;
  returning_.resize(links_.size());
  fade_returning_.resize(fade_links_.size());
  exchange_ = StepExchange{};
}

template class WallBoundary<float>;
template class WallBoundary<double>;

}  // namespace lbstall::boundary
