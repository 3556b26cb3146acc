#!/usr/bin/env bash
# Steady flow past an unconfined cylinder at Re = 40 (cylinder binary, rr, 48 cells per
# diameter on the finest of four levels, domain 120 D x 80 D: 1.25% blockage): drag,
# recirculation length, separation angle and surface pressure against published 2-D
# unbounded results, and the wall-stress reconstruction against the momentum exchange.
#
# The pressure reference. The surface Cp the binary writes is against the density the
# outflow edge and the sponges impose (rho = 1). In a finite domain whose lateral edges admit
# no outflow the static pressure upstream lies above that (the streamwise pressure drop that
# balances the drag and the wake's momentum deficit): /timeseries/cp_upstream, 0.5 D from
# the inflow on the centre line, measured 0.121 in a 30 D x 20 D domain (5% blockage), 0.071
# at 60 x 40, 0.033 at 120 x 80 and 240 x 160. Against that level the front Cp was 1.271,
# against the upstream pressure 1.150 (docs/validation.md): the former test's
# 1.276 was the reference level, not the stagnation pressure. Here Cp is taken against the
# upstream static pressure, the free-stream reference of a wind tunnel. That point is 39.5 D
# upstream; in unbounded 2-D flow the wake's far field (a source of strength F/(rho U))
# raises the pressure there by cd D/(2 pi r) q = 0.006 q, less than a tenth of the bands'
# widths, and not corrected.
#
# usage: check_cylinder_re40.sh BINARY
set -eu
bin=$1
py=/usr/bin/python3; [ -x "$py" ] || py=python3
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
"$bin" --setup unconfined --re 40 --cells-per-diameter 48 --levels 4 --domain-x 120 --domain-y 80 --center-x 40 \
  --u-lattice 0.05 --t-end 60 --sample-every 0.5 --out "$dir/c.h5" --quiet
