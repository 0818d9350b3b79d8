#!/usr/bin/env bash
# treeset plain mode and the extension cards (manual/deck-reference.md §9):
# - guided setup of a rate gyro with noise, quantization and a lag (SNOISE,
#   SQUANT, SLAG) feeding an on/off jet (JETLOGIC): a HYST above THRESH is
#   refused by the simulation's own check; the deck is the hand-written one,
#   validates and simulates: the jet is on/off (±LIMIT or 0), the gyro reads
#   multiples of its STEP, and while the jet fires the rate falls at
#   LIMIT·arm/I = 2 rad/s²; a FREQRESP after LINEAR gives the frequency
#   response of the plant with the lag;
# - a guided beam with YREF, FIRST NODE and geometric stiffness (GSTIFF): its
#   cards are the ones `treeflx --geometric` writes for the same beam; the deck
#   simulates; editing its BODY card recomputes the beam from the recorded data
#   (ELEMENTS changed: the cards of treeflx for the new beam, the point loads
#   still at the tip, the other cards kept);
# - the editor's add for extension cards (GEOMSTIF, SNOISE: references and
#   duplicates refused with the simulation's messages);
# - a deck opened with field errors lists them at once, with card numbers.
set -u
cd "$(dirname "$0")/../.."
BIN=${TT_BIN:-$PWD/build}
SRC=$PWD/tests/treeset
T=$(mktemp -d "${TMPDIR:-/tmp}/treeset_ext.XXXXXX")
trap 'rm -rf "$T"' EXIT

pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }
check() { if eval "$2"; then pass "$1"; else fail "$1" "$3"; fi; }

cd "$T"

# --- sensor and jet extensions ------------------------------------------------
"$BIN/treeset" --plain jets.dat < "$SRC/jets.answers" > jets.log 2>&1
rc=$?
check treeset_ext_jets_exit "[ $rc -eq 0 ]" "exit $rc: $(tail -3 jets.log)"
check treeset_ext_jets_deck "cmp -s jets.dat '$SRC/jets.expected'" "$(diff jets.dat "$SRC/jets.expected" 2>&1 | head -6)"
check treeset_ext_jets_refused "grep -q '^error: JETLOGIC 1 field HYST: expected a hysteresis no larger than THRESH, got 0.6' jets.log" \
    "$(grep -n 'HYST' jets.log | head -3)"
"$BIN/treetops" jets.dat > jets.run 2>&1
rc=$?
check treeset_ext_jets_simulates "[ $rc -eq 0 ] && [ -s jets.csv ]" "exit $rc: $(tail -2 jets.run)"
# Columns: TIME, H1.U1, S1, A1. The jet fires at once (the settled lag reads 0.5)
# and stays on: torque 2 N*m on I = 1 kg*m^2, so U1(0.1) = 0.5 - 2*0.1.
u=$(awk -F, '$1 == "0.1" { print $2 }' jets.csv)
check treeset_ext_jets_decel "awk -v u='$u' 'BEGIN { exit !(u > 0.3 - 1e-9 && u < 0.3 + 1e-9) }'" "U1(0.1) = '$u', expected 0.3"
check treeset_ext_jets_onoff "awk -F, 'NR > 1 && \$4 != 2 && \$4 != -2 && \$4 != 0 { bad = 1 } END { exit bad }' jets.csv" \
    "A1 takes values other than 0 and ±2"
check treeset_ext_jets_quantized "awk -F, 'NR > 1 { q = \$3 / 0.001; d = q - sprintf(\"%.0f\", q); if (d > 1e-6 || d < -1e-6) bad = 1 } END { exit bad }' jets.csv" \
    "S1 is not a multiple of 0.001"

# FREQRESP after LINEAR: an INPUT that is no actuator and FMAX below FMIN refused;
# the response from the jet's command to the gyro: torque -1 N*m per unit
# command on I = 1 kg*m^2 and the lag, G(s) = -1/(s (TAU s + 1)), so at 1 Hz
# |G| = 1/(2 pi sqrt(1 + (2 pi TAU)^2)) and the phase 90 - atan(2 pi TAU) degrees.
check treeset_ext_freqresp_refused "grep -q '^error: FREQRESP S1 field INPUT: ' jets.log && grep -q '^error: FREQRESP A1 S1 field FMAX: expected a frequency above FMIN, got 0.05' jets.log" \
    "$(grep -n 'FREQRESP' jets.log | head -4)"
