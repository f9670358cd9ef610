#!/usr/bin/env bash
# End to end at 2 ranks: run the tiny bonded scenario with snapshots, merge, check the merged files
# with the Python post-processing test, restart from the first snapshot (bit-identical end state),
# then check that merge refuses a missing rank file, a rank file of another run and a short
# dataset, naming each, and writes nothing for those steps.
#   snapshot_pipeline.sh BALLAST_BINARY PYTHON SOURCE_DIR
set -euo pipefail
ballast=$1
python=$2
source_dir=$3
mpi=(mpirun --oversubscribe)
[ "$(id -u)" -eq 0 ] && mpi+=(--allow-run-as-root)
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
scenario=$source_dir/tests/io/data/tiny_bonded.yaml
fail() { echo "snapshot_pipeline: $*" >&2; exit 1; }

"${mpi[@]}" -np 2 "$ballast" run "$scenario" --output "$scratch/run" --quiet >/dev/null
for step in 000000200 000000400 000000600; do
  for rank in 0000 0001; do
    [ -f "$scratch/run/snapshots/step_$step/rank_$rank.h5" ] || fail "rank_$rank.h5 of step $step missing"
  done
done
"$ballast" merge "$scratch/run"
BALLAST_RUN_DIR="$scratch/run" BALLAST_SOURCE_DIR="$source_dir" "$python" "$source_dir/tests/io/python/test_post.py"

# Restart at 2 ranks from step 200: the continued run ends bit-identical to the uninterrupted one.
"${mpi[@]}" -np 2 "$ballast" run "$scenario" --output "$scratch/restarted" --quiet \
  --restart "$scratch/run/snapshots/step_000000200" >/dev/null
"$ballast" merge "$scratch/restarted" >/dev/null
"$python" - "$scratch/run/merged/step_000000600.h5" "$scratch/restarted/merged/step_000000600.h5" <<'PY'
import sys, h5py, numpy as np
a, b = (h5py.File(p, "r") for p in sys.argv[1:3])
for name in ("spheres/id", "spheres/position", "spheres/velocity", "spheres/angular_velocity", "bonds/broken", "breaks/step"):
    if not np.array_equal(a[name][()], b[name][()]):
        sys.exit(f"restart: {name} differs from the uninterrupted run")
PY
# Restarting into the run that holds the snapshot (which --overwrite would delete) is refused.
if "$ballast" run "$scenario" --output "$scratch/run" --overwrite --restart "$scratch/run/snapshots/step_000000200" \
     >/dev/null 2>"$scratch/err"; then
  fail "a restart into its own run directory was accepted"
fi
grep -q "lies inside the output directory" "$scratch/err" || fail "unexpected refusal: $(cat "$scratch/err")"

# A second run into the same directory without --overwrite is refused before it writes anything.
if "${mpi[@]}" -np 2 "$ballast" run "$scenario" --output "$scratch/run" --quiet >/dev/null 2>"$scratch/err"; then
  fail "a second run overwrote the first one's snapshots"
fi
grep -q "already holds a run" "$scratch/err" || fail "unexpected refusal: $(cat "$scratch/err")"

# Broken steps: rank 1 missing at step 200, rank 1 of another scenario (other hash) at step 400,
# a short dataset at step 600. Nothing is merged and each fault is named.
"${mpi[@]}" -np 2 "$ballast" run "$scenario" --output "$scratch/other" --quiet --set stages.1.steps=400 >/dev/null
cp -r "$scratch/run/snapshots" "$scratch/broken-snapshots"
mkdir -p "$scratch/broken" && mv "$scratch/broken-snapshots" "$scratch/broken/snapshots"
rm "$scratch/broken/snapshots/step_000000200/rank_0001.h5"
cp "$scratch/other/snapshots/step_000000400/rank_0001.h5" "$scratch/broken/snapshots/step_000000400/rank_0001.h5"
# A dataset cut short at step 600 (rows no longer match the header's count).
"$python" - "$scratch/broken/snapshots/step_000000600/rank_0000.h5" <<'PY'
import sys, h5py
with h5py.File(sys.argv[1], "r+") as f:
    radius = f["spheres/radius"][()]
    del f["spheres/radius"]
    f["spheres/radius"] = radius[:-1]
PY
if "$ballast" merge "$scratch/broken" >"$scratch/out" 2>"$scratch/err"; then fail "merge accepted broken steps"; fi
grep -q "step_000000600/rank_0000.h5: dataset /spheres/radius has .* rows, expected" "$scratch/err" ||
  fail "short dataset not named: $(cat "$scratch/err")"
grep -q "step_000000200/rank_0001.h5: missing" "$scratch/err" || fail "missing rank not named: $(cat "$scratch/err")"
grep -q "step_000000400/rank_0001.h5: scenario hash" "$scratch/err" || fail "foreign rank not named: $(cat "$scratch/err")"
for step in 000000200 000000400 000000600; do
  [ ! -e "$scratch/broken/merged/step_$step.h5" ] || fail "a merged file was written for broken step $step"
done
echo "snapshot_pipeline: OK"
