#!/usr/bin/python3
"""The headline results table of Case A (or B): our runs beside the paper's values.

Reads the baseline and the two controlled run files of one case (DESIGN.md §6 layout) and
writes a Markdown block: what was run (code version, resolution, collision operator, from
the files' own attributes), then one row per quantity (trigger time t*, alpha at t*, peak
|cl| and |cm| with their change against the baseline, the order of the baseline's sensor
peaks) with the paper's value and where in the paper it stands, or that the paper gives
no number. The paper's values are written below (PAPER) with their places in
/work/shared/seed/000_228aed1f4e10a1a9.txt (Sudharsan & Sharma).

With --splice FILE the block replaces what stands between the markers
    <!-- results_table.py case_a begin -->  and  <!-- results_table.py case_a end -->
in FILE (README.md, docs/results.md), so the tables there are this script's output, not
retyped. --figure PNG also draws the study figure of the README: the vorticity of the BEF
run at its trigger beside the baseline's sensors and the three runs' cl and cm.

Usage:
    results_table.py --baseline A_none.h5 --bef A_bef.h5 --lesp A_lesp.h5 [--case a]
                     [--out table.md] [--splice README.md --splice docs/results.md]
                     [--figure docs/case_a_study.png] [--command "bash scripts/main_job.sh ..."]

Exit status 2 on a missing or malformed file or a FILE without the markers. Needs Debian's
python3-h5py, python3-numpy and python3-matplotlib, hence /usr/bin/python3.
"""

import argparse
import math
import os
import sys

import numpy as np

try:
    import h5py
except ImportError:  # the python3 first on PATH on these machines lacks Debian's packages
    print("results_table.py: error: needs h5py (run with /usr/bin/python3)", file=sys.stderr)
    sys.exit(2)

PAPER_FILE = "seed/000_228aed1f4e10a1a9.txt"  # in ../shared/; LaTeX of the paper

# The paper's statements, quoted with their place (section and figure numbers counted in
# the LaTeX: §3.1 is "Case A: Constant-rate, pitch-up motion", §3.2 "Case B"; figures in
# order: 4 Case A baseline flow fields, 5 LESP/|BEF| of the baseline, 6 alpha of the three
# runs, 7 flow fields at the triggers, 8 Case A loads, 9-11 the same for Case B).
PAPER = {
    "a": {
        "t_bef": ("≈ 4.5", "§3.1, Fig. 7 captions (t*_\\|BEF\\| ∼ 4.5, t*_LESP ∼ 5.0)"),
        "t_lesp": ("≈ 5.0", ""),
        "order": ("\\|BEF\\| peaks before LESP (no times given)",
                  "§3.1, Fig. 5 and text: \"the \\|BEF\\| peak occurs earlier than the LESP peak\""),
        "loads": ("no number: \"large unsteady loads associated with dynamic stall are averted "
                  "in both control cases\"", "§3.1, Fig. 8 (curves only)"),
    },
    "b": {
        "t_bef": ("≈ 5", "§3.2: \"triggered around t* (∼ 5 for σ_\\|BEF\\|)\""),
        "t_lesp": ("later than BEF (no number)", "§3.2: \"the σ_\\|BEF\\| criterion triggering earlier than σ_LESP\""),
        "t_end": ("≈ 8.5 (BEF)", "§3.2: \"beginning at t*_end ∼ 8.5\""),
        "order": ("\\|BEF\\| before LESP (no times given)", "§3.2, Fig. 11 text"),
        "loads": ("no number: \"the rapid increase in the aerodynamic coefficients ... is arrested\"",
                  "§3.2, Fig. 11 (curves only)"),
    },
}


def die(message):
    print(f"results_table.py: error: {message}", file=sys.stderr)
    sys.exit(2)


