#!/usr/bin/env bash
# Runs of treetops that fail (spec §8): simulation failures exit 1 and keep what
# was computed, output paths that would overwrite the deck exit 2 and write
# nothing, usage errors exit 2; plus the .csv format of a good run.
#
#   singular        a point mass on its only rotation axis: M = 0 from T0, reported
#                   as "mass matrix not positive definite at speed H1.U1"
#   late            a point mass on a slider + rotation, falling under gravity to
#                   the configuration where both DOFs move it along x (cos θ = 0,
#                   det M = 0) at t*; RK4 steps into it and the run stops there
#                   (M not positive definite, non-finite accelerations or a
#                   diverged state, whichever is seen first) with the rows before
#                   t* kept
#   diverge         HSPRING K = −1e6 on a 1 kg slider: x = cosh(1000 t) grows until
#                   the program calls it diverged
#   diverge_rot     the same on a rotation: a 2 kg point mass 1 m from a z hinge,
#                   K = −1e6: θ = 1e-3 cosh(707 t); once θ is huge the angle's
#                   sines are noise and an adaptive method crawls: it must still end
#   underflow       the same falling mechanism with RK8PD: θ̇ ~ 1/√(t* − t), the
#                   adaptive step shrinks to nothing just before
#                   t* = √(2 l (1 + sin θ0)/g) (the mass falls freely from height
#                   l sin θ0 to −l; the massless-in-x slider keeps ẋ_mass = 0)
#
# Each prints PASS/FAIL lines. TT_BIN (default build/) holds treetops.
set -u
cd "$(dirname "$0")/../.."
BIN=${TT_BIN:-$PWD/build}
TT="$BIN/treetops"
T=$(mktemp -d "${TMPDIR:-/tmp}/failures.XXXXXX")
trap 'rm -rf "$T"' EXIT

if [ ! -x "$TT" ]; then
    echo "FAIL failures: $TT not built"
    exit 0
fi

pass() { echo "PASS failures/$1: $2"; }
fail() { echo "FAIL failures/$1: $2"; }
# check NAME WHAT CONDITION...: PASS when the command succeeds
check() {
    local name=$1 what=$2
    shift 2
    if "$@" > /dev/null 2>&1; then pass "$name" "$what"; else fail "$name" "$what"; fi
}

# ---------------------------------------------------------------- decks
mkdir -p "$T/decks"
cat > "$T/decks/singular.dat" <<'EOF'
$ point mass (no inertia) on the z axis of its only rotation: M = 0
BODY,1,RIGID,2.0,0,0,1.0
+,0,0,0
HINGE,1,0,0
HROT,1,0,0,1
HINIT,1,1,0,1
TIME,0,1,0.1
OUTPUT,H1.Q1,H1.U1
EOF
# A point mass at (l, 0, 0) of a body turning about z at a hinge point that slides
# along x: mass at (y + l cos θ, l sin θ). M = m [[l², −l sin θ], [−l sin θ, 1]],
# det M = m² l² cos²θ: singular when the mass is straight above or below the slider.
mech() {
    cat <<EOF
BODY,1,RIGID,1.0,1.0,0,0
+,0,0,0
HINGE,1,0,0
HROT,1,0,0,1
HTRAN,1,1,0,0
HINIT,1,1,0.5
GRAVITY,0,-9.81,0
$1
TIME,0,5,0.01
OUTPUT,H1.Q1,H1.Q2,H1.U1,H1.U2
EOF
}
mech "INTEG,RK4,0.001" > "$T/decks/late.dat"
mech "INTEG,RK8PD" > "$T/decks/underflow.dat"
cat > "$T/decks/diverge.dat" <<'EOF'
BODY,1,RIGID,1.0,0,0,0
+,0,0,0
HINGE,1,0,0
HTRAN,1,1,0,0
HSPRING,1,1,-1e6
HINIT,1,1,1
TIME,0,5,0.01
OUTPUT,H1.Q1,H1.U1
EOF
cat > "$T/decks/diverge_rot.dat" <<'EOF'
BODY,1,RIGID,2.0,0,-1,0
+,0,0,0
HINGE,1,0,0
HROT,1,0,0,1
HSPRING,1,1,-1e6
HINIT,1,1,1e-3
TIME,0,5,0.01
OUTPUT,H1.Q1,H1.U1
EOF

