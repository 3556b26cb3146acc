#!/usr/bin/python3
"""Fuzz the command line of the case binaries (DESIGN.md §5, issue 7).

usage: fuzz_flags.py [--verbose] BINARY...

For each binary (named by its file name: taylor_green, cylinder, static_airfoil, case_a,
case_b) the flags are read from --help, and every flag is driven with malformed values
(wrong types, empty, huge, non-finite, missing), plus unknown flags, repeated flags, inline
"--name=value" forms and the conflicting combinations listed in COMBINATIONS below, each
appended to a cheap base command line (a few lattice steps on a tiny grid, so that a value
that happens to be valid finishes in a fraction of a second).

Every run must: end by itself within TIMEOUT_S (no hang), not be killed by a signal, and
exit 0 (the value was valid) or 2. On exit 2 stderr must be exactly one line
"PROGRAM: --flag: reason" naming a flag of the binary (cli.cpp's Parser::fail), and no
output file may have been written (the checks come before any work). Values that are
certainly malformed must give exit 2, and, where the parser itself rejects them, name the
flag given:
  - numbers: "", "abc", "1e400", "nan", "inf", "-inf", "1,2", "0x10", "--", a long string,
    a missing value; integers also "1e308", "-1e308", "99999999999999999999", "2.5";
  - choices ("a | b | c" in the help): anything else;
  - text: the empty string unless it is the default; a missing value;
  - a restart file (a flag named *restart*): nonexistent, empty, garbage, a directory, a
    truncated HDF5 file, and a run file of the binary that is not a checkpoint;
  - unknown flags, positional arguments, a value given to a switch.
Standard library only. Exit status 0 when nothing but KNOWN_HOLES failed.
"""

import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import time

TIMEOUT_S = 20
LONG = "9" * 200 + "x" * 200  # 400 characters, starts like a number

# Cheap base command lines: a few steps on a tiny grid, quiet. --out is added by run().
BASES = {
    "taylor_green": [["--n", "8", "--t-end", "0.05", "--quiet"]],
    "cylinder": [
        ["--cells-per-diameter", "10", "--u-lattice", "0.1", "--t-end", "0.02", "--ramp", "0",
         "--sample-every", "0.01", "--quiet"],
        # The unconfined setup, so that its own flags are checked where they apply.
        ["--setup", "unconfined", "--cells-per-diameter", "4", "--domain-x", "8", "--domain-y", "8",
         "--center-x", "4", "--u-lattice", "0.1", "--t-end", "0.02", "--ramp", "0", "--refined-half", "1",
         "--sample-every", "0.01", "--quiet"],
    ],
    "static_airfoil": [["--cells-per-chord", "16", "--levels", "1", "--domain", "3", "--sponge", "0",
                        "--t-end", "0.01", "--sample-every", "0.01", "--quiet"]],
    "case_a": [["--cells-per-chord", "16", "--levels", "1", "--nose-levels", "0", "--domain", "4", "--t-settle", "0",
                "--t-end", "0.02", "--t-warm", "0", "--sample-every", "0.01", "--re", "1000", "--quiet"]],
    "case_b": [["--cells-per-chord", "16", "--levels", "1", "--nose-levels", "0", "--domain", "4", "--t-settle", "0",
                "--t-end", "0.02", "--t-warm", "0", "--sample-every", "0.01", "--re", "1000", "--quiet"]],
}

