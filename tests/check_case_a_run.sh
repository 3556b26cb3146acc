#!/usr/bin/env bash
# End to end, short: case_a at the quick preset with BEF control writes the DESIGN §6
# layout, and its controller does what DESIGN §2 says, checked from the time series alone:
# sigma recomputed from the raw |BEF| samples, the trigger at the first sample where it is
# <= -0.05, the blend and hold of alpha by the formula; postproc/plot_study.py draws from it
# and postproc/animate.py animates its snapshots.
# The trigger is certain by construction: an impulsive start (--t-settle 0) makes |BEF|
# swing by ~10% between coarse steps while the start transient passes (measured: 0.1 c/U
# after the start it falls 9.6% within 0.02 c/U), so with --t-warm 0.1 sigma crosses -0.05
# within a few steps of the warm-up; a run without a trigger fails.
# usage: check_case_a_run.sh BINARY POSTPROC_DIR
set -eu
bin=$1; post=$2
py=/usr/bin/python3; [ -x "$py" ] || py=python3
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
# Raw sensors (--sensor-filter 0) sampled at every coarse step (--sample-every below one
# step), which is when the controller steps: the file holds every value it saw.
"$bin" --preset quick --control bef --t-settle 0 --t-warm 0.1 --sensor-filter 0 --blend-time 0.4 \
  --t-end 1 --sample-every 0.001 --snapshot-every 0.5 --out "$dir/a.h5" --quiet
"$py" - "$dir/a.h5" <<'PY'
import sys, math, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
assert f.attrs["case"] == "case_a" and f.attrs["control"] == "bef" and "code_version" in f.attrs
ts = f["timeseries"]
names = ["t", "alpha", "alpha_dot", "alpha_ddot", "cl", "cd", "cm", "lesp", "bef", "sigma_lesp", "sigma_bef", "control_state"]
assert set(names) <= set(ts), set(names) - set(ts)
n = ts["t"].shape[0]
assert all(ts[k].shape == (n,) for k in ts), "time series of unequal length"
t = ts["t"][:]
dt = np.diff(t)
# One sample per coarse step (the quick preset's coarsest step, 0.0072 c/U), evenly spaced.
assert abs(t[-1] - 1) < 0.01 and np.all(np.abs(dt / dt[0] - 1) < 1e-9) and dt[0] < 0.01 and t[0] <= dt[0] * 1.0001
alpha, alpha_dot, state = ts["alpha"][:], ts["alpha_dot"][:], ts["control_state"][:]
T_WARM, SIGMA_CTRL, T_BLEND, ALPHA_TARGET = 0.1, -0.05, 0.4, 11.0  # the flags above, DESIGN §2 defaults

# Tracking, DESIGN §2 (Case A): X_ref = max of X = |BEF| over the samples since the
# warm-up, sigma = X / X_ref - 1; NaN (not tracking) before it. Recomputed here from the raw
# samples; the file's column must agree to round-off.
x = np.abs(ts["bef"][:])
tracking = t >= T_WARM - 1e-12
sigma = np.full(n, np.nan)
sigma[tracking] = x[tracking] / np.maximum.accumulate(x[tracking]) - 1
col = ts["sigma_bef"][:]
assert np.array_equal(np.isnan(col), ~tracking), "sigma_bef tracks from another sample than t >= t_warm"
assert np.max(np.abs(col[tracking] - sigma[tracking])) < 1e-12, np.max(np.abs(col[tracking] - sigma[tracking]))
# The trigger: the first sample with sigma <= sigma_ctrl (it must exist: see the header).
fired = np.where(sigma <= SIGMA_CTRL)[0]
assert fired.size > 0, f"no sample with sigma <= {SIGMA_CTRL}: min {np.nanmin(sigma):.4f}"
k = fired[0]
e = f["events"].attrs
assert e["count"] == 1 and abs(e["t_trigger"] - t[k]) < 1e-9, (dict(e), t[k])
t_star = t[k]
assert abs(e["alpha_trigger"] - alpha[k]) < 1e-9 and abs(e["t_end_control"] - (t_star + T_BLEND)) < 1e-9