# t* of the falling mechanism: l = 1, θ0 = 0.5, g = 9.81
TSTAR=$(python3 -c 'import math; print(math.sqrt(2*1.0*(1+math.sin(0.5))/9.81))')

# failed_run NAME CAUSE_REGEX TMIN TMAX PRINTDT: runs decks/NAME.dat into $T/NAME and checks
# the failure: exit 1; stderr gives the time and the cause; .csv with complete rows
# ending in "# incomplete: t=<t>: <cause>", t in [TMIN, TMAX]; .out mentions it.
failed_run() {
    local name=$1 cause=$2 tmin=$3 tmax=$4 dt=$5 rc
    timeout 60 "$TT" "$T/decks/$name.dat" -o "$T/$name" > "$T/$name.stdout" 2> "$T/$name.stderr"
    rc=$?
    if [ $rc -eq 1 ]; then pass "$name" "exit status 1"; else fail "$name" "exit status $rc, expected 1"; fi
    if grep -Eq "t = [0-9.e+-]+" "$T/$name.stderr" && grep -Eiq "$cause" "$T/$name.stderr"; then
        pass "$name" "stderr says when and why: $(grep -m1 -E 't = ' "$T/$name.stderr")"
    else
        fail "$name" "stderr lacks the time or the cause /$cause/: $(tr '\n' ' ' < "$T/$name.stderr")"
    fi
    if [ ! -f "$T/$name.csv" ]; then
        fail "$name" "no .csv written"
    else
        local out
        out=$(python3 - "$T/$name.csv" "$cause" "$tmin" "$tmax" "$T/$name.stderr" "$dt" <<'PY'
import re, sys
path, cause, tmin, tmax, errpath = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4]), sys.argv[5]
lines = open(path).read().split('\n')
ok = True
def say(good, what):
    global ok
    ok = ok and good
    print(("PASS " if good else "FAIL ") + what)
if lines and lines[-1] == '':
    lines = lines[:-1]
header = lines[0].split(',')
say(header[0] == 'TIME', 'header starts with TIME')
rows = lines[1:-1]
last = lines[-1]
widths = [len(r.split(',')) for r in rows]
say(all(w == len(header) for w in widths), '%d rows, each with the %d fields of the header' % (len(rows), len(header)))
nums = True
for r in rows:
    try:
        [float(x) for x in r.split(',')]
    except ValueError:
        nums = False
say(nums, 'every field of every row is a number')
m = re.match(r'# incomplete: t=([^:]+): (.*)$', last)
say(m is not None, 'last line is "# incomplete: t=<t>: <cause>": %r' % last)
if m:
    t = float(m.group(1))
    say(re.search(cause, m.group(2), re.I) is not None, 'the cause matches /%s/' % cause)
    say(tmin <= t <= tmax, 'failure time %.17g in [%g, %g]' % (t, tmin, tmax))
    times = [float(r.split(',')[0]) for r in rows]
    say(all(x <= t for x in times), 'every row is at or before the failure time')
    say(all(times[i] < times[i + 1] for i in range(len(times) - 1)), 'row times increase')
    # the rows are every print row T0 + k·PRINTDT before the failure, none missing
    dt = float(sys.argv[6])
    say(all(times[k] == k * dt for k in range(len(times))) and t - (len(times) - 1) * dt <= dt * (1 + 1e-9),
        'the rows are every print time 0 + k*%g up to the failure' % dt)
    st = re.search(r't = ([0-9.e+-]+)', open(errpath).read())
    say(st is not None and abs(float(st.group(1)) - t) <= 1e-5 * max(1, abs(t)), 'stderr time equals the .csv time')