# Conflicting or out-of-range combinations found in the sources: (extra flags appended to
# the first base, the flag the error must name, or None where exit 0 is also acceptable).
_STUDY_COMBINATIONS = [
    (["--levels", "10"], "--levels"),
    (["--levels", "5"], "--levels"),  # 16 cells per chord: the coarsest has < 2
    (["--levels", "4", "--cells-per-chord", "64"], "--domain"),  # the levels do not fit 4 chords
    (["--t-warm", "1"], "--t-warm"),  # longer than --t-end
    (["--sample-every", "1"], "--sample-every"),  # longer than --t-end
    (["--snapshot-every", "1"], "--snapshot-every"),
    (["--snapshot-times", "1,abc"], "--snapshot-times"),
    (["--snapshot-times", ","], "--snapshot-times"),
    (["--snapshot-alphas", "10,,12"], "--snapshot-alphas"),
    (["--snapshot-alphas", "nan"], "--snapshot-alphas"),
    (["--alpha-target", "95"], "--alpha-target"),
    (["--naca", "2412"], "--naca"),
    (["--naca", "0000"], "--naca"),
    (["--collision", "bgk", "--re", "2e5"], "--re"),
    (["--sigma-ctrl", "0"], "--sigma-ctrl"),
    (["--sigma-ctrl", "-1"], "--sigma-ctrl"),
    (["--blend-time", "0"], "--blend-time"),
    (["--control", "bef", "--blend-time", "1e308"], None),
    (["--domain", "1000", "--cells-per-chord", "8192"], None),  # does not fit in memory
    (["--control", "lesp", "--t-warm", "0.01"], None),
    (["--out", "x.xmf"], "--out"),
    (["--out", "/nonexistent-dir/x.h5"], "--out"),
]
# Checkpoint and restart flags (issue 7), for every binary that has them.
_CHECKPOINT_COMBINATIONS = [
    (["--checkpoint-every", "0.01", "--checkpoint", "/nonexistent-dir/c.h5"], "--checkpoint"),
    (["--out", "same.h5", "--checkpoint", "same.h5", "--checkpoint-every", "0.01"], "--checkpoint"),
    (["--out", "o.h5", "--checkpoint", "o.xmf", "--checkpoint-every", "0.01"], "--checkpoint"),  # the sidecar
    (["--checkpoint-every", "0.01", "--checkpoint", "."], "--checkpoint"),
    (["--stop-at", "1"], "--stop-at"),  # after --t-end
]
COMBINATIONS = {
    "taylor_green": [
        (["--tau", "0.3"], "--tau"),
        (["--tau", "0.5"], "--tau"),
        (["--t-end", "1e-9"], "--t-end"),  # shorter than one step
        (["--sample-every", "1"], "--sample-every"),  # longer than --t-end
        (["--snapshot-every", "1"], None),  # longer than --t-end: first and last snapshot only
        (["--re", "1e308"], "--re"),
        (["--ma", "0.3"], "--ma"),
        (["--out", "x.xmf"], "--out"),
        (["--out", "/nonexistent-dir/x.h5"], "--out"),
        (["--out", "."], "--out"),
    ],
    "cylinder": [
        (["--levels", "2"], "--levels"),  # the channel is uniform
        (["--freestream", "0.5"], "--freestream"),  # unconfined only
        (["--ramp", "0.05"], "--ramp"),  # longer than --t-end
        (["--sample-every", "1"], "--sample-every"),  # longer than --t-end
        (["--cells-per-diameter", "25"], "--cells-per-diameter"),  # channel: a multiple of 10
        (["--motion", "translating", "--t-end", "100"], "--t-end"),
        (["--motion", "oscillating", "--amplitude", "1.8"], "--amplitude"),
        (["--motion", "oscillating", "--kc", "1", "--amplitude", "0.3"], "--kc"),  # --kc sets the amplitude
        (["--collision", "bgk", "--re", "1e4"], "--re"),
        (["--motion", "oscillating", "--frequency", "1e6"], "--frequency"),
        (["--motion", "oscillating", "--frequency", "99999999999999999999"], "--frequency"),
        (["--motion", "rotating", "--rotation-rate", "2"], "--rotation-rate"),  # 0.2 lattice units per step
        (["--setup", "unconfined", "--domain-x", "1000", "--domain-y", "1000", "--cells-per-diameter", "2000"],
         None),  # the grid does not fit in memory
        (["--re", "1e308"], "--re"),
        (["--out", "x.xmf"], "--out"),
        (["--out", "/nonexistent-dir/x.h5"], "--out"),
        (["--setup", "unconfined", "--cells-per-diameter", "8", "--domain-x", "6", "--domain-y", "6",
          "--center-x", "3", "--levels", "2"], None),
        (["--setup", "unconfined", "--cells-per-diameter", "4", "--domain-x", "8", "--domain-y", "8",
          "--center-x", "4", "--levels", "3"], None),
        (["--setup", "unconfined", "--cells-per-diameter", "4", "--domain-x", "8", "--domain-y", "8",
          "--center-x", "0.2"], "--center-x"),
        (["--setup", "unconfined", "--cells-per-diameter", "4", "--domain-x", "8", "--domain-y", "8",
          "--center-x", "4", "--sponge-cells", "2000000000", "--levels", "2"], "--sponge-cells"),
        (["--setup", "unconfined", "--cells-per-diameter", "4", "--domain-x", "8", "--domain-y", "8",
          "--center-x", "4", "--sponge-cells", "1000"], "--sponge-cells"),
        (["--setup", "unconfined", "--cells-per-diameter", "4", "--domain-x", "8", "--domain-y", "8",
          "--center-x", "4", "--motion", "oscillating", "--amplitude", "8"], "--amplitude"),
        (["--setup", "unconfined", "--cells-per-diameter", "4", "--domain-x", "8", "--domain-y", "8",
          "--center-x", "4", "--refined-half", "1000", "--levels", "2"], None),
        (["--setup", "unconfined", "--cells-per-diameter", "4", "--domain-x", "8", "--domain-y", "8",
          "--center-x", "4", "--t-end", "1"], None),  # --ramp is the channel's
    ],
    "static_airfoil": [
        (["--levels", "8"], None),
        (["--levels", "3"], None),
        (["--levels", "2", "--level-margin", "20"], None),
        (["--pad", "5"], None),
        (["--levels", "2", "--pad", "5"], None),
        (["--levels", "1", "--domain", "1000", "--cells-per-chord", "8192"], None),  # does not fit in memory
        (["--sponge", "0.75"], "--sponge"),  # domain/4
        (["--sample-every", "1"], "--sample-every"),
        (["--snapshot-every", "1"], "--snapshot-every"),
        (["--naca", "0000"], "--naca"),
        (["--naca", "00x2"], "--naca"),
        (["--naca", "12"], "--naca"),
        (["--collision", "bgk", "--re", "1e5"], "--re"),
        (["--re", "1e308"], "--re"),
        (["--out", "x.xmf"], "--out"),
        (["--out", "/nonexistent-dir/x.h5"], "--out"),
    ],
    "case_a": _STUDY_COMBINATIONS,
    "case_b": _STUDY_COMBINATIONS + [
        (["--resume-epsilon", "0.5"], "--resume-epsilon"),
        (["--resume-epsilon", "0"], "--resume-epsilon"),
        (["--resume-length", "0"], "--resume-length"),
        (["--t-width", "0"], None),
    ],
}

