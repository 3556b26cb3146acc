#!/usr/bin/env bash
# End to end, short: case_b at the quick preset with BEF control over a compressed Case B
# motion that holds both of Case B's triggers (DESIGN.md §2): one on the up stroke (alpha > 0,
# alpha_dot > 0) and, after the blend, the resumption and the re-arm, one on the negative
# stroke (alpha < 0, alpha_dot < 0), which must blend to -alpha_target. Asserts, from the
# file: the DESIGN §6 layout (root attributes, time series, /events, snapshots, surface,
# XDMF sidecar); both triggers happened where an independent re-implementation of the
# trackers (from the raw BEF in the file) says they must, with sigma <= sigma_ctrl at the
# trigger sample; alpha, alpha_dot, alpha_ddot equal the closed forms (prescribed, blend,
# resumption) and are continuous across the start and end of each blend and resumption;
# and the post-processing scripts that read case_b files draw from it.
# usage: check_case_b_run.sh BINARY POSTPROC_DIR
set -eu
bin=$1; post=$2
py=/usr/bin/python3; [ -x "$py" ] || py=python3
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT

# The motion: Case B's Gaussian-modulated sinusoid (DESIGN §1) with alpha0 = 0 (so that both
# strokes reach the same size) and a 2.5x faster carrier, so that an up stroke to 31.8 deg
# (crest at t = 2.35) and a negative stroke to -34.9 deg (trough at t = 6.71) fit in 7.5 c/U
# (alpha_dot <= 0.42 rad per c/U; Case B's own 0.167, the lattice's limit 1.5). Why both
# triggers are certain: in this run's baseline (`--control none`, same flags, measured) the
# filtered |BEF| peaks at alpha = 28.6 deg (t = 1.71) on the up stroke and at -32.3 deg
# (t = 6.16) on the negative one, as each stroke decelerates towards its end; sigma_bef
# passes -0.05 (the paper's threshold, which we keep) at t = 1.85 and 6.32, 0.50 and 0.39
# c/U before the strokes end, and falls to -0.44 / -0.34 by their ends (9x / 7x the
# threshold): a stroke does not end without its sensor falling well past it. The control is
# shortened so that the first firing's blend (0.6) and resumption (2 k L = 2.21 at L = 0.08,
# eps = 1e-6) end, and the controller
# re-arms, by t = 2.35 + 0.6 + 2.21 = 5.16 even if the up stroke fired at its crest, before
# the negative stroke's |BEF| peaks (t = 6.16). alpha_target = 20 deg keeps the logistic's
# resumption gentle (|alpha - alpha_target| <= 12 deg at t*_end). The window ends at 7.5,
# past the latest possible second t*_end (trough + 0.6 = 7.31): the shortest window that
# holds every junction checked.
T_END=7.5 ALPHA0=0 AMP=35 OMEGA=0.7 TC=6 TW=12 TR=0.5 SIGMA=-0.05 TWARM=0.5 TARGET=20 BLEND=0.6 L=0.08 EPS=1e-6 FILTER=0.2
export T_END ALPHA0 AMP OMEGA TC TW TR SIGMA TWARM TARGET BLEND L EPS FILTER
"$bin" --preset quick --control bef --t-settle 0.5 --t-end $T_END --sample-every 0.005 \
  --alpha0 $ALPHA0 --amplitude $AMP --omega $OMEGA --t-center $TC --t-width $TW --t-ramp $TR \
  --sigma-ctrl $SIGMA --t-warm $TWARM --alpha-target $TARGET --blend-time $BLEND \
  --resume-length $L --resume-epsilon $EPS --sensor-filter $FILTER --out "$dir/b.h5" --quiet
"$py" - "$dir/b.h5" <<'PY'
import math, os, sys
import h5py, numpy as np

P = {k: float(os.environ[k]) for k in
     ("T_END", "ALPHA0", "AMP", "OMEGA", "TC", "TW", "TR", "SIGMA", "TWARM", "TARGET", "BLEND", "L", "EPS", "FILTER")}
deg = math.pi / 180
f = h5py.File(sys.argv[1], "r")

