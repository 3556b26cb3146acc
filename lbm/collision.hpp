// Collision operators on the nine shifted populations g_i = f_i - w_i of one cell.
// Each is a small value type whose operator() relaxes g in place; the kernel inlines it
// into its vectorized loop, so there is no call per cell. Mass and momentum are conserved
// exactly by construction (every correction has zero zeroth and first moments), except
// that Forced adds the body force's momentum F per step, as it must.
#pragma once

#include <cstdint>
#include <string_view>

#include "lbm/d2q9.hpp"

// The loops over the nine populations must be unrolled completely so that each cell's
// state lives in registers and the loop over cells vectorizes; GCC does not always decide
// that by itself for the longer operators.
#define LBSTALL_UNROLL _Pragma("GCC unroll 9")
// And each operator must be inlined into the kernel's cell loop: a call there stops the
// loop from vectorizing (KBC outgrows GCC's inlining limits otherwise: 8x slower).
#define LBSTALL_INLINE inline __attribute__((always_inline))

namespace lbstall {

enum class CollisionKind : std::uint8_t { bgk, rr, kbc };

constexpr std::string_view name(CollisionKind k) {
  switch (k) {
    case CollisionKind::bgk: return "bgk";
    case CollisionKind::rr: return "rr";
    case CollisionKind::kbc: return "kbc";
  }
  return "?";
}
// Parses "bgk" | "rr" | "kbc"; returns false on anything else.
constexpr bool parse_collision(std::string_view s, CollisionKind& k) {
  for (CollisionKind c : {CollisionKind::bgk, CollisionKind::rr, CollisionKind::kbc})
    if (s == name(c)) {
      k = c;
      return true;
    }
  return false;
}

// Density deviation and momentum of shifted populations: rho = 1 + drho, j = sum c_i g_i
// (the weights carry no momentum).
template <typename T>
struct CellMoments {
  T drho, jx, jy;
};

template <typename T>
LBSTALL_INLINE CellMoments<T> cell_moments(const T (&g)[d2q9::Q]) {
  const T drho = ((g[0] + g[1]) + (g[2] + g[3])) + ((g[4] + g[5]) + (g[6] + g[7])) + g[8];
  const T jx = (g[1] - g[3]) + (g[5] - g[6]) + (g[8] - g[7]);
  const T jy = (g[2] - g[4]) + (g[5] - g[8]) + (g[6] - g[7]);
  return {drho, jx, jy};
}

// Non-equilibrium momentum flux Pi^neq = sum c c f - Pi^eq of a cell with moments m and
// velocity u, from the raw second moments of the shifted populations (sum c_x^2 w_i = cs2
// cancels against the rest part of rho cs2, so no equilibrium is formed).
template <typename T>
struct StressMoments {
  T xx, yy, xy;
};
template <typename T>
LBSTALL_INLINE StressMoments<T> non_equilibrium_stress(const T (&g)[d2q9::Q], const CellMoments<T>& m, T ux, T uy) {
  const T sxx = (g[1] + g[3]) + ((g[5] + g[6]) + (g[7] + g[8]));
  const T syy = (g[2] + g[4]) + ((g[5] + g[6]) + (g[7] + g[8]));
  const T sxy = (g[5] - g[6]) + (g[7] - g[8]);
  return {sxx - T(d2q9::cs2) * m.drho - m.jx * ux, syy - T(d2q9::cs2) * m.drho - m.jy * uy, sxy - m.jx * uy};
}

// Populations from their D2Q9 Hermite coefficients (Grad 1949; Shan, Yuan, Chen 2006,
// doi:10.1017/S0022112005008153), shifted by w_i:
//   g_i = w_i [ a0 + c_i.a1 + Hxx bxx + Hyy byy + Hxy bxy + Hxxy cxxy + Hxyy cxyy + Hxxyy d ]
// where the coefficients already carry the 1/(n! cs^2n) factors and index multiplicities.
// Written per pair (i, opp(i)), which share the even part and flip the odd one: with
// cs2 = 1/3 every Hermite value is a small fraction, so this is ~40 flops for nine cells.
template <typename T>
struct Hermite {
  T a0, a1x, a1y, bxx, byy, bxy, cxxy, cxyy, d;
};

template <typename T>
LBSTALL_INLINE void from_hermite(const Hermite<T>& h, T (&g)[d2q9::Q]) {
  using d2q9::w;
  constexpr T third = T(1) / T(3), two_thirds = T(2) / T(3);
  const T sum_b = h.bxx + h.byy;
  g[0] = T(w[0]) * (h.a0 - third * sum_b + h.d / T(9));
  // Axis links (+-1, 0) and (0, +-1).
  const T ex = h.a0 + two_thirds * h.bxx - third * h.byy - T(2) / T(9) * h.d;
  const T ox = h.a1x - third * h.cxyy;
  const T ey = h.a0 + two_thirds * h.byy - third * h.bxx - T(2) / T(9) * h.d;
  const T oy = h.a1y - third * h.cxxy;
  g[1] = T(w[1]) * (ex + ox);
  g[3] = T(w[3]) * (ex - ox);
  g[2] = T(w[2]) * (ey + oy);
  g[4] = T(w[4]) * (ey - oy);
  // Diagonals (1,1)/(-1,-1) and (-1,1)/(1,-1).
  const T ed = h.a0 + two_thirds * sum_b + T(4) / T(9) * h.d;
  const T o57 = (h.a1x + h.a1y) + two_thirds * (h.cxxy + h.cxyy);
  const T o68 = (h.a1y - h.a1x) + two_thirds * (h.cxxy - h.cxyy);
  g[5] = T(w[5]) * (ed + h.bxy + o57);
  g[7] = T(w[7]) * (ed + h.bxy - o57);
  g[6] = T(w[6]) * (ed - h.bxy + o68);
  g[8] = T(w[8]) * (ed - h.bxy - o68);
}

// Hermite coefficients of the shifted second-order equilibrium
// f_i^eq = w_i rho (1 + c.u/cs2 + (c.u)^2/(2cs2^2) - u^2/(2cs2)): a0 = drho (so the rest
// part is never formed as the difference of two numbers near w_i), a1 = rho u / cs2,
// b = rho u u / (2 cs2^2) with the xy term counted twice.
template <typename T>
LBSTALL_INLINE Hermite<T> equilibrium_hermite(T drho, T ux, T uy) {
  const T rho = T(1) + drho;
  return {drho, T(3) * rho * ux, T(3) * rho * uy, T(4.5) * rho * ux * ux, T(4.5) * rho * uy * uy,
          T(9) * rho * ux * uy, T(0), T(0), T(0)};
}

template <typename T>
LBSTALL_INLINE void equilibrium(T drho, T ux, T uy, T (&geq)[d2q9::Q]) {
  from_hermite(equilibrium_hermite(drho, ux, uy), geq);
}

// Populations of a smooth flow to first order in the Knudsen number (Chapman-Enskog):
// the equilibrium plus f1_i = -(w_i rho tau / cs2) Q_i : S, Q_i = c_i c_i - cs2 I, with
// S the strain rate in lattice units (S_ab = (d_a u_b + d_b u_a)/2). Starting a run from
// these instead of the bare equilibrium avoids an initial layer (Mei et al. 2006,
// doi:10.1016/j.compfluid.2005.08.008).
template <typename T>
void chapman_enskog(double drho, double ux, double uy, double sxx, double syy, double sxy, double tau,
                    T (&g)[d2q9::Q]) {
  double geq[d2q9::Q];
  equilibrium(drho, ux, uy, geq);
  for (int i = 0; i < d2q9::Q; ++i) {
    const double cx = d2q9::cx[i], cy = d2q9::cy[i];
    const double qs = (cx * cx - d2q9::cs2) * sxx + (cy * cy - d2q9::cs2) * syy + 2 * cx * cy * sxy;
    g[i] = static_cast<T>(geq[i] - d2q9::w[i] * (1 + drho) * tau / d2q9::cs2 * qs);
  }
}

// Single-relaxation-time BGK (Bhatnagar, Gross, Krook 1954, doi:10.1103/PhysRev.94.511;
// Qian et al. 1992): g <- g - omega (g - g^eq), omega = 1/tau.
template <typename T>
struct Bgk {
  T omega;
  LBSTALL_INLINE void operator()(T (&g)[d2q9::Q]) const {
    const auto m = cell_moments(g);
    const T inv_rho = T(1) / (T(1) + m.drho);
    T geq[d2q9::Q];
    equilibrium(m.drho, m.jx * inv_rho, m.jy * inv_rho, geq);
    LBSTALL_UNROLL
    for (int i = 0; i < d2q9::Q; ++i) g[i] -= omega * (g[i] - geq[i]);
  }
};

// Recursive regularized collision (Malaspinas 2015, arXiv:1505.06900; Coreixas et al. 2017,
// doi:10.1103/PhysRevE.96.033306). The post-collision state is rebuilt on Hermite
// polynomials: the equilibrium with every D2Q9-supported term (orders 3: xxy, xyy, and
// 4: xxyy), and the non-equilibrium part from its second-order moment a1^(2) = Pi^neq plus
// the third-order terms given by the recursion a1^(3)_abg = u_a a1_bg + u_b a1_ag + u_g a1_ab.
// Everything the lattice cannot carry (ghost moments) is filtered, which is what makes it
// stable near tau = 1/2.
template <typename T>
struct RecursiveRegularized {
  T omega;
  LBSTALL_INLINE void operator()(T (&g)[d2q9::Q]) const {
    const auto m = cell_moments(g);
    const T rho = T(1) + m.drho;
    const T inv_rho = T(1) / rho;
    const T ux = m.jx * inv_rho, uy = m.jy * inv_rho;
    const auto a = non_equilibrium_stress(g, m, ux, uy);
    const T axx = a.xx, ayy = a.yy, axy = a.xy;
    // Third-order non-equilibrium by recursion, and the equilibrium's own order-3/4 terms.
    const T axxy = T(2) * ux * axy + uy * axx;
    const T axyy = T(2) * uy * axy + ux * ayy;
    const T keep = T(1) - omega;
    Hermite<T> h = equilibrium_hermite(m.drho, ux, uy);
    // 1/(2cs^4) = 9/2 (xy twice), 1/(2cs^6) = 27/2 (three index orders of xxy), 1/(4cs^8) = 81/4.
    h.bxx += T(4.5) * keep * axx;
    h.byy += T(4.5) * keep * ayy;
    h.bxy += T(9) * keep * axy;
    h.cxxy = T(13.5) * (m.jx * ux * uy + keep * axxy);
    h.cxyy = T(13.5) * (m.jy * ux * uy + keep * axyy);
    h.d = T(20.25) * m.jx * ux * uy * uy;
    from_hermite(h, g);
  }
};

// Entropic multi-relaxation KBC (Karlin, Bösch, Chikatamarla 2014,
// doi:10.1103/PhysRevE.90.031302; Bösch, Chikatamarla, Karlin 2015,
// doi:10.1103/PhysRevE.92.043309), model with the shear part s built from the normal-stress
// difference N = Pi_xx - Pi_yy and Pi_xy (raw moments), everything else of higher order in h:
//   g <- g - beta (2 ds + gamma dh),  beta = omega/2,
//   gamma = 1/beta - (2 - 1/beta) <ds|dh> / <dh|dh>,  <X|Y> = sum X_i Y_i / f_i^eq,
// the gamma that maximizes the entropy of the post-collision state to first order. With
// gamma = 2 it is BGK; where dh vanishes it falls back to BGK.
template <typename T>
struct Kbc {
  T omega;
  // Per-sweep constants, formed once here: GCC does not hoist a division out of the masked
  // branch the vectorized gamma is computed in, and a third division per cell on the
  // critical path cost KBC a third of its rate (perf annotate of the sweep).
  T beta = T(0.5) * omega;
  T inv_beta = T(1) / beta;
  T two_minus_inv_beta = T(2) - inv_beta;
  LBSTALL_INLINE void operator()(T (&g)[d2q9::Q]) const {
    using namespace d2q9;
    const auto m = cell_moments(g);
    const T inv_rho = T(1) / (T(1) + m.drho);
    const T ux = m.jx * inv_rho, uy = m.jy * inv_rho;
    T geq[Q], d[Q];
    equilibrium(m.drho, ux, uy, geq);
    LBSTALL_UNROLL
    for (int i = 0; i < Q; ++i) d[i] = g[i] - geq[i];
    const T dn = T(0.25) * ((d[1] + d[3]) - (d[2] + d[4]));
    const T dp = T(0.25) * ((d[5] + d[7]) - (d[6] + d[8]));
    // ds_i = (0, dn, -dn, dn, -dn, dp, -dp, dp, -dp) and dh_i = d_i - ds_i.
    const T dh[Q] = {d[0],      d[1] - dn, d[2] + dn, d[3] - dn, d[4] + dn,
                     d[5] - dp, d[6] + dp, d[7] - dp, d[8] + dp};
    // gamma needs only ratios of the scalar products, so each 1/f_i^eq may be replaced by
    // the cofactor P/f_i^eq = prod_{j != i} f_j^eq, which scales all three products by the
    // same P > 0: no division at all where nine would dominate the operator's cost. Products
    // of nine O(0.03-0.5) numbers stay far from under- or overflow in float and double.
    // The cofactors come from a tree of partial products (pairs, quads, a quad with f_8),
    // and every sum below is a balanced tree: the operator's cost is its dependency chain
    // (the vectorized loop body is too long for the core to overlap two iterations), and a
    // running product or sum over nine terms is eight multiply or add latencies deep.
    T feq[Q];
    LBSTALL_UNROLL
    for (int i = 0; i < Q; ++i) feq[i] = T(w[i]) + geq[i];
    const T a01 = feq[0] * feq[1], a23 = feq[2] * feq[3], a45 = feq[4] * feq[5], a67 = feq[6] * feq[7];
    const T b0123 = a01 * a23, b4567 = a45 * a67;
    const T rest_hi = b4567 * feq[8], rest_lo = b0123 * feq[8];
    const T c01 = a23 * rest_hi, c23 = a01 * rest_hi, c45 = a67 * rest_lo, c67 = a45 * rest_lo;
    const T cof[Q] = {feq[1] * c01, feq[0] * c01, feq[3] * c23, feq[2] * c23, feq[5] * c45,
                      feq[4] * c45, feq[7] * c67, feq[6] * c67, b0123 * b4567};
    // The shear part takes two values (+-dn on the axes, +-dp on the diagonals), so its
    // products group: <ds|ds> and <ds|dh> cost a few operations each.
    const T ss = dn * dn * ((cof[1] + cof[2]) + (cof[3] + cof[4])) +
                 dp * dp * ((cof[5] + cof[6]) + (cof[7] + cof[8]));
    const T sh = dn * ((cof[1] * dh[1] - cof[2] * dh[2]) + (cof[3] * dh[3] - cof[4] * dh[4])) +
                 dp * ((cof[5] * dh[5] - cof[6] * dh[6]) + (cof[7] * dh[7] - cof[8] * dh[8]));
    T hterm[Q];
    LBSTALL_UNROLL
    for (int i = 0; i < Q; ++i) hterm[i] = cof[i] * dh[i] * dh[i];
    const T hh = (((hterm[1] + hterm[2]) + (hterm[3] + hterm[4])) + ((hterm[5] + hterm[6]) + (hterm[7] + hterm[8]))) +
                 hterm[0];
    // Where dh is round-off against ds (a pure shear state), <ds|dh>/<dh|dh> is noise of
    // the size of ds; there BGK (gamma = 2) is the exact limit. The bound sits well above
    // the squared round-off of dh relative to ds (<dh|dh>/<ds|ds> ~ 1e-7 in float for
    // ds ~ 1e-6, far less in double).
    constexpr T rel = sizeof(T) == 4 ? T(1e-5) : T(1e-12);
    // Branch-free (selects only, the division unconditional on a safe denominator), so that
    // every ISA vectorizes it: as a conditional division the x86-64-v3 build left the whole
    // operator scalar ("control flow in loop").
    const bool entropic = hh > rel * ss;
    const T correction = two_minus_inv_beta * sh / (entropic ? hh : T(1));
    const T gamma = entropic ? inv_beta - correction : T(2);
    // g - beta (2 ds + gamma dh) = g^eq + (1 - omega) d + beta (2 - gamma) dh.
    const T keep = T(1) - omega, extra = beta * (T(2) - gamma);
    LBSTALL_UNROLL
    for (int i = 0; i < Q; ++i) g[i] = geq[i] + keep * d[i] + extra * dh[i];
  }
};

// A uniform body force F added to any operator by Strang splitting of the Guo, Zheng, Shi
// (2002, doi:10.1103/PhysRevE.65.046308) source S_i = w_i [3 (c_i - u).F + 9 (c_i.u)(c_i.F)]:
// half of S before the collision, half after. The operator then sees the momentum
// j + F/2, and for BGK the result is exactly Guo's scheme (1 - omega/2) S; for RR and KBC
// the source's second moment relaxes like the stress. The fluid velocity is (j + F/2)/rho.
template <typename T, typename Collide>
struct Forced {
  Collide collide;
  T fx, fy;
  LBSTALL_INLINE void operator()(T (&g)[d2q9::Q]) const {
    using namespace d2q9;
    const auto m = cell_moments(g);
    const T inv_rho = T(1) / (T(1) + m.drho);
    const T ux = (m.jx + T(0.5) * fx) * inv_rho, uy = (m.jy + T(0.5) * fy) * inv_rho;
    const T uf = ux * fx + uy * fy;
    T half[Q];
    LBSTALL_UNROLL
    for (int i = 0; i < Q; ++i) {
      const T cf = T(cx[i]) * fx + T(cy[i]) * fy, cu = T(cx[i]) * ux + T(cy[i]) * uy;
      half[i] = T(0.5) * T(w[i]) * (T(3) * (cf - uf) + T(9) * cu * cf);
      g[i] += half[i];
    }
    collide(g);
    LBSTALL_UNROLL
    for (int i = 0; i < Q; ++i) g[i] += half[i];
  }
};

}  // namespace lbstall
