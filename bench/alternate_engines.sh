#!/usr/bin/env bash
# Two builds of bench_engine timed alternately, round after round (A, B, A, B, ...): on this
# kind of shared VM the host's state moves within minutes (one-thread rates by up to 30 %, the
# two-thread speed-up between ~1.7x and ~2.0x with the cores' cache-line round trip), so a
# change is judged only against its predecessor measured beside it, never against an old table.
# Each line: the time, the round, A or B (named at the top), the round trip of a line between two cores at the
# start of its run, and per case and thread count the wall rate (and the speed-up over the same
# run's one thread).
#
#   bench/alternate_engines.sh OLD/bench/bench_engine NEW/bench/bench_engine
#   env: ROUNDS (default 4), CASES (default "bi20000 bi2401 mono2401"), THREADS (default 1,2),
#        PARTICLE_STEPS (per row, default 2e8)
# Build the older commit in a worktree of its own:
#   git worktree add /tmp/old REV && cmake -S /tmp/old -B /tmp/old/build && cmake --build /tmp/old/build --target bench_engine
set -euo pipefail
[ $# -eq 2 ] || { sed -n '2,14p' "$0" >&2; exit 2; }
for bin in "$1" "$2"; do [ -x "$bin" ] || { echo "not an executable: $bin" >&2; exit 2; }; done
ROUNDS=${ROUNDS:-4}
CASES=${CASES:-"bi20000 bi2401 mono2401"}
THREADS=${THREADS:-1,2}
PARTICLE_STEPS=${PARTICLE_STEPS:-2e8}
case_args=()
for c in $CASES; do case_args+=(--case "$c"); done

echo "date: $(date -u '+%Y-%m-%d %H:%M UTC'), load average: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "A = $1"
echo "B = $2"
for round in $(seq 1 "$ROUNDS"); do
  for side in A B; do
    bin=$1
    [ "$side" = B ] && bin=$2
    out=$("$bin" "${case_args[@]}" --threads "$THREADS" --particle-steps "$PARTICLE_STEPS" 2>&1)
    trip=$(sed -n 's/^cache-line round trip between two cores at start: \([0-9]* ns\).*/\1/p' <<<"$out")
    # Rows of bench_engine: | label | threads | CPU rate | wall rate | speed-up | ...
    rates=$(grep '^| [bm]' <<<"$out" | awk -F'|' '{
      name = $2; sub(/, e = .*/, "", name); gsub(/^ +| +$/, "", name); gsub(/ /, "", $3); gsub(/ /, "", $5); gsub(/ /, "", $6);
      printf "%s, %s thr: %s%s | ", name, $3, $5, ($6 != "" ? " (" $6 "x)" : "") }')
    printf '%s round %d %s %s | %s\n' "$(date -u +%H:%M:%S)" "$round" "$side" "${trip:-n/a}" "$rates"
  done
done