# ---- layout (DESIGN §6) ------------------------------------------------------------------
a = f.attrs
assert a["case"] == "case_b" and a["control"] == "bef" and "code_version" in a, dict(a)
# Every parameter of the run is an attribute, with the value we passed.
for name, key in (("t-end", "T_END"), ("alpha0", "ALPHA0"), ("amplitude", "AMP"), ("omega", "OMEGA"),
                  ("t-center", "TC"), ("t-width", "TW"), ("t-ramp", "TR"), ("sigma-ctrl", "SIGMA"),
                  ("t-warm", "TWARM"), ("alpha-target", "TARGET"), ("blend-time", "BLEND"),
                  ("resume-length", "L"), ("resume-epsilon", "EPS"), ("sensor-filter", "FILTER")):
    assert float(a[name]) == P[key], (name, a[name], P[key])
for name in ("re", "ma", "collision", "preset", "t-settle", "sample-every", "naca"):
    assert name in a, name
ts = f["timeseries"]
names = ["t", "alpha", "alpha_dot", "alpha_ddot", "cl", "cd", "cm", "lesp", "bef", "sigma_lesp", "sigma_bef",
         "control_state", "lesp_filtered", "bef_filtered"]
assert set(names) <= set(ts), set(names) - set(ts)
n = ts["t"].shape[0]
assert all(ts[k].shape == (n,) and ts[k].dtype == np.float64 for k in ts), "time series of unequal length or type"
t = ts["t"][:]
dt = float(a["sample_interval_used"])
# Sampled at every controller step (the coarsest step, 0.0072 c/U at the quick preset), so
# that the trigger and every junction fall on a sample: t_k = k dt.
assert dt < 0.0075, dt
assert np.all(np.diff(t) > 0) and abs(t[0] - dt) < 1e-12 and abs(t[-1] - P["T_END"]) < dt, (t[0], t[-1])
assert np.allclose(np.diff(t), dt, rtol=1e-9, atol=0), "uneven samples"  # t = k dt, rounding only
alpha, alpha_dot, alpha_ddot = ts["alpha"][:] * deg, ts["alpha_dot"][:], ts["alpha_ddot"][:]
state = ts["control_state"][:]
assert set(np.unique(state)) <= {0.0, 1.0, 3.0}, np.unique(state)  # armed, blending, resuming
for k in ("cl", "cd", "cm", "lesp", "bef"):
    assert np.all(np.isfinite(ts[k][:])), k

# ---- events: both triggers, from the time series --------------------------------------------
e = f["events"].attrs
for k in ("t_trigger", "alpha_trigger", "t_end_control", "count"):
    assert k in e, k
kk = np.flatnonzero((state[1:] == 1) & (state[:-1] == 0)) + 1  # armed -> blending: a firing
assert len(kk) == 2 and int(e["count"]) == 2, (kk, e["count"])  # no optional branch
t1, t2 = t[kk[0]], t[kk[1]]
# The events the file reports are the firings the time series shows (a firing at sample k
# writes state 1 at k: the controller steps before the sample is written).
assert e["t_trigger"] == t1 and np.array_equal(e["t_trigger_all"], [t1, t2]), (e["t_trigger"], t1, t2)
assert abs(e["t_end_control"] - (t1 + P["BLEND"])) < 1e-12
assert np.allclose(e["t_end_control_all"], [t1 + P["BLEND"], t2 + P["BLEND"]], rtol=0, atol=1e-12)
assert np.allclose(e["alpha_trigger_all"], ts["alpha"][kk], rtol=0, atol=1e-12)
k_res = math.log((1 - P["EPS"]) / P["EPS"])  # DESIGN §2: k = ln((1 - eps)/eps)
te1, te2 = t1 + P["BLEND"], t2 + P["BLEND"]
tr1 = te1 + 2 * k_res * P["L"]  # re-arm: s = 1 - eps (control/controller.hpp)
# First: up stroke; second: negative stroke (alpha < 0 and pitching away, alpha alpha_dot > 0).
assert alpha[kk[0]] > 0 and alpha_dot[kk[0]] > 0, (alpha[kk[0]], alpha_dot[kk[0]])
assert alpha[kk[1]] < 0 and alpha_dot[kk[1]] < 0, (alpha[kk[1]], alpha_dot[kk[1]])
assert tr1 < t2 and te2 < t[-1], (tr1, t2, te2)
# The state sequence by the plan's clock: armed, blending to t*_end, resuming to the re-arm,
# armed, blending, resuming.
want = np.where(t < t1, 0, np.where(t < te1, 1, np.where(t < tr1, 3, np.where(t < t2, 0, np.where(t < te2, 1, 3)))))
assert np.array_equal(state, want), np.flatnonzero(state != want)[:5]
# At each trigger sample the sensor's sigma satisfies the threshold.
s_bef = ts["sigma_bef"][:]
for k in kk:
    assert s_bef[k] <= P["SIGMA"], (t[k], s_bef[k])

