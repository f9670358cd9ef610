#!/usr/bin/env bash
# Restarts across rank counts and after faults, at the process level:
#  1. a 2-rank run restarted on 1 rank, and a 1-rank run restarted on 2 ranks, end within the
#     1-vs-N tolerance of the uninterrupted run (max position difference < 1e-8 sphere diameter
#     after 400 steps of a fast squeeze: the runs differ only by force summation order, which
#     measured 1e-13 here);
#  2. a 2-rank run killed with SIGKILL while it runs keeps every complete snapshot readable, and
#     the run continues from the last complete one;
#  3. SIGTERM makes a 2-rank run write a final snapshot and exit cleanly, and it continues;
#  4. --stop-at-step stops a 2-rank run at that step with a snapshot there and status 0. Stopped at a
#     scheduled snapshot's step and continued, it ends bit-identical to the uninterrupted run;
#     stopped elsewhere, within the 1-vs-N tolerance (its extra neighbour rebuild may reorder sums;
#     measured: identical there too).
#     A stop step the snapshot has passed, or a run without snapshots, is refused by name.
#   restart_faults.sh BALLAST_BINARY PYTHON SOURCE_DIR
set -euo pipefail
ballast=$1
python=$2
source_dir=$3
mpi=(mpirun --oversubscribe)
[ "$(id -u)" -eq 0 ] && mpi+=(--allow-run-as-root)
scratch=$(mktemp -d)
trap 'pkill -9 -f "$scratch" 2>/dev/null || true; rm -rf "$scratch"' EXIT
scenario=$source_dir/tests/io/data/tiny_bonded.yaml
fail() { echo "restart_faults: $*" >&2; exit 1; }

# Largest position difference between two merged files, in sphere diameters (same IDs required).
compare() {
  "$python" - "$1" "$2" "$3" <<'PY'
import sys, h5py, numpy as np
a, b = (h5py.File(p, "r") for p in sys.argv[1:3])
if not np.array_equal(a["spheres/id"][()], b["spheres/id"][()]):
    sys.exit("restart: the sphere IDs differ")
d = np.abs(a["spheres/position"][()] - b["spheres/position"][()]).max() / 0.01
print(f"max position difference {d:.3g} diameters")
if not d < float(sys.argv[3]):
    sys.exit(f"restart: positions differ by {d:.3g} diameters (tolerance {sys.argv[3]})")
PY
}

# 1. Across rank counts.
for pair in "2 1" "1 2"; do
  set -- $pair
  "${mpi[@]}" -np "$1" "$ballast" run "$scenario" --output "$scratch/from$1" --quiet >/dev/null
  "${mpi[@]}" -np "$2" "$ballast" run "$scenario" --output "$scratch/to$2from$1" --quiet \
    --restart "$scratch/from$1/snapshots/step_000000200" >/dev/null
  "$ballast" merge "$scratch/from$1" >/dev/null
  "$ballast" merge "$scratch/to$2from$1" >/dev/null
  compare "$scratch/from$1/merged/step_000000600.h5" "$scratch/to$2from$1/merged/step_000000600.h5" 1e-8 ||
    fail "restart from $1 rank(s) on $2"
done

# A longer run with frequent snapshots for the fault cases.
long=(--set stages.1.steps=200000 --set output.snapshot_every=100
      --set stages.1.wall_motion.top.velocity=[0,0,-0.001] --set stages.1.wall_motion.bottom.velocity=[0,0,0.001])
wait_for_snapshots() {  # until at least $2 complete step directories exist in $1
  for _ in $(seq 1 600); do
    local n=0
    for d in "$1"/snapshots/step_*; do
      [ -f "$d/rank_0000.h5" ] && [ -f "$d/rank_0001.h5" ] && n=$((n + 1))
    done
    [ "$n" -ge "$2" ] && return 0
    sleep 0.1
  done
  fail "no snapshots appeared in $1"
}
last_complete() {
  local best=""
  for d in "$1"/snapshots/step_*; do
    [ -f "$d/rank_0000.h5" ] && [ -f "$d/rank_0001.h5" ] && best=$d
  done
  echo "$best"
}

# 2. SIGKILL every rank while the run goes on.
"${mpi[@]}" -np 2 "$ballast" run "$scenario" --output "$scratch/killed" --quiet "${long[@]}" >/dev/null 2>&1 &
runner=$!
wait_for_snapshots "$scratch/killed" 3
pkill -9 -f "ballast run $scenario --output $scratch/killed" || true
wait "$runner" 2>/dev/null || true
from=$(last_complete "$scratch/killed")
[ -n "$from" ] || fail "no complete snapshot survived the kill"
continue_from() {  # restart from $1 into $2 with the same overrides; it must write a later snapshot
  local start
  start=$(basename "$1" | sed 's/step_0*//')
  "${mpi[@]}" -np 2 "$ballast" run "$scenario" --output "$2" "${long[@]}" --restart "$1" >"$2.out" 2>&1 &
  local pid=$!
  for _ in $(seq 1 600); do
    local latest
    latest=$(last_complete "$2")
    if [ -n "$latest" ] && [ "$(basename "$latest" | sed 's/step_0*//')" -gt "$start" ]; then
      kill -TERM "$pid"
      wait "$pid" || true
      grep -q "restart: from" "$2.out" || fail "the continuation from $1 did not say where it restarted"
      return 0
    fi
    sleep 0.1
  done
  fail "the continuation from $1 wrote no later snapshot: $(grep -m3 error "$2.out")"
}
continue_from "$from" "$scratch/after_kill"

