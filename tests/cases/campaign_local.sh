#!/usr/bin/env bash
# treetops campaign on this machine (manual/campaigns.md), through GNU parallel:
#   mc        a 50-run Monte Carlo of the pendulum (mass NORMAL, initial angle
#             UNIFORM): every case ok; summary.csv's per-run MIN/MAX/FINAL equal
#             awk's over each run's .csv, and the printed mean and sigma equal awk's;
#             the same seed gives byte-identical decks; one more variable leaves
#             the other variables' draws unchanged
#   resume    a spring-mass with K = 100, 100, -1e6 (diverges: a physics failure),
#             1e9 (slow: its treetops is killed with SIGKILL), 100, 100: the killed
#             case is an infrastructure failure; the resumed campaign reruns only it;
#             the physics failure is counted, not rerun
#   timeout   --timeout kills a case: an infrastructure failure, no case folder left
#   bad       a bad campaign: exit 2, file:line:column, nothing written
# Each prints PASS/FAIL lines. TT_BIN (default build/) holds treetops.
set -u
cd "$(dirname "$0")/../.."
BIN=${TT_BIN:-$PWD/build}
TT="$BIN/treetops"
T=$(mktemp -d "${TMPDIR:-/tmp}/campaign.XXXXXX")
BG=""
cleanup() { [ -n "$BG" ] && kill "$BG" 2>/dev/null; wait 2>/dev/null; rm -rf "$T"; }
trap cleanup EXIT
pass() { echo "PASS campaign_local/$1: $2"; }
fail() { echo "FAIL campaign_local/$1: $2"; }
check() { local name=$1 what=$2; shift 2; if "$@"; then pass "$name" "$what"; else fail "$name" "$what"; fi; }
if ! command -v parallel > /dev/null; then fail setup "GNU parallel is not installed (bash .ci/deps.sh installs it)"; exit 0; fi