# The trackers re-done from the raw BEF in the file (DESIGN §2, Case B): the causal filter
# (time constant FILTER, x_f += min(1, dt/FILTER) (x - x_f), the first sample taken as is),
# then X_ref = running max of |x_f| over the current phase with alpha alpha_dot > 0 from
# t_warm on (X_ref = X, sigma = 0 outside such phases), forgotten at the re-arm; fire at the
# first armed sample with alpha alpha_dot > 0 and sigma <= sigma_ctrl. The filter and sigma
# are the code's arithmetic in another order (the build contracts to FMA): 1e-12 relative
# covers rounding (the filter is a contraction, errors do not grow) and is far below what a
# wrong rule changes (sigma by percent).
raw = ts["bef"][:]
xf = np.empty(n)
for i in range(n):
    xf[i] = raw[0] if i == 0 else xf[i - 1] + min(1.0, (t[i] - t[i - 1]) / P["FILTER"]) * (raw[i] - xf[i - 1])
assert np.allclose(xf, ts["bef_filtered"][:], rtol=1e-12, atol=0)
X = np.abs(xf)
ref, tracking, armed, fired, sig = 1e-12, False, True, [], np.full(n, np.nan)
t_rearm = None
for i in range(n):
    if fired and t_rearm is not None and t[i] >= t_rearm and not armed:
        armed, ref, tracking = True, 1e-12, False  # the re-arm forgets the reference
    away = alpha[i] * alpha_dot[i] > 0
    if t[i] >= P["TWARM"]:
        ref = max(ref if (tracking and away) else 1e-12, X[i])
        tracking = away
        sig[i] = X[i] / ref - 1
        if armed and away and sig[i] <= P["SIGMA"]:
            fired.append(i)
            armed = False
            t_rearm = t[i] + P["BLEND"] + 2 * k_res * P["L"]
assert fired == list(kk), (fired, list(kk))
w = t >= P["TWARM"]
assert np.allclose(sig[w], s_bef[w], rtol=0, atol=1e-12) and np.all(np.isnan(s_bef[~w]))
print(f"triggers at t = {t1:.4f} (alpha {math.degrees(alpha[kk[0]]):.2f} deg, sigma_bef {s_bef[kk[0]]:.4f}) and "
      f"t = {t2:.4f} (alpha {math.degrees(alpha[kk[1]]):.2f} deg, sigma_bef {s_bef[kk[1]]:.4f}); re-armed at {tr1:.4f}")

# ---- kinematics: closed forms ----------------------------------------------------------------
# Case B's prescribed motion, DESIGN §1 (the paper describes it in words only, §2 "Case B
# is a Gaussian-modulated sinusoid case ..." and its kinematics figure; it has no numbered
# equation for it): alpha_p(t) = alpha0 + A g(t) sin(omega t) tanh(t/t_r),
# g = exp(-((t - t_c)/t_w)^2); with its derivatives to the third by the product rule.
def jet_product(*fs):  # each f = (f, f', f'', f''') as arrays
    out = fs[0]
    for g in fs[1:]:
        a0, a1, a2, a3 = out
        b0, b1, b2, b3 = g
        out = (a0 * b0, a1 * b0 + a0 * b1, a2 * b0 + 2 * a1 * b1 + a0 * b2,
               a3 * b0 + 3 * a2 * b1 + 3 * a1 * b2 + a0 * b3)
    return out

