#!/usr/bin/env bash
# The Schäfer & Turek (1996) 2D-1 benchmark: steady channel flow past a cylinder at Re = 20
# (cylinder binary, default operator rr), read back with h5py, against the published bands.
#
# Reference: M. Schäfer & S. Turek, "Benchmark computations of laminar flow around a
# cylinder", in Flow Simulation with High-Performance Computers II, Notes on Numerical Fluid
# Mechanics 52 (Vieweg 1996), pp. 547-566, Table 3 (test case 2D-1): the lower and upper
# bounds of the participating groups' most accurate results, cd 5.57-5.59, cl 0.0104-0.0110,
# Delta p 0.1172-0.1176. In the benchmark's units (rho = 1, mean inflow U = 0.2), so Delta p
# / (rho U^2) = Delta p / 0.04: 2.93-2.94, which is our dp = (p_front - p_back) / (rho U^2);
# cd and cl are 2 F / (rho U^2 D) in both. The bands are the benchmark's, not fitted here.
#
# usage: check_cylinder_benchmark.sh BINARY [default|validation] [COLLISION (default rr)]
#   default    (ctest label physics, ~45 s at 1 thread): D = 20 and 30 cells, U = 0.01.
#              cd and dp at D = 30 against the published bands; cl, which is outside its band
#              below D ~ 60 (measured, docs/validation.md), against a convergence
#              trend toward the benchmark's converged value.
#   validation (ctest -L validation, ~4 min at 1 thread): D = 60, U = 0.01: all three
#              published bands.
set -eu
bin=$1
mode=${2:-default}
op=${3:-rr}
py=/usr/bin/python3; [ -x "$py" ] || py=python3
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
# U = 0.01 (Ma = 0.017): cd's compressibility error, ~Ma^2, measured +0.0121 (D = 20) and
# +0.0126 (D = 40) from U = 0.01 to 0.02, i.e. ~0.003 left at U = 0.01, inside the band's
# 0.02 width. t = 25 D/U: the slowly decaying oscillation of cl the start excites (period
# ~4 D/U, shrinking ~7x per period) has fallen below 1e-3 of cl by t = 25 (at t = 20 it
# still moved cl by 4e-3 over 3 D/U at U = 0.01; at U = 0.02, D = 20, run to t = 45: 0.01172
# from t = 16 on).
run() { "$bin" --setup channel --re 20 --cells-per-diameter "$1" --u-lattice 0.01 --t-end 25 --collision "$op" --out "$dir/d$1.h5" --quiet; }
case $mode in
  default) run 20; run 30; files="$dir/d20.h5 $dir/d30.h5" ;;
  validation) run 60; files="$dir/d60.h5" ;;
  *) echo "unknown mode $mode"; exit 2 ;;
esac
"$py" - "$mode" $files <<'PY'
import sys, h5py, numpy as np
mode, files = sys.argv[1], sys.argv[2:]
CD, CL, DP = (5.57, 5.59), (0.0104, 0.0110), (0.1172 / 0.04, 0.1176 / 0.04)
# The converged values of the benchmark (John & Matthies 2001, Int. J. Numer. Meth. Fluids
# 37, 885; John 2004, ibid. 44, 777: cd 5.57953523, cl 0.010618948): the target of the
# convergence trend below.
CL_CONV = 0.010618948
fails = 0
res = []
for fn in files:
    f = h5py.File(fn, "r")
    ts = f["timeseries"]
    assert set(ts) >= {"t", "cd", "cl", "dp"}, set(ts)
    n = ts["t"].shape[0]
    assert all(ts[k].shape == (n,) for k in ts), "time series of unequal length"
    t = ts["t"][:]
    cd, cl, dp = (float(ts[k][-1]) for k in ("cd", "cl", "dp"))
    last = t >= t[-1] - 3
    swing = {k: float(np.ptp(ts[k][:][last]) / abs(ts[k][-1])) for k in ("cd", "cl", "dp")}
    D = int(f.attrs["cells-per-diameter"])
    print(f"D = {D}: cd {cd:.4f} {CD}, cl {cl:.5f} {CL}, dp {dp:.4f} ({DP[0]:.3f}, {DP[1]:.3f}); "
          f"change over the last 3 D/U: cd {swing['cd']:.1e}, cl {swing['cl']:.1e}, dp {swing['dp']:.1e}")
    # Steady: over the last 3 D/U (one period of the decaying start-up oscillation) cd and
    # dp change by < 1e-4 and cl by < 1e-3 of their values, a tenth of the bands' half-widths
    # (cd 0.2%, cl 2.8%, dp 0.17%), so the end value is the steady one for the comparison.
    if not (swing["cd"] < 1e-4 and swing["dp"] < 1e-4 and swing["cl"] < 1e-3):
        print("FAIL: not steady"); fails += 1
    res.append((D, cd, cl, dp))
def inside(name, x, band):
    global fails
    if not band[0] <= x <= band[1]:
        print(f"FAIL: {name} {x:.5g} outside the published band {band}"); fails += 1
D, cd, cl, dp = res[-1]
inside("cd", cd, CD)
# dp from the wall pressure the surface reconstruction gives at the two points (the former
# density extrapolation from 1.5 and 2.5 cells, /timeseries/dp_probe, reads the
# operator-dependent near-wall error and was outside the band at every D; notes in
# docs/validation.md).
inside("dp", dp, DP)
if mode == "validation":
    inside("cl", cl, CL)
else:
    # cl, a small difference of large pressure and friction forces, converges slowly: its
    # distance to the converged value fell with an order of ~1.5 (D = 20, 30, 40, 60 at
    # U = 0.01) and enters the band near D = 60 (the validation run). The bound: between
    # D = 20 and 30 the error falls at least at first order, e(30) <= (20/30) e(20) (a
    # consistent scheme with linear interpolated bounce-back cannot converge slower), and
    # cl lies above the converged value at both (the sign of the measured bias).
    (_, _, cl20, _), (_, _, cl30, _) = res
    e20, e30 = cl20 - CL_CONV, cl30 - CL_CONV
    order = np.log(e20 / e30) / np.log(30 / 20) if e20 > 0 and e30 > 0 else float("nan")
    print(f"cl error against the converged {CL_CONV}: {e20:.2e} (D = 20) -> {e30:.2e} (D = 30), order {order:.2f}")
    if not (e20 > 0 and e30 > 0 and e30 <= e20 * 20 / 30):
        print("FAIL: cl does not converge toward the benchmark's value at first order or better"); fails += 1
sys.exit(1 if fails else 0)
PY
echo "1 passed, 0 failed"
