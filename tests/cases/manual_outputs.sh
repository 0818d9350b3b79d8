#!/usr/bin/env bash
# What manual/outputs.md shows, against treetops: the default columns of a deck
# with a one-axis gimbal on a rigid body 1 and on a flexible body 2 with two
# modes; the first rows of data/pendulum.csv; the .m file of the page's
# pendulum deck (run as printed on the page; numbers to 1e-9, A's −g/l to 1e-9
# of −9.81) and its frequency √(g/l)/2π, by hand and from the .lin table.
# Prints PASS/FAIL lines.
set -u
cd "$(dirname "$0")/../.."
TOP=$PWD
BIN=${TT_BIN:-$PWD/build}
. tests/manual_lib.sh
T=$(mktemp -d "${TMPDIR:-/tmp}/manual_outputs.XXXXXX")
trap 'rm -rf "$T"' EXIT
P=$TOP/manual/outputs.md
cd "$T"

cat > def.dat <<'EOD'
BODY    1           RIGID       1.0         0.0         0.0         0.0
+       1.0         1.0         1.0
NODE    1           1           1.0         0.0         0.0
BODY    2           FLEX
NODE    2           1           1.0         0.0         0.0         1.0
MODE    2           1           1.0
MODE    2           2           2.0
SHAPE   2           1           1           1.0         0.0         0.0
SHAPE   2           2           1           0.0         0.0         1.0
HINGE   1           0           0           GIMBAL
HROT    1           0.0         0.0         1.0
HINGE   2           1           1           GIMBAL
HROT    2           0.0         0.0         1.0
TIME    0.0         0.1         0.01
EOD
"$BIN/treetops" def.dat > def.log 2>&1
fenced_block "$P" "TIME,H1.Q1,H2.Q1,E2.1" > exp_def
head -1 def.csv > act_def
same_block manual_outputs_default_columns exp_def act_def

"$BIN/treetops" "$TOP/data/pendulum.dat" -o pend > /dev/null 2>&1
fenced_block "$P" "TIME,H1.Q1,H1.U1,ENERGY,WORK" | grep -v '^…$' > exp_csv
head -3 pend.csv > act_csv
same_block manual_outputs_csv_rows exp_csv act_csv 1e-9

fenced_block "$P" "ACTUATOR1           TMOTOR      1           1" > pend_lin.dat
if "$BIN/treetops" pend_lin.dat > lin.log 2>&1; then
    fenced_block "$P" "StateName = {'H1.Q1'; 'H1.U1'};" > exp_m
    same_block manual_outputs_m_file exp_m pend_lin.m 1e-9
    quoted manual_outputs_frequency "$P" "% 0.4985 Hz, undamped: sqrt(9.81)/(2*pi)" 0.4985 "$(awk 'BEGIN { print sqrt(9.81) / (2 * 3.141592653589793) }')"
    f=$(awk '/^Eigenvalues/ { on = 1; next } on && $1 == 2 { print $4; exit }' pend_lin.lin)
    quoted manual_outputs_lin_frequency "$P" "0.498488 Hz with damping 0" 0.498488 "$f"
    if grep -q "warning: ACTUATOR 1 field ID: no CONNECT feeds A1" lin.log; then pass manual_outputs_lin_warning
    else fail manual_outputs_lin_warning "no warning about the undriven A1: $(head -2 lin.log)"; fi
else fail manual_outputs_lin_runs "$(tail -1 lin.log)"; fi
# the listing's sections in the order the page gives
"$BIN/treetops" "$TOP/data/attitude_control.dat" -o ac > /dev/null 2>&1
got=$(grep -xE 'DECK ECHO|MODEL SUMMARY|DERIVED MODEL DATA|CONTROLLER|TIME HISTORIES' ac.out | tr '\n' ',')
if [ "$got" = "DECK ECHO,MODEL SUMMARY,DERIVED MODEL DATA,CONTROLLER,TIME HISTORIES," ] && _flat < "$P" | grep -qF "(DECK ECHO, with line numbers)"; then
    pass manual_outputs_listing_sections
else fail manual_outputs_listing_sections "sections: $got"; fi
