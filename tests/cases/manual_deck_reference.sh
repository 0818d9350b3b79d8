#!/usr/bin/env bash
# What manual/deck-reference.md shows of the programs: the error message of
# §1 for a BODY 3 whose MASS (columns 33–44 of line 7) reads 1.2.3, with exit
# status 2 and no output file; the three command forms of §8 against
# treetops --help; a FREQRESP card's table in the .lin file (§8, §9); the
# example values of GSTIFF (treeflx --geometric), SQUANT and SLAG (§9).
# Prints PASS/FAIL lines.
set -u
cd "$(dirname "$0")/../.."
TOP=$PWD
BIN=${TT_BIN:-$PWD/build}
. tests/manual_lib.sh
T=$(mktemp -d "${TMPDIR:-/tmp}/manual_deck_reference.XXXXXX")
trap 'rm -rf "$T"' EXIT
P=$TOP/manual/deck-reference.md
cd "$T"
cat > pend.dat <<'EOD'
TITLE   error example
BODY    1           RIGID       1.0         0.0         0.0         -1.0
+       0.0         0.0         0.0
HINGE   1           0           0           GIMBAL
HROT    1           1.0         0.0         0.0
$ a second body with a bad mass
BODY    3           RIGID       1.2.3       0.0         0.0         -1.0
+       0.0         0.0         0.0
HINGE   3           1           0           GIMBAL
HROT    3           1.0         0.0         0.0
TIME    0.0         1.0         0.1
EOD
"$BIN/treetops" pend.dat > err.log 2>&1
rc=$?
fenced_block "$P" 'pend.dat:7:33: error:' > exp_err
same_block manual_deck_reference_error_message exp_err err.log
if [ $rc -eq 2 ] && [ -z "$(ls pend.out pend.csv 2> /dev/null)" ]; then pass manual_deck_reference_error_exit
else fail manual_deck_reference_error_exit "exit $rc"; fi

fenced_block "$P" "treetops --check DECK" > exp_forms
"$BIN/treetops" --help 2>&1 | sed -n 's/^\(usage:\)\{0,1\} *\(treetops [^ ]*\( DECK\)\{0,1\}\( \[-o P[A-Z]*\]\)\{0,1\}\).*/\2/p' | sed 's/\[-o P\]/[-o PREFIX]/' | grep DECK > act_forms
missing=""
while IFS= read -r form; do grep -qxF -- "$form" act_forms || missing="$missing [$form]"; done < exp_forms
if [ -z "$missing" ] && [ "$(wc -l < exp_forms)" -eq "$(wc -l < act_forms)" ]; then pass "manual_deck_reference_commands ($(wc -l < exp_forms) forms)"
else fail manual_deck_reference_commands "page forms not in treetops --help:$missing; help has: $(tr '\n' ';' < act_forms)"; fi

cat > fr.dat <<'EOD'
BODY    1           RIGID       1.0         0.0         0.0         -1.0
+       0.0         0.0         0.0
HINGE   1           0           0           GIMBAL
HROT    1           1.0         0.0         0.0
SENSOR  1           POT         1           1
ACTUATOR1           TMOTOR      1           1
GRAVITY 0.0         0.0         -9.81
LINEAR  0.0
FREQRESPA1          S1          0.01        10.0        50
TIME    0.0         1.0         0.1
EOD
if "$BIN/treetops" fr.dat > fr.log 2>&1 && grep -qi 'frequency response' fr.lin; then pass manual_deck_reference_freqresp_in_lin
else fail manual_deck_reference_freqresp_in_lin "no frequency response table in the .lin: $(tail -1 fr.log)"; fi

# §9 examples: the GSTIFF values of a 1 m cantilever of unit mass per length (mode 1,
# unit modal mass), from treeflx --geometric with 20 elements (the Southwell
# coefficient of the continuous beam is 1.193, Southwell 1921 / Wright et al. 1982);
# the SQUANT step of a 12-bit encoder over one turn, 2π/4096; the SLAG τ of 20 Hz, 1/(2π·20).
"$BIN/treeflx" --length 1 --ei 1 --gj 1 --ea 1e6 --mass-per-length 1 --elements 20 --modes 2 --geometric --body 2 -o g.dat 2> /dev/null
wzz=$(awk -F, '$1 == "GSTIFF" && $3 == "WZZ" && $5 == 1 && $6 == 1 { print $7 }' g.dat)
fx=$(awk -F, '$1 == "GSTIFF" && $3 == "FX" && $4 == 21 && $5 == 1 && $6 == 1 { print $7 }' g.dat)
quoted manual_deck_reference_gstiff_wzz "$P" "GSTIFF  2           WZZ                     1           1           1.1933" 1.1933 "$wzz"
quoted manual_deck_reference_gstiff_fx "$P" "GSTIFF  2           FX          21          1           1           4.6395" 4.6395 "$fx"
quoted manual_deck_reference_southwell "$P" "GSTIFF  2           WZZ                     1           1           1.1933" 1.1933 1.193 0.001
quoted manual_deck_reference_squant "$P" "SQUANT  2           0.0015339808" 0.0015339808 "$(awk 'BEGIN { printf "%.12g", 2 * 3.141592653589793 / 4096 }')"
quoted manual_deck_reference_slag "$P" "SLAG    7           0.0079577472" 0.0079577472 "$(awk 'BEGIN { printf "%.12g", 1 / (2 * 3.141592653589793 * 20) }')"
