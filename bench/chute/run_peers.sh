#!/usr/bin/env bash
# Runs the peer codes (LAMMPS, LIGGGHTS) on the shared chute-flow benchmark and prints one line
# per run: code, ranks, atoms, steps, loop time and particle-steps per second (N*S/T from
# "Loop time of T on P procs for S steps with N atoms"). Installs nothing; see usage below.
set -euo pipefail

usage() {
  cat <<'EOF'
Usage: bench/chute/run_peers.sh [--np N] [--steps S] [--data FILE] [--codes "lammps liggghts"]
                                [--repeat R] [--keep]
  --np N       MPI ranks (env NP, default 1)
  --steps S    time steps to run (env NSTEPS, default 5000)
  --data FILE  data file in the benchmark folder (env DATA, default data.chute32k)
  --codes LIST codes to run, any of lammps liggghts (env CODES, default "lammps liggghts")
  --repeat R   runs per code (env REPEAT, default 1); one output line per run
  --keep       keep the temporary run folder with the logs (its path goes to stderr)
Environment: BALLAST_SHARED (shared folder, default <repo>/../shared), LMP (default lmp),
LIGGGHTS (default liggghts), MPIRUN (default mpirun).
Needs: sudo apt-get install -y lammps liggghts openmpi-bin
EOF
}

die() {
  echo "run_peers.sh: error: $*" >&2
  exit 2
}

script_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo_dir=$(cd "$script_dir/../.." && pwd)
shared_dir=${BALLAST_SHARED:-$repo_dir/../shared}
bench_dir=$shared_dir/bench/chute

np=${NP:-1}
steps=${NSTEPS:-5000}
data=${DATA:-data.chute32k}
codes=${CODES:-lammps liggghts}
repeat=${REPEAT:-1}
keep=0
lmp_exe=${LMP:-lmp}
liggghts_exe=${LIGGGHTS:-liggghts}
mpirun_exe=${MPIRUN:-mpirun}

while [[ $# -gt 0 ]]; do
  case $1 in
    --np) np=${2:?--np needs a value}; shift 2 ;;
    --steps) steps=${2:?--steps needs a value}; shift 2 ;;
    --data) data=${2:?--data needs a value}; shift 2 ;;
    --codes) codes=${2:?--codes needs a value}; shift 2 ;;
    --repeat) repeat=${2:?--repeat needs a value}; shift 2 ;;
    --keep) keep=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) usage >&2; die "unknown argument '$1'" ;;
  esac
done

for pair in "np:$np" "steps:$steps" "repeat:$repeat"; do
  [[ ${pair#*:} =~ ^[1-9][0-9]*$ ]] ||
    die "--${pair%%:*} must be a positive integer, got '${pair#*:}'"
done
[[ -d $bench_dir ]] || die "benchmark folder not found: $bench_dir (set BALLAST_SHARED)"
[[ -f $bench_dir/$data ]] || die "data file not found: $bench_dir/$data"

need() {  # need <executable> <apt packages>
  command -v "$1" >/dev/null 2>&1 ||
    die "'$1' not found; install it with: sudo apt-get install -y $2"
}
need "$mpirun_exe" openmpi-bin
for code in $codes; do
  case $code in
    lammps) need "$lmp_exe" "lammps openmpi-bin" ;;
    liggghts) need "$liggghts_exe" "liggghts openmpi-bin" ;;
    *) die "unknown code '$code' (expected lammps or liggghts)" ;;
  esac
done

mpi_flags=()
if [[ $(id -u) -eq 0 ]]; then
  mpi_flags=(--allow-run-as-root --oversubscribe)
fi
# The Debian builds have OpenMP; the inputs use plain MPI, so one thread per rank.
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}

run_dir=$(mktemp -d "${TMPDIR:-/tmp}/ballast_peers.XXXXXX")
if [[ $keep -eq 1 ]]; then
  echo "run_peers.sh: logs in $run_dir" >&2
else
  trap 'rm -rf "$run_dir"' EXIT
fi
cp "$bench_dir/$data" "$bench_dir/in.chute.lmp" "$bench_dir/in.chute.liggghts" "$run_dir/"
chmod u+w "$run_dir"/*

failed=0
run_one() {  # run_one <code> <executable> <input> <run number>
  local code=$1 exe=$2 input=$3 run=$4
  local log="$run_dir/$code.np$np.run$run.out"
  if ! (cd "$run_dir" && "$mpirun_exe" ${mpi_flags[@]+"${mpi_flags[@]}"} -np "$np" \
          "$exe" -in "$input" -log "$code.np$np.run$run.log" -var DATA "$data" \
          -var NSTEPS "$steps") >"$log" 2>&1; then
    echo "run_peers.sh: $code np=$np failed; last lines of $log:" >&2
    tail -n 15 "$log" >&2
    failed=1
    return 0
  fi
  # Contention check: LAMMPS prints the CPU share it got ("99.3% CPU use"); LIGGGHTS does not.
  local cpu
  cpu=$(awk '/% CPU use with/ { sub(/%.*/, ""); print; exit }' "$log")
  if [[ -n $cpu ]] && awk -v c="$cpu" 'BEGIN { exit !(c < 90) }'; then
    echo "run_peers.sh: warning: $code np=$np got only $cpu% CPU; other processes skew this run" >&2
  fi
  if ! awk -v code="$code" '
      /^Loop time of / { t = $4; p = $6; s = $9; n = $12; found = 1 }
      END {
        if (!found || t <= 0) exit 1
        printf "%s np=%d atoms=%d steps=%d loop_s=%.3f particle_steps_per_s=%.3e\n",
               code, p, n, s, t, n * s / t
      }' "$log"; then
    echo "run_peers.sh: $code np=$np: no 'Loop time of' line in $log" >&2
    tail -n 15 "$log" >&2
    failed=1
  fi
}

for code in $codes; do
  for ((run = 1; run <= repeat; ++run)); do
    case $code in
      lammps) run_one lammps "$lmp_exe" in.chute.lmp "$run" ;;
      liggghts) run_one liggghts "$liggghts_exe" in.chute.liggghts "$run" ;;
    esac
  done
done
exit "$failed"