# Holes known and not yet fixed: reported as KNOWN, not failed (keys are the labels printed
# for failures). Whoever fixes one removes its line; a listed case that passes is reported,
# so that the list stays honest. Empty: every hole the fuzz found is fixed.
KNOWN_HOLES = set()

# Flags each binary listed in --help at commit a5a2420 (2026-12-17), counted with
# `BINARY --help | grep -c '^  --'` minus --help. Regression floors, not physics: a --help
# the parser here no longer reads, or a flag removed, fails the fuzz instead of shrinking it
# silently; whoever removes a flag on purpose lowers its floor.
# Issue 16 added --config and --write-config to every binary (+2).
MIN_FLAGS = {"taylor_green": 18, "cylinder": 32, "static_airfoil": 31, "case_a": 41, "case_b": 46}
# Runs every flag must get (counted by the label, which starts with the flag): a value flag
# gets at least the 14 malformed and edge values plus a missing value and a flag-like value;
# a switch "=1" and "twice".
MIN_RUNS_PER_VALUE_FLAG = 16
MIN_RUNS_PER_SWITCH = 2


def parse_help(binary):
    """[(name, kind, default, choices)] from --help; kind: 'switch' or 'value'."""
    out = subprocess.run([binary, "--help"], capture_output=True, text=True, timeout=TIMEOUT_S)
    if out.returncode != 0:
        raise SystemExit(f"{binary} --help exited {out.returncode}")
    flags = []
    for line in out.stdout.splitlines():
        m = re.match(r"^  --([A-Za-z0-9][A-Za-z0-9-]*)( VALUE)?\s+(.*)$", line)
        if not m or m.group(1) == "help":
            continue
        name, has_value, text = m.group(1), bool(m.group(2)), m.group(3)
        default = None
        d = re.search(r"\[default: (.*)\]$", text)
        if d:
            default = d.group(1)
            text = text[: d.start()]
        choices = None
        if has_value and "|" in text:
            parts = text.split("|")
            first = parts[0].rsplit(": ", 1)[-1].split()
            rest = [p.split() for p in parts[1:]]
            if first and all(rest):
                cand = [first[0]] + [p[0] for p in rest]
                if default in cand and all(re.fullmatch(r"[A-Za-z0-9_]+", c) for c in cand):
                    choices = cand
        flags.append((name, "value" if has_value else "switch", default, choices))
    listed = [line for line in out.stdout.splitlines() if line.startswith("  --") and not line.startswith("  --help")]
    if len(listed) != len(flags):
        unread = [line for line in listed if not any(line.startswith(f"  --{f[0]} ") for f in flags)]
        raise SystemExit(f"{binary} --help: {len(listed)} flag lines, {len(flags)} read; unread: {unread[:3]}")
    if not flags:
        raise SystemExit(f"{binary} --help lists no flags")
    return flags


