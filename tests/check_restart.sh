#!/usr/bin/env bash
# Long runs survive (issue 7, issue 15): checkpoint/restart is bitwise (also across thread
# counts), a killed run's file stays readable, SIGTERM and SIGINT checkpoint and stop,
# damaged or foreign checkpoints are refused, and a diverging run (Taylor-Green and a body
# case) stops with a message and a valid file. The disk-full case is check_disk_full.sh.
# usage: check_restart.sh TAYLOR_GREEN CASE_A CYLINDER STATIC_AIRFOIL POSTPROC_DIR
set -u
tg=$1; ca=$2; cy=$3; sa=$4; post=$5
py=/usr/bin/python3; [ -x "$py" ] || py=python3
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
cd "$dir"
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
section() { echo "== $* (at ${SECONDS} s)"; }  # the log shows where the time goes

# same A B [ATTR...]: bitwise equality of two run files. Every group, dataset and
# attribute (of the root, of every group and of every dataset) must be in both files, and
# each dataset and attribute must have the same stored type, shape and bytes: -0.0 is not
# 0.0 and a NaN's payload counts. Root attributes named after B are excused, for a
# comparison across thread counts ("threads"), beside those always excused below.
same() {
  "$py" - "$@" <<'PY'
import sys, h5py, numpy as np
# Every flag is a root attribute of the run file (cases/driver/run_support.cpp, write_parameters),
# with the values of the file's last invocation; only flags a restart may change
# (kRestartFree, cases/driver/checkpoint.cpp) can differ between an uninterrupted and a restarted
# run. These three always do here:
#   out         the two runs write files of different names;
#   checkpoint  defaults to the --out name with .checkpoint.h5, so differs with it;
#   restart     "" in the uninterrupted run, the checkpoint's name in the restarted one.
# config_toml, the options as a config file, holds the same flags: compared line by line
# without the excused flags' lines.
EXCUSED = {"out", "checkpoint", "restart"} | set(sys.argv[3:])
a, b = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
bad = []

def config_lines(f):
    text = f.attrs.get("config_toml")
    text = text.decode() if isinstance(text, bytes) else text
    return None if text is None else [l for l in text.split("\n") if l.split(" = ", 1)[0] not in EXCUSED]

if config_lines(a) is None or config_lines(b) is None:
    bad.append("/@config_toml missing")
elif config_lines(a) != config_lines(b):
    bad.append("/@config_toml differs beyond the excused flags")

def image(value):
    v = np.asarray(value)
    if v.dtype.kind == "O":  # variable-length strings: their text (the array holds pointers)
        return v.dtype.str, v.shape, repr(v.tolist()).encode()
    return v.dtype.str, v.shape, v.tobytes()

def attrs(oa, ob, path, excused):
    na, nb = set(oa.attrs) - excused, set(ob.attrs) - excused
    bad.extend(f"{path}@{k}: only in {sys.argv[1] if k in na else sys.argv[2]}" for k in sorted(na ^ nb))
    for k in sorted(na & nb):
        ia = str(oa.attrs.get_id(k).dtype), oa.attrs.get_id(k).shape, image(oa.attrs[k])
        ib = str(ob.attrs.get_id(k).dtype), ob.attrs.get_id(k).shape, image(ob.attrs[k])
        if ia != ib:
            bad.append(f"{path}@{k}: {oa.attrs[k]!r} vs {ob.attrs[k]!r}")

def dataset(da, db, path):
    attrs(da, db, path, set())
    va, vb = da[()], db[()]
    if (str(da.dtype), da.shape) != (str(db.dtype), db.shape):
        bad.append(f"{path}: {da.dtype}{da.shape} vs {db.dtype}{db.shape}")
    elif image(va) != image(vb):
        if va.dtype.kind == "O":
            bad.append(f"{path}: text differs")
        else:  # how many values differ in their bits
            ba = va.reshape(-1).view(np.uint8).reshape(va.size, -1)
            bb = vb.reshape(-1).view(np.uint8).reshape(vb.size, -1)
            bad.append(f"{path}: {np.count_nonzero((ba != bb).any(axis=1))} of {va.size} values differ")

def walk(ga, gb, path):
    attrs(ga, gb, path or "/", EXCUSED | {"config_toml"} if path == "" else set())
    bad.extend(f"{path}/{k}: only in {sys.argv[1] if k in ga else sys.argv[2]}" for k in sorted(set(ga) ^ set(gb)))
    for k in sorted(set(ga) & set(gb)):
        xa, xb, p = ga[k], gb[k], path + "/" + k
        if isinstance(xa, h5py.Group) and isinstance(xb, h5py.Group):
            walk(xa, xb, p)
        elif isinstance(xa, h5py.Dataset) and isinstance(xb, h5py.Dataset):
            dataset(xa, xb, p)
        else:
            bad.append(f"{p}: a group in one file, a dataset in the other")

walk(a, b, "")
if bad:
    print(f"differ ({len(bad)}):", bad[:8])
    sys.exit(1)
print(f"bitwise equal: {sys.argv[1]} {sys.argv[2]} ({a['timeseries/t'].shape[0]} samples; "
      f"root attributes excused: {', '.join(sorted(EXCUSED))})")
PY
}

