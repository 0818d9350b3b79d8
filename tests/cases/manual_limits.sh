#!/usr/bin/env bash
# The runs quoted in manual/limits.md:
# §1.4  a treeflx cantilever on a hub at a constant rate Ω (no geometric
#       stiffness): in-plane frequency √(ω1² − Ω²) below ω1, growth at
#       √(Ω² − ω1²) above it, out-of-plane frequency unchanged;
# §3.1  a GIMBAL x,y,z body passing near the lock: large angle rates, ENERGY kept;
# §4.1  MSBDF damps a lightly damped mode numerically: ENERGY − WORK of a stiff
#       chain falls by about 1.3e-5 J at RELTOL 1e-9, and much less at 1e-11.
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
