#include "lbm/grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

namespace lbstall {

namespace {
int floor_to(int v, int m) { return (v >= 0 ? v / m : -((-v + m - 1) / m)) * m; }
int ceil_to(int v, int m) { return -floor_to(-v, m); }
std::string str(int v) { return std::to_string(v); }
}  // namespace

std::vector<LevelRect> nested_rects(const NestedLayout& p) {
  if (p.levels < 1 || p.levels > kMaxLevels)
    throw std::invalid_argument("levels: must be in [1, " + str(kMaxLevels) + "]");
  if (p.block < 2 || p.block % 2) throw std::invalid_argument("block: must be even and >= 2");
  if (p.cells_per_unit < 1) throw std::invalid_argument("cells_per_unit: must be >= 1");
  if (!(p.domain_x > 0 && p.domain_y > 0)) throw std::invalid_argument("domain: sizes must be > 0");
  if (!(p.margin >= 0)) throw std::invalid_argument("margin: must be >= 0");
  std::vector<LevelRect> rects(p.levels);
  const int coarse_scale = 1 << (p.levels - 1);
  // Coarsest level: the whole domain.
  LevelRect& top = rects.back();
  top.nx = ceil_to(static_cast<int>(std::lround(p.domain_x * p.cells_per_unit / coarse_scale)), p.block);
  top.ny = ceil_to(static_cast<int>(std::lround(p.domain_y * p.cells_per_unit / coarse_scale)), p.block);
  if (p.levels == 1) return rects;
  // Finest level around the point, then each coarser one grown by the margin.
  int lo_x = static_cast<int>(std::floor((p.center_x - p.finest_half_x) * p.cells_per_unit));
  int hi_x = static_cast<int>(std::ceil((p.center_x + p.finest_half_x) * p.cells_per_unit));
  int lo_y = static_cast<int>(std::floor((p.center_y - p.finest_half_y) * p.cells_per_unit));
  int hi_y = static_cast<int>(std::ceil((p.center_y + p.finest_half_y) * p.cells_per_unit));
  for (int l = 0; l + 1 < p.levels; ++l) {
    if (l > 0) {
      const int floor = l + 1 < p.levels ? kMinMiddleMargin : kMinNestingMargin;
      const int m = std::max(floor, static_cast<int>(std::ceil(p.margin * p.cells_per_unit / (1 << l))));
      lo_x = lo_x / 2 - m;
      lo_y = lo_y / 2 - m;
      hi_x = (hi_x + 1) / 2 + m;
      hi_y = (hi_y + 1) / 2 + m;
    }
    LevelRect& r = rects[l];
    r.x0 = floor_to(lo_x, p.block);
    r.y0 = floor_to(lo_y, p.block);
    r.nx = ceil_to(hi_x, p.block) - r.x0;
    r.ny = ceil_to(hi_y, p.block) - r.y0;
    lo_x = r.x0;
    lo_y = r.y0;
    hi_x = r.x0 + r.nx;
    hi_y = r.y0 + r.ny;
  }
  return rects;
}

// Bodies across an interface (notes in grid.hpp): the distance (cells) over which a
// stencil cell's fluid weight rises from 0 at the wall to 1, and the floor that keeps
// every fluid cell of a stencil in the fallback.
inline constexpr double kWallRamp = 0.25;
// (1/16 here, a box filter over the stencil as much as a bilinear, put the static
// airfoil's drag 15% off; any floor > 0 keeps the weights continuous.)
inline constexpr double kFallbackFloor = 1e-3;

// The weights of a transfer next to a body (notes in grid.hpp) from its 4x4 stencil's fluid
// weights phi, its cubic weights and its centre (px, py) in stencil units (tap t at
// (t % 4, t / 4)): beta * cubic + (1 - beta) * the fluid-weighted hats, beta = min phi. A
// solid tap (phi = 0) gets exactly 0. False when no tap is fluid.
static bool fluid_only_weights(const double (&phi)[16], const double (&cubic)[16], double px, double py, double (&w)[16]) {
  double beta = 1, a[16], asum = 0;
  for (int t = 0; t < 16; ++t) {
    beta = std::min(beta, phi[t]);
    const double hat = std::max(0.0, 1 - std::abs(px - t % 4)) * std::max(0.0, 1 - std::abs(py - t / 4));
    a[t] = (hat + kFallbackFloor) * phi[t];
    asum += a[t];
  }
  if (!(asum > 0)) return false;
  for (int t = 0; t < 16; ++t) w[t] = beta * cubic[t] + (1 - beta) * a[t] / asum;
  return true;
}

// Values per cell in the prolongation buffers: the nine populations padded to 16, so a
// tap is whole vectors (a 9-wide loop vectorized into shuffles and ran slower in float).
inline constexpr int kCellStride = 16;

template <typename T>
struct Grid<T>::Interface {
  int a = 0, b = 0, nxc = 0, nyc = 0;  // the fine block in coarse local cells
  T to_coarse = 1, to_fine = 1;        // non-equilibrium rescaling factors
  std::vector<T> line_sums;  // restriction scratch: one edge's fine lines summed across it
  // Prolongation stencil cells (coarse local). The buffers below hold kCellStride values
  // per gathered cell in this order: only the rings, ~1/100 of a dense window at production
  // sizes, so a ghost's 16 taps stay in cache (a dense window cost a cache miss per tap).
  std::vector<std::array<int, 2>> gathered;
  struct Ghost {
    int i, j;                 // fine ghost cell
    std::int32_t offset[16];  // tap t: first value of its cell in the buffers
    T weight[16];             // tensor-product cubic Lagrange weight of tap t
    float px, py;             // its centre in stencil units (tap t at (t % 4, t / 4))
  };
  std::vector<Ghost> ghosts;
  std::vector<T> prev, now, next;  // coarse pre-collision states at t - 1, t, t + 1
  std::vector<T> blend;            // their mix at the time a prolongation needs
  std::vector<T> staged;           // the ghosts' states between the prolongation's passes
  bool has_prev = false;
  // Bodies across the interface: the fluid weights of the gathered cells at t and t + 1,
  // and the ghosts whose stencil holds one below 1 (fluid-only transfer this coarse step).
  std::vector<float> phi_prev, phi_now, phi_next;  // at t - 1 too: the half step reads prev
  std::vector<std::uint8_t> fallback;
};

template <typename T>
Grid<T>::Grid(const GridSpec& spec) {
  const int nlev = static_cast<int>(spec.rects.size());
  if (nlev < 1 || nlev > kMaxLevels) throw std::invalid_argument("grid: needs 1 to " + str(kMaxLevels) + " levels");
  if (!(spec.tau_finest > 0.5)) throw std::invalid_argument("grid: tau_finest must be > 1/2");
  levels_.resize(nlev);
  for (int l = 0; l < nlev; ++l) {
    Level& lev = levels_[l];
    lev.rect = spec.rects[l];
    const bool top = l == nlev - 1;
    if (lev.rect.nx < kMinRefinedCells || lev.rect.ny < kMinRefinedCells)
      throw std::invalid_argument("level " + str(l) + ": rectangle smaller than " + str(kMinRefinedCells) + " cells");
    if (!top && (lev.rect.x0 % 2 || lev.rect.y0 % 2 || lev.rect.nx % 2 || lev.rect.ny % 2))
      throw std::invalid_argument("level " + str(l) + ": offsets and sizes must be even (2:1 alignment)");
    const double scale = 1 << l;
    lev.relax = {spec.collision, 1 / (0.5 + (spec.tau_finest - 0.5) / scale), scale * spec.force_x,
                 scale * spec.force_y};
    lev.block = std::make_unique<Block<T>>(lev.rect.nx, lev.rect.ny, top ? spec.edge_x : Edge::open,
                                           top ? spec.edge_y : Edge::open);
  }
  for (int l = 1; l < nlev; ++l) {
    const LevelRect &c = levels_[l].rect, &f = levels_[l - 1].rect;
    auto in = std::make_unique<Interface>();
    Interface& I = *in;
    I.a = f.x0 / 2 - c.x0;
    I.b = f.y0 / 2 - c.y0;
    I.nxc = f.nx / 2;
    I.nyc = f.ny / 2;
    const int m = l + 1 < nlev ? kMinMiddleMargin : kMinNestingMargin;
    if (I.a < m || I.b < m || I.a + I.nxc > c.nx - m || I.b + I.nyc > c.ny - m)
      throw std::invalid_argument("level " + str(l - 1) + ": must lie inside level " + str(l) + " with at least " +
                                  str(m) + " coarse cells to spare on every side");
    const double tau_c = 1 / levels_[l].relax.omega, tau_f = 1 / levels_[l - 1].relax.omega;
    I.to_coarse = static_cast<T>(2 * tau_c / tau_f);
    I.to_fine = static_cast<T>(tau_f / (2 * tau_c));
    I.line_sums.assign(static_cast<std::size_t>(std::max(f.nx, f.ny) + 2) * d2q9::Q, T(0));
    // Prolongation window [a-3, a+nxc+2] x [b-3, b+nyc+2]: its four outer rings (three
    // uncovered, one covered that the coarse level still evolves) are gathered.
    const int wx0 = I.a - 3, wy0 = I.b - 3, wnx = I.nxc + 6, wny = I.nyc + 6;
    std::vector<std::int32_t> compact(static_cast<std::size_t>(wnx) * wny, -1);
    for (int wj = 0; wj < wny; ++wj)
      for (int wi = 0; wi < wnx; ++wi)
        if (wi <= 3 || wi >= wnx - 4 || wj <= 3 || wj >= wny - 4) {
          compact[static_cast<std::size_t>(wj) * wnx + wi] = static_cast<std::int32_t>(I.gathered.size());
          I.gathered.push_back({wx0 + wi, wy0 + wj});
        }
    I.now.assign(I.gathered.size() * kCellStride, T(0));
    I.next = I.prev = I.blend = I.now;
    // Cubic (4-point Lagrange) interpolation: the coupling error enters at every fine step,
    // and with bilinear transfer the Taylor-Green error converged at first order only
    // (measured here); the cubic transfer restores second order. The centre of fine cell i
    // sits at coarse-centre index a + (i + 1/2)/2 - 1/2.
    // Along the interface the stencil is centred; across it, one-sided on the outer rings
    // (the covered side holds valid data in its first ring only).
    auto stencil = [](int base, int i, int n_fine, int n_coarse, int w0, int (&idx)[4], double (&w)[4]) -> double {
      const double s = base + (i + 0.5) / 2 - 0.5;
      int first;
      if (i < 0)
        first = base - 3;
      else if (i >= n_fine)
        first = base + n_coarse - 1;
      else
        first = static_cast<int>(std::floor(s)) - 1;
      const double p = s - first;
      for (int k = 0; k < 4; ++k) {
        double lk = 1;
        for (int m = 0; m < 4; ++m)
          if (m != k) lk *= (p - m) / (k - m);
        w[k] = lk;
        idx[k] = first + k - w0;
      }
      return p;
    };
    for (int j = -1; j <= f.ny; ++j)
      for (int i = -1; i <= f.nx; ++i) {
        if (i >= 0 && i < f.nx && j >= 0 && j < f.ny) continue;
        typename Interface::Ghost g{};
        g.i = i;
        g.j = j;
        int xs[4], ys[4];
        double wx[4], wy[4];
        g.px = static_cast<float>(stencil(I.a, i, f.nx, I.nxc, wx0, xs, wx));
        g.py = static_cast<float>(stencil(I.b, j, f.ny, I.nyc, wy0, ys, wy));
        for (int t = 0; t < 16; ++t) {
          const std::int32_t c = compact[static_cast<std::size_t>(ys[t / 4]) * wnx + xs[t % 4]];
          if (c < 0) throw std::logic_error("grid: prolongation stencil leaves the gathered rings");
          g.offset[t] = c * kCellStride;
          g.weight[t] = static_cast<T>(wx[t % 4] * wy[t / 4]);
        }
        I.ghosts.push_back(g);
      }
    I.phi_now.assign(I.gathered.size(), 1.0f);
    I.phi_next = I.phi_prev = I.phi_now;
    levels_[l].fine = std::move(in);
  }
}

template <typename T>
Grid<T>::~Grid() = default;

template <typename T>
bool Grid<T>::covered(int l, int x, int y) const {
  if (l == 0) return false;
  const Interface& I = *levels_[l].fine;
  return x >= I.a && x < I.a + I.nxc && y >= I.b && y < I.b + I.nyc;
}

namespace {
// Replaces the non-equilibrium part of g by k times itself; mass and momentum are
// unchanged. All of it is rescaled, higher-order (ghost) parts included: keeping only the
// stress projection (regularized transfer) measured first-order interface errors here.
template <typename T>
LBSTALL_INLINE void rescale_non_equilibrium(T (&g)[d2q9::Q], T k) {
  const auto m = cell_moments(g);
  const T inv_rho = T(1) / (T(1) + m.drho);
  T geq[d2q9::Q];
  equilibrium(m.drho, m.jx * inv_rho, m.jy * inv_rho, geq);
  for (int i = 0; i < d2q9::Q; ++i) g[i] = geq[i] + k * (g[i] - geq[i]);
}
}  // namespace

template <typename T>
void Grid<T>::restrict_to_coarse(int l) {
  Interface& I = *levels_[l].fine;
  const Block<T>& fine = *levels_[l - 1].block;
  Block<T>& coarse = *levels_[l].block;
  // The coarse centre is the centre of its 2x2 fine cells; the 4x4 fine cells around it
  // give its value to third order (weights -1/16, 9/16, 9/16, -1/16 per axis): the plain
  // 2x2 average is only second order, too little for a second-order coupling (see the
  // prolongation note in the constructor). The restricted ring is kRestrictionDepth cells
  // inside the fine block's edge. Separable: along each edge of the ring the four fine
  // lines across it are summed once per fine cell, then four of those sums make a coarse
  // cell, half the fine reads of the direct 4x4 sum.
  constexpr T w[4] = {T(-1) / 16, T(9) / 16, T(9) / 16, T(-1) / 16};
  constexpr int r = kRestrictionDepth;
  // A body across the interface (notes in grid.hpp): false where the coarse cell keeps its
  // own state; else `sum` (the cubic value on entry) holds what it gets.
  const bool bodies = levels_[l - 1].solid != nullptr;
  auto fluid_only = [&](int cx, int cy, T (&sum)[d2q9::Q]) {
    const int fx0 = 2 * (cx - I.a) - 1, fy0 = 2 * (cy - I.b) - 1;  // first of the 4x4 fine cells
    double phi[16], cubic[16], weight[16];
    bool all_fluid = true;
    for (int t = 0; t < 16; ++t) {
      phi[t] = fluid_weight(l - 1, fx0 + t % 4, fy0 + t / 4);
      cubic[t] = double(w[t % 4]) * double(w[t / 4]);
      all_fluid = all_fluid && phi[t] == 1;
    }
    if (all_fluid) return true;  // the separable cubic value stands
    // The coarse centre sits at (1.5, 1.5) in stencil units.
    if (!fluid_only_weights(phi, cubic, 1.5, 1.5, weight)) return false;
    for (int i = 0; i < d2q9::Q; ++i) sum[i] = 0;  // it may hold a solid cell's value
    for (int t = 0; t < 16; ++t) {
      if (weight[t] == 0) continue;
      T g[d2q9::Q];
      fine.load(fx0 + t % 4, fy0 + t / 4, g);
      for (int i = 0; i < d2q9::Q; ++i) sum[i] += static_cast<T>(weight[t]) * g[i];
    }
    return true;
  };
  // One edge: coarse cells c0..c1 along it, at coarse position `across`; `horizontal` edges
  // run along x. fine_at(along, across_fine) maps to fine cell coordinates.
  auto edge = [&](bool horizontal, int across, int c0, int c1) {
    const int origin_along = horizontal ? I.a : I.b, origin_across = horizontal ? I.b : I.a;
    const int f_across = 2 * (across - origin_across) - 1;  // first of the four fine lines
    const int f0 = 2 * (c0 - origin_along) - 1, f1 = 2 * (c1 - origin_along) + 2;
    T* sums = I.line_sums.data();
#pragma omp parallel for schedule(static)
    for (int fa = f0; fa <= f1; ++fa) {
      T acc[d2q9::Q] = {};
      for (int k = 0; k < 4; ++k) {
        T g[d2q9::Q];
        if (horizontal)
          fine.load(fa, f_across + k, g);
        else
          fine.load(f_across + k, fa, g);
        for (int i = 0; i < d2q9::Q; ++i) acc[i] += w[k] * g[i];
      }
      std::copy(acc, acc + d2q9::Q, sums + static_cast<std::size_t>(fa - f0) * d2q9::Q);
    }
#pragma omp parallel for schedule(static)
    for (int c = c0; c <= c1; ++c) {
      T sum[d2q9::Q] = {};
      const int first = 2 * (c - origin_along) - 1 - f0;
      for (int k = 0; k < 4; ++k)
        for (int i = 0; i < d2q9::Q; ++i) sum[i] += w[k] * sums[static_cast<std::size_t>(first + k) * d2q9::Q + i];
      if (bodies && !(horizontal ? fluid_only(c, across, sum) : fluid_only(across, c, sum))) continue;
      rescale_non_equilibrium(sum, I.to_coarse);
      if (horizontal)
        coarse.store(c, across, sum);
      else
        coarse.store(across, c, sum);
    }
  };
  const int xl = I.a + r, xr = I.a + I.nxc - 1 - r, yb = I.b + r, yt = I.b + I.nyc - 1 - r;
  edge(true, yb, xl, xr);
  edge(true, yt, xl, xr);
  edge(false, xl, yb + 1, yt - 1);
  edge(false, xr, yb + 1, yt - 1);
}

template <typename T>
void Grid<T>::gather_coarse(int l, std::vector<T>& buffer) {
  Interface& I = *levels_[l].fine;
  const Block<T>& coarse = *levels_[l].block;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(I.gathered.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t c = 0; c < n; ++c) {
    const auto [x, y] = I.gathered[c];
    T g[d2q9::Q];
    coarse.load(x, y, g);
    std::copy(g, g + d2q9::Q, buffer.begin() + c * kCellStride);
  }
}

template <typename T>
float Grid<T>::fluid_weight(int l, int x, int y) const {
  const Level& lev = levels_[l];
  if (!lev.solid) return 1;
  if (solid(l, x, y)) return 0;
  // No solid cell within two cells: the wall is more than kWallRamp away.
  if (!lev.near[static_cast<std::size_t>(y) * lev.rect.nx + x]) return 1;
  const double s = std::clamp(lev.distance(x, y) / kWallRamp, 0.0, 1.0);
  return static_cast<float>(s * s * (3 - 2 * s));
}

template <typename T>
void Grid<T>::weigh_taps(int l, std::vector<float>& phi) {
  Interface& I = *levels_[l].fine;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(I.gathered.size());
  if (!levels_[l].solid) {
    std::fill(phi.begin(), phi.end(), 1.0f);
  } else {
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t c = 0; c < n; ++c) phi[c] = fluid_weight(l, I.gathered[c][0], I.gathered[c][1]);
  }
  // The ghosts whose stencil holds a weight below 1 at t or t + 1 (computed once the t + 1
  // weights are known; none at all where every gathered cell has weight 1).
  I.fallback.clear();
  bool any = false;
  auto below = [&](std::size_t c) { return phi[c] < 1 || I.phi_now[c] < 1 || I.phi_prev[c] < 1; };
  for (std::size_t c = 0; c < phi.size() && !any; ++c) any = below(c);
  if (!any) return;
  I.fallback.assign(I.ghosts.size(), 0);
  for (std::size_t k = 0; k < I.ghosts.size(); ++k)
    for (int t = 0; t < 16; ++t) {
      const std::size_t c = static_cast<std::size_t>(I.ghosts[k].offset[t] / kCellStride);
      if (below(c)) I.fallback[k] = 1;
    }
}

