#!/usr/bin/env bash
# Instructions per coarse step of the study grid, counted by callgrind: a number free of
# timing noise, to compare changes on a busy machine (issue 14, item 6).
#   bash bench/callgrind_step.sh            double and float, Case A's default layout
# Environment: BUILD_DIR (default /tmp/build_callgrind), REALS (default "double float"),
# NOSE_LEVELS (default 2, the layout's), STEPS (measured coarse steps, default 2), JOBS
# (build jobs, default 2), OUT_DIR (callgrind output files, default BUILD_DIR/callgrind).
#
# It configures a separate build with -DLBSTALL_NATIVE=OFF -DLBSTALL_MARCH=x86-64-v3
# (valgrind 3.19 lacks AVX-512, so no -march=native on an AVX-512 machine), builds
# bench/step_count and runs it under callgrind on one thread (OMP_NUM_THREADS=1: no
# spin-waiting, the count does not depend on the scheduling): two warm-up coarse steps
# uninstrumented, then STEPS coarse steps instrumented (valgrind's client requests). It
# prints the total per coarse step and its split, from the inclusive counts: sweeps
# (lbstall::step_with, the collide-stream kernel and its ghost edges), body
# (BodyFlow::on_step, the hook after each level's sweep: walls, bounce-back, re-cutting,
# refill, plus the far field on the coarsest level) and coupling (everything else in the
# step: restriction, prolongation, gathering, the transfers' fluid weights, of which
# Grid::fluid_weight with the body's wall distance is shown apart).
# Needs valgrind (Debian package valgrind) and callgrind_annotate.
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-/tmp/build_callgrind}
reals=${REALS:-double float}
nose=${NOSE_LEVELS:-2}
steps=${STEPS:-2}
out=${OUT_DIR:-$build/callgrind}
command -v valgrind >/dev/null || { echo "callgrind_step.sh: valgrind not found (apt-get install valgrind)" >&2; exit 2; }
command -v callgrind_annotate >/dev/null || { echo "callgrind_step.sh: callgrind_annotate not found" >&2; exit 2; }

cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Release -DLBSTALL_NATIVE=OFF -DLBSTALL_MARCH=x86-64-v3 \
  -DLBSTALL_TESTS=OFF >/dev/null
cmake --build "$build" -j "${JOBS:-2}" --target step_count >/dev/null
if grep -q '^LBSTALL_HAVE_CALLGRIND_H:INTERNAL=1' "$build/CMakeCache.txt"; then
  collect=(--instr-atstart=no)
else  # no client requests compiled in: collect inside measured_steps() only
  collect=(--toggle-collect='*measured_steps*')
fi
mkdir -p "$out"
echo "# $(lscpu | sed -n 's/^Model name: *//p'), $(valgrind --version), x86-64-v3 build, 1 thread"
for real in $reals; do
  file="$out/callgrind.$real.nose$nose.out"
  OMP_NUM_THREADS=1 valgrind --tool=callgrind "${collect[@]}" --callgrind-out-file="$file" \
    "$build/bench/step_count" --real "$real" --nose-levels "$nose" --steps "$steps" 2>"$out/valgrind.$real.log" |
    sed 's/, [0-9.]* s per coarse step (wall time, not a benchmark)//'
  callgrind_annotate --inclusive=yes --threshold=100 "$file" 2>/dev/null >"$file.txt"
  # The totals of the output file (the larger of its "summary:" and "totals:" lines: with
  # --instr-atstart=no the summary reads 0), and the inclusive counts
  # of the functions a phase is made of (summed over the entries whose name matches).
  total=$(sed -n 's/^\(summary\|totals\): *\([0-9]*\).*/\2/p' "$file" | sort -n | tail -1)
  phase() {
    awk -v re="$1" '{ n = $1; gsub(",", "", n) } n ~ /^[0-9]+$/ && $0 ~ re { s += n } END { printf "%.0f\n", s }' "$file.txt"
  }
  sweep=$(phase "lbstall::step_with<$real, ")
  body=$(phase "lbstall::bodyflow::BodyFlow<$real>::on_step[(]int[)] ")
  levels=$(phase "lbstall::Grid<$real>::step_level[(]int[)] ")
  weights=$(phase "lbstall::Grid<$real>::fluid_weight[(]")
  awk -v t="$total" -v n="$steps" -v s="$sweep" -v b="$body" -v l="$levels" -v w="$weights" -v r="$real" 'BEGIN {
    printf "%s: %.0f instructions per coarse step (%.4g; %s coarse steps: %s)\n", r, t / n, t / n, n, t
    printf "%s:   sweeps %.1f%%, body %.1f%%, coupling %.1f%% (of which fluid weights %.1f%%)\n", r,
      100 * s / t, 100 * b / t, 100 * (t - l) / t, 100 * w / t }'
done
