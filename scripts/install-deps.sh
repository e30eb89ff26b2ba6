#!/usr/bin/env bash
# Installs every Debian 12 package jamflow needs to build, test and plot. Idempotent: skips
# what is installed, runs `apt-get update` only when something is missing, and fails loudly
# naming any package that cannot be installed. Run as root (or with sudo available).
set -euo pipefail

packages=(
  g++ make cmake git pkg-config               # toolchain (CMake >= 3.25 on Debian 12)
  nlohmann-json3-dev                          # campaigns, summaries
  libhdf5-dev                                 # results and checkpoints
  libeigen3-dev                               # small linear algebra in fits/reports
  libgsl-dev                                  # nonlinear least squares, RNG
  libfmt-dev                                  # formatting
  libcli11-dev                                # the command line
  libgtest-dev                                # tests
  libbenchmark-dev                            # benchmarks
  gnuplot-nox                                 # plots (run time)
)
# Extra packages for optional parts, e.g. `JAMFLOW_EXTRA_PACKAGES="munge slurmctld slurmd slurm-client"`.
read -r -a extra <<< "${JAMFLOW_EXTRA_PACKAGES:-}"
packages+=("${extra[@]}")

missing=()
for p in "${packages[@]}"; do
  if [ "$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null)" != "install ok installed" ]; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  sudo="sudo"
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
for p in "${missing[@]}"; do
  cand=$(apt-cache policy "$p" 2>/dev/null | awk '/Candidate:/ {print $2}')
  if [ -z "$cand" ] || [ "$cand" = "(none)" ]; then
    echo "install-deps: package '$p' cannot be installed: apt has no candidate for it" >&2
    exit 1
  fi
done
if ! $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/tmp/jamflow-install-deps.log 2>&1; then
  tail -n 20 /tmp/jamflow-install-deps.log >&2
  for p in "${missing[@]}"; do
    [ "$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null)" = "install ok installed" ] ||
      echo "install-deps: package '$p' failed to install (log: /tmp/jamflow-install-deps.log)" >&2
  done
  exit 1
fi
echo "install-deps: done"
