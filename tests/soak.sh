#!/usr/bin/env bash
# Long runs, not part of `make test` (`make soak`, about a minute):
#  1. a free-flying branched tree (SPHERE root with three translations, gimbal
#     children with hinge springs, a slider; no gravity, no dampers) for 2000 s:
#     ENERGY, HX..HZ and PX..PZ stay constant;
#  2. a stiff chain (hinge spring 1e8 N/m with a heavy damper, eigenvalues
#     -1e4 and -1e6 beside a 1.6 Hz slow mode) with INTEG MSBDF for 200 s:
#     ENERGY - WORK stays constant and the slow mode follows its closed form;
#  3. every deck in data/ with TF multiplied by 10 (TIME card rewritten in
#     free-field form): exit 0, the .csv reaches the new TF with no
#     "# incomplete" line, and ENERGY - WORK stays constant when both are output.
# Prints PASS/FAIL lines and ends with "N passed, N failed".
set -u
cd "$(dirname "$0")/.."
BIN=${TT_BIN:-$PWD/${BUILD:-build}}
TREETOPS="$BIN/treetops"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0; fail=0
ok()  { echo "PASS $*"; pass=$((pass + 1)); }
bad() { echo "FAIL $*"; fail=$((fail + 1)); }
finish() { echo "$pass passed, $fail failed"; [ "$fail" -eq 0 ]; exit $?; }

if [ ! -x "$TREETOPS" ]; then
    bad "soak: $TREETOPS not built"
    finish
fi

# run NAME DECK: simulates DECK (output prefix next to it); the run's time in $secs.
run() {
    local name=$1 deck=$2 start rc
    start=$(date +%s)
    nice -n 5 "$TREETOPS" "$deck" -o "${deck%.dat}" > "$tmp/$name.stdout" 2> "$tmp/$name.stderr"
    rc=$?
    secs=$(( $(date +%s) - start ))
    if [ $rc -ne 0 ]; then
        bad "$name: treetops exited $rc after ${secs}s: $(head -3 "$tmp/$name.stderr" | tr '\n' ' ')"
        return 1
    fi
    return 0
}

# check CSV TF SPEC...: each SPEC is "LABEL:EXPR:TOL" where EXPR is a python
# expression over the columns of one row (names with '.' written with '_',
# e.g. H1_Q1) and t; the check is max over rows |EXPR(row) - EXPR(row0)| <= TOL
# (or, for "LABEL:EXPR:TOL:abs", max |EXPR(row)| <= TOL). Also requires the
# last row at TF and no "# incomplete" line. Prints one "ok|fail LABEL msg" per spec.
check() {
    python3 - "$@" <<'PY'
import math, sys
csv, tf, specs = sys.argv[1], float(sys.argv[2]), sys.argv[3:]
rows, names, incomplete = [], None, None
for line in open(csv):
    line = line.strip()
    if not line: continue
    if line.startswith('#'):
        if 'incomplete' in line: incomplete = line
        continue
    if names is None:
        names = [n.strip().replace('.', '_') for n in line.split(',')]
        continue
    rows.append([float(v) for v in line.split(',')])
if incomplete or not rows:
    print("fail run %s" % (incomplete or "no rows")); sys.exit(0)
t_last = rows[-1][0]
if abs(t_last - tf) > 1e-9 * max(1.0, abs(tf)):
    print("fail run last row at t=%r, expected TF=%r" % (t_last, tf)); sys.exit(0)
print("ok run %d rows to t=%g" % (len(rows), t_last))
for spec in specs:
    parts = spec.split(':')
    label, expr, tol = parts[0], parts[1], float(parts[2])
    absolute = len(parts) > 3 and parts[3] == 'abs'
    code = compile(expr, label, 'eval')
    env = {'math': math, 'pi': math.pi, 'cos': math.cos, 'sin': math.sin, 'sqrt': math.sqrt}
    def value(r):
        d = dict(env); d.update(zip(names, r)); d['t'] = r[0]
        return eval(code, d)
    base = 0.0 if absolute else value(rows[0])
    worst, at = 0.0, rows[0][0]
    for r in rows:
        v = value(r)
        if not math.isfinite(v):
            worst, at = math.inf, r[0]; break
        e = abs(v - base)
        if e > worst: worst, at = e, r[0]
    what = "max |%s%s| = %.3g at t=%g (tol %.3g)" % (expr, "" if absolute else " - initial", worst, at, tol)
    print(("ok" if worst <= tol else "fail") + " " + label + " " + what)
PY
}

