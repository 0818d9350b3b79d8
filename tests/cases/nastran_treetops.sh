#!/usr/bin/env bash
# A NASTRAN body in treetops (issue 15): the shared cantilever with its CBEAM
# made a CBAR (tests/nastran/cbar_only.*: NODE cards cannot carry a CBEAM's
# lumped torsional inertia; bending is the same), imported by treeflx --nastran
# with 4 modes (the modal truncation: the two bending pairs), clamped at its
# root GRID 1 (a hinge without DOFs) and linearized. Its eigenvalues are the
# f06's (RADIANS 2.869282E+03 and 1.680493E+04), its mass and centre of mass
# those of the f06's grid point weight generator (2.610514E-02, x 5.496071), its
# inertia about the centre of mass I(S) in bending (2.607945E-01) and, in
# torsion, the CONM2's 2.59E-03 (the f06's 3.765757E-03 less the CBEAM's two
# lumped torsional inertias, 2 x 7.4851E-4 x pi/2 x 1 / 2).
set -u
cd "$(dirname "$0")/../.."
BIN=${TT_BIN:-$PWD/build}
T=$(mktemp -d "${TMPDIR:-/tmp}/nastran_tt.XXXXXX")
trap 'rm -rf "$T"' EXIT
pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }
near() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a / b - 1; if (d < 0) d = -d; exit !(d <= t) }'; }

"$BIN/treeflx" --nastran tests/nastran/cbar_only.dat --modes 4 --with-body -o "$T/body.dat" 2> "$T/flx.err" ||
    { fail nastran_treetops_import "$(cat "$T/flx.err")"; exit 0; }
cat > "$T/lin.dat" <<'EOD'
TITLE NASTRAN cantilever clamped at GRID 1, linearized
INCLUDE body.dat
HINGE   1           0           0           GIMBAL
LINEAR  0.0
TIME    0.0         0.001       0.0001
EOD
(cd "$T" && "$BIN/treetops" lin.dat -o lin > lin.log 2>&1) || { fail nastran_treetops_run "$(tail -2 "$T/lin.log")"; exit 0; }
read -r w1 w2 < <(awk '/^Eigenvalues/ { on = 1; next } on && $1 ~ /^[0-9]+$/ { w = $3 < 0 ? -$3 : $3; if (!a) a = w; b = w } END { printf "%.7e %.7e\n", a, b }' "$T/lin.lin")
if near "$w1" 2.869282E+03 1e-6 && near "$w2" 1.680493E+04 1e-6; then pass "nastran_treetops_frequencies ($w1 $w2 rad/s)"
else fail nastran_treetops_frequencies "$w1 $w2 rad/s, the f06 2.869282E+03 1.680493E+04"; fi
n=$(awk '/^Eigenvalues/ { on = 1; next } on && $1 ~ /^[0-9]+$/ { n++ } END { print n }' "$T/lin.lin")
[ "$n" = 8 ] && pass nastran_treetops_truncation || fail nastran_treetops_truncation "$n eigenvalues, expected 8 (4 modes)"
read -r m cx < <(sed -n 's/^ *mass \([^ ]*\)  centre of mass (\([^,]*\),.*/\1 \2/p' "$T/lin.out" | head -1)
if near "$m" 2.610514E-02 1e-6 && near "$cx" 5.496071 1e-6; then pass "nastran_treetops_mass_cm ($m, $cx)"
else fail nastran_treetops_mass_cm "mass $m centre x $cx"; fi
read -r ixx iyy izz < <(awk '/inertia about the centre of mass:/ { getline a; getline b; getline c; split(a, x); split(b, y); split(c, z); print x[1], y[2], z[3]; exit }' "$T/lin.out")
if near "$ixx" 2.59E-03 1e-6 && near "$iyy" 2.607945E-01 1e-6 && near "$izz" 2.607945E-01 1e-6; then
    pass "nastran_treetops_inertia ($ixx $iyy $izz)"
else fail nastran_treetops_inertia "$ixx $iyy $izz"; fi
