#!/usr/bin/env bash
# The main job: Case A of the study at its default preset, baseline and both controlled
# runs (BEF and LESP), then the paper's figures and a summary table (postproc/plot_study.py)
# and an animation of each run (postproc/animate.py).
# On a 2-core machine the three runs take about 3 minutes. With --case b (or --case both)
# Case B's three runs instead (or as well), with its figures at the paper's t = 6 and 7.8.
# usage: main_job.sh BUILD_DIR RESULTS_DIR [--case a|b|both] [extra case flags, e.g. --preset quick]
set -euo pipefail
build=$1; out=$2; shift 2
cases=a
if [ "${1:-}" = "--case" ]; then
  cases=${2:?--case needs a, b or both}; shift 2
fi
case "$cases" in a) list="a" ;; b) list="b" ;; both) list="a b" ;; *) echo "main_job.sh: --case must be a, b or both" >&2; exit 2 ;; esac
mkdir -p "$out"
py=/usr/bin/python3; [ -x "$py" ] || py=python3
for c in $list; do
  if [ "$c" = a ]; then
    # The paper's Case A angles for the vorticity figures (and every trigger instant).
    snap=(--snapshot-alphas 10,12,15,16.8,17.5,18.9,21,22.5); paper="bef=4.5,lesp=5.0"; paper_end=""
  else
    snap=(--snapshot-times 6,7.8); paper="bef=5"; paper_end="bef=8.5"
  fi
  for mode in none bef lesp; do
    echo "== case_$c --control $mode $*"
    # Every option of the run into a config file, then the run from it: `case_$c --config
    # $out/case_${c}_$mode.toml` repeats it.
    config="$out/case_${c}_$mode.toml"
    "$build/cases/case_$c" --control "$mode" "${snap[@]}" --out "$out/case_${c}_$mode.h5" "$@" --write-config "$config"
    "$build/cases/case_$c" --config "$config"
  done
  "$py" postproc/plot_study.py --baseline "$out/case_${c}_none.h5" --run bef="$out/case_${c}_bef.h5" \
    --run lesp="$out/case_${c}_lesp.h5" --out-prefix "$out/case_$c" --paper "$paper" --paper-end "$paper_end"
  # The headline table, ours beside the paper's values (README.md, docs/results.md splice it).
  "$py" postproc/results_table.py --case "$c" --baseline "$out/case_${c}_none.h5" --bef "$out/case_${c}_bef.h5" \
    --lesp "$out/case_${c}_lesp.h5" --out "$out/case_${c}_headline.md" > /dev/null
  # An animation of each run from its snapshots (the angles above, the triggers and the
  # end; add e.g. --snapshot-every 0.1 to the extra flags for a smooth one).
  for mode in none bef lesp; do
    "$py" postproc/animate.py "$out/case_${c}_$mode.h5" --out "$out/case_${c}_$mode.gif"
  done
  echo "== results in $out/ (HDF5 + XDMF for ParaView, PNG figures, GIF animations, case_${c}_summary.md, case_${c}_headline.md, a config file per run)"
done