row=$(grep '^  1.000000e+00 ' jets.lin)
check treeset_ext_freqresp_1hz "echo '$row' | awk '{ pi = atan2(0, -1); g = 1 / (2 * pi * sqrt(1 + (2 * pi * 0.01)^2)); p = 90 - atan2(2 * pi * 0.01, 1) * 180 / pi; exit !((\$2 - g) / g < 1e-4 && (g - \$2) / g < 1e-4 && \$4 - p < 1e-2 && p - \$4 < 1e-2) }'" \
    "row '$row'"

# --- a guided beam with geometric stiffness -------------------------------------
"$BIN/treeset" --plain spin.dat < "$SRC/spinbeam.answers" > spin.log 2>&1
rc=$?
check treeset_ext_beam_exit "[ $rc -eq 0 ]" "exit $rc: $(tail -3 spin.log)"
"$BIN/treeflx" --length 1 --ei 1e2 --gj 1e2 --ea 1e6 --mass-per-length 1 --elements 4 --modes 2 --yref 0,0,1 \
    --first-node 11 --geometric --body 1 -o spin.flx 2> treeflx.err || fail treeset_ext_treeflx "$(head -2 treeflx.err)"
{
    printf 'TITLE   Spinning beam\nBODY    1           FLEX\n'
    sed 's/^\$ treeflx: /$ treeset beam: /' spin.flx
    printf 'HINGE   1           0           0\nHROT    1           0.0         0.0         1.0\n'
    printf 'HINIT   1           1                       10.0\nTIME                1.0         0.01\nOUTPUT  E1.1        H1.U1\n'
} > spin.expected
# treeflx's cards, NODE, MODE and SHAPE values rounded to fit the fixed format (issue 18).
awk -f "$SRC/same_cards.awk" spin.dat spin.expected > spin.cmp
same=$?
check treeset_ext_beam_deck_is_treeflx "[ $same -eq 0 ]" "$(cat spin.cmp)"
check treeset_ext_beam_gstiff "grep -q '^GSTIFF,1,FX,15,1,1,' spin.dat && grep -q '^GSTIFF,1,WZZ,,1,1,' spin.dat" \
    "$(grep GSTIFF spin.dat | head -3)"
"$BIN/treetops" spin.dat > spin.run 2>&1
rc=$?
# No load excites the beam: the spin rate stays 10 rad/s.
u=$(tail -1 spin.csv | cut -d, -f3)
check treeset_ext_beam_simulates "[ $rc -eq 0 ] && awk -v u='$u' 'BEGIN { exit !(u > 10 - 1e-9 && u < 10 + 1e-9) }'" "exit $rc, U1 '$u': $(tail -2 spin.run)"

# Editing the BODY card recomputes the beam: 6 elements instead of 4.
cp spin.dat edit.dat
{ echo "edit 2"; echo; for _ in $(seq 8); do echo; done; echo 6; for _ in $(seq 12); do echo; done; echo save; echo; echo quit; } \
    | "$BIN/treeset" --plain edit.dat > edit.log 2>&1
rc=$?
check treeset_ext_recompute_offer "grep -q 'BODY 1 is a beam made by treeset or treeflx: change the beam data' edit.log && grep -q 'BODY 1 beam ELEMENTS: number of beam elements (nodes: elements + 1) \[4\]: 6' edit.log" \
    "$(grep -n 'beam' edit.log | head -3)"
"$BIN/treeflx" --length 1 --ei 1e2 --gj 1e2 --ea 1e6 --mass-per-length 1 --elements 6 --modes 2 --yref 0,0,1 \
    --first-node 11 --geometric --body 1 -o edit.flx 2>> treeflx.err
{
    printf 'TITLE   Spinning beam\nBODY    1           FLEX\n'
    sed 's/^\$ treeflx: /$ treeset beam: /' edit.flx
    sed -n '/^HINGE/,$p' spin.dat
} > edit.expected
awk -f "$SRC/same_cards.awk" edit.dat edit.expected > edit.cmp
same=$?
check treeset_ext_recompute_deck "[ $rc -eq 0 ] && [ $same -eq 0 ]" "exit $rc: $(cat edit.cmp)"
"$BIN/treetops" --check edit.dat > edit.check 2>&1
check treeset_ext_recompute_check "[ $? -eq 0 ]" "$(head -3 edit.check)"

