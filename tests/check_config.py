#!/usr/bin/python3
"""Config files repeat runs (issue 16): for every case binary, on the fuzz's cheap base
command line (tests/fuzz_flags.py BASES):

1. `BINARY BASE --write-config run.toml` exits 0, writes the file and nothing else (no run);
2. its keys are the binary's flags of --help (less --config, --write-config), and each
   value equals the attribute of that name in the run file of `BINARY BASE` (the run
   file's attributes hold the same set);
3. `BINARY --config run.toml --out other.h5` writes a run file whose every dataset is
   bitwise that of `BINARY BASE` and whose every attribute is the same but --out's and the
   checkpoint's path, which follows --out;
4. postproc/run_config.py of the run file gives that config file back;
5. a flag beside --config wins over the file's value (--sample-every halved).

usage: check_config.py CASES_BUILD_DIR [BINARY...]
"""

import os
import re
import subprocess
import sys
import tempfile

import h5py

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fuzz_flags import BASES  # noqa: E402  (the cheap base command lines)

ENV = dict(os.environ, OMP_NUM_THREADS="1")
RUN_CONFIG = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "postproc", "run_config.py")
PATHS = {"out", "checkpoint"}  # differ between the two runs by construction


def run(cmd, cwd):
    p = subprocess.run(cmd, cwd=cwd, env=ENV, capture_output=True, text=True, timeout=120)
    if p.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)}: exit {p.returncode}: {p.stderr.strip()}")


def datasets(path):
    out = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda name, obj: out.__setitem__(name, obj[()]) if isinstance(obj, h5py.Dataset) else None)
    return out


def attributes(path):
    with h5py.File(path, "r") as f:
        return {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}


def same_value(text, attr):
    """The config's text of a value against the run file's attribute (numbers as numbers)."""
    if text.startswith('"'):
        return str(attr) == text[1:-1]
    if isinstance(attr, str):
        return attr == text
    return float(text) == float(attr)


def check(binary, problems):
    prog = os.path.basename(binary)
    base = BASES[prog][0]
    flags = set(re.findall(r"(?m)^  --([a-z0-9-]+)", subprocess.run([binary, "--help"], capture_output=True,
                                                                    text=True).stdout))
    with tempfile.TemporaryDirectory(prefix=f"config_{prog}_") as d:
        def fail(msg):
            problems.append(f"{prog}: {msg}")

        run([binary] + base + ["--write-config", "run.toml"], d)
        if sorted(os.listdir(d)) != ["run.toml"]:
            return fail(f"--write-config wrote {sorted(os.listdir(d))}, only run.toml expected (nothing run)")
        with open(os.path.join(d, "run.toml")) as f:
            config = dict(re.findall(r"(?m)^([a-z0-9-]+) = (.*)$", f.read()))
        if set(config) != flags - {"config", "write-config", "help"}:
            fail(f"config keys against --help's flags differ by {sorted(set(config) ^ (flags - {'config', 'write-config', 'help'}))}")

        run([binary] + base + ["--out", "direct.h5"], d)
        run([binary, "--config", "run.toml", "--out", "via_config.h5"], d)
        direct, via = attributes(os.path.join(d, "direct.h5")), attributes(os.path.join(d, "via_config.h5"))
        for key, text in config.items():
            if key not in direct:
                fail(f"the run file has no attribute {key}")
            elif key not in PATHS and not same_value(text, direct[key]):
                fail(f"{key}: config {text}, run file {direct[key]}")
        for key in set(direct) | set(via):
            if key not in PATHS | {"config_toml"} and str(direct.get(key)) != str(via.get(key)):
                fail(f"attribute {key}: {direct.get(key)} direct, {via.get(key)} via --config")
        a, b = datasets(os.path.join(d, "direct.h5")), datasets(os.path.join(d, "via_config.h5"))
        if set(a) != set(b):
            fail(f"datasets differ: {sorted(set(a) ^ set(b))}")
        for name in set(a) & set(b):
            if a[name].dtype != b[name].dtype or a[name].tobytes() != b[name].tobytes():
                fail(f"dataset {name} differs between the direct run and the run from its config")

        # The run file's copy of its options (postproc/run_config.py) is the config file,
        # but for the two paths, which the direct run gave differently.
        extracted = subprocess.run([sys.executable, RUN_CONFIG, os.path.join(d, "direct.h5")], capture_output=True,
                                   text=True).stdout
        with open(os.path.join(d, "run.toml")) as f:
            written = f.read()
        strip = lambda t: re.sub(r'(?m)^(out|checkpoint) = .*$', "", t)  # noqa: E731
        if strip(extracted) != strip(written):
            fail("postproc/run_config.py of the direct run is not the --write-config file")

        # The command line wins over the file.
        sample = "sample-every"
        if float(config.get(sample, 0)) <= 0:
            return fail(f"no positive --{sample} in the config to override")
        half = float(config[sample]) / 2
        run([binary, "--config", "run.toml", "--out", "override.h5", f"--{sample}", repr(half)], d)
        if float(attributes(os.path.join(d, "override.h5"))[sample]) != half:
            fail(f"--{sample} {half} beside --config did not win over the file's {config[sample]}")
        print(f"{prog}: {len(config)} options, {len(a)} datasets bitwise equal through --write-config/--config")


def main(argv):
    if not argv:
        print(__doc__)
        return 2
    cases = argv[0]
    names = argv[1:] or list(BASES)
    problems = []
    for name in names:
        check(os.path.abspath(os.path.join(cases, name)), problems)
    for p in problems:
        print("FAIL:", p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