def text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def load(path):
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        die(f"{path}: {e}")
    with f:
        if "timeseries" not in f:
            die(f"{path}: no /timeseries")
        ts = f["timeseries"]
        need = ("t", "alpha", "cl", "cm", "lesp", "bef")
        missing = [k for k in need if k not in ts]
        if missing:
            die(f"{path}: /timeseries lacks {', '.join(missing)}")
        run = {k: ts[k][:] for k in ts}
        ev = dict(f["events"].attrs) if "events" in f else {}
        run["attrs"] = {k: text(v) for k, v in f.attrs.items()}
        run["diverged"] = "divergence" in f
    run["t_trigger"] = float(ev.get("t_trigger", math.nan))
    run["alpha_trigger"] = float(ev.get("alpha_trigger", math.nan))
    run["t_end_control"] = float(ev.get("t_end_control", math.nan))
    run["count"] = int(ev.get("count", 0)) if not math.isnan(run["t_trigger"]) else 0
    run["path"] = path
    return run


def case_a_alpha(t):
    """alpha of Case A's prescribed motion (DESIGN §1): alpha0 + rate t_r ln cosh(t/t_r), degrees."""
    return 4.0 + math.degrees(0.05 * 0.5 * math.log(math.cosh(t / 0.5)))


def peak(run, key):
    return float(np.nanmax(np.abs(run[key])))


def sensor_peak(run, key):
    sig = run.get(key + "_filtered", run[key])
    k = int(np.nanargmax(np.abs(sig)))
    return float(run["t"][k]), float(run["alpha"][k])


def fmt_t(x):
    return "—" if math.isnan(x) else f"{x:.3f}"


def fmt_deg(x):
    return "—" if math.isnan(x) else f"{x:.2f}°"


def block(case, base, bef, lesp, command):
    paper = PAPER[case]
    a = base["attrs"]
    lines = []
    lines.append(f"Case {case.upper()}, `{a.get('preset', '?')}` preset: {a.get('cells_per_chord_used', '?')} cells per "
                 f"chord on the airfoil, {a.get('finest_cells_per_chord', '?')} at the leading edge "
                 f"({a.get('nose_levels_used', '?')} nose levels, {a.get('levels_used', '?')} levels), "
                 f"{a.get('collision', '?')}, {a.get('real', '?')}, Re {float(a.get('re', 'nan')):.0f}, "
                 f"M {a.get('ma', '?')}; code {a.get('code_version', '?')}. Ours: t* and α at t* from `/events`, "
                 f"peaks over the whole run (t ≤ {float(a.get('t-end', 'nan')):g}). Paper: SU2 uRANS (SST), "
                 f"598 × 180 O-mesh.")
    lines.append("")
    lines.append("| quantity | baseline | BEF control | LESP control | paper | where in the paper |")
    lines.append("| --- | --- | --- | --- | --- | --- |")
    lines.append(f"| trigger time t* [c/U] | — | {fmt_t(bef['t_trigger'])} | {fmt_t(lesp['t_trigger'])} | "
                 f"BEF {paper['t_bef'][0]}, LESP {paper['t_lesp'][0]} | "
                 f"{'; '.join(s for s in (paper['t_bef'][1], paper['t_lesp'][1]) if s)} |")
    if case == "a":
        derived = (f"not stated (the prescribed motion gives {case_a_alpha(4.5):.1f}° at t = 4.5, "
                   f"{case_a_alpha(5.0):.1f}° at 5.0)")
        where = "— (DSV coalesces near α = 17.5°: §3.1, Fig. 4)"
    else:
        derived, where = "not stated", "—"
    lines.append(f"| α at t* | — | {fmt_deg(bef['alpha_trigger'])} | {fmt_deg(lesp['alpha_trigger'])} | {derived} | {where} |")
    if case == "b":
        lines.append(f"| t*_end [c/U] | — | {fmt_t(bef['t_end_control'])} | {fmt_t(lesp['t_end_control'])} | "
                     f"{paper['t_end'][0]} | {paper['t_end'][1]} |")
    for n, key in enumerate(("cl", "cm")):
        p0 = peak(base, key)
        cells = [f"{p0:.3f}"]
        for r in (bef, lesp):
            p = peak(r, key)
            cells.append(f"{p:.3f} ({100 * (p / p0 - 1):+.0f}%)".replace("-", "−"))
        said = paper["loads"] if n == 0 else ("no number (as for cl)", paper["loads"][1])
        lines.append(f"| peak \\|{key}\\| (change vs baseline) | {' | '.join(cells)} | {said[0]} | {said[1]} |")
    tb, ab = sensor_peak(base, "bef")
    tl, al = sensor_peak(base, "lesp")
    lines.append(f"| baseline sensor peaks (filtered) | \\|BEF\\| t = {tb:.3f} ({ab:.1f}°), LESP t = {tl:.3f} ({al:.1f}°) "
                 f"| | | {paper['order'][0]} | {paper['order'][1]} |")
    notes = []
    for name, r in (("baseline", base), ("BEF", bef), ("LESP", lesp)):
        if r["diverged"]:
            notes.append(f"the {name} run diverged (its file has /divergence); its peaks are up to then")
        if r is not base and r["count"] > 1:
            notes.append(f"the {name} run fired {r['count']} times; t* is the first")
    if notes:
        lines.append("")
        lines.append("Note: " + "; ".join(notes) + ".")
    lines.append("")
    lines.append(f"Generated by `{command}` from `{os.path.basename(base['path'])}`, `{os.path.basename(bef['path'])}`, "
                 f"`{os.path.basename(lesp['path'])}` in RESULTS, the main job's output (`bash scripts/main_job.sh build RESULTS`); one realization: see "
                 f"[docs/results.md](docs/results.md) for the spread between realizations.")
    return "\n".join(lines) + "\n"


