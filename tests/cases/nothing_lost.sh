#!/usr/bin/env bash
# Nothing lost (issue 18): a run stopped by SIGTERM/SIGINT/SIGHUP leaves its
# rows in the .csv and .out, marked incomplete with the time, and exits with
# 128 + the signal; memory does not grow with the number of rows; a write
# error (file size limit) is reported with the file name, exit 1, and leaves
# the earlier run's files as they were and no temporary; an earlier run's
# .lin/.m that this run does not replace are removed; --progress / --quiet.
set -u
cd "$(dirname "$0")/../.."
SRC=$PWD
BIN=${TT_BIN:-$PWD/build}
T=$(mktemp -d "${TMPDIR:-/tmp}/nothing_lost.XXXXXX")
trap 'umount "$T/full" 2>/dev/null; rm -rf "$T"' EXIT

pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }
# pendulum deck with TIME 0 TF 0.01 (a row every 0.01 s) and extra cards
pendulum() {
    sed "s/^TIME .*/$(printf 'TIME    %-12s%-12s%s' 0.0 "$1" 0.01)/" "$SRC/data/pendulum.dat"
    shift
    for c in "$@"; do echo "$c"; done
}

# 1. Signals: a run of 10^7 rows is stopped after a second.
pendulum 100000.0 > "$T/long.dat"
for sig in TERM INT HUP; do
    case $sig in TERM) code=143 ;; INT) code=130 ;; HUP) code=129 ;; esac
    # (a background job starts with SIGINT ignored, which treetops respects)
    env --default-signal=INT "$BIN/treetops" "$T/long.dat" -o "$T/k$sig" > "$T/k$sig.log" 2>&1 &
    pid=$!
    sleep 1
    kill -$sig $pid
    wait $pid
    rc=$?
    rows=$(grep -c '^[0-9]' "$T/k$sig.csv" 2>/dev/null || echo 0)
    last=$(tail -1 "$T/k$sig.csv" 2>/dev/null)
    if [ "$rc" -eq "$code" ] && [ "$rows" -gt 10 ] && [ "$(head -1 "$T/k$sig.csv")" = "TIME,H1.Q1,H1.U1,ENERGY,WORK" ] \
        && echo "$last" | grep -Eq "^# incomplete: t=[0-9.e+]+: interrupted by SIG$sig at [0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9:]{8}Z\$"; then
        pass "lost/sig$sig: exit $code, $rows rows in the .csv, then \"$(echo "$last" | cut -c1-60)...\""
    else
        fail "lost/sig$sig" "exit $rc (want $code), $rows rows, last line '$last': $(tail -2 "$T/k$sig.log")"
    fi
    if grep -q '^\*\*\* SIMULATION INCOMPLETE: stopped at t = .*: interrupted by SIG'"$sig" "$T/k$sig.out" 2>/dev/null \
        && [ "$(grep -c '^ *[0-9].*e[-+][0-9][0-9] ' "$T/k$sig.out")" -ge "$rows" ]; then
        pass "lost/sig${sig}_listing: the .out listing holds the rows and says the run is incomplete"
    else
        fail "lost/sig${sig}_listing" "$(tail -2 "$T/k$sig.out" 2>/dev/null)"
    fi
done
# nohup: a signal ignored on entry stays ignored
pendulum 3000.0 > "$T/nohup.dat"
(trap '' HUP; exec "$BIN/treetops" "$T/nohup.dat" -o "$T/nohup" > "$T/nohup.log" 2>&1) &
pid=$!
sleep 0.5
kill -HUP $pid 2>/dev/null
wait $pid
rc=$?
[ "$rc" -eq 0 ] && tail -1 "$T/nohup.csv" | grep -q "^3000.0," && pass "lost/nohup: with SIGHUP ignored on entry the run goes on to TF" \
    || fail "lost/nohup" "exit $rc, last line $(tail -1 "$T/nohup.csv" 2>/dev/null | cut -c1-40)"
