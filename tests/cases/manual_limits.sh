#!/usr/bin/env bash
# The runs quoted in manual/limits.md:
# §1.4  a treeflx cantilever on a hub at a constant rate Ω (no geometric
#       stiffness): in-plane frequency √(ω1² − Ω²) below ω1, growth at
#       √(Ω² − ω1²) above it, out-of-plane frequency unchanged;
# §3.1  a GIMBAL x,y,z body passing near the lock: large angle rates, ENERGY kept;
# §4.1  MSBDF damps a lightly damped mode numerically: ENERGY − WORK of a stiff
#       chain falls by about 1.3e-5 J at RELTOL 1e-9, and much less at 1e-11.
# and every number the page quotes, against those runs, treeflx and formulas
#       (the Ω = 30 run, stopped by the deflection guard; the lumped inertia;
#       the flexible arm's drift, damper work and sag).
# Prints PASS/FAIL lines.
set -u
cd "$(dirname "$0")/../.."
BIN=${TT_BIN:-$PWD/build}
T=$(mktemp -d "${TMPDIR:-/tmp}/manual_limits.XXXXXX")
trap 'rm -rf "$T"' EXIT
pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }
near() {
    if awk -v v="$2" -v r="$3" -v t="$4" 'BEGIN { e = (v - r) / r; if (e < 0) e = -e; exit !(e <= t) }'; then pass "$1"
    else fail "$1" "got $2, expected $3 within $4 relative"; fi
}
# freq CSV COLUMN: mean frequency from upward zero crossings
freq() {
    awk -F, -v c="$2" 'NR > 1 && !/^#/ { if (n++ && p < 0 && $c >= 0) { x = pt - p * ($1 - pt) / ($c - p); if (!k++) a = x; b = x } pt = $1; p = $c }
        END { printf "%.10g\n", (k > 1) ? (k - 1) / (b - a) : 0 }' "$1"
}

"$BIN/treeflx" --length 2 --ei-z 1000 --ei-y 4000 --gj 1000 --ea 1e7 --mass-per-length 1.5 \
    --elements 8 --modes 3 --body 2 --with-body -o "$T/blade.dat" 2> /dev/null
f1=$(sed -n 's/^\$ treeflx: mode 1 \([^ ]*\) Hz.*/\1/p' "$T/blade.dat")
f2=$(sed -n 's/^\$ treeflx: mode 2 \([^ ]*\) Hz.*/\1/p' "$T/blade.dat")
# spin W MODE TF: the hub at W rad/s, mode MODE started at 0.001
spin() {
    cat > "$T/spin.dat" <<EOD
TITLE   Cantilever on a hub at a constant rate
BODY    1           RIGID       20.0        0.0         0.0         0.0
+       1.5         1.5         2.5
NODE    1           1           0.5         0.0         0.0
HINGE   1           0           0           GIMBAL
HROT    1           0.0         0.0         1.0
HPRESC  1           1           RATE        1
FUNC    1           CONST       $1
INCLUDE blade.dat
HINGE   2           1           1           GIMBAL
MINIT   2           $2           0.001
INTEG   RK8PD                   1e-10       1e-12
TIME    0.0         $3         0.001
OUTPUT  E2.1        E2.2
EOD
    (cd "$T" && timeout 120 "$BIN/treetops" spin.dat -o "spin$1_$2" > /dev/null 2>&1)
}
for W in 0.0 15.0 21.0; do
    if spin $W 1 3.0; then
        ref=$(awk -v f="$f1" -v w="$W" 'BEGIN { o = 2*3.141592653589793*f; printf "%.10g", sqrt(o*o - w*w)/(2*3.141592653589793) }')
        near "manual_limits_spin_${W%.0}_in_plane_frequency" "$(freq "$T/spin${W}_1.csv" 2)" "$ref" 1e-4
    else fail "manual_limits_spin_${W%.0}_runs" "treetops failed"; fi
done
if spin 24.0 1 0.8; then
    rate=$(awk -F, 'NR > 1 && $1 == 0.3 { a = $2 } NR > 1 && $1 == 0.8 { b = $2 } END { printf "%.10g", log(b / a) / 0.5 }' "$T/spin24.0_1.csv")
    ref=$(awk -v f="$f1" 'BEGIN { o = 2*3.141592653589793*f; printf "%.10g", sqrt(24*24 - o*o) }')
    near manual_limits_spin_24_diverges "$rate" "$ref" 0.01
