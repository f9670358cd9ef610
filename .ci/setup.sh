#!/usr/bin/env bash
# Sets up a fresh Debian machine for ballast, builds it, then runs what is asked:
#   bash .ci/setup.sh run    -> the default scenario (scenarios/default.yaml)
#   bash .ci/setup.sh test   -> the whole test suite (ctest)
#   bash .ci/setup.sh build  -> only install and build
# Installs missing Debian packages with apt-get (as root, or with sudo when available).
set -euo pipefail
cd "$(dirname "$0")/.."

mode="${1:-build}"
build_dir="${BALLAST_BUILD_DIR:-build}"
packages=(g++ make cmake pkg-config libeigen3-dev libyaml-cpp-dev libopenmpi-dev openmpi-bin
          libhdf5-openmpi-dev libmetis-dev libgtest-dev googletest python3
          python3-h5py python3-numpy python3-matplotlib)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -ne 0 ] && command -v sudo >/dev/null && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
fi

cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build_dir" -j"$(nproc)"

# Open MPI refuses root without this; oversubscription lets 2-rank tests run on any core count.
mpi_flags=()
[ "$(id -u)" -eq 0 ] && mpi_flags+=(--allow-run-as-root)
mpi_flags+=(--oversubscribe)
export OMPI_MCA_rmaps_base_oversubscribe=1

case "$mode" in
  build) ;;
  run)
    out="${BALLAST_OUTPUT:-out/default}"
    mpirun "${mpi_flags[@]}" -np 2 "$build_dir/io/cli/ballast" run scenarios/default.yaml --output "$out" --overwrite
    ;;
  test)
    ctest --test-dir "$build_dir" --output-on-failure -j"$(nproc)" --timeout 900
    ;;
  *) echo "setup: unknown mode '$mode' (run, test or build)" >&2; exit 2 ;;
esac
