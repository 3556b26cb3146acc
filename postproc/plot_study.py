#!/usr/bin/python3
"""The study's figures and summary from the run files of one case (DESIGN.md §6).

Given the baseline run and the controlled runs of Case A (or B), draws
  <prefix>_kinematics.png  alpha, alpha_dot, alpha_ddot vs t, every run, trigger lines;
  <prefix>_sensors.png     LESP and |BEF| of the baseline over their maxima (raw, and
                           the filtered signals the trackers see), with each run's trigger;
  <prefix>_loads.png       cl, cd, cm vs t for every run;
  <prefix>_vorticity_<run>_<NN>.png  vorticity contours with streamlines near the airfoil
                           for each snapshot of each run (the finest level, solid masked);
and writes <prefix>_summary.md: trigger time and angle, peak |cl| and |cm| and their
change against the baseline, next to the paper's values.

Usage:
    plot_study.py --baseline A.h5 --run bef=B.h5 --run lesp=C.h5 --out-prefix results/case_a
                  [--paper "bef=4.5,lesp=5.0"] [--paper-end "bef=8.5"] [--no-fields]

Exit status 2 on a missing or malformed file. Needs Debian's python3-h5py, python3-numpy
and python3-matplotlib, hence /usr/bin/python3.
"""

import argparse
import math
import sys

import matplotlib

matplotlib.use("Agg")  # headless

import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

NEEDED = ("t", "alpha", "alpha_dot", "alpha_ddot", "cl", "cd", "cm", "lesp", "bef", "control_state")


def die(message):
    print(f"plot_study.py: error: {message}", file=sys.stderr)
    sys.exit(2)


def load(label, path):
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        die(f"{path}: {e}")
    if "timeseries" not in f:
        die(f"{path}: no /timeseries")
    ts = f["timeseries"]
    missing = [k for k in NEEDED if k not in ts]
    if missing:
        die(f"{path}: /timeseries lacks {', '.join(missing)}")
    run = {k: ts[k][:] for k in ts}
    ev = f["events"].attrs if "events" in f else {}
    run["label"] = label
    run["file"] = f
    run["t_trigger"] = float(ev.get("t_trigger", math.nan))
    run["alpha_trigger"] = float(ev.get("alpha_trigger", math.nan))
    run["t_end_control"] = float(ev.get("t_end_control", math.nan))
    return run


def trigger_lines(ax, runs, colors):
    for r in runs:
        if not math.isnan(r["t_trigger"]):
            ax.axvline(r["t_trigger"], color=colors[r["label"]], ls="--", lw=0.8)


def figure_kinematics(runs, colors, out):
    fig, axes = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
    for key, ax, unit in zip(("alpha", "alpha_dot", "alpha_ddot"), axes, ("deg", "rad per c/U", "rad per (c/U)^2")):
        for r in runs:
            ax.plot(r["t"], r[key], color=colors[r["label"]], lw=1.2, label=r["label"])
        trigger_lines(ax, runs, colors)
        ax.set_ylabel(f"{key} [{unit}]")
        ax.grid(alpha=0.3)
    axes[0].legend()
    axes[-1].set_xlabel("t [c/U]")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def figure_sensors(base, runs, colors, out):
    fig, axes = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True)
    for ax, key in zip(axes, ("lesp", "bef")):
        raw = np.abs(base[key])
        ax.plot(base["t"], raw / np.nanmax(raw), color="0.6", lw=0.6, label=f"baseline {key} (raw)")
        if key + "_filtered" in base:
            filt = np.abs(base[key + "_filtered"])
            ax.plot(base["t"], filt / np.nanmax(filt), color="k", lw=1.3, label=f"baseline {key} (filtered)")
        trigger_lines(ax, runs, colors)
        ax.set_ylabel(("LESP" if key == "lesp" else "|BEF|") + " / max")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[-1].set_xlabel("t [c/U]")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def figure_loads(runs, colors, out):
    fig, axes = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
    for key, ax in zip(("cl", "cd", "cm"), axes):
        for r in runs:
            ax.plot(r["t"], r[key], color=colors[r["label"]], lw=1.0, label=r["label"])
        trigger_lines(ax, runs, colors)
        ax.set_ylabel(key)
        ax.grid(alpha=0.3)
    axes[0].legend()
    axes[-1].set_xlabel("t [c/U]")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def figure_fields(run, prefix):
    """Vorticity of the finest level with streamlines, one PNG per snapshot."""
    f = run["file"]
    if "snapshots" not in f:
        return []
    written = []
    for name in sorted(f["snapshots"]):
        g = f["snapshots"][name]
        if "level_0" not in g:
            continue
        lv = g["level_0"]
        w = np.array(lv["vorticity"], dtype=float)
        ux, uy = np.array(lv["ux"], dtype=float), np.array(lv["uy"], dtype=float)
        mask = np.array(lv["mask"], dtype=float) if "mask" in lv else np.ones_like(w)
        ny, nx = w.shape
        h = float(lv.attrs["spacing"])
        ox, oy = (float(v) for v in lv.attrs["origin"])
        x, y = ox + h * np.arange(nx), oy + h * np.arange(ny)
        solid = mask < 0.5
        w[solid] = np.nan
        ux[solid], uy[solid] = 0.0, 0.0
        lim = np.nanpercentile(np.abs(w), 99) or 1.0
        fig, ax = plt.subplots(figsize=(7, 7 * ny / nx + 0.6))
        ax.contourf(x, y, np.clip(w, -lim, lim), levels=np.linspace(-lim, lim, 41), cmap="RdBu_r", extend="both")
        ax.streamplot(x, y, ux, uy, color="k", linewidth=0.4, density=1.2, arrowsize=0.5)
        ax.contourf(x, y, solid.astype(float), levels=[0.5, 1.5], colors=["0.3"])
        ax.set_aspect("equal")
        ax.set_xlabel("x / c (from the pivot)")
        ax.set_ylabel("y / c")
        ax.set_title(f"{run['label']}: t = {g.attrs['t']:.3f}, alpha = {g.attrs.get('alpha', math.nan):.2f} deg")
        fig.tight_layout()
        out = f"{prefix}_vorticity_{run['label']}_{name}.png"
        fig.savefig(out, dpi=110)
        plt.close(fig)
        written.append(out)
    return written