left=$(find "$T" -name '.*tmp*' | wc -l)
[ "$left" -eq 0 ] && pass "lost/no_temporaries: a stopped run leaves no temporary file" || fail "lost/no_temporaries" "$(find "$T" -name '.*tmp*')"

# 2. Memory: ten times the rows, about the same peak memory (KiB).
pendulum 200.0 > "$T/m1.dat"
pendulum 2000.0 > "$T/m10.dat"
# (under AddressSanitizer freed memory is held in quarantine: none for this check)
peak() {
    ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}quarantine_size_mb=0" /usr/bin/time -f %M "$BIN/treetops" "$1" -o "$2" 2>&1 >/dev/null | tail -1
}
if [ -x /usr/bin/time ]; then
    k1=$(peak "$T/m1.dat" "$T/m1"); k10=$(peak "$T/m10.dat" "$T/m10")
    r1=$(grep -c '^[0-9]' "$T/m1.csv"); r10=$(grep -c '^[0-9]' "$T/m10.csv")
    if [ "$r10" -ge $((r1 * 9)) ] && [ "$k10" -lt $((k1 + 4096)) ]; then
        pass "lost/bounded_memory: $r1 rows peak ${k1} KiB, $r10 rows peak ${k10} KiB"
    else
        fail "lost/bounded_memory" "$r1 rows peak ${k1} KiB, $r10 rows peak ${k10} KiB (more than 4 MiB more)"
    fi
else
    echo "NOTE /usr/bin/time is missing: the memory check is skipped"
fi

# 3. A write error: the file size limit (ulimit -f, 1024-byte blocks) is hit
# while writing the .csv (about 70 kB). SIGXFSZ must not kill the run silently.
pendulum 10.0 > "$T/w.dat"
"$BIN/treetops" "$T/w.dat" -o "$T/w" > /dev/null 2>&1
cp "$T/w.csv" "$T/w.csv.before"; cp "$T/w.out" "$T/w.out.before"
(ulimit -f 40; exec "$BIN/treetops" "$T/w.dat" -o "$T/w" > "$T/wfail.log" 2>&1)
rc=$?
if [ "$rc" -eq 1 ] && grep -q "^treetops: error: cannot write $T/w.csv: File too large" "$T/wfail.log"; then
    pass "lost/write_error: exit 1, \"$(head -1 "$T/wfail.log" | sed "s|$T/||")\""
else
    fail "lost/write_error" "exit $rc: $(cat "$T/wfail.log")"
fi
if cmp -s "$T/w.csv" "$T/w.csv.before" && cmp -s "$T/w.out" "$T/w.out.before" && [ "$(find "$T" -name '.w.*' | wc -l)" -eq 0 ]; then
    pass "lost/write_error_consistent: the earlier run's .csv and .out are left as they were, no temporary left"
else
    fail "lost/write_error_consistent" "files changed or temporaries left: $(ls -a "$T" | grep '^\.w' | tr '\n' ' ')"
fi
# the listing (larger than the .csv) hits the limit after the .csv is complete
(ulimit -f 72; exec "$BIN/treetops" "$T/w.dat" -o "$T/w" > "$T/wfail2.log" 2>&1)
rc=$?
if [ "$rc" -eq 1 ] && grep -q "cannot write $T/w.out" "$T/wfail2.log" && cmp -s "$T/w.csv" "$T/w.csv.before" \
    && cmp -s "$T/w.out" "$T/w.out.before"; then
    pass "lost/listing_write_error: the .out write error keeps the new .csv from standing beside the old .out"
else
    fail "lost/listing_write_error" "exit $rc: $(head -2 "$T/wfail2.log")"
fi