else fail manual_limits_spin_24_runs "treetops failed"; fi
if spin 21.0 2 3.0; then
    near manual_limits_spin_21_out_of_plane_unchanged "$(freq "$T/spin21.0_2.csv" 3)" "$f2" 1e-4
else fail manual_limits_spin_21_oop_runs "treetops failed"; fi

cat > "$T/lock.dat" <<'EOD'
TITLE   gimbal near lock
BODY    1           RIGID       1.0         0.0         0.0         0.0
+       0.3         0.2         0.1
HINGE   1           0           0           GIMBAL
HROT    1           1.0         0.0         0.0
HROT    1           0.0         1.0         0.0
HROT    1           0.0         0.0         1.0
HINIT   1           1           0.0         0.3
HINIT   1           2           1.5         1.0
HINIT   1           3           0.0         0.5
TIME    0.0         5.0         0.01
OUTPUT  H1.Q2       H1.U1       ENERGY
EOD
if (cd "$T" && "$BIN/treetops" lock.dat > /dev/null 2>&1); then
    read -r q2 u1 de < <(awk -F, 'NR == 2 { e0 = $4 } NR > 1 { if ($2 > q) q = $2; u = $3 < 0 ? -$3 : $3; if (u > um) um = u; d = $4 - e0; if (d < 0) d = -d; if (d > dm) dm = d }
        END { printf "%.10g %.10g %.3g\n", q, um, dm }' "$T/lock.csv")
    if awk -v q="$q2" -v u="$u1" -v d="$de" 'BEGIN { exit !(1.5707963267948966 - q < 0.002 && u > 200 && d < 1e-9) }'; then
        pass manual_limits_gimbal_near_lock
    else fail manual_limits_gimbal_near_lock "max H1.Q2 $q2, max |H1.U1| $u1, ENERGY drift $de"; fi
else fail manual_limits_gimbal_near_lock "treetops failed"; fi

# bdf RELTOL: the largest change of ENERGY − WORK over 200 s of a stiff chain
bdf() {
    cat > "$T/bdf.dat" <<EOD
TITLE   stiff two-mass chain, MSBDF
BODY    1           RIGID       1.0
+       0.01        0.01        0.01
HINGE   1           0           0
HTRAN   1           1.0         0.0         0.0
HSPRING 1           1           100.0
HINIT   1           1           0.1
BODY    2           RIGID       0.01
+       0.001       0.001       0.001
HINGE   2           1           0
HTRAN   2           1.0         0.0         0.0
HSPRING 2           1           1.0e8       1.0e4
INTEG   MSBDF       1e-5        $1          1e-13
TIME    0.0         200.0       0.1
OUTPUT  ENERGY      WORK
EOD
    (cd "$T" && "$BIN/treetops" bdf.dat > /dev/null 2>&1) &&
        awk -F, 'NR == 2 { d0 = $2 - $3 } NR > 1 && !/^#/ { d = $2 - $3 - d0; if (d < 0) d = -d; if (d > m) m = d } END { printf "%.6g\n", m }' "$T/bdf.csv"
}
d9=$(bdf 1e-9); d11=$(bdf 1e-11)
if [ -n "$d9" ] && [ -n "$d11" ]; then
    near manual_limits_msbdf_drift_reltol_1e-9 "$d9" 1.3e-5 0.5
    if awk -v a="$d9" -v b="$d11" 'BEGIN { exit !(b < a / 5) }'; then pass manual_limits_msbdf_drift_falls_with_reltol
    else fail manual_limits_msbdf_drift_falls_with_reltol "drift $d11 J at 1e-11 against $d9 J at 1e-9"; fi
else fail manual_limits_msbdf_runs "treetops failed"; fi

# ---- the numbers limits.md prints, against the runs above and the formulas ------------
. tests/manual_lib.sh
P=manual/limits.md
quoted manual_limits_page_f1 $P "f1 = 3.58643 Hz, ω1 = 22.534 rad/s" 3.58643 "$f1"
quoted manual_limits_page_w1 $P "f1 = 3.58643 Hz, ω1 = 22.534 rad/s" 22.534 "$(awk -v f="$f1" 'BEGIN { print 2 * 3.141592653589793 * f }')"
quoted manual_limits_page_f2 $P "7.17287 Hz at rest, is still at 7.17287 Hz at Ω = 21 rad/s" 7.17287 "$f2"
w1=$(awk -v f="$f1" 'BEGIN { print 2 * 3.141592653589793 * f }')
for W in 0 15 21; do
    ref=$(awk -v w1="$w1" -v w="$W" 'BEGIN { printf "%.10g", sqrt(w1*w1 - w*w)/(2*3.141592653589793) }')
    row=$(grep -E "^\| $W \| " $P | head -1)
    sim=$(echo "$row" | sed -n 's/.*oscillates at \([0-9.]*\) Hz.*/\1/p'); form=$(echo "$row" | awk -F'|' '{ gsub(/[ Hz]/, "", $5); print $5 }')
    quoted "manual_limits_page_table_${W}_simulated" $P "oscillates at $sim Hz" "$sim" "$(freq "$T/spin${W}.0_1.csv" E2.1)"
    quoted "manual_limits_page_table_${W}_formula" $P "| $form Hz |" "$form" "$ref"
    quoted "manual_limits_page_table_${W}_ratio" $P "| $W | $(echo "$row" | awk -F'|' '{ gsub(/ /, "", $3); print $3 }') |" \
        "$(echo "$row" | awk -F'|' '{ gsub(/ /, "", $3); print $3 }')" "$(awk -v w1="$w1" -v w="$W" 'BEGIN { print w / w1 }')"
done
g24=$(awk -v w1="$w1" 'BEGIN { print sqrt(24*24 - w1*w1) }')
quoted manual_limits_page_growth_24 $P "growth rate √(Ω² − ω1²) = 8.26 /s" 8.26 "$g24"
quoted manual_limits_page_growth_24_run $P "grows as e^{8.24 t}: 0.031 at 0.5 s" 8.24 "$rate"
quoted manual_limits_page_value_24 $P "grows as e^{8.24 t}: 0.031 at 0.5 s" 0.031 "$(stat "$T/spin24.0_1.csv" E2.1 at=0.5)"
quoted manual_limits_page_ratio_24 $P "| 24 | 1.07 |" 1.07 "$(awk -v w1="$w1" 'BEGIN { print 24 / w1 }')"
# Ω = 30: the deflection guard stops the run (exit 1) once the tip has moved more than the beam's 2 m
spin 30.0 1 0.6; rc30=$?
c30="$T/spin30.0_1.csv"
if [ $rc30 -eq 1 ] && grep -q "^# incomplete: t=0.411.*elastic deflection 2.003 m exceeds the body's size 2 m" "$c30"; then
    pass manual_limits_spin_30_stops
    r30=$(awk -v a="$(stat "$c30" E2.1 at=0.3)" -v b="$(stat "$c30" E2.1 at=0.4)" 'BEGIN { print log(b / a) / 0.1 }')
    quoted manual_limits_page_growth_30 $P "grows as e^{19.8 t}: 1.71 at 0.411 s, where the run stops (exit 1)" 19.8 "$r30"
    quoted manual_limits_page_value_30 $P "grows as e^{19.8 t}: 1.71 at 0.411 s, where the run stops (exit 1)" 1.71 "$(stat "$c30" E2.1 last)"
    quoted manual_limits_page_stop_30 $P "stops at t = 0.411 s, when the tip has moved 2.003 m on a 2 m beam" 0.411 "$(stat "$c30" E2.1 argmax)"
else fail manual_limits_spin_30_stops "exit $rc30, last line: $(tail -1 "$c30" 2>/dev/null)"; fi
quoted manual_limits_page_growth_30_formula $P "| 19.8 /s |" 19.8 "$(awk -v w1="$w1" 'BEGIN { print sqrt(900 - w1*w1) }')"
quoted manual_limits_page_ratio_30 $P "| 30 | 1.33 |" 1.33 "$(awk -v w1="$w1" 'BEGIN { print 30 / w1 }')"
quoted manual_limits_page_hub_ratio $P "spins at 2 rad/s, about 0.09 ω1" 0.09 "$(awk -v w1="$w1" 'BEGIN { print 2 / w1 }')"
# §3.1 the gimbal run
if [ -s "$T/lock.csv" ]; then
    quoted manual_limits_page_lock_distance $P "comes within 0.0008 rad of q2 = π/2" 0.0008 "$(awk -v q="$q2" 'BEGIN { print 1.5707963267948966 - q }')" 0.0001
    quoted manual_limits_page_lock_rate $P "H1.U1 reaches 235 rad/s" 235 "$u1"
    if _flat < $P | grep -qF "keeps ENERGY to about 1e-10 here" && awk -v d="$de" 'BEGIN { exit !(d < 3e-10 && d > 3e-11) }'; then pass "manual_limits_page_lock_energy (drift $de)"
    else fail manual_limits_page_lock_energy "ENERGY drift $de"; fi
fi
# §1.3 lumped inertia: 10 elements of a 1.5 kg/m, 2 m beam, about its centre, from treeflx's NODE cards
"$BIN/treeflx" --length 2 --ei 1e4 --gj 5e3 --ea 1e9 --mass-per-length 1.5 --elements 10 --modes 2 -o "$T/lump.dat" 2> /dev/null
Ic=$(awk '/^NODE/ { if (index($0, ",")) split($0, f, ","); else split($0, f, " "); x = f[4] - 1; s += f[7] * x * x } END { printf "%.10g", s }' "$T/lump.dat")
quoted manual_limits_page_lumped_inertia $P "(1.02 instead of 1.0 kg·m² about the centre" 1.02 "$Ic"
quoted manual_limits_page_lumped_formula $P "(1.02 instead of 1.0 kg·m² about the centre" 1.02 "$(awk 'BEGIN { print 1.5*2*2*2/12 + 1.5*2*0.2*0.2/6 }')"
# §1.3 treeflx accuracy (the second cantilever mode, 10 and 40 elements, from the table in treeflx.md §7)
for ne in 10 40; do
    e=$(grep -E "^\| $ne \| " manual/treeflx.md | awk -F'|' '{ gsub(/[ %−-]/, "", $6); print $6 }')
    case $ne in 10) ph="(1.6 % low for the second cantilever mode with 10 elements" ; pv=1.6 ;; 40) ph="0.1 % with 40" ; pv=0.1 ;; esac
    quoted "manual_limits_page_treeflx_ne$ne" $P "$ph" "$pv" "$e"