def summary(base, runs, paper, paper_end, out):
    cl0, cm0 = np.nanmax(np.abs(base["cl"])), np.nanmax(np.abs(base["cm"]))
    lines = ["| run | t* | alpha at t* [deg] | t*_end | peak \\|cl\\| | change | peak \\|cm\\| | change | paper t* | paper t*_end |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in runs:
        cl, cm = np.nanmax(np.abs(r["cl"])), np.nanmax(np.abs(r["cm"]))
        ts = "—" if math.isnan(r["t_trigger"]) else f"{r['t_trigger']:.3f}"
        at = "—" if math.isnan(r["alpha_trigger"]) else f"{r['alpha_trigger']:.2f}"
        te = "—" if math.isnan(r["t_end_control"]) else f"{r['t_end_control']:.3f}"
        dcl = "—" if r is base else f"{100 * (cl / cl0 - 1):+.0f}%"
        dcm = "—" if r is base else f"{100 * (cm / cm0 - 1):+.0f}%"
        lines.append(f"| {r['label']} | {ts} | {at} | {te} | {cl:.3f} | {dcl} | {cm:.3f} | {dcm} | "
                     f"{paper.get(r['label'], '—')} | {paper_end.get(r['label'], '—')} |")
    # Peaks of the baseline's (filtered) sensors, whose order the paper reports.
    notes = []
    for key in ("lesp", "bef"):
        sig = base.get(key + "_filtered", base[key])
        k = int(np.nanargmax(np.abs(sig)))
        notes.append(f"baseline {key} peaks at t = {base['t'][k]:.3f} (alpha = {base['alpha'][k]:.2f} deg)")
    text = "\n".join(lines) + "\n\n" + "; ".join(notes) + ".\n"
    with open(out, "w") as fh:
        fh.write(text)
    return text


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--baseline", required=True, help="the run without control")
    ap.add_argument("--run", action="append", default=[], help="LABEL=FILE of a controlled run (repeatable)")
    ap.add_argument("--out-prefix", required=True, help="path prefix of the outputs")
    ap.add_argument("--paper", default="", help="LABEL=VALUE pairs of the paper's trigger times, comma-separated")
    ap.add_argument("--paper-end", default="", help="LABEL=VALUE pairs of the paper's t*_end, comma-separated")
    ap.add_argument("--no-fields", action="store_true", help="skip the vorticity figures")
    a = ap.parse_args()
    base = load("baseline", a.baseline)
    runs = [base]
    for spec in a.run:
        if "=" not in spec:
            die(f"--run expects LABEL=FILE, got '{spec}'")
        label, path = spec.split("=", 1)
        runs.append(load(label, path))
    paper = dict(kv.split("=", 1) for kv in a.paper.split(",") if "=" in kv)
    paper_end = dict(kv.split("=", 1) for kv in a.paper_end.split(",") if "=" in kv)
    palette = ["k", "tab:red", "tab:blue", "tab:green", "tab:purple"]
    colors = {r["label"]: palette[i % len(palette)] for i, r in enumerate(runs)}
    p = a.out_prefix
    figure_kinematics(runs, colors, p + "_kinematics.png")
    figure_sensors(base, runs, colors, p + "_sensors.png")
    figure_loads(runs, colors, p + "_loads.png")
    fields = [] if a.no_fields else sum((figure_fields(r, p) for r in runs), [])
    text = summary(base, runs, paper, paper_end, p + "_summary.md")
    print(text)
    print(f"wrote {p}_kinematics.png, {p}_sensors.png, {p}_loads.png, {p}_summary.md and {len(fields)} field figures")


if __name__ == "__main__":
    try:
        main()
    except (KeyError, ValueError, IndexError) as e:
        # A file with the right groups but a missing attribute or an all-NaN series.
        die(f"malformed run file: {type(e).__name__}: {e}")
