#!/usr/bin/python3
"""The flag reference (docs/flags.md) from the binaries' own --help, so that it cannot drift
from the code: every case binary's groups, flags, help lines and defaults, as the binary
prints them. Nothing here is typed by hand.

usage: /usr/bin/python3 scripts/flags_doc.py build/cases > docs/flags.md
       /usr/bin/python3 scripts/flags_doc.py build/cases --check docs/flags.md
           (exit 1 if the file is not what the binaries print now: regenerate it)
"""

import os
import subprocess
import sys

BINARIES = ["taylor_green", "cylinder", "static_airfoil", "case_a", "case_b"]


def reference(cases_dir):
    parts = ["# Flags of every case binary (generated)\n",
             "Written by `/usr/bin/python3 scripts/flags_doc.py build/cases > docs/flags.md` from each "
             "binary's `--help`; the test `flags_doc` fails when this file and the binaries part. "
             "Every flag can also be a line `name = value` of a `--config` file "
             "([running.md](running.md#config-files---config----write-config)).\n"]
    for name in BINARIES:
        out = subprocess.run([os.path.join(cases_dir, name), "--help"], capture_output=True, text=True, timeout=30)
        if out.returncode != 0:
            raise SystemExit(f"flags_doc.py: {name} --help exited {out.returncode}")
        parts.append(f"## `{name}`\n\n```\n{out.stdout.rstrip()}\n```\n")
    return "\n".join(parts)


def main(argv):
    if not argv or argv[0].startswith("-"):
        print(__doc__)
        return 2
    text = reference(argv[0])
    if len(argv) == 3 and argv[1] == "--check":
        try:
            with open(argv[2]) as f:
                current = f.read()
        except OSError as e:
            print(f"flags_doc.py: {e}")
            return 1
        if current != text:
            print(f"{argv[2]} is not what the binaries print now: run "
                  f"`/usr/bin/python3 scripts/flags_doc.py {argv[0]} > {argv[2]}`")
            return 1
        print(f"{argv[2]}: the --help of {len(BINARIES)} binaries, up to date")
        return 0
    sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