template <typename T>
void Grid<T>::prolong_to_fine(int l, bool half_step) {
  Interface& I = *levels_[l].fine;
  Block<T>& fine = *levels_[l - 1].block;
  // Weights of the coarse states at t - 1, t, t + 1: t itself, or t + 1/2 by the quadratic
  // through the three (-1/8, 3/4, 3/8; third order like the spatial transfer), linear on
  // the first step where t - 1 does not exist yet.
  T wp = 0, wt = 1, wn = 0;
  if (half_step) {
    if (I.has_prev) {
      wp = T(-0.125), wt = T(0.75), wn = T(0.375);
    } else {
      wt = T(0.5), wn = T(0.5);
    }
  }
  // Blend the time levels once per gathered cell, then interpolate in space per ghost.
  const std::ptrdiff_t nv = static_cast<std::ptrdiff_t>(I.blend.size());
  T* __restrict blend = I.blend.data();
  const T *prev = I.prev.data(), *now = I.now.data(), *next = I.next.data();
#pragma omp parallel for simd schedule(static)
  for (std::ptrdiff_t k = 0; k < nv; ++k) blend[k] = wp * prev[k] + wt * now[k] + wn * next[k];
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(I.ghosts.size());
  const T to_fine = I.to_fine;
  // A ghost next to a body (notes in grid.hpp): the cubic weighted by beta, the rest by
  // the fluid-weighted hats; inside the body (no fluid tap) the cubic alone.
  auto fluid_only_prolongation = [&](const typename Interface::Ghost& gh, T (&acc)[kCellStride]) {
    double phi[16], cubic[16], weight[16];
    for (int t = 0; t < 16; ++t) {
      const std::size_t c = static_cast<std::size_t>(gh.offset[t] / kCellStride);
      // A cell solid at t - 1 holds solid dynamics in `prev`, which the half step reads.
      phi[t] = std::min({I.phi_now[c], I.phi_next[c], wp != T(0) ? I.phi_prev[c] : 1.0f});
      cubic[t] = double(gh.weight[t]);
    }
    if (!fluid_only_weights(phi, cubic, gh.px, gh.py, weight)) std::copy(cubic, cubic + 16, weight);
    for (int t = 0; t < 16; ++t) {
      const T wt = static_cast<T>(weight[t]);
      if (wt == T(0)) continue;
      const T* cell = blend + gh.offset[t];
      for (int i = 0; i < kCellStride; ++i) acc[i] += wt * cell[i];
    }
  };
  // Three passes: interpolate each ghost (16 taps of whole padded cells: one or two
  // full-width vector FMAs per tap) into a staging array, one row per population; rescale
  // and collide all ghosts in one vectorized loop across ghosts, as the sweep does across
  // cells (one ghost at a time ran the operator scalar: KBC's long dependency chain made
  // that a third of a coarse step); then hand each ghost to the fine block.
  I.staged.resize(static_cast<std::size_t>(n) * d2q9::Q);
  T* __restrict staged = I.staged.data();
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t c = 0; c < n; ++c) {
    const auto& gh = I.ghosts[c];
    T acc[kCellStride] = {};
    if (!I.fallback.empty() && I.fallback[c]) {
      fluid_only_prolongation(gh, acc);
    } else {
      for (int t = 0; t < 16; ++t) {
        const T* cell = blend + gh.offset[t];
#pragma omp simd
        for (int i = 0; i < kCellStride; ++i) acc[i] += gh.weight[t] * cell[i];
      }
    }
    for (int i = 0; i < d2q9::Q; ++i) staged[i * n + c] = acc[i];
  }
  // Fixed batches of ghosts, vectorized within each: which ghosts share a vector (and
  // which fall in a loop's remainder, where FMA contraction may round differently) must
  // not depend on the thread count, or restarts would not be bitwise across thread counts.
  constexpr std::ptrdiff_t kBatch = 64;
  const std::ptrdiff_t batches = (n + kBatch - 1) / kBatch;
  with_collision<T>(levels_[l - 1].relax, [&](const auto& collide) {
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t batch = 0; batch < batches; ++batch) {
      const std::ptrdiff_t end = std::min(n, (batch + 1) * kBatch);
#pragma omp simd
      for (std::ptrdiff_t c = batch * kBatch; c < end; ++c) {
        T g[d2q9::Q];
        LBSTALL_UNROLL
        for (int i = 0; i < d2q9::Q; ++i) g[i] = staged[i * n + c];
        rescale_non_equilibrium(g, to_fine);
        collide(g);
        LBSTALL_UNROLL
        for (int i = 0; i < d2q9::Q; ++i) staged[i * n + c] = g[i];
      }
    }
  });
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t c = 0; c < n; ++c) {
    T g[d2q9::Q];
    for (int i = 0; i < d2q9::Q; ++i) g[i] = staged[i * n + c];
    fine.set_post_collision(I.ghosts[c].i, I.ghosts[c].j, g);
  }
}