PY
)
        echo "$out" | sed "s#^PASS #PASS failures/$name: csv: #; s#^FAIL #FAIL failures/$name: csv: #"
    fi
    if [ -f "$T/$name.out" ] && grep -q "INCOMPLETE" "$T/$name.out" && grep -Eiq "$cause" "$T/$name.out"; then
        pass "$name" ".out exists and reports the failure"
    else
        fail "$name" ".out missing or silent about the failure"
    fi
    if ls "$T" | grep -q '\.tmp'; then fail "$name" "temporary files left: $(ls "$T" | grep '\.tmp' | tr '\n' ' ')"
    else pass "$name" "no temporary files left"; fi
}

failed_run singular "mass matrix not positive definite at speed H1\.U1 \(pivot 0, diagonal 0\) at t = 0" 0 0 0.1
# RK4 STEP 0.001: a step at or just past t* fails
failed_run late "mass matrix not positive definite at speed H1\.U[12]|non-finite accelerations|diverg" "$TSTAR" "$(python3 -c "print($TSTAR + 0.01)")" 0.01
# cosh(1000 t) passes 1e10 at t = 0.0237 and overflows at t = 0.711: the run must stop in between
failed_run diverge "diverg|not finite|overflow" 0.0237 0.711 0.01
# θ = 1e-3 cosh(707.1 t) passes 1e10 at t = 0.0433 and overflows at t = 1.015
failed_run diverge_rot "diverg|not finite|overflow" 0.0433 1.015 0.01
failed_run underflow "underflow" "$(python3 -c "print($TSTAR - 1e-3)")" "$(python3 -c "print($TSTAR + 1e-6)")" 0.01

# the rows kept are the solution before t*: the mass falls freely,
# y_mass = l sin θ = sin θ0 − g t²/2, and x_mass = y + l cos θ stays cos θ0
python3 - "$T/late.csv" <<'PY'
import math, sys
rows = [l.split(',') for l in open(sys.argv[1]).read().split('\n')[1:] if l and not l.startswith('#')]
worst = max(max(abs(math.sin(float(r[1])) - (math.sin(0.5) - 9.81 * float(r[0]) ** 2 / 2)),
                abs(float(r[2]) + math.cos(float(r[1])) - math.cos(0.5))) for r in rows)
ok = worst < 1e-6 and len(rows) == 55
print(("PASS" if ok else "FAIL") + " failures/late: the %d rows before t* follow the free fall of the mass (max error %.2g)" % (len(rows), worst))
PY

# ---------------------------------------------------------------- outputs that would overwrite the deck
mkdir -p "$T/o"
cp data/pendulum.dat "$T/o/X.csv"
cp data/pendulum.dat "$T/o/Y.out"
sum() { cksum < "$1"; }
for deck in X.csv Y.out; do
    base=${deck%.*}
    before=$(sum "$T/o/$deck")
    for prefix in "" "$T/o/$base" "$T/o/./$base"; do
        if [ -z "$prefix" ]; then args=("$T/o/$deck"); how="default PREFIX"; else args=("$T/o/$deck" -o "$prefix"); how="-o $prefix"; fi
        "$TT" "${args[@]}" > "$T/o.stdout" 2> "$T/o.stderr"
        rc=$?
        if [ $rc -eq 2 ] && [ "$(sum "$T/o/$deck")" = "$before" ] && [ ! -e "$T/o/$base.out" -o "$deck" = Y.out ] &&
            [ ! -e "$T/o/$base.csv" -o "$deck" = X.csv ] && grep -q "overwrite" "$T/o.stderr"; then
            pass "overwrite" "deck $deck, $how: exit 2, deck unchanged, nothing written"
        else
            fail "overwrite" "deck $deck, $how: exit $rc, $(tr '\n' ' ' < "$T/o.stderr")"
        fi
    done
done
ls "$T/o" | grep -qv -E '^(X\.csv|Y\.out)$' && fail "overwrite" "stray files: $(ls "$T/o" | tr '\n' ' ')" ||
    pass "overwrite" "no other file in the deck's folder"