# report NAME OUTPUT-OF-check: turns check lines into PASS/FAIL lines.
report() {
    local name=$1 line
    while IFS= read -r line; do
        case "$line" in
            ok\ *)   ok "$name ${line#ok }" ;;
            fail\ *) bad "$name ${line#fail }" ;;
            *)       bad "$name: $line" ;;
        esac
    done <<< "$2"
    [ -n "$2" ] || bad "$name: no check output"
}

# --- 1. Free-flying branched tree --------------------------------------------
# Body 1 (SPHERE + 3 translations to N) carries body 2 (2 rotations) and body 3
# (3 rotations); body 3 carries body 4 (1 rotation and a slider). Every gimbal
# DOF and the slider have a hinge spring (conservative, internal), no damping,
# no gravity: energy and both momenta of the system are constants of motion.
cat > "$tmp/freeflier.dat" <<'EOF'
TITLE, Soak: free-flying branched tree, 2000 s
BODY,1,RIGID,50.0,0.1,-0.05,0.02
+,10.0,12.0,8.0,0.5,-0.3,0.2
NODE,1,1,1.0,0.0,0.0
NODE,1,2,-1.0,0.2,0.0
HINGE,1,0,0,SPHERE
HTRAN,1,1.0,0.0,0.0
HTRAN,1,0.0,1.0,0.0
HTRAN,1,0.0,0.0,1.0
HQUAT,1,0.9,0.3,0.2,0.24494897427831783
HINIT,1,1,,0.3
HINIT,1,2,,-0.2
HINIT,1,3,,0.5
HINIT,1,4,0.1,0.05
HINIT,1,5,,-0.02
HINIT,1,6,,0.03
BODY,2,RIGID,5.0,0.5,0.0,0.0
+,0.2,1.0,1.0
HINGE,2,1,1,GIMBAL
HROT,2,0.0,0.0,1.0
HROT,2,0.0,1.0,0.0
HSPRING,2,1,50.0,,0.1
HSPRING,2,2,50.0
HINIT,2,1,0.2,1.0
HINIT,2,2,-0.1,-0.5
BODY,3,RIGID,3.0,0.0,0.4,0.0
+,0.3,0.1,0.3
NODE,3,1,0.0,0.8,0.0
HINGE,3,1,2,GIMBAL
HROT,3,1.0,0.0,0.0
HROT,3,0.0,1.0,0.0
HROT,3,0.0,0.0,1.0
HSPRING,3,1,50.0
HSPRING,3,2,50.0
HSPRING,3,3,50.0
HINIT,3,1,0.1,0.4
HINIT,3,2,0.0,-0.3
HINIT,3,3,-0.2,0.2
BODY,4,RIGID,2.0,0.0,0.0,0.3
+,0.1,0.1,0.05
HINGE,4,3,1,GIMBAL
HROT,4,0.0,1.0,0.0
HTRAN,4,0.0,0.0,1.0
HSPRING,4,1,20.0
HSPRING,4,2,200.0
HINIT,4,1,0.3,0.0
HINIT,4,2,0.05,0.1
INTEG,RK8PD,1e-3,1e-10,1e-12
TIME,0.0,2000.0,1.0
OUTPUT,ENERGY
OUTPUT,HX,HY,HZ,PX,PY,PZ
EOF
# Tolerances: 1e-6 relative to the initial energy and to the largest initial
# momentum component (RELTOL 1e-10; tighter tolerances are roundoff-limited and slow).
if run freeflier "$tmp/freeflier.dat"; then
    ok "freeflier: 2000 s run (${secs}s)"
    out=$(python3 - "$tmp/freeflier.csv" <<'PY'
import sys
names, rows = None, []
for line in open(sys.argv[1]):
    if line.startswith('#') or not line.strip(): continue
    if names is None: names = line.strip().split(','); continue
    rows.append([float(v) for v in line.split(',')]); break
r = dict(zip(names, rows[0]))
h = max(abs(r[k]) for k in ('HX', 'HY', 'HZ'))
p = max(abs(r[k]) for k in ('PX', 'PY', 'PZ'))
print(1e-6 * max(abs(r['ENERGY']), 1e-3), 1e-6 * max(h, 1e-3), 1e-6 * max(p, 1e-3))
PY
)
    read -r tolE tolH tolP <<< "$out"
    report freeflier "$(check "$tmp/freeflier.csv" 2000 \
        "ENERGY:ENERGY:$tolE" "HX:HX:$tolH" "HY:HY:$tolH" "HZ:HZ:$tolH" \
        "PX:PX:$tolP" "PY:PY:$tolP" "PZ:PZ:$tolP")"
fi