# signal_at SIGNAL T CHECKPOINT ERRFILE COMMAND...: runs COMMAND (stderr into ERRFILE) and
# sends it SIGNAL as soon as its periodic checkpoint CHECKPOINT holds simulated time >= T,
# so the signal lands mid-run on a slow machine and a fast one alike (a fixed sleep may land
# before the handler is installed or after the run has ended). SIGINT is at its default in
# the child, as for a program started from a terminal (a job a script starts with & has it
# ignored). Prints how the process ended: "exit N", "signal N", or "ended before the signal".
signal_at() {
  "$py" - "$@" <<'PY'
import signal, subprocess, sys, time, h5py
sig, t_at, checkpoint, err, cmd = getattr(signal, "SIG" + sys.argv[1]), float(sys.argv[2]), sys.argv[3], sys.argv[4], sys.argv[5:]
with open(err, "w") as e:
    p = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stderr=e,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    sent = False
    while p.poll() is None and not sent:
        try:
            with h5py.File(checkpoint, "r") as f:
                t = float(f.attrs["t"])
            if t >= t_at:
                p.send_signal(sig)
                sent = True
                print(f"  {sig.name} sent after the checkpoint of t = {t:.4g}", file=sys.stderr)
        except (OSError, KeyError):  # not there yet (it appears by a rename, complete)
            pass
        time.sleep(0.01)
    rc = p.wait()
print("ended before the signal" if not sent else f"signal {-rc}" if rc < 0 else f"exit {rc}")
PY
}

# samples FILE: the length of FILE's time series.
samples() { "$py" -c "import h5py, sys; print(h5py.File(sys.argv[1], 'r')['timeseries/t'].shape[0])" "$1"; }

section 1 stop and restart
# 1. taylor_green: --stop-at then --restart equals the uninterrupted run, bitwise.
TG="--n 96 --t-end 0.4 --snapshot-every 0.1 --quiet --threads 1"
"$tg" $TG --out full.h5 || fail "taylor_green full run"
"$tg" $TG --out part.h5 --stop-at 0.17 2>stop.txt || fail "taylor_green --stop-at"
grep -q "continue with the same flags and --restart" stop.txt || fail "no continue message: $(cat stop.txt)"
"$tg" $TG --out part.h5 --restart part.checkpoint.h5 || fail "taylor_green restart"
same full.h5 part.h5 || fail "taylor_green restart not bitwise"

# The comparator itself can fail: copies of full.h5 with one value turned from 0.0 into
# -0.0 (equal as numbers, not in their bits), a root attribute one ulp off, an attribute
# missing in the second file, and one only in the second. Each must be rejected, naming
# what was altered.
"$py" - <<'PY'
import shutil, h5py, numpy as np
for name in ("neg0", "ulp", "fewer", "more"):
    shutil.copy("full.h5", f"self_{name}.h5")
with h5py.File("self_neg0.h5", "r+") as f:
    t = f["timeseries/t"]
    assert t[0] == 0 and not np.signbit(t[0]), "t[0] is not +0.0"
    t[0] = -0.0
with h5py.File("self_ulp.h5", "r+") as f:
    f.attrs["re"] = np.nextafter(f.attrs["re"], np.inf)
with h5py.File("self_fewer.h5", "r+") as f:
    del f["snapshots/000001"].attrs["t"]