# a deck named X.lin without a LINEAR card: no .lin or .m is written, so it runs
mkdir -p "$T/l"
cp data/pendulum.dat "$T/l/Z.lin"
before=$(sum "$T/l/Z.lin")
"$TT" "$T/l/Z.lin" > /dev/null 2> "$T/l.stderr"
rc=$?
if [ $rc -eq 0 ] && [ "$(sum "$T/l/Z.lin")" = "$before" ] && [ -s "$T/l/Z.out" ] && [ ! -e "$T/l/Z.m" ]; then
    pass "overwrite" "deck Z.lin without LINEAR: runs, deck unchanged"
else
    fail "overwrite" "deck Z.lin without LINEAR: exit $rc: $(tr '\n' ' ' < "$T/l.stderr")"
fi
# with a LINEAR card it would be overwritten: refused
printf 'LINEAR  0.0\n' >> "$T/l/Z.lin"
before=$(sum "$T/l/Z.lin")
"$TT" "$T/l/Z.lin" > /dev/null 2> "$T/l.stderr"
rc=$?
if [ $rc -eq 2 ] && [ "$(sum "$T/l/Z.lin")" = "$before" ] && grep -q overwrite "$T/l.stderr"; then
    pass "overwrite" "deck Z.lin with LINEAR: exit 2, deck unchanged"
else
    fail "overwrite" "deck Z.lin with LINEAR: exit $rc: $(tr '\n' ' ' < "$T/l.stderr")"
fi
# -o into a folder that does not exist: a usage error before any run, nothing written
"$TT" data/pendulum.dat -o "$T/no/such/folder/x" > /dev/null 2> "$T/nf.stderr"
rc=$?
if [ $rc -eq 2 ] && [ ! -e "$T/no" ] && grep -q "there is no folder" "$T/nf.stderr"; then
    pass "overwrite" "-o into a missing folder: exit 2, says so"
else
    fail "overwrite" "-o into a missing folder: exit $rc: $(tr '\n' ' ' < "$T/nf.stderr")"
fi
# through a symbolic link to the folder
ln -s "$T/o" "$T/lnk"
"$TT" "$T/o/X.csv" -o "$T/lnk/X" > /dev/null 2>&1
rc=$?
if [ $rc -eq 2 ] && [ ! -e "$T/o/X.out" ]; then pass "overwrite" "-o through a symlinked folder: exit 2"; else fail "overwrite" "-o through a symlinked folder: exit $rc"; fi
# an included file
mkdir -p "$T/inc"
printf 'TITLE with an include\nINCLUDE part.csv\n' > "$T/inc/main.dat"
grep -v '^TITLE' data/pendulum.dat > "$T/inc/part.csv"
before=$(sum "$T/inc/part.csv")
"$TT" "$T/inc/main.dat" -o "$T/inc/part" > /dev/null 2> "$T/inc.stderr"
rc=$?
if [ $rc -eq 2 ] && [ "$(sum "$T/inc/part.csv")" = "$before" ] && [ ! -e "$T/inc/part.out" ]; then
    pass "overwrite" "PREFIX onto an included file: exit 2, file unchanged, no .out"
else
    fail "overwrite" "PREFIX onto an included file: exit $rc: $(tr '\n' ' ' < "$T/inc.stderr")"
fi
# and the include deck itself runs fine with its default PREFIX
"$TT" "$T/inc/main.dat" > /dev/null 2>&1
check "overwrite" "the include deck with its default PREFIX runs (exit 0)" test $? -eq 0

# ---------------------------------------------------------------- unwritable output folders
for prefix in "$T/no/such/folder/run" "$T/inc/main.dat/run"; do
    "$TT" data/pendulum.dat -o "$prefix" > /dev/null 2> "$T/w.stderr"
    rc=$?
    if { [ $rc -eq 1 ] || [ $rc -eq 2 ]; } && grep -q "error" "$T/w.stderr" && grep -q "${prefix%/run}" "$T/w.stderr"; then
        pass "unwritable" "-o $prefix: exit $rc with a message naming the path"
    else
        fail "unwritable" "-o $prefix: exit $rc: $(tr '\n' ' ' < "$T/w.stderr")"
    fi