# ---------------------------------------------------------------- mc
cp data/pendulum.dat "$T/pendulum.dat"
cat > "$T/mc.dat" <<'EOF'
$ Monte Carlo of the pendulum
INCLUDE pendulum.dat
CAMPAIGN 2026        50
VARY    MASS        BODY        1           MASS        NORMAL      1.0
+       0.05
VARY    Q0          HINIT       1/1         Q0          UNIFORM     0.3
+       0.6
EOF
sed 's/^CAMPAIGN.*/CAMPAIGN 2026        50\nVARY    G           GRAVITY                 GZ          UNIFORM     -9.9\n+       -9.7/' "$T/mc.dat" > "$T/mc3.dat"
"$TT" campaign generate "$T/mc.dat" > "$T/gen.log" 2>&1
check mc "generate exits 0" [ $? -eq 0 ]
check mc "50 run decks and a manifest of 51 lines" [ "$(ls "$T/mc/runs" | wc -l)" -eq 50 -a "$(wc -l < "$T/mc/manifest.csv")" -eq 51 ]
"$TT" campaign generate "$T/mc.dat" -o "$T/again" > /dev/null 2>&1
same=1; for d in "$T"/mc/runs/*; do cmp -s "$d/deck.dat" "$T/again/runs/$(basename "$d")/deck.dat" || same=0; done
check mc "the same seed gives byte-identical decks" [ $same -eq 1 ]
check mc "and the same manifest" cmp -s "$T/mc/manifest.csv" "$T/again/manifest.csv"
"$TT" campaign generate "$T/mc3.dat" > /dev/null 2>&1
check mc "one more variable (G) leaves the draws of MASS and Q0 unchanged" \
    [ "$(cut -d, -f1-3 "$T/mc/manifest.csv")" = "$(cut -d, -f1,3,4 "$T/mc3/manifest.csv")" ]
check mc "the drawn values are in the decks" grep -q "^HINIT   1           1           $(sed -n 2p "$T/mc/manifest.csv" | cut -d, -f3)\$" "$T/mc/runs/00000/deck.dat"
"$TT" campaign run "$T/mc" --jobs 2 > "$T/run.out" 2>&1
check mc "run --jobs 2 exits 0" [ $? -eq 0 ]
check mc "status: 50 ok" grep -q "50 runs: 50 ok, 0 physics failures, 0 infrastructure failures, 0 missing" "$T/run.out"
check mc "a GNU parallel joblog of 50 jobs, all exit 0" [ "$(awk -F'\t' 'NR > 1 && $7 == 0' "$T/mc/joblog.txt" | wc -l)" -eq 50 ]
"$TT" campaign summary "$T/mc" --output H1.Q1 > "$T/summary.out" 2>&1
check mc "summary exits 0" [ $? -eq 0 ]
# per-run metrics from the run's own .csv, by awk
bad=0
for r in $(seq 0 49); do
    want=$(awk -F, 'NR == 2 { mn = $2; mx = $2 } NR > 1 && $1 !~ /^#/ { if ($2 + 0 < mn + 0) mn = $2; if ($2 + 0 > mx + 0) mx = $2; f = $2 }
                    END { printf "%.12g %.12g %.12g\n", mn, mx, f }' "$T/mc/runs/$(printf %05d $r)/out/case.csv")
    got=$(awk -F, -v r=$r 'NR > 1 && $1 == r { printf "%.12g %.12g %.12g\n", $5, $6, $7 }' "$T/mc/summary.csv")
    [ "$want" = "$got" ] || { bad=1; echo "run $r: csv $want, summary $got"; }
done
check mc "summary.csv MIN/MAX/FINAL of H1.Q1 equal those of every run's .csv" [ $bad -eq 0 ]
check mc "summary.csv carries the manifest's inputs" [ "$(cut -d, -f1-3 "$T/mc/summary.csv" | tail -n +2)" = "$(cut -d, -f1-3 "$T/mc/manifest.csv" | tail -n +2)" ]
stats=$(for r in $(seq 0 49); do awk -F, 'NR > 1 && $1 !~ /^#/ { f = $2 } END { print f }' "$T/mc/runs/$(printf %05d $r)/out/case.csv"; done |
        awk '{ s += $1; ss += $1 * $1; n++ } END { m = s / n; printf "%.5g %.5g\n", m, sqrt((ss - n * m * m) / (n - 1)) }')
got=$(awk '$1 == "H1.Q1.FINAL" { printf "%.5g %.5g\n", $3, $4 }' "$T/summary.out")
check mc "mean and sigma of H1.Q1.FINAL ($got) equal awk's over the .csv files ($stats)" [ "$stats" = "$got" ]
"$TT" campaign summary "$T/mc" --require "H1.Q1.MAX<0.45" --confidence 0.9 > "$T/req.out" 2>&1
met=$(for r in $(seq 0 49); do
      awk -F, 'NR > 1 && $1 !~ /^#/ && (NR == 2 || $2 + 0 > m + 0) { m = $2 } END { print (m < 0.45) ? 1 : 0 }' "$T/mc/runs/$(printf %05d $r)/out/case.csv"
      done | awk '{ s += $1 } END { print s }')
check mc "the requirement counts $met of 50 runs met" grep -q "met in $met of 50 complete runs" "$T/req.out"

# ---------------------------------------------------------------- plots
# a gnuplot on PATH that keeps a copy of each script treeplot gives it
if GNUPLOT=$(command -v gnuplot); then
    mkdir -p "$T/bin" "$T/scripts"
    printf '#!/bin/sh\ncp "$1" "%s/scripts/$(basename "$1").$$"\nexec "%s" "$@"\n' "$T" "$GNUPLOT" > "$T/bin/gnuplot"
    chmod +x "$T/bin/gnuplot"
    PATH="$T/bin:$PATH" "$TT" campaign summary "$T/mc" --output H1.Q1 --require "H1.Q1.MAX<0.45" --plot > /dev/null 2> "$T/plot.err"
    for f in H1.Q1.png H1.Q1.MAX.hist.png H1.Q1.MAX.vs.MASS.png H1.Q1.MAX.vs.Q0.png; do
        check plots "--plot drew plots/$f" [ -s "$T/mc/plots/$f" ]
    done
    check plots "the overlay has the 50 runs in one panel, without a legend of them" \
        [ "$(head -1 "$T/mc/plots/H1.Q1.csv" | tr ',' '\n' | grep -c '^RUN')" -eq 50 -a "$(cat "$T"/scripts/* | grep -c '^unset key')" -ge 1 ]
    check plots "the histogram's counts add up to 50 runs" \
        [ "$(awk -F, 'NR > 2 && NR % 2 == 0 { s += $2 } END { print s }' "$T/mc/plots/H1.Q1.MAX.hist.csv")" -eq 50 ]
    # gnuplot quotes strings with ' or ", either is fine here
    scatter_script() { cat "$T"/scripts/* | grep -q 'with points pt 7' && cat "$T"/scripts/* | grep -qE "set xlabel ['\"]Q0['\"]"; }
    check plots "the scatter is drawn with points against the input's name" \
        scatter_script
    # the scatter's points are the manifest's Q0 and summary.csv's H1.Q1.MAX
    want=$(awk -F, 'NR > 1 { printf "%.10g %.10g\n", $3, $6 }' "$T/mc/summary.csv" | sort -g)
    got=$(awk -F, 'NR > 1 { printf "%.10g %.10g\n", $1, $2 }' "$T/mc/plots/H1.Q1.MAX.vs.Q0.csv" | sort -g)
    check plots "the scatter's points are (Q0, H1.Q1.MAX) of every run" [ "$want" = "$got" ]
else
    echo "(gnuplot not installed: the campaign plots are not checked)"
fi
"$BIN/treeplot" "$T/mc/runs/00000/out/case.csv" H1.Q1 --xlabel "ANGLE AXIS" --ascii > "$T/ascii.txt" 2>&1
check plots "treeplot --xlabel labels the text plot's axis" grep -q "ANGLE AXIS" "$T/ascii.txt"

# ---------------------------------------------------------------- resume
cat > "$T/spring.dat" <<'EOF'
BODY,1,RIGID,1.0,0,0,0
+,0,0,0
HINGE,1,0,0
HTRAN,1,1,0,0
HSPRING,1,1,100.0
HINIT,1,1,1
TIME,0,5,0.01
OUTPUT,H1.Q1,H1.U1
CAMPAIGN
VARY,K,HSPRING,1/1,K,LIST,100.0
+,100.0,-1e6,1e9,100.0,100.0
EOF
"$TT" campaign generate "$T/spring.dat" -o "$T/sp" > /dev/null 2>&1
"$TT" campaign run "$T/sp" --jobs 2 > "$T/sp1.out" 2>&1 &
BG=$!
pid=""
for i in $(seq 1 400); do
    pid=$(pgrep -f -- "$T/sp/runs/00003/deck.dat -o" | head -1)
    [ -n "$pid" ] && break
    sleep 0.02
done
[ -n "$pid" ] && kill -KILL "$pid"
wait $BG; rc=$?; BG=""
check resume "the killed case's treetops was found and killed (pid ${pid:-none})" [ -n "$pid" ]
check resume "the campaign with a killed case exits 1" [ $rc -eq 1 ]
check resume "status: 4 ok, 1 physics failure, 1 infrastructure failure" grep -q "6 runs: 4 ok, 1 physics failures, 1 infrastructure failures, 0 missing" "$T/sp1.out"
"$TT" campaign status "$T/sp" > "$T/st.out" 2>&1
check resume "status names run 3 killed by signal 9" grep -q "run 3: infrastructure failure: treetops was killed by signal 9" "$T/st.out"
check resume "status names run 2's physics failure" grep -q "run 2: physics failure: treetops: simulation failed" "$T/st.out"
check resume "the killed case has no case folder" [ ! -e "$T/sp/runs/00003/out" -a -z "$(ls -d "$T"/sp/runs/00003/out.tmp.* 2>/dev/null)" ]
before=$(for r in 0 1 2 4 5; do stat -c %i "$T/sp/runs/0000$r/out"; done)
jobs1=$(wc -l < "$T/sp/joblog.txt")
"$TT" campaign run "$T/sp" --jobs 2 > "$T/sp2.out" 2>&1
check resume "the resumed campaign exits 0" [ $? -eq 0 ]
check resume "status: 5 ok, 1 physics failure" grep -q "6 runs: 5 ok, 1 physics failures, 0 infrastructure failures, 0 missing" "$T/sp2.out"
check resume "the resume ran one job, case 3 (6 cases: one case per job)" [ "$(tail -n +$((jobs1 + 1)) "$T/sp/joblog.txt" | awk -F'\t' '{ print $NF }' | sed 's/.*--case \([0-9]*\).*/\1/')" = 3 ]
after=$(for r in 0 1 2 4 5; do stat -c %i "$T/sp/runs/0000$r/out"; done)
check resume "the other case folders (the physics failure too) are untouched" [ "$before" = "$after" ]
"$TT" campaign run "$T/sp" --case 2 > "$T/again.out" 2>&1
check resume "a physics failure is complete: run --case exits 0 and does not rerun it" \
    [ $? -eq 0 -a "$(stat -c %i "$T/sp/runs/00002/out")" = "$(echo "$before" | sed -n 3p)" ]

