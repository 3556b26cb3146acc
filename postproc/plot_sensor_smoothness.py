#!/usr/bin/python3
"""Raw LESP and |BEF| of pitching runs, and how smooth they are between output samples.

For each run file (label=FILE), prints per window of 2 c/U the largest change between
successive samples relative to the value, and the largest second difference
|x[k+1] - 2 x[k] + x[k-1]| / x[k] (a jump shows in it whole, a smooth change hardly), and
draws the raw sensors of every run over two time windows into OUT.png. Made for comparing
`case_a --wall-fade 0.5` (the default) with `--wall-fade 0` at `--sample-every 0.0072`
(every coarse step at the default preset).

Usage:
    plot_sensor_smoothness.py --run fade=A.h5 --run nofade=B.h5 --out docs/case_a_sensors_fading.png

Exit status 2 on a missing or malformed file. Needs Debian's python3-h5py, python3-numpy
and python3-matplotlib, hence /usr/bin/python3.
"""
import argparse
import os
import sys

os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")  # read runs still being written

import numpy as np


def fail(message):
    print(f"plot_sensor_smoothness.py: {message}", file=sys.stderr)
    sys.exit(2)


def read(label, path):
    import h5py
    try:
        with h5py.File(path, "r") as f:
            ts = f["timeseries"]
            return {k: ts[k][:] for k in ("t", "lesp", "bef")}
    except (OSError, KeyError) as e:
        fail(f"{label}={path}: not a pitching run file ({e})")


def smoothness(t, x, t0, width=2.0):
    w = (t >= t0) & (t <= t0 + width)
    x = np.abs(x[w])
    if x.size < 3:
        return float("nan"), float("nan")
    step = np.abs(np.diff(x)) / x[:-1]
    kink = np.abs(x[2:] - 2 * x[1:-1] + x[:-2]) / x[1:-1]
    return step.max(), kink.max()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--run", action="append", required=True, metavar="LABEL=FILE")
    ap.add_argument("--out", required=True, help="figure (PNG)")
    ap.add_argument("--windows", default="0.5,2,4,6", help="window starts (c/U), comma-separated")
    a = ap.parse_args()
    runs = []
    for r in a.run:
        if "=" not in r:
            fail(f"--run must be LABEL=FILE, got '{r}'")
        label, path = r.split("=", 1)
        runs.append((label, read(label, path)))
    try:
        starts = [float(v) for v in a.windows.split(",")]
    except ValueError:
        fail(f"--windows must be numbers, got '{a.windows}'")
    print("| run | sensor | " + " | ".join(f"t in [{s:g}, {s + 2:g}]: step / 2nd diff" for s in starts) + " |")
    print("|---|---|" + "---|" * len(starts))
    for label, d in runs:
        for k in ("lesp", "bef"):
            cells = [smoothness(d["t"], d[k], s) for s in starts]
            print(f"| {label} | {k} | " + " | ".join(f"{100 * j:.2f}% / {100 * q:.2f}%" for j, q in cells) + " |")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(2, 2, figsize=(12, 6.5), sharex="col")
    for col, (lo, hi) in enumerate(((1.0, 3.0), (4.0, 6.0))):
        for label, d in runs:
            w = (d["t"] > lo) & (d["t"] < hi)
            ax[0, col].plot(d["t"][w], d["lesp"][w], ".-", ms=2, lw=0.6, label=label)
            ax[1, col].plot(d["t"][w], np.abs(d["bef"][w]), ".-", ms=2, lw=0.6, label=label)
        ax[0, col].set_ylabel("LESP (raw)")
        ax[1, col].set_ylabel("|BEF| (raw)")
        ax[1, col].set_xlabel("t (c/U)")
    ax[0, 0].legend()
    fig.suptitle("Raw sensors at every output sample")
    fig.tight_layout()
    fig.savefig(a.out, dpi=90)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