template <typename T>
void Grid<T>::step_level(int l) {
  step(*levels_[l].block, levels_[l].relax);
  if (hook_) hook_(l);
}

template <typename T>
void Grid<T>::advance(int l) {
  Level& lev = levels_[l];
  if (l == 0) {
    step_level(0);
    return;
  }
  Interface& I = *lev.fine;
  restrict_to_coarse(l);
  advance(l - 1);
  step_level(l);
  gather_coarse(l, I.next);
  weigh_taps(l, I.phi_next);
  prolong_to_fine(l, false);
  advance(l - 1);
  prolong_to_fine(l, true);
  std::swap(I.prev, I.now);
  std::swap(I.now, I.next);
  std::swap(I.phi_prev, I.phi_now);
  std::swap(I.phi_now, I.phi_next);
  I.has_prev = true;
}

template <typename T>
void Grid<T>::advance() {
  if (!started_) {
    for (int l = 1; l < levels(); ++l) {
      gather_coarse(l, levels_[l].fine->now);
      weigh_taps(l, levels_[l].fine->phi_now);
    }
    started_ = true;
  }
  advance(levels() - 1);
  ++coarse_steps_;
}

template <typename T>
Totals Grid<T>::totals() const {
  Totals t{0, 0, 0};
  for (int l = 0; l < levels(); ++l) {
    const Totals tl = totals_where(*levels_[l].block, [&](int x, int y) { return covered(l, x, y); });
    const double area = double(1 << l) * double(1 << l);
    t.mass += area * tl.mass;
    t.px += area * tl.px;
    t.py += area * tl.py;
  }
  return t;
}

