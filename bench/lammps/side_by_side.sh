#!/usr/bin/env bash
# jamflow and LAMMPS on the same sheared state, one right after the other (issue 3, "Speed").
# bench_engine prepares the case, shears it to strain 2 (--pre-strain), writes it as a LAMMPS data file and
# times its own sheared steps (1 thread, and 2 with THREADS=1,2); then LAMMPS shears the same
# state (1 rank, and 2 MPI ranks with RANKS="1 2") at each skin of SKINS. Measurement only:
# LAMMPS (Debian's `lammps` package, binary lmp) is not a dependency of jamflow.
#
#   bench/lammps/side_by_side.sh [CASE ...]       CASE: bi2401 mono2401 bi20000 (default: all 3)
#   env: BENCH (bench_engine binary), PARTICLE_STEPS (per timing, default 1e8 jamflow, 1/3
#        of it LAMMPS), SKINS (default "0.1 0.2 0.3"), RANKS (default "1"), THREADS (default 1)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
BENCH=${BENCH:-$here/../../build-sim/bench/bench_engine}
PARTICLE_STEPS=${PARTICLE_STEPS:-1e8}
SKINS=${SKINS:-"0.1 0.2 0.3"}
RANKS=${RANKS:-1}
THREADS=${THREADS:-1}
command -v lmp >/dev/null || { echo "lmp not found: apt-get install -y lammps" >&2; exit 2; }
[ -x "$BENCH" ] || { echo "no $BENCH: build the bench_engine target" >&2; exit 2; }
cases=("$@")
[ ${#cases[@]} -gt 0 ] || cases=(bi2401 mono2401 bi20000)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "date: $(date -u '+%Y-%m-%d %H:%M UTC'), load average: $(cut -d' ' -f1-3 /proc/loadavg), $(lmp -h | sed -n 2p | xargs)"
echo
echo "| case | code | ranks/threads | skin | particle-steps/s (wall) | particle-steps/s (CPU) | jamflow / this (wall, CPU; same count) |"
echo "|---|---|---|---|---|---|---|"
for c in "${cases[@]}"; do
  out=$("$BENCH" --case "$c" --threads "$THREADS" --particle-steps "$PARTICLE_STEPS" --write-lammps "$work/$c.data")
  # Rows of bench_engine: | label | threads | CPU rate | wall rate | ...
  mapfile -t rows < <(grep '^| [bm]' <<<"$out" | grep -v '^| case')
  label=$(cut -d'|' -f2 <<<"${rows[0]}" | xargs)
  declare -A j_cpu=() j_wall=()
  for r in "${rows[@]}"; do
    t=$(cut -d'|' -f3 <<<"$r" | xargs)
    j_cpu[$t]=$(cut -d'|' -f4 <<<"$r" | xargs)
    j_wall[$t]=$(cut -d'|' -f5 <<<"$r" | xargs)
    echo "| $label | jamflow | $t thread(s) | 0.2 | ${j_wall[$t]} | ${j_cpu[$t]} | |"
  done
  # shellcheck disable=SC1090
  source "$work/$c.data.vars"
  N=$(awk '/ atoms$/ {print $1; exit}' "$work/$c.data")
  steps=$(awk -v p="$PARTICLE_STEPS" -v n="$N" 'BEGIN {s = int(p / 3 / n); print (s < 200 ? 200 : s)}')
  for np in $RANKS; do
    for skin in $SKINS; do
      log="$work/log.$c.$np.$skin"
      launch=(lmp)
      [ "$np" = 1 ] || launch=(mpirun --allow-run-as-root --oversubscribe -np "$np" lmp)
      "${launch[@]}" -in "$here/in.sheared" -log "$log" -screen none -var data "$work/$c.data" \
        -var gamma_n "$gamma_n" -var erate "$erate" -var steps "$steps" -var skin "$skin"
      # "Loop time of T on P procs for S steps with N atoms" and "C% CPU use with ..."
      read -r wall cpu < <(awk '/^Loop time of/ {t = $4; s = $9; n = $12}
                                /% CPU use with/ {u = $1 + 0}
                                END {w = s * n / t; printf "%.3g %.3g\n", w, w / (u / 100 * '"$np"')}' "$log")
      # against jamflow on as many threads as LAMMPS has ranks (1 thread if not measured)
      t=$np; [ -n "${j_wall[$t]:-}" ] || t=1
      ratio=$(awk -v jw="${j_wall[$t]}" -v jc="${j_cpu[$t]}" -v w="$wall" -v c="$cpu" 'BEGIN {printf "%.1f, %.1f", jw / w, jc / c}')
      echo "| $label | LAMMPS | $np rank(s) | $skin | $wall | $cpu | $ratio |"
    done
  done
done
