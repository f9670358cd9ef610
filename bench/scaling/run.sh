#!/usr/bin/env bash
# Strong scaling 1 -> 2 ranks of ballast on the chamber-sized bonded system and on the chute,
# with LAMMPS on the chute in the same run. Prints particle-steps/s, parallel efficiency
# (rate at N ranks / (N x rate at 1 rank)) and ballast/LAMMPS ratios.
#   bench/scaling/run.sh [--repeat R] [--binary build/io/cli/ballast]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../.." && pwd)
binary="$repo/build/io/cli/ballast"
repeat=2
while [[ $# -gt 0 ]]; do
  case $1 in
    --repeat) repeat=$2; shift 2 ;;
    --binary) binary=$2; shift 2 ;;
    *) echo "run.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
mpi=(mpirun --oversubscribe)
[ "$(id -u)" -eq 0 ] && mpi+=(--allow-run-as-root)
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

# Best particle-steps/s of `repeat` runs of ballast on a scenario at np ranks.
ballast_rate() {
  local scenario=$1 np=$2 best=0 rate
  for ((k = 0; k < repeat; ++k)); do
    rate=$("${mpi[@]}" -np "$np" "$binary" run "$scenario" --quiet --overwrite --output "$scratch/run" |
           sed -n 's/.*= \([0-9.e+]*\) particle-steps\/s.*/\1/p')
    best=$(awk -v a="$best" -v b="$rate" 'BEGIN { print (b > a) ? b : a }')
  done
  echo "$best"
}

lammps_rate() {
  local np=$1
  "$repo/bench/chute/run_peers.sh" --np "$np" --codes lammps --repeat "$repeat" |
    sed -n 's/.*particle_steps_per_s=\([0-9.e+]*\).*/\1/p' | sort -g | tail -n 1
}

printf '%-16s %6s %18s %11s\n' system ranks particle-steps/s efficiency
for system in "$repo/bench/scaling/bonded_chamber.yaml" "$repo/bench/chute/chute.yaml"; do
  name=$(basename "$system" .yaml)
  r1=$(ballast_rate "$system" 1)
  r2=$(ballast_rate "$system" 2)
  printf '%-16s %6d %18.4g %11s\n' "$name" 1 "$r1" "-"
  printf '%-16s %6d %18.4g %10.1f%%\n' "$name" 2 "$r2" "$(awk -v a="$r1" -v b="$r2" 'BEGIN { print 100 * b / (2 * a) }')"
done
if command -v lmp >/dev/null; then
  l1=$(lammps_rate 1)
  l2=$(lammps_rate 2)
  printf '%-16s %6d %18.4g %11s\n' lammps-chute 1 "$l1" "-"
  printf '%-16s %6d %18.4g %10.1f%%\n' lammps-chute 2 "$l2" "$(awk -v a="$l1" -v b="$l2" 'BEGIN { print 100 * b / (2 * a) }')"
else
  echo "lmp not found: apt-get install lammps to compare with LAMMPS" >&2
fi
