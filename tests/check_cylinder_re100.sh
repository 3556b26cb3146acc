#!/usr/bin/env bash
# Periodic shedding behind an unconfined cylinder at Re = 100 (cylinder binary): mean drag,
# lift amplitude and Strouhal number against published 2-D results, for one collision
# operator and one resolution.
#
# usage: check_cylinder_re100.sh BINARY OPERATOR CELLS_PER_D
#
# Layout (cheap, and the same far field at both resolutions): domain 80 D x 80 D (blockage
# B = 1/80), centre 24 D from the inflow; the finest level (CELLS_PER_D) covers +-2.5 D round
# the body, each coarser level 1 D more, the coarsest 5 cells per D (levels 3 at D = 20, 4
# at D = 40). Measured (rr, D = 20, docs/validation.md): a 40 x 40 D domain (centre
# 12 D from the inflow) raised St by 1.6%, cd by 2.1% and the cl amplitude by 4% against
# this one; a 2.5-cells-per-D coarsest level (one level more) lowered the cl amplitude by
# 0.6-1.8% and, in this domain, made the periods irregular (spread 7e-3 against 1.3e-3). U = 0.05 (Ma = 0.087). A transverse far-field pulse
# (--kick 5) starts the shedding, which is saturated by t = 60 D/U; the quantities are taken
# over whole periods
# in t in [60, t_end].
#
# References (2-D computations of the unbounded flow, and Williamson's fit to parallel-
# shedding experiments):
#   Williamson 1988 (Phys. Fluids 31, 2742), St = -3.3265/Re + 0.1816 + 1.6e-4 Re: 0.1643 at
#     Re = 100 (the fit the review Williamson 1996, Annu. Rev. Fluid Mech. 28, 477, shows);
#   Liu, Zheng & Sung 1998 (J. Comput. Phys. 139, 35; their comparison table at Re = 100):
#     cd 1.350 +- 0.012 (mean +- oscillation), cl +-0.339, St 0.164;
#   Braza, Chassaing & Ha Minh 1986 (J. Fluid Mech. 165, 79): cd 1.364 +- 0.015, cl +-0.25,
#     St 0.160 (a coarse early grid: its cl is the outlier of the set);
#   Park, Kwon & Choi 1998 (KSME Int. J. 12, 1200): cd 1.33, St 0.165, cl amplitude ~0.33
#     (their lift is given as an rms, 0.23-0.24; the amplitude is sqrt(2) x rms);
#   Qu, Norberg, Davidson, Peng & Wang 2013 (J. Fluids Struct. 39, 347; large domain): cd
#     1.32, St 0.165, cl rms 0.2256 (amplitude 0.319 for a sinusoid);
#   Posdziech & Grundmann 2007 (J. Fluids Struct. 23, 479): cd, St and the lift fall with the
#     domain size and converge only for domains of hundreds of D (a few per cent in the
#     loads between tens of D and the limit).
# The values are as these papers and the later comparisons that tabulate them give them,
# recalled, not re-read this session (the search found no copy).
# Bands:
#   St 0.160-0.166: Braza's 0.160 to Park's and Qu's 0.165, and the 0.164-0.166 the issue
#     quotes from the St-Re fit;
#   cd mean 1.32-1.37: Qu's 1.32 to Braza's 1.364 (rounded up to the next 0.01);
#   cl amplitude 0.30-0.35: Qu's 0.319 to Liu's 0.339, each widened by 5% for the domain
#     and resolution sensitivity the references themselves show (Posdziech & Grundmann):
#     0.303 -> 0.30 and 0.356, taken as 0.35 (the stricter rounding);
#     Braza's 0.25, a coarse early grid, left out (with it the band would not test damping).
# Blockage: St and cd are corrected to the free stream with the 2-D Allen & Vincenti (1944,
# NACA Report 782) velocity increment eps = (pi^2/12) B^2 + (cd/4) B (solid + wake blockage;
# B = 1/80: eps ~ 0.0044), St_c = St / (1 + eps), cd_c = cd (1 - 3 eps_s - 2 eps_w),
# cl_c = cl (1 - 2 eps) (the loads over the corrected dynamic pressure).
set -eu
bin=$1 op=$2 D=$3
py=/usr/bin/python3; [ -x "$py" ] || py=python3
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
levels=3; [ "$D" -ge 40 ] && levels=4
t_end=120; [ "$D" -ge 40 ] && t_end=100
"$bin" --setup unconfined --re 100 --collision "$op" --cells-per-diameter "$D" --levels $levels --refined-half 2.5 \
  --domain-x 80 --domain-y 80 --center-x 24 --u-lattice 0.05 --kick 5 --t-end $t_end --sample-every 0.05 \
  --out "$dir/c.h5" --quiet
"$py" - "$dir/c.h5" <<'PY'
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
ts = f["timeseries"]
t, cd, cl = ts["t"][:], ts["cd"][:], ts["cl"][:]
m = t >= 60
t, cd, cl = t[m], cd[m], cl[m]
c = cl - cl.mean()
ups = [t[k] + (t[k + 1] - t[k]) * (-c[k]) / (c[k + 1] - c[k]) for k in range(len(c) - 1) if c[k] < 0 <= c[k + 1]]
fails = 0
if len(ups) < 4:
    print(f"FAIL: no periodic shedding after t = 60 (cl in [{cl.min():.3f}, {cl.max():.3f}])")
    sys.exit(1)
periods = np.diff(ups)
st = 1 / periods.mean()
w = (t >= ups[0]) & (t <= ups[-1])
cd_mean = cd[w].mean()
amps = [0.5 * np.ptp(cl[(t >= a) & (t <= b)]) for a, b in zip(ups[:-1], ups[1:])]
cl_amp = float(np.mean(amps))
B = 1 / 80
eps_s, eps_w = np.pi**2 / 12 * B**2, cd_mean / 4 * B
eps = eps_s + eps_w
st_c, cd_c, cl_c = st / (1 + eps), cd_mean * (1 - 3 * eps_s - 2 * eps_w), cl_amp * (1 - 2 * eps)
print(f"{f.attrs['collision']} D = {int(f.attrs['cells-per-diameter'])}: {len(periods)} periods in t in [{ups[0]:.1f}, {ups[-1]:.1f}]: "
      f"St {st:.4f} (corrected {st_c:.4f}), cd mean {cd_mean:.4f} ({cd_c:.4f}), cl amplitude {cl_amp:.4f} ({cl_c:.4f}); "
      f"period spread {periods.std() / periods.mean():.1e}, cl amplitude first/last period {amps[0]:.4f}/{amps[-1]:.4f}")
def band(name, x, lo, hi):
    global fails
    if not lo <= x <= hi:
        print(f"FAIL: {name} {x:.4f} outside [{lo}, {hi}]"); fails += 1
# Saturated and periodic: periods equal to 0.5% and the amplitude of the first and last
# period within 2% (a growing oscillation, or one still far from its limit cycle, is not
# what the references give; the kick's overshoot still relaxes by ~0.2% per period, which
# moves the window's mean amplitude by < 1%, a fifth of the band's half-width); measured
# 2e-4 and 0.9%.
band("period spread", periods.std() / periods.mean(), 0, 5e-3)
band("cl amplitude change", abs(amps[-1] / amps[0] - 1), 0, 0.02)
band("St (blockage-corrected)", st_c, 0.160, 0.166)
band("cd mean (blockage-corrected)", cd_c, 1.32, 1.37)
band("cl amplitude (blockage-corrected)", cl_c, 0.30, 0.35)
sys.exit(1 if fails else 0)
PY
echo "1 passed, 0 failed"