done

# ---------------------------------------------------------------- usage
"$TT" --help > "$T/u.stdout" 2> "$T/u.stderr"
rc=$?
if [ $rc -eq 0 ] && grep -q "usage: treetops DECK" "$T/u.stdout"; then pass "usage" "--help: exit 0, usage on stdout"; else fail "usage" "--help: exit $rc"; fi
"$TT" --version > "$T/u.stdout" 2> "$T/u.stderr"
rc=$?
if [ $rc -eq 0 ] && grep -Eq "^treetops [0-9]" "$T/u.stdout"; then pass "usage" "--version: exit 0: $(cat "$T/u.stdout")"; else fail "usage" "--version: exit $rc"; fi
"$TT" > "$T/u.stdout" 2> "$T/u.stderr"
rc=$?
if [ $rc -eq 2 ] && grep -q "usage:" "$T/u.stderr"; then pass "usage" "no arguments: exit 2 and the usage"; else fail "usage" "no arguments: exit $rc"; fi
"$TT" --frobnicate data/pendulum.dat > "$T/u.stdout" 2> "$T/u.stderr"
rc=$?
if [ $rc -eq 2 ] && grep -q "frobnicate" "$T/u.stderr"; then pass "usage" "unknown option: exit 2 naming it"; else fail "usage" "unknown option: exit $rc"; fi
"$TT" data/pendulum.dat -o > "$T/u.stdout" 2> "$T/u.stderr"
rc=$?
if [ $rc -eq 2 ]; then pass "usage" "-o without PREFIX: exit 2"; else fail "usage" "-o without PREFIX: exit $rc"; fi
"$TT" "$T/no_such_deck.dat" > "$T/u.stdout" 2> "$T/u.stderr"
rc=$?
if [ $rc -eq 2 ] && [ -s "$T/u.stderr" ]; then pass "usage" "missing deck file: exit 2 with a message"; else fail "usage" "missing deck file: exit $rc"; fi

# ---------------------------------------------------------------- .csv format of a good run
"$TT" data/pendulum.dat -o "$T/good" > /dev/null 2>&1
rc=$?
check "csv" "pendulum.dat runs (exit 0)" test $rc -eq 0
python3 - "$T/good.csv" <<'PY'
import re, sys
lines = open(sys.argv[1]).read().split('\n')
def say(good, what):
    print(("PASS" if good else "FAIL") + " failures/csv: " + what)
say(lines[-1] == '' and not any(l.startswith('#') for l in lines), 'ends with a newline, no comment line in a complete run')
lines = lines[:-1]
say(lines[0] == 'TIME,H1.Q1,H1.U1,ENERGY,WORK', 'header is TIME, then the OUTPUT names: ' + lines[0])
rows = [l.split(',') for l in lines[1:]]
say(len(rows) == 1001 and all(len(r) == 5 for r in rows), '1001 rows (T0..TF by 0.01) of 5 fields')
# shortest round trip: the field reads back as a double whose shortest repr has
# the same significant digits
def digits(s):
    m = re.match(r'^-?(\d*)\.?(\d*)(?:[eE]([+-]?\d+))?$', s)
    if not m:
        return None
    return (m.group(1) + m.group(2)).lstrip('0').rstrip('0') or '0'
bad = []
for r in rows:
    for s in r:
        x = float(s)
        if digits(s) is None or digits(s) != digits(repr(x)):
            bad.append(s)
say(not bad, 'every number is in shortest round-trip form' + (': ' + ' '.join(bad[:5]) if bad else ''))
times = [float(r[0]) for r in rows]
say(all(times[k] == 0.0 + k * 0.01 for k in range(1000)) and times[-1] == 10.0, 'TIME is exactly T0 + k*PRINTDT, last TF')
PY