# --- extension cards from the editor's add ----------------------------------------
cp spin.dat off.dat
printf '%s\n' "add GEOMSTIF" 2 1 "" off save "" quit | "$BIN/treeset" --plain off.dat > off.log 2>&1
check treeset_ext_add_geomstif "grep -q '^error: no FLEX body 2 (choose from: 1)' off.log && grep -q '^error: GEOMSTIF 1 STATE is required' off.log && grep -qx 'GEOMSTIF1           OFF' off.dat" \
    "$(grep -n 'GEOMSTIF' off.log off.dat | head -4)"
check treeset_ext_add_geomstif_help "grep -q '^GEOMSTIF 1 STATE: ON: the GSTIFF cards act; OFF: the conventional modal model, cards kept \[\]: ' off.log" "$(grep -n STATE off.log | head -2)"
"$BIN/treetops" --check off.dat > off.check 2>&1
check treeset_ext_add_geomstif_check "[ $? -eq 0 ]" "$(head -3 off.check)"
cp jets.dat noise.dat
printf '%s\n' "add SNOISE" 9 1 quit | "$BIN/treeset" --plain noise.dat > noise.log 2>&1
check treeset_ext_add_snoise_refused "grep -q '^error: no sensor 9 (choose from: 1)' noise.log && grep -q '^error: SNOISE 1 field ID: duplicate SNOISE ID, first given at line 10' noise.log && cmp -s noise.dat jets.dat" \
    "$(grep -n 'error' noise.log | head -4)"

# SNOISE anew from the editor: help line, range and the simulation's check.
cp jets.dat noise2.dat
printf '%s\n' "delete 8" "add SNOISE" 1 "?" -1 1e-4 "" 0 0.002 save "" quit | "$BIN/treeset" --plain noise2.dat > noise2.log 2>&1
check treeset_ext_add_snoise_help "grep -q '^SIGMA: standard deviation of the noise (output unit); required; >= 0.0' noise2.log && grep -q '^error: expected a real >= 0.0, got -1' noise2.log && grep -q '^error: expected a real > 0.0, got 0' noise2.log" \
    "$(sed -n '/add SNOISE/,$p' noise2.log | head -8)"
check treeset_ext_add_snoise_deck "grep -qx 'SNOISE  1           0.0001                  0.002' noise2.dat && [ \$(grep -c '^SNOISE' noise2.dat) -eq 1 ]" "$(grep -n SNOISE noise2.dat)"

# --- a deck opened with errors ---------------------------------------------------
sed 's/^\(BODY    1           RIGID       \)10.0/\11x/; s/^\(SQUANT  1           \)0.001/\1-0.001/' jets.dat > bad.dat
printf '%s\n' "edit 2" "" "" 10 "" "" "" "" "" "" "" "" "" "edit 9" "" 0.001 save "" quit | "$BIN/treeset" --plain bad.dat > bad.log 2>&1
rc=$?
check treeset_ext_open_problems "grep -q '^--- bad.dat as opened: 2 error(s), 0 warning(s) ---' bad.log && grep -q '^card 2: bad.dat:2:33: error: BODY 1 field MASS: expected a real, got \"1x\"' bad.log && grep -q '^card 9: bad.dat:11:21: error: SQUANT 1 field STEP: expected a resolution > 0, got -0.001' bad.log" \
    "$(head -5 bad.log)"
check treeset_ext_open_corrected "[ $rc -eq 0 ] && cmp -s bad.dat jets.dat" "exit $rc: $(diff bad.dat jets.dat | head -4)"
printf '%s\n' quit | "$BIN/treeset" --plain jets.dat > good.log 2>&1
check treeset_ext_open_valid_quiet "! grep -q 'as opened' good.log" "$(head -3 good.log)"