class Fuzzer:
    def __init__(self, binary, verbose):
        self.binary = os.path.abspath(binary)
        self.prog = os.path.basename(binary)
        self.verbose = verbose
        self.flags = parse_help(binary)
        self.names = {"--" + f[0] for f in self.flags}
        self.runs = 0
        self.runs_per_flag = {}
        self.failures = []  # (label, message)
        self.known = []
        self.known_fixed = []
        self.slow = []  # (seconds, label)
        self.root = tempfile.mkdtemp(prefix=f"fuzz_{self.prog}_")
        self.work = os.path.join(self.root, "work")
        self.fixtures = os.path.join(self.root, "fixtures")
        os.mkdir(self.work)
        os.mkdir(self.fixtures)

    def close(self):
        shutil.rmtree(self.root, ignore_errors=True)

    def clean_work(self):
        for entry in os.listdir(self.work):
            p = os.path.join(self.work, entry)
            if os.path.isdir(p) and not os.path.islink(p):
                shutil.rmtree(p, ignore_errors=True)
            else:
                os.unlink(p)

    @staticmethod
    def strip(base, names):
        """base without the flags in names (and their values)."""
        out, k = [], 0
        while k < len(base):
            a = base[k]
            if a in names:
                k += 1
                if k < len(base) and not base[k].startswith("--"):
                    k += 1
                continue
            out.append(a)
            k += 1
        return out

    def run(self, label, args, must_fail=False, expect_flag=None, base=None, expect_text=None):
        """Runs base + args; checks the outcome. expect_flag: the flag the error must name
        (exit 2 only); expect_text: words its reason must hold. Returns (rc, stderr)."""
        base = self.bases()[0] if base is None else base
        given = {a.split("=", 1)[0] for a in args if a.startswith("--")}
        cmd = [self.binary] + self.strip(base, given)
        if "--out" not in given:
            cmd += ["--out", os.path.join(self.work, "run.h5")]
        cmd += args
        self.runs += 1
        first = label.split(" ", 1)[0].split("=", 1)[0]
        self.runs_per_flag[first] = self.runs_per_flag.get(first, 0) + 1
        t0 = time.monotonic()
        env = dict(os.environ, OMP_NUM_THREADS="1")
        problem = None
        rc, err = None, ""
        try:
            p = subprocess.run(cmd, cwd=self.work, env=env, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE, timeout=TIMEOUT_S)
            rc, err = p.returncode, p.stderr.decode("utf-8", "replace")
        except subprocess.TimeoutExpired:
            problem = f"timed out after {TIMEOUT_S} s"
        except OSError as e:  # e.g. the binary being relinked meanwhile
            problem = f"cannot run it: {e}"
        dt = time.monotonic() - t0
        if dt > 1.0:
            self.slow.append((dt, label))
        if problem is None:
            lines = err.splitlines()
            if rc < 0:
                problem = f"killed by signal {-rc}"
            elif rc not in (0, 2):
                problem = f"exit code {rc}"
            elif rc == 0 and must_fail:
                problem = "accepted (exit 0), must be refused with exit 2"
            elif rc == 2:
                m = re.match(rf"^{re.escape(self.prog)}: (\S*?): (.+)$", lines[0]) if len(lines) == 1 else None
                if len(lines) != 1 or not m:
                    problem = "stderr is not one line 'PROGRAM: --flag: reason'"
                else:
                    named = m.group(1)
                    if expect_flag is not None and named != expect_flag:
                        problem = f"names {named}, expected {expect_flag}"
                    elif expect_flag is None and named not in self.names:
                        problem = f"names {named}, which is not a flag of {self.prog}"
                    elif expect_text is not None and expect_text not in m.group(2):
                        problem = f"the reason does not say '{expect_text}'"
                if problem is None and os.listdir(self.work):
                    problem = f"exit 2 but wrote {sorted(os.listdir(self.work))} (checks must come before any work)"
        self.clean_work()
        key = f"{self.prog} {label}"
        shown = err.strip().splitlines()
        shown = (shown[0][:160] + (f" [+{len(shown) - 1} lines]" if len(shown) > 1 else "")) if shown else ""
        if problem:
            entry = (key, f"{problem}; stderr: {shown!r}")
            if key in KNOWN_HOLES:
                self.known.append(entry)
            else:
                self.failures.append(entry)
        elif key in KNOWN_HOLES:
            self.known_fixed.append(key)
        if self.verbose:
            print(f"  {'FAIL' if problem else 'ok  '} rc={rc} {dt:5.2f}s {key} :: {shown}")
        return rc, err

    def bases(self):
        if self.prog not in BASES:
            raise SystemExit(f"fuzz_flags.py: no base command line for {self.prog} (add it to BASES)")
        return BASES[self.prog]

    def make_fixtures(self):
        """Restart-file fixtures: every one must be refused."""
        fx = self.fixtures
        open(os.path.join(fx, "empty.h5"), "wb").close()
        with open(os.path.join(fx, "garbage.h5"), "wb") as f:
            f.write(b"this is not an HDF5 file\n" * 40)
        os.mkdir(os.path.join(fx, "a_directory"))
        out = [os.path.join(fx, "missing.h5"), os.path.join(fx, "empty.h5"), os.path.join(fx, "garbage.h5"),
               os.path.join(fx, "a_directory")]
        # A run file of this binary (valid HDF5, not a checkpoint), and the same truncated.
        run_file = os.path.join(fx, "runfile.h5")
        p = subprocess.run([self.binary] + self.bases()[0] + ["--out", run_file], cwd=fx, capture_output=True,
                           timeout=TIMEOUT_S, env=dict(os.environ, OMP_NUM_THREADS="1"))
        if p.returncode == 0 and os.path.exists(run_file):
            with open(run_file, "rb") as f:
                data = f.read()
            with open(os.path.join(fx, "truncated.h5"), "wb") as f:
                f.write(data[: len(data) // 2])
            out += [run_file, os.path.join(fx, "truncated.h5")]
        else:
            self.failures.append((f"{self.prog} (base run)", f"the base command line failed: exit {p.returncode}"))
        return out

    def fuzz(self):
        flags = self.flags
        by_name = {f[0]: f for f in flags}
        # The base command lines must run.
        for i, base in enumerate(self.bases()):
            self.run(f"(base {i})", [], base=base)
        restart_files = None
        for name, kind, default, choices in flags:
            flag = "--" + name
            if kind == "switch":
                self.run(f"{flag}=1", [f"{flag}=1"], must_fail=True, expect_flag=flag)
                self.run(f"{flag} twice", [flag, flag])
                continue
            # The kind of value: the parser's own error tells numbers from text.
            _, e = self.run(f"{flag} abc", [flag, "abc"], must_fail=(choices is not None), expect_flag=(
                flag if choices is not None else None))
            numeric = "cannot parse 'abc'" in e
            integer = False
            done = {"abc"}
            if numeric:  # 1e308 parses as a double, not as an int
                _, e = self.run(f"{flag} 1e308", [flag, "1e308"])
                integer = "cannot parse '1e308'" in e
                done.add("1e308")
                if integer:
                    self.run(f"{flag} 2.5", [flag, "2.5"], must_fail=True, expect_flag=flag)
            if not numeric and default is not None and re.fullmatch(r"-?([1-9][0-9]*|0)(\.[0-9]+)?(e[-+]?[0-9]+)?",
                                                                  default):
                self.failures.append((f"{self.prog} {flag}", f"default {default} looks numeric but 'abc' is accepted"))
            is_restart = "restart" in name
            malformed = ["", "1e400", "nan", "inf", "-inf", "1,2", "0x10", "--", LONG]
            maybe = ["-1", "0", "99999999999999999999", "1e308", "-1e308"]
            for v in [v for v in malformed + maybe if v not in done]:
                if numeric:
                    certain = v in malformed or (integer and v in ("99999999999999999999", "1e308", "-1e308"))
                    parse_level = certain  # the parser rejects these: it must name the flag
                elif choices is not None:
                    certain, parse_level = v not in choices, v == "--"
                elif is_restart:  # no such file; "" may mean no restart
                    certain, parse_level = v != "" or default != "", v == "--"
                else:
                    certain = v == "--" or (v == "" and default != "")
                    parse_level = v == "--"
                label = f"{flag} {shlex.quote(v) if v != LONG else '<400 chars>'}"
                self.run(label, [flag, v], must_fail=certain, expect_flag=flag if (parse_level or (certain and not
                         numeric)) else None)
            # Missing value: the flag last on the line.
            self.run(f"{flag} (no value)", [flag], must_fail=True, expect_flag=flag)
            # A value that looks like a flag is not taken as the value.
            self.run(f"{flag} --quiet", [flag, "--quiet"], must_fail=True, expect_flag=flag)
            if numeric:
                self.run(f"{flag}=", [f"{flag}="], must_fail=True, expect_flag=flag)
                self.run(f"{flag}=abc", [f"{flag}=abc"], must_fail=True, expect_flag=flag)
                # Repeated: the last value wins (cli.cpp), and a malformed one anywhere fails.
                self.run(f"{flag} abc {flag} 1", [flag, "abc", flag, "1"], must_fail=True, expect_flag=flag)
                self.run(f"{flag} 1 {flag} abc", [flag, "1", flag, "abc"], must_fail=True, expect_flag=flag)
            if is_restart:
                if restart_files is None:
                    restart_files = self.make_fixtures()
                for path in restart_files:
                    self.run(f"{flag} <{os.path.basename(path)}>", [flag, path], must_fail=True, expect_flag=flag)
            # Flags of the other base command lines (e.g. the unconfined cylinder).
            for i, base in enumerate(self.bases()[1:], 1):
                for v in ["", "abc", "nan", "1e400", "-1", "0", "1e308", "-1e308", "99999999999999999999"]:
                    certain = (numeric and v in ("", "abc", "nan", "1e400")) or (choices is not None) or \
                        (numeric and integer and v in ("1e308", "-1e308", "99999999999999999999")) or \
                        (not numeric and v == "" and default != "")
                    self.run(f"(base {i}) {flag} {shlex.quote(v)}", [flag, v], must_fail=certain, base=base)
        # Unknown flags and stray arguments.
        self.run("--bogus-flag 1", ["--bogus-flag", "1"], must_fail=True, expect_flag="--bogus-flag")
        self.run("--bogus-flag", ["--bogus-flag"], must_fail=True, expect_flag="--bogus-flag")
        self.run("--Quiet", ["--Quiet"], must_fail=True, expect_flag="--Quiet")
        self.run("--", ["--"], must_fail=True, expect_flag="--")
        self.run("--=1", ["--=1"], must_fail=True, expect_flag="--")
        self.run("stray", ["stray"], must_fail=True, expect_flag="stray")
        self.run("-q", ["-q"], must_fail=True, expect_flag="-q")
        self.run("''", [""], must_fail=True, expect_flag="")
        # Combinations.
        for args, expect in COMBINATIONS.get(self.prog, []) + _CHECKPOINT_COMBINATIONS:
            missing = [a for a in args if a.startswith("--") and a not in self.names]
            if missing:  # renamed or removed: the combination would silently not be run
                self.failures.append((f"{self.prog} {' '.join(args)}", f"names flags {self.prog} does not have: {missing}"))
                continue
            self.run(" ".join(shlex.quote(a) for a in args), args, must_fail=expect is not None, expect_flag=expect)
        self.fuzz_config()
        self.check_coverage()

    def fuzz_config(self):
        """Config files (issue 16): --write-config writes one that runs; an unknown key, a
        malformed value, an array, a section, an unreadable file, or a flag beside it that
        conflicts with the file's values: one line naming the key's flag (or --config), exit 2,
        nothing written."""
        good = os.path.join(self.fixtures, "good.toml")
        rc, _ = self.run("--write-config (base)", ["--write-config", good])
        if rc != 0 or not os.path.isfile(good):
            self.failures.append((f"{self.prog} --write-config", "the base command line wrote no config file"))
            return
        with open(good) as f:
            text = f.read()
        keys = dict(re.findall(r"(?m)^([a-z0-9-]+) = (.*)$", text))
        want = {f[0] for f in self.flags} - {"config", "write-config"}
        if set(keys) != want:
            self.failures.append((f"{self.prog} --write-config", f"keys differ from --help's flags: "
                                  f"{sorted(set(keys) ^ want)}"))
        self.run("--config (written)", ["--config", good], base=[])

        numeric = next(k for k, v in keys.items() if re.fullmatch(r"-?[0-9][0-9.e+-]*", v) and k != "threads")
        switch = next((f[0] for f in self.flags if f[1] == "switch"), None)
        # (label, the key whose line is dropped first or None, lines appended, the flag the
        # error names, words its reason holds). The last four are read otherwise than they
        # look by CLI11 alone (cli.cpp's check_config_file): a key repeated lines apart (CLI11
        # keeps the first), a '#' in a quoted value (CLI11 cuts the line there), an unquoted
        # list for a text option (an array), a switch not true/false (CLI11 takes yes, 1.5).
        bad = [("unknown key", None, ["bogus-key = 1"], "--config", "unknown key 'bogus-key'"),
               ("unknown section", None, ["[bogus]", "x = 1"], "--config", "unknown section [bogus]"),
               ("not configurable", None, ['config = "x.toml"'], "--config", "cannot be set in a config file"),
               ("malformed value", numeric, [f"{numeric} = abc"], f"--{numeric}", "cannot parse 'abc'"),
               ("array value", numeric, [f"{numeric} = [1, 2]"], f"--{numeric}", "takes one value"),
               ("repeated key", None, [f"{numeric} = {keys[numeric]}"], "--config", "given twice"),
               ("'#' in a value", "out", ['out = "a#b.h5"'], "--out", "'#' inside a value"),
               ("unquoted list", "out", ["out = a,b"], "--out", "a list must be quoted")]
        if switch:
            bad.append((f"{switch} = maybe", switch, [f"{switch} = maybe"], f"--{switch}", "cannot parse 'maybe'"))
        for label, dropped, lines, expect, words in bad:
            body = text if dropped is None else re.sub(rf"(?m)^{re.escape(dropped)} = .*$\n", "", text)
            path = os.path.join(self.fixtures, "bad.toml")
            with open(path, "w") as f:
                f.write(body + "".join(line + "\n" for line in lines))
            self.run(f"--config ({label})", ["--config", path], must_fail=True, expect_flag=expect, base=[],
                     expect_text=words)
        self.run("--config twice", ["--config", good, "--config", good], must_fail=True, expect_flag="--config",
                 base=[])
        # "--name=" is an empty value, not a request for the next argument.
        self.run(f"--{numeric}= --quiet", [f"--{numeric}=", "--quiet"], must_fail=True, expect_flag=f"--{numeric}")
        if switch:
            rc, _ = self.run(f"--{switch}=false beside --config", ["--config", good, f"--{switch}=false"], base=[])
            if rc != 0:
                self.failures.append((f"{self.prog} --{switch}=false", "refused: a switch the file sets cannot be "
                                      "turned off"))
        # --write-config stops only where the run would start: a bad checkpoint is refused first.
        if "--restart" in self.names:
            garbage = os.path.join(self.fixtures, "garbage_restart.h5")
            with open(garbage, "wb") as f:
                f.write(b"not HDF5\n" * 40)
            self.run("--write-config with a bad --restart", ["--write-config", os.path.join(self.work, "w.toml"),
                     "--restart", garbage], must_fail=True, expect_flag="--restart")
        for missing in [os.path.join(self.fixtures, "missing.toml"), self.fixtures]:
            self.run(f"--config <{os.path.basename(missing)}>", ["--config", missing], must_fail=True,
                     expect_flag="--config", base=[], expect_text="cannot read")
        # A flag on the command line that conflicts with the file's values: the combination's
        # check names it, as without a file.
        for args, expect in COMBINATIONS.get(self.prog, []):
            if expect is not None and all(a in self.names for a in args if a.startswith("--")):
                self.run("--config + " + " ".join(args), ["--config", good] + args, must_fail=True,
                         expect_flag=expect, base=[])
                break

    def check_coverage(self):
        """The fuzz ran what it says: every flag of --help, each with its runs."""
        floor = MIN_FLAGS.get(self.prog)
        if floor is None or len(self.flags) < floor:
            self.failures.append((f"{self.prog} --help", f"{len(self.flags)} flags read, at least {floor} expected"))
        for name, kind, _, _ in self.flags:
            want = MIN_RUNS_PER_SWITCH if kind == "switch" else MIN_RUNS_PER_VALUE_FLAG
            got = self.runs_per_flag.get("--" + name, 0)
            if got < want:
                self.failures.append((f"{self.prog} --{name}", f"driven {got} times, at least {want} expected"))


def main(argv):
    verbose = "--verbose" in argv
    binaries = [a for a in argv if a != "--verbose"]
    if not binaries:
        print(__doc__)
        return 2
    t0 = time.monotonic()
    failures, known, known_fixed, slow, runs = [], [], [], [], 0
    for b in binaries:
        f = Fuzzer(b, verbose)
        t = time.monotonic()
        try:
            f.fuzz()
        finally:
            f.close()
        print(f"{f.prog}: {len(f.flags)} flags, {f.runs} runs, {time.monotonic() - t:.1f} s, "
              f"{len(f.failures)} failures, {len(f.known)} known holes")
        failures += f.failures
        known += f.known
        known_fixed += f.known_fixed
        slow += f.slow
        runs += f.runs
    for key, msg in known:
        print(f"KNOWN HOLE (not failed): {key}: {msg}")
    for key in known_fixed:
        print(f"KNOWN HOLE NOW PASSES, remove it from KNOWN_HOLES: {key}")
    for dt, label in sorted(slow, reverse=True)[:5]:
        print(f"slow run: {dt:.1f} s: {label}")
    for key, msg in failures:
        print(f"FAIL: {key}: {msg}")
    print(f"{runs} runs in {time.monotonic() - t0:.1f} s: {len(failures)} failures, {len(known)} known holes")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
