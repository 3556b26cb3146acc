#!/usr/bin/python3
"""The config file of a run, from its run file: every option the run was started with, as
the binary's --write-config writes it (the run file's root attribute config_toml), so that
`BINARY --config RUN.toml` repeats the run from the HDF5 file alone.

Usage:
    run_config.py RUN.h5 [--out RUN.toml] [--as-given]

Without --out the file goes to standard output. `restart` and `stop-at` are emptied (a run
file of a restarted or stopped run repeats as one whole run from t = 0); --as-given keeps
them as the last invocation gave them. Exit status 2 if the file cannot be read, was
written before config files existed (no config_toml), or holds options a config file
cannot (the binary said so in config_toml: "# not a config file: ...").
"""

import argparse
import re
import sys

import h5py


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("run", help="the run file (HDF5)")
    p.add_argument("--out", help="write the config here instead of standard output")
    p.add_argument("--as-given", action="store_true", help="keep restart and stop-at as the last invocation gave them")
    a = p.parse_args(argv)
    try:
        with h5py.File(a.run, "r") as f:
            text = f.attrs.get("config_toml")
            case = f.attrs.get("case", "?")
    except OSError as e:
        print(f"run_config.py: {a.run}: {e}", file=sys.stderr)
        return 2
    if text is None:
        print(f"run_config.py: {a.run}: no config_toml attribute (a run file older than config files)",
              file=sys.stderr)
        return 2
    text = text.decode() if isinstance(text, bytes) else str(text)
    if text.startswith("# not a config file: "):
        print(f"run_config.py: {a.run}: {text[2:].strip()}", file=sys.stderr)
        return 2
    if not a.as_given:
        text = re.sub(r'(?m)^restart = ".*"$', 'restart = ""', text)
        text = re.sub(r"(?m)^stop-at = .*$", "stop-at = 0", text)
    if a.out:
        try:
            with open(a.out, "w") as f:
                f.write(text)
        except OSError as e:
            print(f"run_config.py: --out: {e}", file=sys.stderr)
            return 2
        print(f"{a.out}: the options of {case} run {a.run}")
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
