#!/usr/bin/env bash
# Static NACA 0012 at Re = 1000, alpha = 5 deg (static_airfoil at 64, 128, 256 cells per
# chord): the surface-integrated force against the momentum exchange; the sensors LESP and
# BEF are printed (neither has converged here: below).
# usage: check_airfoil_surface.sh BINARY
set -eu
bin=$1
py=/usr/bin/python3; [ -x "$py" ] || py=python3
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
for n in 64 128 256; do
  "$bin" --alpha 5 --re 1000 --cells-per-chord $n --t-end 12 --sample-every 0.05 --out "$dir/n$n.h5" --quiet
done
"$py" - "$dir" <<'PY'
import sys, h5py, numpy as np
fails = 0
res = {}
for n in (64, 128, 256):
    ts = h5py.File(f"{sys.argv[1]}/n{n}.h5", "r")["timeseries"]
    res[n] = {k: float(ts[k][-1]) for k in ("cl", "cd", "cm", "cl_surface", "cd_surface", "cm_surface", "lesp", "bef", "bef_exact")}
    r = res[n]
    print(f"{n:3d} cells/c: cl {r['cl']:.4f} / surface {r['cl_surface']:.4f}, cd {r['cd']:.4f} / {r['cd_surface']:.4f}, "
          f"cm {r['cm']:.4f} / {r['cm_surface']:.4f}, LESP {r['lesp']:.4f}, BEF {r['bef']:.2f} (exact form {r['bef_exact']:.2f})")
r = res[256]
# Pressure + friction over the reconstructed surface against the momentum exchange, at the
# finest resolution: within 2% for cl and cd (the issue's bound). cm is not asserted: it
# is a small difference of moments (measured 7.5% apart at 256 cells).
for k in ("cl", "cd"):
    if not abs(r[k + "_surface"] / r[k] - 1) < 0.02:
        print(f"FAIL: {k} surface {r[k + '_surface']:.4f} vs exchange {r[k]:.4f}"); fails += 1
# LESP is printed, not asserted. Its former check ("the changes shrink", 0.0041 -> 0.0183
# -> 0.0169) passed on the 64-cell value only, which the far field's corner error had set
# (boundary/far_field.cpp, fixed in issue 15): now 0.0210 / 0.0192 / 0.0177, changes
# 0.0018 then 0.0015, no order to speak of. Here LESP is ill-posed as a convergence check:
# its C_s (the integral of Cp n.e_xi over xi <= 0.3c) is a near-cancelling sum, +0.0028 /
# -0.0023 / -0.0020 (it changes sign between 64 and 128 cells per chord), and, being over
# an open contour, it moves by 0.12 dCp with the pressure level: the upstream static
# pressure is dCp = 0.007-0.008 above the outflow's rho = 1 every Cp refers to (a 20-chord
# domain; 0.0034 at 40 chords, where LESP at 64 cells reads +5%). Measured with the run
# files' surface Cp and the coarsest level's density 0.5 c in from the inflow.
# docs/results.md, Known gaps.
# BEF and its exact form are printed, not asserted: at this nose resolution (4 cells across
# the leading-edge radius at 256) they have not converged (-34 / -74 / -136, growing; the
# nose levels and docs/results.md "Known gaps"); test_airfoil_stability and
# static_airfoil_nose_patch check BEF where the nose is resolved.
sys.exit(1 if fails else 0)
PY
echo "1 passed, 0 failed"
