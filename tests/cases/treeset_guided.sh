#!/usr/bin/env bash
# treeset plain mode, driven through a pipe, for the later parts of the guided
# setup (issue 8):
# - a FLEX body from a beam entered in the guided setup: checkSpec's messages
#   refuse bad answers, the frequencies are shown, "no" asks again with the
#   answers as defaults; the NODE/MODE/SHAPE cards written into the deck are
#   those treeflx writes for the same beam (NODE, MODE, SHAPE values rounded to
#   fit the fixed format: same_cards.awk); a session cut in the middle of the
#   beam questions is recovered from its journal;
# - a USER controller block (USER, USERPAR, USERLIB) in the guided controller
#   questions, the library checked (warnings for a missing file, a missing
#   symbol, sizes that differ from the library's); the deck simulates and the
#   integral action takes the angle to its command;
# - the check after each card: a problem of the card just completed is shown
#   at once (and the session goes on), the ones a later section settles are not;
# - "run" in the editor: treetops on the model, its result (exit status,
#   first error lines naming the deck, where the output files are).
set -u
cd "$(dirname "$0")/../.."
BIN=${TT_BIN:-$PWD/build}
SRC=$PWD/tests/treeset
ROOT=$PWD
T=$(mktemp -d "${TMPDIR:-/tmp}/treeset_guided.XXXXXX")
trap 'rm -rf "$T"' EXIT

pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }
check() { if eval "$2"; then pass "$1"; else fail "$1" "$3"; fi; }

cd "$T"

# --- the beam -------------------------------------------------------------
"$BIN/treeset" --plain flexbeam.dat < "$SRC/flexbeam.answers" > flexbeam.log 2>&1
rc=$?
check treeset_beam_exit "[ $rc -eq 0 ]" "exit $rc: $(tail -3 flexbeam.log)"
check treeset_beam_checkspec "grep -q '^error: LENGTH: must be positive, got -1' flexbeam.log && grep -q '^error: ROTARY polar: the polar rotary inertia exceeds' flexbeam.log && grep -q '^error: ELEMENTS: must be 1 to 500, got 0' flexbeam.log" \
    "checkSpec messages not shown: $(grep '^error' flexbeam.log | head -3)"
check treeset_beam_asks_again "grep -q 'BODY 1 beam LENGTH: beam length (m) \[2\]: ' flexbeam.log && grep -q 'BODY 1 beam MODES: number of modes written to the deck \[3\]: 2' flexbeam.log" \
    "the second pass does not offer the first answers as defaults"
# The same beam made by treeflx: its cards are the deck's, its frequencies the ones shown.
"$BIN/treeflx" --length 2 --ei 1e4 --gj 5e3 --ea 1e7 --mass-per-length 1.5 --tip-mass 0.5 --elements 2 --modes 2 \
    --zeta 0.01 --body 1 -o beam.flx 2> treeflx.err || fail treeset_beam_treeflx "treeflx failed: $(head -2 treeflx.err)"
{
    printf 'TITLE   Flexible arm\nBODY    1           FLEX\n'
    sed 's/^\$ treeflx: /$ treeset beam: /' beam.flx
    printf 'HINGE   1           0           0\nHROT    1           0.0         0.0         1.0\n'
    printf 'MINIT   1           1           0.01\nTIME                1.0         0.01\nOUTPUT  E1.1        E1.2\n'
} > flexbeam.expected
# treeflx's cards, their values rounded to fit the fixed format (issue 18: treeset writes NODE, MODE and SHAPE fixed).
awk -f "$SRC/same_cards.awk" flexbeam.dat flexbeam.expected > beam.cmp
same=$?
check treeset_beam_deck_is_treeflx "[ $same -eq 0 ]" "$(cat beam.cmp)"
check treeset_beam_cards_fixed_format "! grep -q '^\(NODE\|MODE\|SHAPE\),' flexbeam.dat && grep -q '^MODE    1           1           8.234397171 0.01\$' flexbeam.dat" \
    "$(grep -n '^MODE\|^SHAPE' flexbeam.dat | head -3)"
