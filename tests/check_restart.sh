#!/usr/bin/env bash
# Long runs survive (issue 7): checkpoint/restart is bitwise, a killed run's file stays
# readable, SIGTERM checkpoints and stops, damaged or foreign checkpoints are refused, and
# a diverging run stops with a message and a valid file.
# usage: check_restart.sh TAYLOR_GREEN CASE_A CYLINDER STATIC_AIRFOIL POSTPROC_DIR
set -u
tg=$1; ca=$2; cy=$3; sa=$4; post=$5
py=/usr/bin/python3; [ -x "$py" ] || py=python3
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
cd "$dir"
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

# Bitwise equality of two run files: every dataset (time series, snapshots, surfaces) and
# the /events attributes.
same() {
  "$py" - "$1" "$2" <<'PY'
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
bad = []
def walk(ga, gb, path):
    if set(ga) != set(gb):
        bad.append(f"{path}: members {sorted(set(ga) ^ set(gb))}")
    for k in set(ga) & set(gb):
        if isinstance(ga[k], h5py.Group):
            walk(ga[k], gb[k], path + "/" + k)
        elif not np.array_equal(ga[k][()], gb[k][()], equal_nan=True):
            bad.append(path + "/" + k)
walk(a, b, "")
if "events" in a:
    ea, eb = dict(a["events"].attrs), dict(b["events"].attrs)
    if any(not (ea[k] == eb.get(k) or (np.isnan(ea[k]) and np.isnan(eb.get(k, 0)))) for k in ea):
        bad.append(f"/events {ea} vs {eb}")
if bad:
    print("differ:", bad[:8])
    sys.exit(1)
print(f"bitwise equal: {sys.argv[1]} {sys.argv[2]} ({a['timeseries/t'].shape[0]} samples)")
PY
}

# 1. taylor_green: --stop-at then --restart equals the uninterrupted run, bitwise.
TG="--n 96 --t-end 0.4 --snapshot-every 0.1 --quiet --threads 1"
"$tg" $TG --out full.h5 || fail "taylor_green full run"
"$tg" $TG --out part.h5 --stop-at 0.17 2>stop.txt || fail "taylor_green --stop-at"
grep -q "continue with the same flags and --restart" stop.txt || fail "no continue message: $(cat stop.txt)"
"$tg" $TG --out part.h5 --restart part.checkpoint.h5 || fail "taylor_green restart"
same full.h5 part.h5 || fail "taylor_green restart not bitwise"

# The other body cases likewise: an oscillating cylinder (moving walls, refill, the
# impulse spreader's memory) and a static airfoil on two levels with snapshots.
CY="--setup unconfined --motion oscillating --cells-per-diameter 16 --domain-x 12 --domain-y 8 --center-x 5 --levels 2 --re 100 --t-end 1.5 --quiet --threads 1"
"$cy" $CY --out cy_full.h5 && "$cy" $CY --out cy_part.h5 --stop-at 0.6 2>/dev/null \
  && "$cy" $CY --out cy_part.h5 --restart cy_part.checkpoint.h5 && same cy_full.h5 cy_part.h5 || fail "cylinder restart"
SA="--cells-per-chord 32 --levels 2 --domain 6 --sponge 1 --alpha 8 --t-end 1 --snapshot-every 0.5 --quiet --threads 1"
"$sa" $SA --out sa_full.h5 && "$sa" $SA --out sa_part.h5 --stop-at 0.4 2>/dev/null \
  && "$sa" $SA --out sa_part.h5 --restart sa_part.checkpoint.h5 && same sa_full.h5 sa_part.h5 || fail "static_airfoil restart"

# A stop between output samples (cylinder samples every 1 D/U, stops at 1.3), and a
# SIGTERM while case_a settles at alpha0 before t = 0: checkpoints there, and the restarts
# equal the uninterrupted runs.
CY2="--cells-per-diameter 10 --t-end 3 --sample-every 1 --quiet --threads 1"
"$cy" $CY2 --out cy2_full.h5 && "$cy" $CY2 --out cy2.h5 --stop-at 1.3 2>stop2.txt && [ -f cy2.checkpoint.h5 ] \
  && "$cy" $CY2 --out cy2.h5 --restart cy2.checkpoint.h5 && same cy2_full.h5 cy2.h5 || fail "cylinder stop between samples"
