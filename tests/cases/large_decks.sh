#!/usr/bin/env bash
# Large decks are checked in O(n log n): a chain of 100 000 bodies (each the
# child of the one before, so the tree is 100 000 deep) is read, validated, built
# and summarized by `treetops --check` well within 30 s. The bound is a guard
# against quadratic behaviour, not a benchmark: a quadratic check took > 60 s
# for 10 000 bodies. TT_BIN (default build/) holds treetops.
set -u
cd "$(dirname "$0")/../.."
BIN=${TT_BIN:-$PWD/build}
TT="$BIN/treetops"
T=$(mktemp -d "${TMPDIR:-/tmp}/large.XXXXXX")
trap 'rm -rf "$T"' EXIT
if [ ! -x "$TT" ]; then
    echo "FAIL large_decks: $TT not built"
    exit 0
fi
n=100000
awk -v n=$n 'BEGIN {
    for (i = 1; i <= n; i++) {
        printf "BODY,%d,RIGID,1,0,0,-1\n+,0.1,0.1,0.1\nNODE,%d,1,0,0,-1\n", i, i
        printf "HINGE,%d,%d,%d\nHROT,%d,1,0,0\n", i, i - 1, (i == 1 ? 0 : 1), i
    }
    print "TIME,0,0.01,0.01"
    print "OUTPUT,H1.Q1"
}' > "$T/chain.dat"
start=$(date +%s.%N)
timeout 60 "$TT" --check "$T/chain.dat" > "$T/summary" 2> "$T/err"
rc=$?
secs=$(echo "$(date +%s.%N) - $start" | bc)
if [ $rc -eq 0 ] && [ "$(echo "$secs < 30" | bc)" = 1 ]; then
    echo "PASS large_decks/chain: --check of a $n-body chain in ${secs%.*} s (< 30 s)"
else
    echo "FAIL large_decks/chain: --check of a $n-body chain: exit $rc after $secs s: $(head -c 300 "$T/err")"
fi
grep -q "^Degrees of freedom: NS = $n\$" "$T/summary" \
    && echo "PASS large_decks/ns: the summary counts NS = $n" \
    || echo "FAIL large_decks/ns: no 'Degrees of freedom: NS = $n' in the summary"
# the tree's deepest line is clipped to 80 columns, not indented 400 000 columns
longest=$(awk '{ if (length($0) > m) m = length($0) } END { print m }' "$T/summary")
[ "$longest" -le 80 ] && echo "PASS large_decks/width: summary lines stay within 80 columns" \
    || echo "FAIL large_decks/width: a summary line of $longest columns"