def prescribed(tt):
    tt = np.asarray(tt, dtype=float)
    u = (tt - P["TC"]) / P["TW"]
    g0 = np.exp(-u * u)
    tw = P["TW"]
    g = (g0, -2 * u * g0 / tw, (4 * u * u - 2) * g0 / tw**2, (12 * u - 8 * u**3) * g0 / tw**3)
    om = P["OMEGA"]
    s, c = np.sin(om * tt), np.cos(om * tt)
    sn = (s, om * c, -om**2 * s, -om**3 * c)
    x = tt / P["TR"]
    th, sech2 = np.tanh(x), 1 / np.cosh(x) ** 2
    tr = P["TR"]
    h = (th, sech2 / tr, -2 * th * sech2 / tr**2, (4 * th * th * sech2 - 2 * sech2 * sech2) / tr**3)
    A = P["AMP"] * deg
    v = jet_product(g, sn, h)
    return (P["ALPHA0"] * deg + A * v[0], A * v[1], A * v[2], A * v[3])

def smooth_step(tau, T):  # w = 6 tau^5 - 15 tau^4 + 10 tau^3 (paper eq. 5), derivatives in t
    return (tau**3 * (10 - 15 * tau + 6 * tau**2), 30 * tau**2 * (1 - tau) ** 2 / T,
            60 * tau * (1 - tau) * (1 - 2 * tau) / T**2, 60 * (6 * tau**2 - 6 * tau + 1) / T**3)

def logistic(gam, Lr):  # s = 1/(1 + e^-gamma) (paper eq. 7), derivatives in t
    s = 1 / (1 + np.exp(-gam))
    s1 = s * (1 - s)
    s2 = s1 * (1 - 2 * s)
    return (s, s1 / Lr, s2 / Lr**2, (s2 * (1 - 2 * s) - 2 * s1 * s1) / Lr**3)

def blend(frm, to, wt):  # (1 - W) frm + W to, and its derivatives (Leibniz)
    d = tuple(b - a for a, b in zip(frm, to))
    wd = jet_product(wt, d)
    return tuple(a + b for a, b in zip(frm, wd))

# The commanded motion (paper eqs. 5 and 7, DESIGN §2's "-k" and sign rule): the blend
# from t* to t*_end towards +-alpha_target (the sign of alpha at the trigger), then the
# logistic from alpha(t*_end) back to alpha_p, prescribed again from the re-arm.
events = [(t1, +1.0), (t2, -1.0)]
def commanded(tt):
    tt = np.atleast_1d(np.asarray(tt, dtype=float))
    out = [np.empty_like(tt) for _ in range(4)]
    for i, x in enumerate(tt):
        p = prescribed(x)
        r = p
        for ts_, sign in events:
            te, tra = ts_ + P["BLEND"], ts_ + P["BLEND"] + 2 * k_res * P["L"]
            T = (sign * P["TARGET"] * deg, 0.0, 0.0, 0.0)
            if ts_ <= x < te:
                r = blend(p, T, smooth_step((x - ts_) / P["BLEND"], P["BLEND"]))
            elif te <= x < tra:
                r = blend(T, p, logistic((x - te) / P["L"] - k_res, P["L"]))
        for j in range(4):
            out[j][i] = r[j]
    return out

# Before the first trigger alpha is the prescribed motion; compared to 1e-9 (rad, and rad
# per c/U^n for the rates; the file's alpha is in degrees, 1e-9 rad = 6e-8 deg): both sides
# evaluate the same closed form in double (exp, sin, tanh within a few ulp: 1e-15 of values
# below 1), and any wrong parameter or term moves it by far more (an omega off by 1e-6
# moves alpha by ~1e-6 rad at t = 2).
pre = t < t1
ap = prescribed(t[pre])
for name, got, want_ in (("alpha", alpha[pre], ap[0]), ("alpha_dot", alpha_dot[pre], ap[1]),
                         ("alpha_ddot", alpha_ddot[pre], ap[2])):
    err = np.max(np.abs(got - want_))
    assert err < 1e-9, (name, err)