# --- 2. Stiff chain with MSBDF -----------------------------------------------
# Body 1 (1 kg) slides on x against a 100 N/m spring; body 2 (0.01 kg) slides
# on body 1 with a 1e8 N/m spring and a 1e4 N·s/m damper (overdamped fast
# mode, eigenvalues about -1e4 and -1e6). The slow mode is x1 = 0.1 cos(w t),
# w = sqrt(100 / 1.01), to O(K1/K2) = 1e-6 in w (phase error < 2e-3 rad at 200 s).
cat > "$tmp/stiff.dat" <<'EOF'
TITLE, Soak: stiff two-mass chain, MSBDF
BODY,1,RIGID,1.0
+,0.01,0.01,0.01
HINGE,1,0,0
HTRAN,1,1.0,0.0,0.0
HSPRING,1,1,100.0
HINIT,1,1,0.1
BODY,2,RIGID,0.01
+,0.001,0.001,0.001
HINGE,2,1,0
HTRAN,2,1.0,0.0,0.0
HSPRING,2,1,1.0e8,1.0e4
INTEG,MSBDF,1e-5,1e-11,1e-13
TIME,0.0,200.0,0.1
OUTPUT,H1.Q1,H2.Q1,ENERGY,WORK
EOF
if run stiff "$tmp/stiff.dat"; then
    ok "stiff: 200 s MSBDF run (${secs}s)"
    # E0 = 0.5 J; ENERGY - WORK within 1e-5 J; x1 within 2e-3 m of the closed form.
    # BDF formulas damp an oscillation numerically (energy lost, not booked in
    # WORK): over the 316 slow periods it is 1.6e-4, 1.3e-5, 5.6e-6, 1.2e-6 J at
    # RELTOL 1e-8, 1e-9, 1e-10, 1e-11 (measured), falling with the tolerance as an
    # integration error must; RELTOL 1e-11 leaves a margin of 8 below 1e-5 J.
    report stiff "$(check "$tmp/stiff.csv" 200 \
        "energy-work:ENERGY-WORK:1e-5" \
        "slow-mode:H1_Q1-0.1*cos(sqrt(100/1.01)*t):2e-3:abs" \
        "fast-mode:H2_Q1:1e-9:abs")"
fi

# --- 3. Every sample deck with TF x 10 ---------------------------------------
# tentimes DECK OUT: copies DECK with its TIME card rewritten as TIME,t0,10*tf,dt
# (fixed columns 9-20, 21-32, 33-44 or free field). Prints the new TF.
tentimes() {
    python3 - "$1" "$2" <<'PY'
import re, sys
src, dst = sys.argv[1], sys.argv[2]
out, tf = [], None
for line in open(src):
    body = line.rstrip('\n')
    m = re.match(r'(?i)time(?=[ ,]|$)', body)
    if m and tf is None:
        if body[4:5] == ',':
            f = [x.strip() for x in body[5:].split(',')]
        else:
            f = [body[8 + 12 * k: 20 + 12 * k].strip() for k in range(3)]
        f += [''] * (3 - len(f))
        num = lambda s: float(s.replace('D', 'E').replace('d', 'e')) if s else 0.0
        t0, t1, dt = num(f[0]), num(f[1]), f[2]
        tf = t0 + 10.0 * (t1 - t0)
        body = 'TIME,%r,%r,%s' % (t0, tf, dt)
    out.append(body + '\n')
if tf is None: sys.exit(3)
open(dst, 'w').write(''.join(out))
print(repr(tf))
PY
}

n=0
for deck in data/*.dat; do
    [ -e "$deck" ] || continue
    grep -qiE '^TIME([ ,]|$)' "$deck" || continue   # include-only decks
    name=data10x-$(basename "$deck" .dat)
    work="$tmp/$name"
    mkdir -p "$work"
    cp -r data/. "$work"/
    target="$work/$(basename "$deck")"
    if ! tf=$(tentimes "$deck" "$target"); then
        bad "$name: could not rewrite the TIME card"
        continue
    fi
    n=$((n + 1))
    if run "$name" "$target"; then
        csv="${target%.dat}.csv"
        specs=()
        if head -1 "$csv" | grep -q ',ENERGY\b' && head -1 "$csv" | grep -q ',WORK\b'; then
            specs+=("energy-work:ENERGY-WORK:1e-5")
        fi
        report "$name" "$(check "$csv" "$tf" "${specs[@]}")"
        echo "     ($name: TF $tf in ${secs}s)"
    fi
done
[ $n -gt 0 ] || bad "data10x: no sample decks with a TIME card in data/"

finish