with h5py.File("self_more.h5", "r+") as f:
    f["timeseries"].attrs["note"] = "extra"
PY
for alt in "neg0 /timeseries/t:" "ulp /@re:" "fewer /snapshots/000001@t: only in full.h5" "more /timeseries@note: only in self_more.h5"; do
  name=${alt%% *}; what=${alt#* }
  if same full.h5 self_$name.h5 >self.txt; then
    fail "same() accepts self_$name.h5"
  else
    grep -qF "$what" self.txt || fail "same() rejects self_$name.h5 without naming '$what': $(cat self.txt)"
  fi
done

# The other body cases likewise: an oscillating cylinder (moving walls, refill, the
# impulse spreader's memory) and a static airfoil on two levels with snapshots.
CY="--setup unconfined --motion oscillating --cells-per-diameter 16 --domain-x 12 --domain-y 8 --center-x 5 --levels 2 --re 100 --t-end 1.5 --quiet --threads 1"
"$cy" $CY --out cy_full.h5 && "$cy" $CY --out cy_part.h5 --stop-at 0.6 2>/dev/null \
  && "$cy" $CY --out cy_part.h5 --restart cy_part.checkpoint.h5 && same cy_full.h5 cy_part.h5 || fail "cylinder restart"
SA="--cells-per-chord 32 --levels 2 --domain 6 --sponge 1 --alpha 8 --t-end 1 --snapshot-every 0.5 --quiet --threads 1"
"$sa" $SA --out sa_full.h5 && "$sa" $SA --out sa_part.h5 --stop-at 0.4 2>/dev/null \
  && "$sa" $SA --out sa_part.h5 --restart sa_part.checkpoint.h5 && same sa_full.h5 sa_part.h5 || fail "static_airfoil restart"

# A stop between output samples (cylinder samples every 1 D/U, stops at 1.3), and a
# SIGTERM while case_a settles at alpha0 before t = 0 (sent after its checkpoint of
# t = -1.5, periodic ones every 0.5 from t = -2): checkpoints there, and the restarts equal
# the uninterrupted runs.
CY2="--cells-per-diameter 10 --t-end 3 --sample-every 1 --quiet --threads 1"
"$cy" $CY2 --out cy2_full.h5 && "$cy" $CY2 --out cy2.h5 --stop-at 1.3 2>stop2.txt && [ -f cy2.checkpoint.h5 ] \
  && "$cy" $CY2 --out cy2.h5 --restart cy2.checkpoint.h5 && same cy2_full.h5 cy2.h5 || fail "cylinder stop between samples"
CA2="--preset quick --nose-levels 0 --t-settle 2 --t-end 0.3 --t-warm 0.1 --threads 1 --quiet"
"$ca" $CA2 --out st_full.h5 || fail "case_a settle run"
res=$(signal_at TERM -1.5 st.checkpoint.h5 st.txt "$ca" $CA2 --out st.h5 --checkpoint-every 0.5)
{ [ "$res" = "exit 143" ] && grep -q "terminated (SIGTERM) at t = -" st.txt; } || fail "SIGTERM while settling: $res, $(cat st.txt)"
"$ca" $CA2 --out st.h5 --restart st.checkpoint.h5 && same st_full.h5 st.h5 || fail "restart from the settling phase"

section 2 SIGKILL
# 2. Killed with SIGKILL in the middle of its output (a long run writing samples every 64
# steps, periodic checkpoints every 0.05), after its checkpoints of t = 0.1, 0.5 and 0.9 of
# 1.2: the file holds fewer samples than the uninterrupted run (else the kill came after
# the end and tested nothing), opens in h5py and the postproc script, and a restart from the
# last periodic checkpoint (older than the file's last samples) equals the uninterrupted run.
TG2="--n 256 --t-end 1.2 --sample-every 0.0025 --snapshot-every 0.2 --quiet --threads 1"
"$tg" $TG2 --out long_full.h5 || fail "long full run"
n_full=$(samples long_full.h5)
for at in 0.1 0.5 0.9; do
  rm -f killed.h5 killed.checkpoint.h5
  res=$(signal_at KILL $at killed.checkpoint.h5 /dev/null "$tg" $TG2 --out killed.h5 --checkpoint-every 0.05)
  [ "$res" = "signal 9" ] || fail "SIGKILL at t = $at: $res"
  "$py" -c "
import h5py, sys
f = h5py.File('killed.h5', 'r'); n = f['timeseries/t'].shape[0]
assert all(f['timeseries'][k].shape[0] == n for k in f['timeseries']), 'ragged series'
assert 0 < n < $n_full, f'{n} samples, the uninterrupted run $n_full: not killed mid-run'
print('killed after t = $at: readable,', n, 'of $n_full samples,', len(f['snapshots']), 'snapshots')
" || fail "file killed after t = $at unreadable or not cut short"
  "$py" "$post/plot_vorticity.py" killed.h5 --out killed.png >/dev/null 2>&1 || fail "postproc cannot read the killed file (t = $at)"
  if [ -f killed.checkpoint.h5 ]; then
    "$tg" $TG2 --out killed.h5 --restart killed.checkpoint.h5 || fail "restart after kill (t = $at)"
    same long_full.h5 killed.h5 || fail "restart after kill (t = $at) not bitwise"
  else
    fail "no checkpoint after t = $at"
  fi
done

section 3 SIGTERM, SIGINT
# 3. SIGTERM and SIGINT (^C) mid-run, after the periodic checkpoint of t = 0.3 of 1.2: a
# final checkpoint (later than that one), a message, exit 128 + 15 or 128 + 2 (an exit
# code, not death by the signal: the handler ran), fewer samples than the uninterrupted
# run; the restart completes it bitwise.
for sig in TERM:143:terminated INT:130:interrupted; do
  IFS=: read -r name code word <<<"$sig"
  rm -f sig.h5 sig.checkpoint.h5
  res=$(signal_at $name 0.3 sig.checkpoint.h5 sig.txt "$tg" $TG2 --out sig.h5 --checkpoint-every 0.05)
  [ "$res" = "exit $code" ] || fail "SIG$name: $res (expected exit $code), $(cat sig.txt)"
  grep -q "$word (SIG$name) at t = .*checkpoint 'sig.checkpoint.h5' written" sig.txt || fail "no SIG$name message: $(cat sig.txt)"
  t_msg=$(sed -n 's/.*(SIG[A-Z]*) at t = \([^;]*\);.*/\1/p' sig.txt)
  "$py" -c "
import h5py; t = h5py.File('sig.checkpoint.h5', 'r').attrs['t']; n = h5py.File('sig.h5', 'r')['timeseries/t'].shape[0]
# The message prints t to 6 significant digits: the checkpoint is the one it announced.
assert abs(t - float('${t_msg:-nan}')) <= 1e-5 * t, f'the checkpoint of t = {t} is not the one SIG$name wrote'
assert t > 0.3 and n < $n_full, f'checkpoint at t = {t}, {n} samples, the uninterrupted run $n_full: not mid-run'
print('SIG$name: checkpoint at t =', t, 'with', n, 'of $n_full samples')" || fail "SIG$name checkpoint or file"
  "$tg" $TG2 --out sig.h5 --restart sig.checkpoint.h5 && same long_full.h5 sig.h5 || fail "restart after SIG$name"
done

section 4 case_a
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
# The same run twice writes the same checkpoint, byte for byte: the state image holds no
# uninitialised padding (boundary/links.hpp Link and control/tracker.hpp's State name and
# zero theirs; before, 4-64 bytes of each image differed between two runs of one binary).
if [ "$stop" != none ]; then
  "$ca" $CA --out a_twice.h5 --stop-at $stop 2>/dev/null || fail "case_a --stop-at, twice"
  "$py" - a_part.checkpoint.h5 a_twice.checkpoint.h5 <<'PY' || fail "two runs of case_a wrote different checkpoints"
import sys, h5py, numpy as np
a, b = (h5py.File(p, "r") for p in sys.argv[1:3])
x, y = a["state"][()], b["state"][()]
differ = np.count_nonzero(x != y) if x.shape == y.shape else -1
print(f"case_a checkpoint twice: {x.size} bytes, {differ} differ, checksums {a.attrs['checksum']} / {b.attrs['checksum']}")
sys.exit(0 if differ == 0 and a.attrs["checksum"] == b.attrs["checksum"] else 1)
PY
fi
"$ca" $CA --out a_part.h5 --restart a_part.checkpoint.h5 || fail "case_a restart"
same a_full.h5 a_part.h5 || fail "case_a restart not bitwise"
# Resumed from a checkpoint older than the file's trigger and stopped before the trigger
# comes again, the file holds no trigger: count 0 and none of the per-event arrays the cut
# part wrote (stop at 0.5, keep that checkpoint, run on past the trigger at t = 0.67 to
# 0.9, resume from the kept one, stop at 0.6).
rm -f s.h5 s.checkpoint.h5
"$ca" $CA --out s.h5 --stop-at 0.5 2>/dev/null && cp s.checkpoint.h5 s_pre.h5 \
  && "$ca" $CA --out s.h5 --restart s.checkpoint.h5 --stop-at 0.9 2>/dev/null \
  && "$py" -c "import h5py; assert 't_trigger_all' in h5py.File('s.h5', 'r')['events'].attrs" \
  && "$ca" $CA --out s.h5 --restart s_pre.h5 --stop-at 0.6 2>/dev/null \
  && "$py" -c "
import h5py; e = h5py.File('s.h5', 'r')['events'].attrs
stale = [k for k in e if k.endswith('_all')]
assert e['count'] == 0 and not stale, (e['count'], stale)
print('case_a resumed before its trigger: no stale events')" || fail "stale /events after a restart from before the trigger"

# The study's run file killed mid-run (SIGKILL after a checkpoint of t >= 0.3 of 3, its
# snapshots every 0.1): cut short, and h5py and postproc/plot_study.py read it.
res=$(signal_at KILL 0.3 a_killed.checkpoint.h5 /dev/null "$ca" ${CA/--t-end 1.2/--t-end 3} --snapshot-every 0.1 \
      --checkpoint-every 0.4 --out a_killed.h5)
[ "$res" = "signal 9" ] || fail "case_a SIGKILL: $res"
"$py" -c "
import h5py; t = h5py.File('a_killed.h5', 'r')['timeseries/t'][-1]
assert t < 3, f'last sample at t = {t}: the run was not cut short'
print('case_a killed: last sample at t =', t)" || fail "case_a killed file not cut short"
"$py" "$post/plot_study.py" --baseline a_killed.h5 --out-prefix a_killed_fig >plot.txt 2>&1 \
  && echo "case_a killed: plot_study reads it" || fail "plot_study cannot read the killed case_a file: $(tail -3 plot.txt)"

section 5 thread counts
# 5. Thread counts. The results do not depend on them (the walls' link lists are joined in
# the serial order, boundary/wall.cpp collect_in_order; lbm/grid.cpp; the unit test
# MovingBody.PitchingAirfoilIsBitwiseTheSameAtAnyThreadCount covers 16 steps of a body), so
# a run at 2 threads, a checkpoint of 2 threads restarted at 2, and one of 1 thread
# restarted at 2 all equal the 1-thread run bitwise: taylor_green, and a short case_a (its
# nose levels, walls, link lists rebuilt as the body turns, the controller; settling
# included). The 2-thread commands wait passively: the 2 cores are shared (ctest -j2), and
# threads spinning for a descheduled one made a 0.4-long case_a run 3x slower (31 s against
# 9.7 s on a loaded machine); the wait policy changes no arithmetic (the comparisons would
# see it).
cores=$(env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT nproc)  # nproc itself honours OMP_NUM_THREADS
[ "$cores" -ge 2 ] || fail "the thread checks need 2 cores, this machine has $cores"
two() { OMP_NUM_THREADS=2 OMP_WAIT_POLICY=passive "$@" --threads 2; }
TGT="--n 96 --t-end 0.4 --snapshot-every 0.1 --quiet"
CAT="--preset quick --t-end 0.3 --t-settle 0.1 --t-warm 0.1 --quiet"
for c in "$tg:TGT:0.17" "$ca:CAT:0.15"; do
  IFS=: read -r bin flags at <<<"$c"; flags=${!flags}; n=$(basename "$bin")
  "$bin" $flags --threads 1 --out ${n}_t1.h5 || fail "$n at 1 thread"
  two "$bin" $flags --out ${n}_t2.h5 2>warn.txt || fail "$n at 2 threads"
  [ -s warn.txt ] && fail "$n at 2 threads: $(cat warn.txt)"  # e.g. capped at fewer cores
  same ${n}_t1.h5 ${n}_t2.h5 threads || fail "$n: 2 threads differ from 1"
  two "$bin" $flags --out ${n}_22.h5 --stop-at $at 2>/dev/null && two "$bin" $flags --out ${n}_22.h5 --restart ${n}_22.checkpoint.h5 \
    && same ${n}_t2.h5 ${n}_22.h5 || fail "$n: 2-thread restart of a 2-thread checkpoint differs"
  "$bin" $flags --threads 1 --out ${n}_12.h5 --stop-at $at 2>/dev/null && two "$bin" $flags --out ${n}_12.h5 --restart ${n}_12.checkpoint.h5 \
    && same ${n}_t1.h5 ${n}_12.h5 threads || fail "$n: 2-thread restart of a 1-thread checkpoint differs"
done

section 6 refused
# 6. Damaged, foreign and mismatched checkpoints, and run files: exit 2, one line naming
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
refused --out "$tg" $TG --out /dev/full

section 7 divergence
# 7. Divergence: BGK at tau = 0.50001 and Mach 0.29 on 32^2 blows up near t = 13; exit 3,
# the message names the time and the cell, the file holds the samples so far and a last
# snapshot.
"$tg" --n 32 --tau 0.50001 --ma 0.29 --t-end 40 --quiet --threads 1 --out div.h5 2>div.txt; rc=$?
[ $rc -eq 3 ] || fail "divergence exit code $rc"
grep -q "diverged at t = .* at cell (" div.txt || fail "divergence message: $(cat div.txt)"
"$py" -c "
import h5py; f = h5py.File('div.h5', 'r'); print('diverged file readable:', f['timeseries/t'].shape[0], 'samples, diverged_at', f.attrs['diverged_at'])" || fail "diverged file unreadable"

# A body case made unstable on purpose: a static airfoil at Re = 1e6 and Mach 0.29 on 32
# cells per chord (tau - 1/2 = 1.6e-5) with the recursive-regularized operator, which does
# not hold it (KBC is the one that runs such Re, docs/methods.md), blows up near t = 2.3 of 4.
# Exit 3; the message names the level and the place in x/c, y/c from the pivot, and the
# run file holds the same in /divergence, its samples up to then and a last snapshot.
"$sa" --cells-per-chord 32 --levels 2 --domain 6 --sponge 1 --alpha 20 --collision rr --re 1e6 --ma 0.29 \
  --t-end 4 --quiet --threads 1 --out sdiv.h5 2>sdiv.txt; rc=$?
[ $rc -eq 3 ] || fail "static_airfoil divergence exit code $rc: $(cat sdiv.txt)"
pos=$(sed -n 's/.*diverged at t = \([^:]*\): .* on level \([0-9]*\) at x\/c = \([-+.0-9]*\), y\/c = \([-+.0-9]*\) from the pivot.*/\1 \2 \3 \4/p' sdiv.txt)
[ -n "$pos" ] || fail "static_airfoil divergence message: $(cat sdiv.txt)"
"$py" - sdiv.h5 $pos <<'PY' || fail "static_airfoil diverged file: /divergence, samples or snapshot"
import sys, h5py
t_msg, level, x, y = float(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5])
f = h5py.File(sys.argv[1], "r"); d = f["divergence"].attrs
# The message prints 6 significant digits of t and 4 decimals of x/c, y/c: equal to those.
assert abs(d["t"] - t_msg) <= 1e-5 * d["t"] and d["level"] == level, (dict(d), t_msg, level)
assert abs(d["x"] - x) <= 5e-5 and abs(d["y"] - y) <= 5e-5 and d["unit"] == "c", (dict(d), x, y)
assert abs(x) <= 3 and abs(y) <= 3, "outside the 6-chord domain round the pivot"
ts = f["timeseries/t"]
assert 0 < ts[-1] <= d["t"] < 4, (ts[-1], d["t"])
assert len(f["snapshots"]) >= 1, "no last snapshot"
print(f"static_airfoil diverged at t = {d['t']:.4g} ({d['what']}) on level {level} at x/c = {x:+.4f}, "
      f"y/c = {y:+.4f}; {ts.shape[0]} samples and {len(f['snapshots'])} snapshot(s) readable")
PY

section end
[ $fails -eq 0 ] && echo "all restart checks passed" || { echo "$fails failures"; exit 1; }