# And everywhere: the blends, the resumption, prescribed again between the re-arm and the
# second trigger (same tolerance and reason: the logistic and the quintic are closed forms).
cmd = commanded(t)
for name, got, j in (("alpha", alpha, 0), ("alpha_dot", alpha_dot, 1), ("alpha_ddot", alpha_ddot, 2)):
    err = np.max(np.abs(got - cmd[j]))
    assert err < 1e-9, (name, err, t[np.argmax(np.abs(got - cmd[j]))])

# ---- the negative stroke's answer -------------------------------------------------------------
# DESIGN §2: a trigger while alpha < 0 blends to -alpha_target. The event says so, and the
# file's alpha reaches -alpha_target at t*_end: at the first sample at or past t*_end it
# is within what the resumption's start can have moved it, eps |alpha_p - target| plus a
# sample's worth of the logistic's rate (< 1e-5 rad here), of -20 deg; +20 deg is 40 deg away.
assert np.array_equal(e["alpha_target_all"], [P["TARGET"], -P["TARGET"]]), e["alpha_target_all"]
j2 = int(np.searchsorted(t, te2))
assert abs(alpha[j2] + P["TARGET"] * deg) < 1e-5, math.degrees(alpha[j2])
# And it heads there through the blend: the distance to -alpha_target at the last blend
# sample is (1 - w) |alpha_p + alpha_target| with 1 - w ~ 10 (dt/0.6)^3 = 2e-5, against
# |alpha* + alpha_target| >= 8 deg at the trigger (|BEF| peaks below -28 deg, above).
blend2 = (t >= t2) & (t < te2)
dist = np.abs(alpha[blend2] + P["TARGET"] * deg)
assert dist[-1] < 0.05 * dist[0], (dist[0], dist[-1])
j1 = int(np.searchsorted(t, te1))
assert abs(alpha[j1] - P["TARGET"] * deg) < 1e-5, math.degrees(alpha[j1])

# ---- continuity across the junctions ----------------------------------------------------------
# For f in (alpha, alpha_dot, alpha_ddot) and consecutive samples t_j, t_j+1 around each
# junction (t*, t*_end of both firings, the first re-arm), a continuous f obeys
#   |f(t_j+1) - f(t_j)| <= (t_j+1 - t_j) max |f'| over [t_j, t_j+1]
# (mean value theorem), f' the next derivative (alpha_dot, alpha_ddot, alpha_dddot) of the
# commanded motion, evaluated analytically above on 2001 points of the interval: the grid's
# max is within (dt/2000) max|f''| of the sup; the motion's shortest time scale is L = 0.08
# (|f''| <~ |f'|/L), so that is dt/(2000 L) = 5e-5 of it, which the 1e-3 relative margin
# covers twenty times over. Plus the jump the formula
# makes on purpose: the logistic starts at s = eps, not 0 (and ends at 1 - eps), so at t*_end
# and at the re-arm alpha, alpha_dot, alpha_ddot jump by J = |f(t+) - f(t-)| of order
# eps |alpha_p - alpha_target| / L^n (DESIGN §2; control/controller.hpp), computed from the
# two one-sided closed forms; and 1e-12 for the file's rounding (alpha in degrees: 1e-16 rel).
# A real discontinuity, e.g. the paper's "+k" (alpha jumps by (1 - 2 eps) |alpha_p - target|
# at t*_end, ~0.2 rad) or a target signed differently in the blend and the resumption, is
# orders of magnitude above the bound (0.0072 x ~0.5 rad per c/U for alpha).
def one_sided_jump(x, j):
    # The documented jump at junction x: the right limit minus the left limit.
    h = 1e-9
    lo, hi = commanded([x - h]), commanded([x + h])
    # Remove the smooth change over 2h (|f'| * 2h, < 1e-8 here).
    return abs(hi[j][0] - lo[j][0]) - 2 * h * max(abs(lo[j + 1][0]), abs(hi[j + 1][0]))