template <typename T>
std::vector<long> Grid<T>::cells_per_level() const {
  std::vector<long> n;
  for (const Level& lev : levels_) n.push_back(long(lev.rect.nx) * lev.rect.ny);
  return n;
}

template <typename T>
std::vector<long> Grid<T>::uncovered_cells_per_level() const {
  std::vector<long> n = cells_per_level();
  for (int l = 1; l < levels(); ++l) n[l] -= long(levels_[l].fine->nxc) * levels_[l].fine->nyc;
  return n;
}

template <typename T>
void Grid<T>::save_state(io::StateWriter& out) const {
  out.section("grid");
  out.put(std::int32_t(levels()));
  for (const Level& lev : levels_) {
    out.put(lev.rect);
    lev.block->save_state(out);
    if (lev.fine) {
      // prev and now are the coarse states at t - 1 and t; next is rewritten before use.
      out.put(lev.fine->prev);
      out.put(lev.fine->now);
      out.put(std::uint8_t(lev.fine->has_prev));
      out.put(lev.fine->phi_prev);
      out.put(lev.fine->phi_now);
    }
  }
  out.put(std::uint8_t(started_));
  out.put(std::int64_t(coarse_steps_));
}

template <typename T>
void Grid<T>::load_state(io::StateReader& in) {
  in.section("grid");
  if (in.get<std::int32_t>() != levels()) throw io::StateError("state image: another number of grid levels");
  for (int l = 0; l < levels(); ++l) {
    Level& lev = levels_[l];
    const auto r = in.get<LevelRect>();
    if (r.x0 != lev.rect.x0 || r.y0 != lev.rect.y0 || r.nx != lev.rect.nx || r.ny != lev.rect.ny)
      throw io::StateError("state image: level " + std::to_string(l) + " has another extent");
    lev.block->load_state(in);
    if (lev.fine) {
      in.get_exact(lev.fine->prev, lev.fine->prev.size(), "a coupling buffer");
      in.get_exact(lev.fine->now, lev.fine->now.size(), "a coupling buffer");
      lev.fine->has_prev = in.get<std::uint8_t>() != 0;
      in.get_exact(lev.fine->phi_prev, lev.fine->phi_prev.size(), "the coupling's fluid weights");
      in.get_exact(lev.fine->phi_now, lev.fine->phi_now.size(), "the coupling's fluid weights");
    }
  }
  started_ = in.get<std::uint8_t>() != 0;
  coarse_steps_ = static_cast<long>(in.get<std::int64_t>());
}

template class Grid<float>;
template class Grid<double>;

}  // namespace lbstall
