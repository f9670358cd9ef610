#!/usr/bin/env bash
# Chute-flow benchmark: ballast against LAMMPS in the same run, best of R runs each, and the
# ratio ballast / LAMMPS in particle-steps per second. Builds nothing.
set -euo pipefail

usage() {
  cat <<'USAGE'
Usage: bench/chute/run.sh [--np N] [--repeat R] [--steps S] [BALLAST_BINARY]
  BALLAST_BINARY  default build/io/cli/ballast
  --np N          MPI ranks for both codes (default 1).
  --repeat R      runs per code, the best is reported (default 3)
  --steps S       time steps (default 5000, as in bench/chute/chute.yaml)
Environment: MPIRUN (default mpirun), and those of run_peers.sh (LMP, BALLAST_SHARED).
USAGE
}

die() {
  echo "run.sh: error: $*" >&2
  exit 2
}

script_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo_dir=$(cd "$script_dir/../.." && pwd)
np=1
repeat=3
steps=5000
ballast=$repo_dir/build/io/cli/ballast
mpirun_exe=${MPIRUN:-mpirun}

while [[ $# -gt 0 ]]; do
  case $1 in
    --np) np=${2:?--np needs a value}; shift 2 ;;
    --repeat) repeat=${2:?--repeat needs a value}; shift 2 ;;
    --steps) steps=${2:?--steps needs a value}; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    -*) usage >&2; die "unknown argument '$1'" ;;
    *) ballast=$1; shift ;;
  esac
done
for pair in "np:$np" "repeat:$repeat" "steps:$steps"; do
  [[ ${pair#*:} =~ ^[1-9][0-9]*$ ]] || die "--${pair%%:*} must be a positive integer, got '${pair#*:}'"
done
[[ -x $ballast ]] || die "ballast binary not found or not executable: $ballast"

ballast_np=1
launcher=()
if [[ $np -gt 1 ]]; then
  ballast_np=$np
  launcher=("$mpirun_exe" -np "$np")
  [[ $(id -u) -eq 0 ]] && launcher+=(--allow-run-as-root --oversubscribe)
fi

out_dir=$(mktemp -d "${TMPDIR:-/tmp}/ballast_chute.XXXXXX")
trap 'rm -rf "$out_dir"' EXIT

best() { sort -g | tail -n 1; }

# ballast prints "performance: ... = X particle-steps/s; ..." as its last line.
ballast_rates=()
ballast_phases=""
for ((run = 1; run <= repeat; ++run)); do
  line=$(${launcher[@]+"${launcher[@]}"} "$ballast" run "$script_dir/chute.yaml" --overwrite \
           --output "$out_dir/run$run" --quiet --set "stages.0.steps=$steps" | tail -n 1)
  rate=$(sed -n 's/.*= \([0-9.eE+-]*\) particle-steps\/s.*/\1/p' <<<"$line")
  [[ -n $rate ]] || die "no performance line from ballast: $line"
  echo "ballast run $run: $rate particle-steps/s" >&2
  ballast_rates+=("$rate")
  if [[ $(printf '%s\n' "${ballast_rates[@]}" | best) == "$rate" ]]; then
    ballast_phases=${line#*rebuilds; }
  fi
done
ballast_best=$(printf '%s\n' "${ballast_rates[@]}" | best)

lammps_lines=$("$script_dir/run_peers.sh" --codes lammps --np "$np" --steps "$steps" --repeat "$repeat")
echo "$lammps_lines" | sed 's/^/lammps: /' >&2
lammps_best=$(sed -n 's/.*particle_steps_per_s=\([0-9.eE+-]*\).*/\1/p' <<<"$lammps_lines" | best)
[[ -n $lammps_best ]] || die "no LAMMPS result"

printf '%-8s %5s %18s\n' code ranks particle-steps/s
printf '%-8s %5d %18.3e\n' ballast "$ballast_np" "$ballast_best"
printf '%-8s %5d %18.3e\n' lammps "$np" "$lammps_best"
awk -v b="$ballast_best" -v l="$lammps_best" 'BEGIN { printf "ratio ballast/lammps: %.2f\n", b / l }'
echo "ballast phases (best run): $ballast_phases"