f1=$(sed -n 's/^\$ treeflx: mode 1 \([^ ]*\) Hz$/\1/p' beam.flx)
shown=$(sed -n 's/^  mode 1: \([^ ]*\) Hz$/\1/p' flexbeam.log | tail -1)
check treeset_beam_frequencies_shown "awk -v a='$f1' -v b='$shown' 'BEGIN { exit !(a > 0 && (a - b) / a < 1e-5 && (b - a) / a < 1e-5) }'" \
    "shown '$shown' Hz, treeflx '$f1' Hz"
"$BIN/treetops" --check flexbeam.dat > flexbeam.check 2>&1
check treeset_beam_check "[ $? -eq 0 ]" "$(head -3 flexbeam.check)"
"$BIN/treeset" --rewrite flexbeam.dat > flexbeam.rewrite 2>/dev/null
check treeset_beam_normal_form "cmp -s flexbeam.rewrite flexbeam.dat" "treeset --rewrite changes the written deck"

# Cut in the middle of the beam questions (end of input after MASS/LENGTH), then recovered.
head -n 11 "$SRC/flexbeam.answers" | "$BIN/treeset" --plain cut.dat > cut.log 2> cut.err
rc=$?
check treeset_beam_cut_journal "[ $rc -eq 1 ] && [ ! -e cut.dat ] && [ \$(wc -l < cut.dat.journal) -eq 11 ]" "exit $rc, journal $(wc -l < cut.dat.journal 2>/dev/null)"
tail -n +12 "$SRC/flexbeam.answers" | "$BIN/treeset" --plain --recover cut.dat > cut2.log 2>&1
rc=$?
check treeset_beam_recovered "[ $rc -eq 0 ] && cmp -s cut.dat flexbeam.dat && [ ! -e cut.dat.journal ]" "exit $rc: $(diff cut.dat flexbeam.dat 2>&1 | head -4)"

# --- the USER block -------------------------------------------------------
mkdir -p userctl
cp "$ROOT/data/userctl/pd_user.so" userctl/ 2>/dev/null || fail treeset_user_lib "no data/userctl/pd_user.so (make all builds it)"
"$BIN/treeset" --plain user.dat < "$SRC/user.answers" > user.log 2>&1
rc=$?
check treeset_user_exit "[ $rc -eq 0 ]" "exit $rc: $(tail -3 user.log)"
check treeset_user_deck "cmp -s user.dat '$SRC/user.expected'" "$(diff user.dat "$SRC/user.expected" | head -6)"
check treeset_user_questions "grep -q '^Controller block 1 of 1: card \[\]: USER' user.log && grep -q 'USERLIB 1: C symbol of the block.s entry function (a tt_user_entry) \[pd_user\]: ' user.log && grep -q '^error: expected an integer <= 1, got 2' user.log" \
    "$(grep -n 'USER' user.log | head -5)"
check treeset_user_no_warning "! grep -q '^warning' user.log" "$(grep '^warning' user.log)"
"$BIN/treetops" user.dat > user.run 2>&1
rc=$?
# Integral action: the angle ends at the 0.4 rad command despite the disturbance torque.
q=$(tail -1 user.csv | cut -d, -f2)
check treeset_user_simulates "[ $rc -eq 0 ] && awk -v q='$q' 'BEGIN { exit !(q > 0.399 && q < 0.401) }'" "exit $rc, final H1.Q1 '$q': $(tail -2 user.run)"