CA2="--preset quick --nose-levels 0 --t-settle 2 --t-end 0.3 --t-warm 0.1 --threads 1 --quiet"
"$ca" $CA2 --out st_full.h5 || fail "case_a settle run"
"$ca" $CA2 --out st.h5 2>st.txt & pid=$!
sleep 1.5; kill -TERM $pid; wait $pid; rc=$?
{ [ $rc -eq 143 ] && grep -q "at t = -" st.txt; } || fail "SIGTERM while settling: rc $rc, $(cat st.txt)"
"$ca" $CA2 --out st.h5 --restart st.checkpoint.h5 && same st_full.h5 st.h5 || fail "restart from the settling phase"

# 2. Killed with SIGKILL in the middle of its output (a long run writing samples every 64
# steps): the file opens in h5py and the postproc script, and a restart from the last
# periodic checkpoint (older than the file's last samples) equals the uninterrupted run.
TG2="--n 256 --t-end 1.2 --sample-every 0.0025 --snapshot-every 0.2 --quiet --threads 1"
"$tg" $TG2 --out long_full.h5 || fail "long full run"
for delay in 0.7 1.3 2.1; do
  rm -f killed.h5 killed.checkpoint.h5
  "$tg" $TG2 --out killed.h5 --checkpoint-every 0.05 & pid=$!
  sleep $delay
  kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
  "$py" -c "
import h5py, sys
f = h5py.File('killed.h5', 'r'); n = f['timeseries/t'].shape[0]
assert all(f['timeseries'][k].shape[0] == n for k in f['timeseries']), 'ragged series'
print('killed after $delay s: readable,', n, 'samples,', len(f['snapshots']), 'snapshots')
" || fail "file killed after $delay s unreadable"
  "$py" "$post/plot_vorticity.py" killed.h5 --out killed.png >/dev/null 2>&1 || fail "postproc cannot read the killed file ($delay s)"
  if [ -f killed.checkpoint.h5 ]; then
    "$tg" $TG2 --out killed.h5 --restart killed.checkpoint.h5 || fail "restart after kill ($delay s)"
    same long_full.h5 killed.h5 || fail "restart after kill ($delay s) not bitwise"
  else
    fail "no checkpoint after $delay s"
  fi
done

# 3. SIGTERM: a final checkpoint, a message, exit 128 + 15; the restart completes it.
rm -f term.h5 term.checkpoint.h5
"$tg" $TG2 --out term.h5 2>term.txt & pid=$!
sleep 1
kill -TERM $pid; wait $pid; rc=$?
[ $rc -eq 143 ] || fail "SIGTERM exit code $rc"
grep -q "terminated (SIGTERM)" term.txt || fail "no SIGTERM message: $(cat term.txt)"
"$tg" $TG2 --out term.h5 --restart term.checkpoint.h5 && same long_full.h5 term.h5 || fail "restart after SIGTERM"

