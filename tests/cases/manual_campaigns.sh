#!/usr/bin/env bash
# What manual/campaigns.md shows, against treetops campaign: the two campaign
# files printed on the page are data/campaigns/*.dat; the gain sweep run as on
# the page gives the table's numbers; the Monte Carlo gives the quoted
# statistics of S4.MAX and the printed requirement lines, its worst run reruns
# alone bit for bit; the nominal deck's peak angle; the closed forms quoted in
# "The summary" ((1 - C)^(1/n) and ln(1 - C)/ln P). Prints PASS/FAIL lines.
set -u
cd "$(dirname "$0")/../.."
TOP=$PWD
BIN=${TT_BIN:-$PWD/build}
TT=$BIN/treetops
. tests/manual_lib.sh
T=$(mktemp -d "${TMPDIR:-/tmp}/manual_campaigns.XXXXXX")
trap 'rm -rf "$T"' EXIT
P=$TOP/manual/campaigns.md
if ! command -v parallel > /dev/null; then fail manual_campaigns "GNU parallel is not installed (bash .ci/deps.sh installs it)"; exit 0; fi

# the whole code block of PAGE whose first line is FIRST (deck comments start with "$ ")
fenced_block() {
    awk -v m="$2" '/^```/ { if (on) exit; fence = !fence; first = 1; next }
        fence && first && $0 == m { on = 1 } { first = 0 } on { print }' "$1"
}
for f in attitude_gain_sweep attitude_monte_carlo; do
    fenced_block "$P" "$(head -1 data/campaigns/$f.dat)" > "$T/$f.page"
    same_block "manual_campaigns/$f: the page prints data/campaigns/$f.dat" "$T/$f.page" data/campaigns/$f.dat
done

# ---- the gain sweep, as on the page (from the repository's top folder)
"$TT" campaign generate data/campaigns/attitude_gain_sweep.dat -o "$T/sweep" > /dev/null 2>&1
"$TT" campaign run "$T/sweep" --jobs 2 > /dev/null 2>&1
"$TT" campaign summary "$T/sweep" --output B1.WX --output S4 > /dev/null 2>&1
S=$T/sweep/summary.csv
metric() { awk -F, -v r="$2" -v c="$(col "$1" "$3")" 'NR > 1 && $1 == r { print $c }' "$1"; }
for r in 0 1 2 3 4; do
    line=$(grep -E "^\| $((10 + 40 * r)) \|" "$P" | head -1)
    set -- $(echo "$line" | tr -d '|' | sed 's/−/-/g')
    quoted "manual_campaigns/sweep KDX $1 B1.WX.MIN" "$P" "$line" "$2" "$(metric "$S" $r B1.WX.MIN)"
    quoted "manual_campaigns/sweep KDX $1 S4.MAX" "$P" "$line" "$3" "$(metric "$S" $r S4.MAX)"
    quoted "manual_campaigns/sweep KDX $1 B1.WX.FINAL" "$P" "$line" "$4" "$(metric "$S" $r B1.WX.FINAL)"
done
quoted manual_campaigns/sweep-undershoot "$P" "(a rate undershoot of −0.037 rad/s)" -0.037 "$(metric "$S" 0 B1.WX.MIN)"

# ---- the Monte Carlo
"$TT" campaign generate data/campaigns/attitude_monte_carlo.dat -o "$T/mc" > /dev/null 2>&1
"$TT" campaign run "$T/mc" --jobs 2 > /dev/null 2>&1
(cd "$T" && "$TT" campaign summary mc --output S4 --require "S4.MAX<0.08" --confidence 0.9 --target 0.99 --plot > summary.out 2> summary.err)
check_png() { [ -s "$T/mc/plots/S4.png" ]; }
if check_png; then pass "manual_campaigns/mc: --plot drew mc/plots/S4.png"; else fail manual_campaigns/mc "no mc/plots/S4.png: $(cat "$T/summary.err")"; fi
row=$(awk '$1 == "S4.MAX"' "$T/summary.out")
set -- $row
quoted manual_campaigns/mc-mean "$P" "S4.MAX has mean 0.06170 rad" 0.06170 "$3"
quoted manual_campaigns/mc-sigma "$P" "σ 0.004537 rad" 0.004537 "$4"
quoted manual_campaigns/mc-p95 "$P" "95th percentile 0.06970 rad" 0.06970 "$8"
quoted manual_campaigns/mc-max "$P" "maximum 0.07261 rad" 0.07261 "$9"
# S4.MAX of every run from its own .csv: the summary's mean
m=$(for d in "$T"/mc/runs/*; do awk -F, -v c="$(col "$d/out/case.csv" S4)" 'NR > 1 && $1 !~ /^#/ && (NR == 2 || $c + 0 > m + 0) { m = $c } END { print m }' "$d/out/case.csv"; done |
    awk '{ s += $1; n++ } END { printf "%.17g", s / n }')
quoted manual_campaigns/mc-mean-by-awk "$P" "S4.MAX has mean 0.06170 rad" 0.06170 "$m"
"$TT" data/attitude_control.dat -o "$T/nominal" > /dev/null 2>&1
quoted manual_campaigns/nominal "$P" "(the nominal deck: 0.06198)" 0.06198 "$(stat "$T/nominal.csv" S4 max)"
page_block "$P" "requirement S4.MAX < 0.08: met in 200 of 200 complete runs (physics failures count as not met)" all | head -3 > "$T/req.page"
grep -A4 "^requirement S4.MAX < 0.08" "$T/summary.out" | sed -n 2,4p > "$T/req.got"
same_block "manual_campaigns/mc: the requirement lines printed on the page" "$T/req.page" "$T/req.got"
grep -q "^requirement S4.MAX < 0.08: met in 200 of 200 complete runs" "$T/summary.out" && pass "manual_campaigns/mc: 200 of 200 met" || fail manual_campaigns/mc "not 200 of 200: $(grep '^requirement' "$T/summary.out")"
quoted manual_campaigns/mc-bound "$P" "with probability at least 0.9886 at 90 % confidence" 0.9886 "$(awk 'BEGIN { printf "%.17g", 0.1 ^ (1 / 200) }')"
quoted manual_campaigns/mc-needed "$P" "and 230 clean runs would show 0.99" 230 "$(awk 'BEGIN { n = log(0.1) / log(0.99); print (n == int(n)) ? n : int(n) + 1 }')"
(cd "$T" && "$TT" mc/runs/00031/deck.dat -o rerun31 > /dev/null 2>&1)
if cmp -s "$T/rerun31.csv" "$T/mc/runs/00031/out/case.csv"; then pass "manual_campaigns/mc: run 31 rerun alone gives the same .csv, bit for bit"
else fail manual_campaigns/mc "run 31 rerun alone differs from its case .csv"; fi

# ---- closed forms quoted in "The summary"
quoted manual_campaigns/cp-1000 "$P" "1000 clean runs show 0.9977 at 90 %" 0.9977 "$(awk 'BEGIN { printf "%.17g", 0.1 ^ (1 / 1000) }')"
quoted manual_campaigns/success-run "$P" "22 runs for 0.9 at 90 %" 22 "$(awk 'BEGIN { n = log(0.1) / log(0.9); print (n == int(n)) ? n : int(n) + 1 }')"