# A full disk: a 64 KiB tmpfs (needs root; skipped without it).
mkdir -p "$T/full"
if mount -t tmpfs -o size=64k tmpfs "$T/full" 2>/dev/null; then
    "$BIN/treetops" "$T/w.dat" -o "$T/full/w" > "$T/full.log" 2>&1
    rc=$?
    if [ "$rc" -eq 1 ] && grep -q "^treetops: error: cannot write $T/full/w.csv: No space left on device" "$T/full.log" \
        && [ -z "$(ls -A "$T/full")" ]; then
        pass "lost/disk_full: exit 1, the .csv named with \"No space left on device\", nothing left on the full disk"
    else
        fail "lost/disk_full" "exit $rc: $(head -2 "$T/full.log"); left: $(ls -A "$T/full" | tr '\n' ' ')"
    fi
    umount "$T/full"
else
    echo "NOTE cannot mount a small tmpfs (not root?): the full-disk check is skipped"
fi

# 4. Stale linear models: a good LINEAR run writes .lin and .m; a run whose
# linearization fails must not leave that .m; a run without LINEAR removes both.
pendulum 10.0 "LINEAR  5.0         1e-06       OPEN" > "$T/lin.dat"
pendulum 10.0 "LINEAR  5.0         1e300       OPEN" > "$T/linbad.dat"
"$BIN/treetops" "$T/lin.dat" -o "$T/L" > /dev/null 2>&1
[ -s "$T/L.m" ] && [ -s "$T/L.lin" ] || fail "lost/lin_setup" "the good LINEAR run wrote no .lin/.m"
cp "$T/L.m" "$T/L.m.good"
"$BIN/treetops" "$T/linbad.dat" -o "$T/L" > "$T/linbad.log" 2>&1
if [ ! -e "$T/L.m" ] && grep -q "LINEARIZATION FAILED" "$T/L.lin"; then
    pass "lost/stale_m_removed: after a failed linearization the earlier .m is gone and the .lin says FAILED"
else
    fail "lost/stale_m_removed" "$(ls "$T" | grep '^L\.' | tr '\n' ' '): $(tail -2 "$T/linbad.log")"
fi
"$BIN/treetops" "$T/lin.dat" -o "$T/L" > /dev/null 2>&1
[ -s "$T/L.m" ] || fail "lost/lin_setup2" "the good LINEAR run wrote no .m"
"$BIN/treetops" "$T/w.dat" -o "$T/L" > /dev/null 2>&1
[ ! -e "$T/L.m" ] && [ ! -e "$T/L.lin" ] && pass "lost/stale_lin_removed: a run without LINEAR removes an earlier run's .lin and .m" \
    || fail "lost/stale_lin_removed" "$(ls "$T" | grep '^L\.' | tr '\n' ' ')"
printf 'x = 1;\n' > "$T/L.m"
"$BIN/treetops" "$T/w.dat" -o "$T/L" > /dev/null 2>&1
[ "$(cat "$T/L.m")" = "x = 1;" ] && pass "lost/own_m_kept: a PREFIX.m not written by Treetops is left alone" \
    || fail "lost/own_m_kept" "L.m was changed or removed"

# 5. Progress on a non-terminal: none by default for a short run, lines with
# --progress (the last one at 100 %), nothing with --quiet.
"$BIN/treetops" "$T/w.dat" -o "$T/p" 2> "$T/p0.log"
"$BIN/treetops" --progress "$T/w.dat" -o "$T/p" 2> "$T/p1.log"
"$BIN/treetops" --quiet "$T/w.dat" -o "$T/p" 2> "$T/p2.log"
if ! grep -q '% done' "$T/p0.log" && grep -q '^treetops: 100.0% done, t = 10 s of 10$' "$T/p1.log" && ! grep -q '% done' "$T/p2.log"; then
    pass "lost/progress_options: --progress prints progress lines, --quiet and a short default run none"
else
    fail "lost/progress_options" "default: $(head -c 200 "$T/p0.log") | --progress: $(head -c 200 "$T/p1.log") | --quiet: $(head -c 200 "$T/p2.log")"
fi