junctions = [("t*_1", t1), ("t*_end_1", te1), ("re-arm_1", tr1), ("t*_2", t2), ("t*_end_2", te2)]
series = (("alpha", alpha), ("alpha_dot", alpha_dot), ("alpha_ddot", alpha_ddot))
for label, x in junctions:
    jx = int(np.searchsorted(t, x))  # first sample at or past the junction
    for j in (jx - 1, jx):  # the pair reaching the junction and the pair leaving it
        grid = np.linspace(t[j], t[j + 1], 2001)
        c = commanded(grid)
        for d, (name, fv) in enumerate(series):
            jump = abs(fv[j + 1] - fv[j])
            # The eps-jump only where the pair holds the junction (t* falls on a sample; t*_end
            # and the re-arm fall between two).
            holds = t[j] <= x <= t[j + 1] and label.startswith(("t*_end", "re-arm"))
            J = max(0.0, one_sided_jump(x, d)) if holds else 0.0
            bound = (t[j + 1] - t[j]) * np.max(np.abs(c[d + 1])) * (1 + 1e-3) + J + 1e-12
            assert jump <= bound, (label, name, t[j], jump, bound)
            print(f"  {label:9s} {name:10s} [{t[j]:.4f}, {t[j + 1]:.4f}]: jump {jump:.3e} <= bound {bound:.3e}"
                  + (f" (of which eps-jump {J:.1e})" if J > 0 else ""))

# ---- snapshots, surface, sidecar ----------------------------------------------------------------
snaps = f["snapshots"]
assert len(snaps) >= 3, list(snaps)  # each trigger and the end
snap_t = []
for name in snaps:
    g = snaps[name]
    assert "t" in g.attrs and "alpha" in g.attrs, name
    levels = [k for k in g if k.startswith("level_")]
    assert levels and "level_0" in g, name
    for lv in levels:
        L_ = g[lv]
        for fld in ("rho", "ux", "uy", "vorticity", "mask"):
            assert fld in L_ and L_[fld].shape == L_["rho"].shape and L_[fld].ndim == 2, (name, lv, fld)
        assert "origin" in L_.attrs and "spacing" in L_.attrs and float(L_.attrs["spacing"]) > 0, (name, lv)
    snap_t.append(float(g.attrs["t"]))
    # The snapshot's alpha is the commanded alpha at its time (1e-9 deg: the same double).
    k = int(np.argmin(np.abs(t - g.attrs["t"])))
    assert t[k] == g.attrs["t"] and abs(g.attrs["alpha"] - ts["alpha"][k]) < 1e-9, (name, g.attrs["alpha"])
for x in (t1, t2, t[-1]):  # a snapshot at every firing and at the end (docs/running.md)
    assert x in snap_t, (x, snap_t)
surf = f["surface"]
assert sorted(surf) == sorted(snaps)
for name in surf:
    s = surf[name]
    m = s["s"].shape
    for fld in ("s", "xi", "x", "y", "cp", "cf", "omega_w", "dpds"):
        assert fld in s and s[fld].shape == m and np.all(np.isfinite(s[fld][:])), (name, fld)
    assert s.attrs["t"] == snaps[name].attrs["t"]
xmf = open(sys.argv[1][:-3] + ".xmf").read()
for name in snaps:
    assert f"b.h5:/snapshots/{name}/level_0/vorticity" in xmf, name
assert xmf.count("<Time Value=") >= len(snaps)
print("run file ok:", n, "samples,", len(snaps), "snapshots")
PY
# The post-processing that reads case_b files: the study's figures and summary (the run as
# its own baseline and as the BEF run, as main_job.sh --case b calls it), a vorticity field,
# and the sensor-smoothness table.
"$py" "$post/plot_study.py" --baseline "$dir/b.h5" --run bef="$dir/b.h5" --out-prefix "$dir/fig" >/dev/null
for f in kinematics sensors loads; do [ -s "$dir/fig_$f.png" ]; done
grep -q '| bef |' "$dir/fig_summary.md"
ls "$dir"/fig_vorticity_bef_*.png >/dev/null
"$py" "$post/plot_vorticity.py" "$dir/b.h5" --snapshot 000001 --out "$dir/w.png" >/dev/null
[ -s "$dir/w.png" ]
"$py" "$post/plot_sensor_smoothness.py" --run b="$dir/b.h5" --out "$dir/smooth.png" --windows 0.5,2,4 >/dev/null
[ -s "$dir/smooth.png" ]
echo "1 passed, 0 failed"
