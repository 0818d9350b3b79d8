#!/usr/bin/env bash
# Campaign benchmark (make bench-campaign; manual/campaigns.md "Performance"):
# N runs (default 1000) of a 1-second rigid deck (the pendulum of data/ with
# TIME 0 1 0.01) generated, run through GNU parallel on every core and
# summarized. Prints the wall and CPU times, the core use (target: wall within
# 1.2 x CPU / cores) and the per-run overhead over treetops alone (target: under
# 20 ms of CPU per run), measured, never asserted.
set -u
cd "$(dirname "$0")/.."
BIN=${TT_BIN:-$PWD/build}
TT="$BIN/treetops"
N=${1:-1000}
CORES=$(nproc)
T=$(mktemp -d "${TMPDIR:-/tmp}/bench_campaign.XXXXXX")
trap 'rm -rf "$T"' EXIT
sed 's/^TIME .*/TIME    0.0         1.0         0.01/' data/pendulum.dat > "$T/base.dat"
cat > "$T/mc.dat" <<EOF
INCLUDE base.dat
CAMPAIGN 1           $N
VARY    Q0          HINIT       1/1         Q0          UNIFORM     0.1
+       1.0
EOF
# times of one command: wall, user+system CPU of it and its children
timed() { /usr/bin/time -f "%e %U %S" -o "$T/time" "$@" > /dev/null 2>&1; awk '{ printf "%s %.3f\n", $1, $2 + $3 }' "$T/time"; }
read gw gc < <(timed "$TT" campaign generate "$T/mc.dat" -o "$T/c")
read rw rc < <(timed "$TT" campaign run "$T/c" --jobs "$CORES")
read sw sc < <(timed "$TT" campaign summary "$T/c" --output H1.Q1)
# treetops alone on the first 100 run decks, one after the other
M=$(( N < 100 ? N : 100 ))
mkdir -p "$T/alone"
cat > "$T/alone.sh" <<EOF
for r in \$(seq 0 $((M - 1))); do "$TT" "$T/c/runs/\$(printf %05d \$r)/deck.dat" -o "$T/alone/run" > /dev/null 2>&1; done
EOF
read aw ac < <(timed bash "$T/alone.sh")
ok=$("$TT" campaign status "$T/c" | sed -n 's/.* runs: \([0-9]*\) ok.*/\1/p')
awk -v n="$N" -v m="$M" -v cores="$CORES" -v ok="$ok" -v gw="$gw" -v gc="$gc" -v rw="$rw" -v rc="$rc" -v sw="$sw" -v sc="$sc" -v ac="$ac" -v aw="$aw" 'BEGIN {
    alone = ac / m
    printf "campaign benchmark: %d runs of a 1-second rigid deck on %d cores (%s ok)\n", n, cores, ok
    printf "  generate: %.2f s wall, %.2f s CPU\n", gw, gc
    printf "  run:      %.2f s wall, %.2f s CPU; CPU/cores = %.2f s: wall/(CPU/cores) = %.2f (target <= 1.2)\n", rw, rc, rc / cores, rw / (rc / cores)
    printf "  speed-up of run over treetops alone one after the other: %.2f (ideal %d; the machine shared with other load lowers both)\n", aw / m * n / rw, cores
    printf "  summary:  %.2f s wall, %.2f s CPU\n", sw, sc
    printf "  treetops alone: %.1f ms CPU, %.1f ms wall per run (one after the other)\n", 1000 * alone, 1000 * aw / m
    printf "  overhead of generate + run + summary over treetops alone: %.1f ms CPU per run (target < 20)\n", 1000 * ((gc + rc + sc) / n - alone)
    printf "  files: %d per run (deck.dat, out/case.csv, out/case.out, out/log.txt, out/status.txt)\n", 5
}'