# ------------------------------------------------ a failed linearization
# LINEAR DELTA 1e300 on the pendulum: every perturbed evaluation overflows. The
# failure is reported (.lin, stderr, exit 1) and the run still goes on to TF
# (it ended at TLIN with "# incomplete" because the Plant kept the failure).
{ cat data/pendulum.dat; echo "LINEAR,1.0,1e300"; } > "$T/decks/linfail.dat"
"$TT" "$T/decks/linfail.dat" -o "$T/linfail" > /dev/null 2> "$T/linfail.err"
rc=$?
check "linfail" "a failed linearization exits 1" test $rc -eq 1
check "linfail" "the run goes on to TF = 10 (last row 10.0)" grep -q '^10\.0,' "$T/linfail.csv"
check "linfail" "no '# incomplete' line in the .csv" bash -c "! grep -q '^# incomplete' '$T/linfail.csv'"
check "linfail" "the .lin says it failed and why" grep -q 'LINEARIZATION FAILED: a perturbed evaluation failed: .*DELTA = 1e+300' "$T/linfail.lin"
check "linfail" "stderr says the linearization failed" grep -q 'treetops: linearization failed:' "$T/linfail.err"
check "linfail" "stderr does not call the simulation failed" bash -c "! grep -q 'simulation failed' '$T/linfail.err'"
# A good linearization after a failed evaluation is not spoilt: the same deck at
# DELTA 1e-6 still writes its .m
{ cat data/pendulum.dat; echo "LINEAR,1.0,1e-6"; } > "$T/decks/linok.dat"
"$TT" "$T/decks/linok.dat" -o "$T/linok" > /dev/null 2>&1
check "linfail" "DELTA 1e-6 linearizes (exit 0, .m written)" test $? -eq 0 -a -s "$T/linok.m"

# ------------------------------------------------ special files as decks
# A deck or INCLUDE that is a device or a FIFO is refused without reading it
# (memory grew until killed; a FIFO blocked forever), by treetops and by
# treeset --rewrite, which uses the same reader.
TS="$BIN/treeset"
mkfifo "$T/pipe"
{ cat data/pendulum.dat; echo "INCLUDE $T/pipe"; } > "$T/decks/fifo.dat"
timeout 10 "$TT" --check "$T/decks/fifo.dat" > /dev/null 2> "$T/fifo.err"
rc=$?
check "special" "INCLUDE of a FIFO: exit 2 at once (not blocked)" test $rc -eq 2
check "special" "INCLUDE of a FIFO: the error names it, at the INCLUDE card" \
    grep -q "fifo.dat:13:9: error: cannot read INCLUDE file \"$T/pipe\": not a regular file" "$T/fifo.err"
timeout 10 "$TT" /dev/zero -o "$T/zero" > /dev/null 2> "$T/zero.err"
rc=$?
check "special" "the deck /dev/zero: exit 2 at once" test $rc -eq 2
check "special" "the deck /dev/zero: one error, nothing written" \
    bash -c "[ \$(wc -l < '$T/zero.err') -eq 1 ] && [ ! -e '$T/zero.out' ] && [ ! -e '$T/zero.csv' ]"
if [ -x "$TS" ]; then
    for special in /dev/zero "$T/pipe"; do
        timeout 10 "$TS" --rewrite "$special" "$T/rewritten.dat" > /dev/null 2> "$T/rw.err"
        rc=$?
        check "special" "treeset --rewrite $special: exit 2 at once, not a regular file" \
            bash -c "[ $rc -eq 2 ] && grep -q 'not a regular file' '$T/rw.err' && [ ! -e '$T/rewritten.dat' ]"
    done
    timeout 10 "$TS" --rewrite "$T/decks/fifo.dat" "$T/rewritten.dat" > /dev/null 2>&1
    rc=$?
    check "special" "treeset --rewrite of a deck INCLUDEing a FIFO: exit 2 at once" test $rc -eq 2
fi