# ---------------------------------------------------------------- timeout
"$TT" campaign generate "$T/spring.dat" -o "$T/to" > /dev/null 2>&1
"$TT" campaign run "$T/to" --case 3 --timeout 0.2 > "$T/to.out" 2>&1
check timeout "a timed-out case exits 1" [ $? -eq 1 ]
check timeout "it says so" grep -q "run 3: infrastructure failure: timed out after 0.2 s and killed" "$T/to.out"
check timeout "and leaves no case folder" [ ! -e "$T/to/runs/00003/out" -a -z "$(ls -d "$T"/to/runs/00003/out.tmp.* 2>/dev/null)" ]

# ---------------------------------------------------------------- lost to a power cut
# Case files are renamed into place without fsync (treetops --no-sync) and the
# batch is synced once at its end; a case whose status never reached the disk
# (an empty status.txt, as a power cut before that sync leaves it) is missing,
# and only it runs again.
: > "$T/mc/runs/00007/out/status.txt"
"$TT" campaign status "$T/mc" > "$T/lost.out" 2>&1
check lost "an empty status.txt counts as missing" grep -q "50 runs: 49 ok, 0 physics failures, 0 infrastructure failures, 1 missing" "$T/lost.out"
"$TT" campaign run "$T/mc" --case 7 --case 8 > "$T/lost2.out" 2>&1
check lost "run --case reruns it (status ok again) and leaves the complete one alone" \
    [ "$(head -1 "$T/mc/runs/00007/out/status.txt")" = ok -a -n "$(grep "run 8: already complete: ok" "$T/lost2.out")" ]
"$TT" --quiet "$T/mc/runs/00007/deck.dat" -o "$T/durable7" > /dev/null 2>&1
check lost "the rerun case's .csv equals a durable run of its deck" cmp -s "$T/durable7.csv" "$T/mc/runs/00007/out/case.csv"

# ---------------------------------------------------------------- bad
printf 'INCLUDE pendulum.dat\nCAMPAIGN 1\nVARY    M           BODY        1           MASS        GAUSS       1.0\n' > "$T/bad.dat"
"$TT" campaign generate "$T/bad.dat" > "$T/bad.out" 2>&1
check bad "a bad campaign exits 2" [ $? -eq 2 ]
check bad "with file:line:column naming the field" grep -q "bad.dat:3:57: error: VARY field HOW" "$T/bad.out"
check bad "and writes nothing" [ ! -e "$T/bad" ]
