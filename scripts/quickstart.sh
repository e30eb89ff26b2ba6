#!/usr/bin/env bash
# The README's two commands. Each installs what is needed, builds, and runs one job:
#   bash scripts/quickstart.sh reproduce   -> jamflow reproduce-paper --scale quick (./paper-report)
#   bash scripts/quickstart.sh test        -> the whole test suite (ctest), as CI runs it
# Options through the environment: BUILD_DIR (default build), JOBS (default: number of cores),
# JAMFLOW_CMAKE_ARGS (extra CMake arguments, e.g. -DJAMFLOW_NATIVE=ON or -DJAMFLOW_SANITIZE=ON).
set -euo pipefail
cd "$(dirname "$0")/.."

mode=${1:-}
case "$mode" in
  reproduce|test|test-sanitize) ;;
  *) echo "usage: bash scripts/quickstart.sh reproduce|test|test-sanitize" >&2; exit 2 ;;
esac

jobs=${JOBS:-$(nproc)}
build=${BUILD_DIR:-build}
extra_packages=""
[ "$mode" != reproduce ] && extra_packages="munge slurmctld slurmd slurm-client"
JAMFLOW_EXTRA_PACKAGES="$extra_packages" bash scripts/install-deps.sh

cmake_args=(-DCMAKE_BUILD_TYPE=Release)
if [ "$mode" = test-sanitize ]; then
  build=${BUILD_DIR:-build-sanitize}
  cmake_args=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DJAMFLOW_SANITIZE=ON -DJAMFLOW_BUILD_BENCH=OFF)
fi
read -r -a user_args <<< "${JAMFLOW_CMAKE_ARGS:-}"
cmake -S . -B "$build" "${cmake_args[@]}" "${user_args[@]}" >/dev/null
cmake --build "$build" -j "$jobs"

case "$mode" in
  reproduce)
    "$build/jamflow" reproduce-paper --scale quick --jobs "$jobs" --out paper-report
    ;;
  test|test-sanitize)
    # The whole suite but the long form of the stress tests (ctest -L long runs those).
    ctest --test-dir "$build" --output-on-failure -j "$jobs" -LE long
    ;;
esac