# 4. case_a across a control trigger: stop before it, restart, compare everything.
CA="--preset quick --t-end 1.2 --t-settle 0.3 --control bef --t-warm 0.2 --sigma-ctrl -0.01 --threads 1 --quiet"
"$ca" $CA --out a_full.h5 || fail "case_a full run"
# Stop halfway to the trigger (after the warm-up).
stop=$("$py" -c "
import h5py, math; t = h5py.File('a_full.h5', 'r')['events'].attrs['t_trigger']
print(max(0.25, 0.5 * t) if not math.isnan(t) and t > 0.3 else 'none')")
echo "case_a: trigger window, stopping at t = $stop"
[ "$stop" != none ] || fail "the case_a window holds no trigger after t = 0.3"
[ "$stop" != none ] && { "$ca" $CA --out a_part.h5 --stop-at $stop 2>/dev/null || fail "case_a --stop-at"; }
"$ca" $CA --out a_part.h5 --restart a_part.checkpoint.h5 || fail "case_a restart"
same a_full.h5 a_part.h5 || fail "case_a restart not bitwise"

# The study's run file killed mid-run (SIGKILL, its snapshots every 0.1): h5py and
# postproc/plot_study.py read it.
"$ca" ${CA/--t-end 1.2/--t-end 3} --snapshot-every 0.1 --out a_killed.h5 & pid=$!
sleep 4
kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
"$py" "$post/plot_study.py" --baseline a_killed.h5 --out-prefix a_killed_fig >plot.txt 2>&1 \
  && echo "case_a killed after 4 s: plot_study reads it" || fail "plot_study cannot read the killed case_a file: $(tail -3 plot.txt)"

# 5. Damaged, foreign and mismatched checkpoints, and run files: exit 2, one line naming
# the flag, nothing run.
refused() {  # expected-flag, then the command
  local flag=$1; shift
  "$@" >out.txt 2>err.txt; local rc=$?
  if [ $rc -ne 2 ] || [ "$(wc -l <err.txt)" -ne 1 ] || ! grep -q -- "$flag" err.txt; then
    fail "expected exit 2 naming $flag from: $* (rc $rc: $(head -c 300 err.txt))"
  fi
}
"$tg" $TG --out c.h5 --stop-at 0.1 2>/dev/null
cp c.checkpoint.h5 good.h5
head -c $(( $(stat -c %s good.h5) / 2 )) good.h5 >truncated.h5
cp good.h5 flipped.h5
"$py" -c "
import h5py; f = h5py.File('flipped.h5', 'r+'); d = f['state']; v = d[1000]; d[1000] = v ^ 0xFF"
echo "not hdf5" >text.h5
refused --restart "$tg" $TG --out c.h5 --restart truncated.h5
refused --restart "$tg" $TG --out c.h5 --restart flipped.h5
refused --restart "$tg" $TG --out c.h5 --restart text.h5
refused --restart "$tg" $TG --out c.h5 --restart missing.h5
refused --restart "$tg" $TG --out c.h5 --restart full.h5                  # a run file, not a checkpoint
refused --restart "$tg" ${TG/--n 96/--n 64} --out c.h5 --restart good.h5  # another configuration
refused --restart "$tg" $TG --re 200 --out c.h5 --restart good.h5
refused --restart "$ca" $CA --out a.h5 --restart good.h5                  # another case
refused --out "$tg" $TG --out a_full.h5 --restart good.h5                 # the run file of another run
refused --restart "$tg" ${TG/--t-end 0.4/--t-end 0.8} --out c.h5 --restart good.h5  # --t-end is configuration
refused --stop-at "$tg" $TG --out c.h5 --stop-at 0.1 --restart good.h5    # the checkpoint is there already
refused --checkpoint "$tg" $TG --out c.h5 --checkpoint ./c.h5             # the run file, spelled otherwise
refused --checkpoint "$tg" $TG --out r.h5.tmp --checkpoint r.h5           # its partial file would be the run file
refused --stop-at "$tg" $TG --out c.h5 --stop-at 0.5
refused --checkpoint "$tg" $TG --out c.h5 --checkpoint c.h5
refused --out "$tg" $TG --out /proc/lbstall.h5

# 6. Divergence: BGK at tau = 0.50001 and Mach 0.29 on 32^2 blows up near t = 13; exit 3,
# the message names the time and the cell, the file holds the samples so far and a last
# snapshot.
"$tg" --n 32 --tau 0.50001 --ma 0.29 --t-end 40 --quiet --threads 1 --out div.h5 2>div.txt; rc=$?
[ $rc -eq 3 ] || fail "divergence exit code $rc"
grep -q "diverged at t = .* at cell (" div.txt || fail "divergence message: $(cat div.txt)"
"$py" -c "
import h5py; f = h5py.File('div.h5', 'r'); print('diverged file readable:', f['timeseries/t'].shape[0], 'samples, diverged_at', f.attrs['diverged_at'])" || fail "diverged file unreadable"

# 7. A disk that fills up during the run: one line naming --out, exit 2 (no abort), and the
# file readable up to its last flush. Needs a small tmpfs (root with mount rights, as on the
# CI machine); skipped, and said so, where it cannot be mounted.
refused --out "$tg" $TG --out /dev/full
mkdir -p tiny
if mount -t tmpfs -o size=600k tmpfs tiny 2>/dev/null; then
  trap 'umount "$dir/tiny" 2>/dev/null; rm -rf "$dir"' EXIT
  "$tg" $TG --snapshot-every 0.05 --out tiny/full.h5 >out.txt 2>err.txt; rc=$?
  { [ $rc -eq 2 ] && [ "$(wc -l <err.txt)" -eq 1 ] && grep -q -- "--out" err.txt; } || fail "disk full: rc $rc, $(cat err.txt)"
  "$py" -c "
import h5py; f = h5py.File('tiny/full.h5', 'r'); print('disk full: file readable,', f['timeseries/t'].shape[0], 'samples')" \
    || fail "the run file on the full disk is unreadable"
  umount tiny
else
  echo "disk-full check skipped: cannot mount a tmpfs here"
fi

[ $fails -eq 0 ] && echo "all restart checks passed" || { echo "$fails failures"; exit 1; }