done
# §4.2 and §1.1: the flexible arm's drift, damper work and energy, and its sag
SIM=$BIN/treetops
if "$SIM" data/flexible_arm.dat -o "$T/arm" > /dev/null 2>&1; then
    c="$T/arm.csv"
    d=$(awk -F, -v a="$(col "$c" ENERGY)" -v b="$(col "$c" WORK)" 'NR > 1 && !/^#/ { e = $a - $b; if (NR == 2) e0 = e; x = e - e0; if (x < 0) x = -x; if (x > m) m = x } END { printf "%.3g", m }' "$c")
    if _flat < $P | grep -qF "(for example 2·10⁻¹¹ J over 4 s of" && awk -v d="$d" 'BEGIN { exit !(d > 2e-12 && d < 2e-10) }'; then pass "manual_limits_page_arm_drift (run $d J)"
    else fail manual_limits_page_arm_drift "drift $d J, page about 2e-11"; fi
    quoted manual_limits_page_arm_work $P "whose damper takes 44 J of its 69 J" 44 "$(awk -v w="$(stat "$c" WORK last)" 'BEGIN { print -w }')"
    quoted manual_limits_page_arm_energy $P "whose damper takes 44 J of its 69 J" 69 "$(stat "$c" ENERGY first)"
    quoted manual_limits_page_arm_sag $P "average by 9.74 mm under gravity" 9.74 "$(awk -v m="$(stat "$c" N2.7.Z mean)" 'BEGIN { print 1000 * (0.2 - m) }')"
    quoted manual_limits_page_arm_sag_eb $P "against 9.82 mm for" 9.82 "$(awk 'BEGIN { EI = 2000; L = 1.2; q = 3*9.81; P = 2*9.81; print 1000 * (q*L^4/(8*EI) + P*L^3/(3*EI) + 0.05*P*L^2/(2*EI)) }')"
else fail manual_limits_arm_runs "treetops failed"; fi