def splice(path, case, body):
    begin, end = f"<!-- results_table.py case_{case} begin -->", f"<!-- results_table.py case_{case} end -->"
    try:
        with open(path) as fh:
            old = fh.read()
    except OSError as e:
        die(f"--splice {path}: {e}")
    i, j = old.find(begin), old.find(end)
    if i < 0 or j < i:
        die(f"--splice {path}: no '{begin}' ... '{end}' markers")
    # Links are written relative to the repository root; inside docs/ they are relative to docs/.
    if os.path.basename(os.path.dirname(os.path.abspath(path))) == "docs":
        body = body.replace("](docs/", "](")
    new = old[:i + len(begin)] + "\n" + body + old[j:]
    with open(path, "w") as fh:
        fh.write(new)


def figure(base, bef, lesp, bef_path, out):
    """The README's figure: the BEF run's vorticity at its trigger beside the sensors and loads."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import animate  # the same field drawing as the animations

    with h5py.File(bef_path, "r") as f:
        snaps = f.get("snapshots", {})
        names = [n for n in snaps if animate.levels_of(snaps[n])]
        if not names:
            die(f"--figure: {bef_path} holds no field snapshots")
        tt = bef["t_trigger"]
        name = min(names, key=lambda n: abs(float(snaps[n].attrs["t"]) - tt) if not math.isnan(tt) else 0.0)
        g = snaps[name]
        levels = animate.levels_of(g)
        k = animate.airfoil_level(levels)
        layers = [(animate.field(lv), animate.extent(lv)) for _, lv in reversed(levels[:k + 1])]
        t_snap, a_snap = float(g.attrs["t"]), float(g.attrs.get("alpha", math.nan))
    w_air = layers[0][0][0]
    vmax = float(np.nanpercentile(np.abs(w_air), 99)) if np.isfinite(w_air).any() else 1.0
    cmap = plt.get_cmap("RdBu_r").copy()
    cmap.set_bad((0, 0, 0, 0))
    fig = plt.figure(figsize=(11, 4.8))
    ax_f = fig.add_axes([0.06, 0.12, 0.48, 0.78])
    for (w, overlay), e in layers:
        im = ax_f.imshow(w, origin="lower", extent=e, cmap=cmap, vmin=-vmax, vmax=vmax, interpolation="nearest")
        solid = overlay[..., 3] > 0
        if solid.any():  # the grey of the solid cells, cropped to them (a transparent edge resamples to a line)
            rows, cols = np.where(solid.any(axis=1))[0], np.where(solid.any(axis=0))[0]
            r0, r1, c0, c1 = rows[0], rows[-1] + 1, cols[0], cols[-1] + 1
            hx, hy = (e[1] - e[0]) / solid.shape[1], (e[3] - e[2]) / solid.shape[0]
            ax_f.imshow(overlay[r0:r1, c0:c1], origin="lower", interpolation="nearest",
                        extent=(e[0] + c0 * hx, e[0] + c1 * hx, e[2] + r0 * hy, e[2] + r1 * hy))
    e0 = layers[0][1]  # the airfoil's level
    ax_f.set_xlim(max(-0.45, e0[0]), min(0.95, e0[1]))
    ax_f.set_ylim(max(-0.42, e0[2]), min(0.38, e0[3]))
    ax_f.set_aspect("equal")
    fig.colorbar(im, ax=ax_f, shrink=0.7, label="vorticity [U/c]")
    ax_f.set_xlabel("x / c (from the pivot)")
    ax_f.set_ylabel("y / c")
    ax_f.set_title(f"BEF control at its trigger: t = {t_snap:.2f}, α = {a_snap:.1f}°, vorticity", fontsize=10)
    colors = {"baseline": "k", "BEF": "tab:red", "LESP": "tab:blue"}
    runs = (("baseline", base), ("BEF", bef), ("LESP", lesp))
    ax_s = fig.add_axes([0.62, 0.56, 0.36, 0.36])
    for key, ls, label in (("lesp", "-", "LESP"), ("bef", "--", "|BEF|")):
        sig = np.abs(base.get(key + "_filtered", base[key]))
        ax_s.plot(base["t"], sig / np.nanmax(sig), color="k", ls=ls, lw=1.1, label=f"baseline {label} / max")
    ax_c = fig.add_axes([0.62, 0.12, 0.36, 0.36], sharex=ax_s)
    for name, r in runs:
        ax_c.plot(r["t"], r["cl"], color=colors[name], lw=1.0, label=f"cl {name}")
        ax_c.plot(r["t"], r["cm"], color=colors[name], lw=0.8, ls=":")
    for ax in (ax_s, ax_c):
        for name, r in runs[1:]:
            if not math.isnan(r["t_trigger"]):
                ax.axvline(r["t_trigger"], color=colors[name], ls="--", lw=0.8)
        ax.grid(alpha=0.3)
    ax_s.set_ylim(0, 1.05)
    ax_s.legend(fontsize=7, loc="upper left")
    ax_s.set_title("sensors (filtered); dashed: triggers of BEF (red), LESP (blue)", fontsize=9)
    ax_c.set_ylabel("cl (solid), cm (dotted)")
    ax_c.set_xlabel("t [c/U]")
    ax_c.legend(fontsize=7, loc="upper left")
    plt.setp(ax_s.get_xticklabels(), visible=False)
    try:
        fig.savefig(out, dpi=100)
    except OSError as e:
        die(f"--figure: cannot write '{out}': {e}")
    plt.close(fig)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--baseline", required=True, help="run file without control")
    ap.add_argument("--bef", required=True, help="run file with BEF control")
    ap.add_argument("--lesp", required=True, help="run file with LESP control")
    ap.add_argument("--case", choices=("a", "b"), default="a")
    ap.add_argument("--out", help="write the block to this file too")
    ap.add_argument("--splice", action="append", default=[], help="replace the marked block in FILE (repeatable)")
    ap.add_argument("--figure", help="draw the study figure to this PNG")
    ap.add_argument("--command", help="the command line to record as the block's source (default: this one)")
    a = ap.parse_args()
    base, bef, lesp = load(a.baseline), load(a.bef), load(a.lesp)
    if a.command:
        command = a.command
    else:  # the run files' folder written as RESULTS (the main job's output folder)
        runs_dir = os.path.dirname(a.baseline)
        argv = [arg.replace(runs_dir + "/", "RESULTS/") if runs_dir else arg for arg in sys.argv[1:]]
        command = "/usr/bin/python3 postproc/results_table.py " + " ".join(argv)
    body = block(a.case, base, bef, lesp, command)
    if a.out:
        try:
            with open(a.out, "w") as fh:
                fh.write(body)
        except OSError as e:
            die(f"--out: {e}")
    for path in a.splice:
        splice(path, a.case, body)
    if a.figure:
        figure(base, bef, lesp, a.bef, a.figure)
    print(body, end="")


if __name__ == "__main__":
    try:
        main()
    except (KeyError, ValueError, IndexError) as e:
        die(f"malformed run file: {type(e).__name__}: {e}")