# Warnings from the library questions, in the editor's controller wizard: a file
# that does not exist, a symbol the library lacks, NIN other than the library's.
cp user.dat warn.dat
{
    echo "wizard controller"; echo 3
    printf '%s\n' USER "" 2 "" 1 "" 1 0 missing.so x
    printf '%s\n' USER "" 2 "" 1 "" 1 0 userctl/pd_user.so nosuch
    printf '%s\n' USER "" 3 "" 1 "" 1 0 userctl/pd_user.so pd_user
    echo quit; echo yes
} | "$BIN/treeset" --plain warn.dat > warn.log 2>&1
check treeset_user_warn_missing "grep -q '^warning: there is no file .*missing.so (yet)' warn.log" "$(grep -n warning warn.log | head -3)"
check treeset_user_warn_symbol "grep -q '^warning: symbol \"nosuch\" not found' warn.log" "$(grep -n warning warn.log | head -3)"
check treeset_user_warn_sizes "grep -q '^warning: USER 4: library \"userctl/pd_user.so\" symbol \"pd_user\" has NIN 2, the USER card says 3' warn.log" \
    "$(grep -n warning warn.log | head -4)"
check treeset_user_warn_kept "cmp -s warn.dat user.dat && grep -q 'USER ID \[2\]: ' warn.log" "deck changed or IDs not offered in turn"

# --- the check after each card --------------------------------------------
# A body whose inertia breaks the triangle inequality: reported right after its
# card, before the next question; its missing hinge is not (the hinges come later).
printf '%s\n' "" 1 "" "" 1 "" "" "" 1 1 3 "" "" "" | "$BIN/treeset" --plain tri.dat > tri.log 2>&1
check treeset_check_card_at_once "grep -B1 -A2 '^check: error: BODY 1 field IXX: ' tri.log | sed -n '1p;4p' | tr '\n' '|' | grep -q '^BODY 1 IYZ: .*|Number of fixed points of body 0'" \
    "$(grep -n -A1 '^check' tri.log | head -4)"
check treeset_check_deferred "! grep -q 'has no HINGE card' tri.log" "a problem of a later section was shown"
check treeset_check_kept "[ \$(wc -l < tri.dat.journal) -eq 14 ]" "answers lost: $(wc -l < tri.dat.journal)"
# In the editor: a spring with both ends on one node is an error at once; the
# card is kept (the session goes on), the check lists it too.
cp "$SRC/pendulum.expected" spring.dat
printf '%s\n' "add SPRING" 1 1 0 1 0 10 "" "" check quit yes | "$BIN/treeset" --plain spring.dat > spring.log 2>&1
check treeset_check_editor "grep -q '^check: error: SPRING 1 field NODE2: both ends are node 0 of body 1' spring.log && grep -q ':.*: error: SPRING 1 field NODE2' spring.log" \
    "$(grep -n 'error' spring.log | head -3)"

# --- run from the editor --------------------------------------------------
cp user.dat run.dat
printf '%s\n' run quit | "$BIN/treeset" --plain run.dat > run.log 2>&1
check treeset_run_result "grep -q '^treetops on run.dat: finished: exit 0' run.log && grep -q \"^  $T/run.out  (listing)\" run.log && grep -q \"^  $T/run.csv  (time histories)\" run.log" \
    "$(grep -n -A4 '^treetops on' run.log | head -8)"
check treeset_run_files "[ -s run.out ] && [ -s run.csv ] && ! ls -A | grep -q '^\.treeset-run'" "$(ls -A)"
# An unsaved change that makes the deck wrong (TLIN past TF): exit 2, the error names the deck.
printf '%s\n' "add LINEAR" 99 "" "" run quit yes | "$BIN/treeset" --plain run.dat > run2.log 2>&1
check treeset_run_error "grep -q '^treetops on run.dat (the model as edited, not saved yet): failed: exit 2' run2.log && grep -q '^  run.dat:[0-9]*:[0-9]*: error: LINEAR field TLIN' run2.log && ! grep -q 'treeset-run' run2.log" \
    "$(grep -n -A4 '^treetops on' run2.log | head -8)"
check treeset_run_unsaved_kept "cmp -s run.dat user.dat" "the deck was changed by the run"