# Kinematics, DESIGN §2: Case A's alpha_p(t) = 4 + 0.05 * 0.5 ln cosh(t / 0.5) rad (in
# degrees) until t*, then alpha = (1 - w) alpha_p + w alpha_target, w = 6s^5 - 15s^4 + 10s^3,
# s = (t - t*) / 0.4, then alpha_target held. 1e-9 deg / 1e-9 rad: round-off of the formula.
a_p = 4 + np.degrees(0.05 * 0.5 * np.log(np.cosh(t / 0.5)))
ad_p = 0.05 * np.tanh(t / 0.5)  # rad per c/U
s = np.clip((t - t_star) / T_BLEND, 0, 1)
w = s**3 * (10 - 15 * s + 6 * s * s)
dw = 30 * s * s * (1 - s) ** 2 / T_BLEND
a_exact = (1 - w) * a_p + w * ALPHA_TARGET
ad_exact = (1 - w) * ad_p + dw * np.radians(ALPHA_TARGET - a_p)
assert np.max(np.abs(alpha - a_exact)) < 1e-9, np.max(np.abs(alpha - a_exact))
assert np.max(np.abs(alpha_dot - ad_exact)) < 1e-9, np.max(np.abs(alpha_dot - ad_exact))
held = t > t_star + T_BLEND + 1e-9
assert held.sum() >= 10, "the window ends before the hold"  # the run must show the hold
# control_state: 0 armed, 1 blending, 2 holding (DESIGN §6).
assert np.all(state[t < t_star - 1e-9] == 0) and np.all(state[(t >= t_star) & ~held] == 1) and np.all(state[held] == 2)
print(f"trigger at t = {t_star:.4f} (sigma {sigma[k]:.4f}), alpha {alpha[k]:.3f} -> {ALPHA_TARGET} deg, "
      f"held from {t_star + T_BLEND:.3f}")
assert len(f["snapshots"]) >= 1 and len(f["surface"]) >= 1
print("run file ok:", n, "samples")
PY
grep -q 'a.h5:/snapshots/000000' "$dir/a.xmf"
# The study's figures and summary draw from it (the run as its own baseline and as a run).
"$py" "$post/plot_study.py" --baseline "$dir/a.h5" --run bef="$dir/a.h5" --out-prefix "$dir/fig" >/dev/null
for f in kinematics sensors loads; do [ -s "$dir/fig_$f.png" ]; done
grep -q '| bef |' "$dir/fig_summary.md"
ls "$dir"/fig_vorticity_bef_*.png >/dev/null
# The headline table (postproc/results_table.py): spliced between its markers, the rest of
# the file kept, the trigger time the one in /events, the figure drawn; no markers: exit 2.
printf 'head\n<!-- results_table.py case_a begin -->\nold\n<!-- results_table.py case_a end -->\ntail\n' > "$dir/doc.md"
"$py" "$post/results_table.py" --baseline "$dir/a.h5" --bef "$dir/a.h5" --lesp "$dir/a.h5" \
  --splice "$dir/doc.md" --figure "$dir/study.png" >/dev/null
t_star=$("$py" -c "import h5py, sys; print(f\"{h5py.File(sys.argv[1], 'r')['events'].attrs['t_trigger']:.3f}\")" "$dir/a.h5")
if ! { head -1 "$dir/doc.md" | grep -qx head && tail -1 "$dir/doc.md" | grep -qx tail && ! grep -qx old "$dir/doc.md" \
       && grep -q "^| trigger time t\* \[c/U\] | — | $t_star | $t_star |" "$dir/doc.md" && [ -s "$dir/study.png" ]; }; then
  echo "FAIL: results_table.py: t* $t_star not in the spliced table:"; cat "$dir/doc.md"; exit 1
fi
rc=0; "$py" "$post/results_table.py" --baseline "$dir/a.h5" --bef "$dir/a.h5" --lesp "$dir/a.h5" --splice "$dir/a.xmf" 2>/dev/null >/dev/null || rc=$?
[ $rc -eq 2 ] || { echo "FAIL: results_table.py --splice without markers: rc $rc"; exit 1; }
# The animation (postproc/animate.py): one GIF frame per field snapshot; a bad --out is
# refused with exit 2 and one line.
"$py" "$post/animate.py" "$dir/a.h5" --out "$dir/a.gif" >/dev/null
"$py" - "$dir/a.h5" "$dir/a.gif" <<'PY'
import sys, h5py
from PIL import Image
n = len(h5py.File(sys.argv[1], "r")["snapshots"])
frames = Image.open(sys.argv[2]).n_frames
assert n >= 2 and frames == n, (n, frames)  # --snapshot-every 0.5 over t <= 1: 2 or more
print(f"animation: {frames} frames, one per snapshot")
PY
rc=0; "$py" "$post/animate.py" "$dir/a.h5" --out "$dir/a.avi" 2>"$dir/err.txt" || rc=$?
# (One `if`, not an && chain: under set -e only the chain's last command could fail the test.)
if ! { [ $rc -eq 2 ] && [ "$(wc -l <"$dir/err.txt")" -eq 1 ] && grep -q -- "--out" "$dir/err.txt" && [ ! -e "$dir/a.avi" ]; }; then
  echo "FAIL: animate.py --out a.avi: rc $rc, $(cat "$dir/err.txt")"; exit 1
fi
echo "1 passed, 0 failed"