# 3. SIGTERM: a final snapshot, a clean exit, a continuation.
"${mpi[@]}" -np 2 "$ballast" run "$scenario" --output "$scratch/termed" "${long[@]}" >"$scratch/term.out" 2>&1 &
runner=$!
wait_for_snapshots "$scratch/termed" 2
kill -TERM "$runner"
status=0
wait "$runner" || status=$?
grep -q "snapshot: stopped at step" "$scratch/term.out" || fail "no final snapshot on SIGTERM: $(cat "$scratch/term.out")"
# Each rank exits with 130 (stopped by a signal); mpirun reports that as a failure of the job.
[ "$status" -ne 0 ] || fail "a run stopped by SIGTERM exited with status 0"
grep -q "stopped by signal at step" "$scratch/term.out" || fail "no clean stop message: $(cat "$scratch/term.out")"
final=$(sed -n 's/.*state written to \(.*\)$/\1/p' "$scratch/term.out" | tail -n 1)
[ -f "$final/rank_0000.h5" ] && [ -f "$final/rank_0001.h5" ] || fail "final snapshot $final incomplete"
continue_from "$final" "$scratch/after_term"

# 4. --stop-at-step, against the uninterrupted 2-rank run of case 1 ($scratch/from2).
for stop in 400 333; do
  out=$scratch/stop$stop
  status=0
  "${mpi[@]}" -np 2 "$ballast" run "$scenario" --output "$out" --stop-at-step "$stop" >"$out.out" 2>&1 || status=$?
  [ "$status" -eq 0 ] || fail "--stop-at-step $stop exited with status $status: $(tail -3 "$out.out")"
  grep -q "stopped at step $stop (--stop-at-step)" "$out.out" || fail "--stop-at-step $stop: no stop message"
  snap=$out/snapshots/$(printf 'step_%09d' "$stop")
  [ -f "$snap/rank_0000.h5" ] && [ -f "$snap/rank_0001.h5" ] || fail "--stop-at-step $stop: no snapshot $snap"
  [ ! -e "$out/snapshots/step_000000600" ] || fail "--stop-at-step $stop ran on to the end"
  "${mpi[@]}" -np 2 "$ballast" run "$scenario" --output "$out.cont" --restart "$snap" --quiet >/dev/null
  "$ballast" merge "$out.cont" >/dev/null
  [ "$stop" -eq 400 ] && tol=1e-300 || tol=1e-8  # 1e-300: nothing but an exact match passes
  compare "$scratch/from2/merged/step_000000600.h5" "$out.cont/merged/step_000000600.h5" "$tol" ||
    fail "the continuation after --stop-at-step $stop"
done
status=0
"${mpi[@]}" -np 2 "$ballast" run "$scenario" --output "$scratch/stop_passed" --restart "$scratch/stop400/snapshots/step_000000400" \
  --stop-at-step 350 >"$scratch/stop_passed.out" 2>&1 || status=$?
[ "$status" -ne 0 ] && grep -q "stop-at-step 350: the snapshot .* is already at step 400" "$scratch/stop_passed.out" ||
  fail "a stop step before the snapshot's was not refused: $(tail -3 "$scratch/stop_passed.out")"
status=0
"${mpi[@]}" -np 2 "$ballast" run "$scenario" --output "$scratch/stop_nosnap" --set output.snapshot_every=0 \
  --stop-at-step 100 >"$scratch/stop_nosnap.out" 2>&1 || status=$?
[ "$status" -ne 0 ] && grep -q "leaves no state to continue from: set output.snapshot_every > 0" "$scratch/stop_nosnap.out" ||
  fail "--stop-at-step without snapshots was not refused: $(tail -3 "$scratch/stop_nosnap.out")"
status=0
"$ballast" run "$scenario" --output "$scratch/stop_bad" --stop-at-step 12x >"$scratch/stop_bad.out" 2>&1 || status=$?
[ "$status" -ne 0 ] && grep -q "needs a positive whole number of steps, not '12x'" "$scratch/stop_bad.out" ||
  fail "a malformed --stop-at-step was not refused: $(tail -3 "$scratch/stop_bad.out")"
echo "restart_faults: OK"
