#!/usr/bin/env bash
# Weak-scaling check with oversubscribed ranks: a bonded block whose length grows with the rank
# count (the same work per rank), run at 1, 2, 4 and 8 ranks. Checks correctness (sphere and bond
# counts equal the lattice's closed-form counts) and prints the communication volume per rank,
# which should stay flat when the decomposition cuts the block into equal slabs. On a 2-core
# machine the wall time of 4 and 8 ranks is meaningless; the counts and volumes are not.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../.." && pwd)
binary=${1:-$repo/build/io/cli/ballast}
mpi=(mpirun --oversubscribe)
[ "$(id -u)" -eq 0 ] && mpi+=(--allow-run-as-root)
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

r=0.005
per_rank=10   # lattice columns along x per rank
ny=10; nz=10
status=0
printf '%5s %8s %8s %10s %28s\n' ranks spheres bonds expected "bytes/step per rank (min..max)"
for np in 1 2 4 8; do
  nx=$((per_rank * np))
  hx=$(awk -v n="$nx" -v r="$r" 'BEGIN { printf "%.6f", 2 * r * n }')
  hy=$(awk -v n="$ny" -v r="$r" 'BEGIN { printf "%.6f", 2 * r * n }')
  hz=$(awk -v n="$nz" -v r="$r" 'BEGIN { printf "%.6f", 2 * r * n }')
  out=$("${mpi[@]}" -np "$np" "$binary" run "$repo/bench/bonded_block/bonded_block.yaml" --overwrite \
        --output "$scratch/w$np" \
        --set "particles.0.hi=[$hx,$hy,$hz]" --set "domain.hi=[$(awk -v h="$hx" 'BEGIN{print h+0.01}'),$hy,$hz]" \
        --set "walls.top.point=[0,0,$hz]" --set stages.1.steps=200)
  spheres=$(tail -n 1 "$scratch/w$np/timeseries.csv" | cut -d, -f13)
  bonds=$(tail -n 1 "$scratch/w$np/timeseries.csv" | awk -F, '{ print $16 + $17 }')
  # A cubic lattice of nx * ny * nz touching spheres has 3 n - (ny nz + nx nz + nx ny) bonds.
  expected=$((3 * nx * ny * nz - ny * nz - nx * nz - nx * ny))
  volume=$(echo "$out" | sed -n 's/.*sent \([0-9.e+]*\.\.[0-9.e+]*\) bytes\/step.*/\1/p')
  printf '%5d %8d %8d %10d %28s\n' "$np" "$spheres" "$bonds" "$expected" "$volume"
  if [ "$spheres" -ne $((nx * ny * nz)) ] || [ "$bonds" -ne "$expected" ]; then
    echo "weak.sh: wrong counts at $np ranks" >&2
    status=1
  fi
done
exit $status