"$py" - "$dir/c.h5" <<'PY'
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
ts, g = f["timeseries"], f["surface/000000"]
t = ts["t"][:]
cd, cds = float(ts["cd"][-1]), float(ts["cd_surface"][-1])
L = float(ts["recirculation_length"][-1])
# The reference: the median of cp_upstream over the last 10 D/U (below), not its last sample.
last = t >= t[-1] - 10
cp_up = float(np.median(ts["cp_upstream"][:][last]))
theta = np.degrees(g["s"][:])  # from the rear, counter-clockwise
cf, cp = g["cf"][:], g["cp"][:]
# Separation: the zero of the wall shear on the upper rear quarter (linear between points).
up = np.where((theta > 0) & (theta < 90))[0]
zeros = [theta[k] + (theta[k + 1] - theta[k]) * cf[k] / (cf[k] - cf[k + 1]) for k in up[:-1] if cf[k] * cf[k + 1] < 0]
front, rear = cp[len(cp) // 2] - cp_up, cp[0] - cp_up
# Blockage correction of the drag for B = D/H = 1/80, the classical 2-D one (Allen &
# Vincenti 1944, NACA Report 782; as in Barlow, Rae & Pope, Low-Speed Wind Tunnel Testing,
# 3rd ed. 1999, ch. 9): solid blockage eps_s = (pi^2/12) B^2 (a circle's doublet and its
# images in the side walls), wake blockage eps_w = (cd/4) B, cd_c = cd (1 - 3 eps_s - 2 eps_w).
# Our lateral edges impose (U, 0), i.e. v = 0 as a slip wall does. Checked against our own
# domain study (docs/validation.md): cd 1.636 / 1.549 / 1.521 / 1.511 at 5 / 2.5 /
# 1.25 / 0.625% blockage extrapolate to ~1.505; the correction gives 1.506 from the 1.25% run.
B = 1 / 80
eps_s, eps_w = np.pi**2 / 12 * B**2, cd / 4 * B
cd_c = cd * (1 - 3 * eps_s - 2 * eps_w)
drift = float(np.ptp(ts["cd"][:][last]) / cd)
# The reference pressure is steady but for short acoustic pulses crossing the probe, 0.5 D
# from the inflow: single samples 0.01-0.035 q below the level (measured at t = 46 and at
# t = 60, the last sample, while t = 47-59 read 0.0224-0.0239; the surface's front Cp
# 1.1672-1.1677 at t = 52-60). Hence the median over the last 10 D/U as the reference; its
# spread is printed (measured: level 0.0229, front Cp against it 1.144, against the last
# sample it was 1.155).
up_last = ts["cp_upstream"][:][last]
print(f"cp_upstream over the last 10 D/U: median {cp_up:.4f}, min {up_last.min():.4f}, max {up_last.max():.4f}, "
      f"last {float(ts['cp_upstream'][-1]):.4f}")
print(f"cd {cd:.4f} (blockage-corrected {cd_c:.4f}; surface {cds:.4f}, {abs(cds / cd - 1):.2%}), cd change over the "
      f"last 10 D/U {drift:.1e}, L/D {L:.3f}, separation {zeros} deg from the rear, cp against the upstream pressure "
      f"(cp_upstream {cp_up:.4f}): front {front:.3f} rear {rear:.3f}; against rho = 1: {cp[len(cp) // 2]:.3f}, {cp[0]:.3f}")
fails = 0
def band(name, x, lo, hi):
    global fails
    ok = lo <= x <= hi
    if not ok:
        print(f"FAIL: {name} {x:.4f} outside [{lo}, {hi}]"); fails += 1
# Steady: cd changes by < 0.5% over the last 10 D/U, a tenth of the drag band's width
# (measured 0.07% between t = 60 and 80: the start's acoustic waves still crossing).
band("cd drift", drift, 0, 5e-3)
# Surface pressure + friction against momentum exchange: 2% (the issue's bound; measured 0.12%).
band("surface drag / exchange - 1", abs(cds / cd - 1), 0, 0.02)
# (The values below are the papers' as the later comparisons tabulate them, recalled, not
# re-read this session; table numbers omitted for that reason.)
# Drag, unbounded 2-D: Fornberg 1980 (J. Fluid Mech. 98, 819) 1.498, Dennis & Chang 1970
# (J. Fluid Mech. 42, 471) 1.522; Tritton 1959 (J. Fluid Mech. 6, 547, Fig. 3)
# measured 1.5-1.6 round Re = 40 (read from the figure; the upper end is uncertain to ~0.02).
# Band: the widest of these, [1.49, 1.60].
band("blockage-corrected cd", cd_c, 1.49, 1.60)
# Recirculation length from the rear surface, L/D: Coutanceau & Bouard 1977 (J. Fluid Mech.
# 79, 231; experiment corrected to zero blockage) 2.13, Fornberg 1980 2.24, Dennis & Chang
# 1970 2.345 (L/a = 4.69). Band: [2.10, 2.35].
band("L/D", L, 2.10, 2.35)
# Separation angle from the rear: Dennis & Chang 1970 53.8 deg, Coutanceau & Bouard 1977
# 53.5 deg; the issue's 53.5 +- 1 deg: [52.5, 54.5]. Measured 50.9 / 52.0 / 52.9 deg at 24 /
# 40 / 48 cells per D in the 30 x 20 domain: it converges from below.
if len(zeros) != 1:
    print("FAIL: not one separation point on the upper rear quarter"); fails += 1
else:
    band("separation angle", zeros[0], 52.5, 54.5)
# Surface pressure against the upstream pressure, unbounded: front stagnation 1.14-1.21 and
# base -0.45 to -0.52 (Dennis & Chang 1970; Grove, Shair, Petersen & Acrivos 1964, J. Fluid
# Mech. 19, 60 (base pressure, experiment); the ranges as this test quoted them before issue
# 15, not re-read from the papers' tables this session). The front Cp against the upstream
# pressure needs no blockage correction to first order (the total pressure is carried along
# the stagnation streamline); measured 1.150 / 1.146 / 1.144 / 1.143 at 5 / 2.5 / 1.25 /
# 0.625% blockage. The base Cp moves with blockage (-0.634 / -0.535 / -0.502 / -0.492).
band("front Cp", front, 1.14, 1.21)
band("base Cp", rear, -0.52, -0.45)
sys.exit(1 if fails else 0)
PY
echo "1 passed, 0 failed"
