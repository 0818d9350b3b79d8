#!/usr/bin/env bash
# treeflx --nastran (issue 15, milestone 1): the shared pyNastran cantilever
# (tests/nastran, BSD licence beside it) is read and summarized (12 GRIDs, 9
# CBAR, 1 CBEAM, 1 CONM2, counted by hand from its cards), the USET card it
# does not use is a warning, and every malformed model of tests/bad_nastran is
# exit 2 with its "file:line:col: error:" (the first line of each file) and
# no output file written or changed.
set -u
cd "$(dirname "$0")/../.."
BIN=${TT_BIN:-$PWD/build}/treeflx
T=$(mktemp -d "${TMPDIR:-/tmp}/nastran.XXXXXX")
trap 'rm -rf "$T"' EXIT

pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }
check() { if eval "$2"; then pass "$1"; else fail "$1" "$3"; fi; }

"$BIN" --nastran tests/nastran/beam_modes.dat --check -o "$T/sum.dat" 2> "$T/err"
rc=$?
check nastran_good_exit "[ $rc -eq 0 ]" "exit $rc: $(head -3 "$T/err")"
check nastran_grids "grep -qx '\\\$ nastran: 12 GRIDs' '$T/sum.dat'" "$(cat "$T/sum.dat")"
check nastran_cbar "grep -qx '\\\$ nastran: 9 CBAR' '$T/sum.dat'" "$(cat "$T/sum.dat")"
check nastran_cbeam "grep -qx '\\\$ nastran: 1 CBEAM' '$T/sum.dat'" "$(cat "$T/sum.dat")"
check nastran_conm2 "grep -qx '\\\$ nastran: 1 CONM2' '$T/sum.dat'" "$(cat "$T/sum.dat")"
check nastran_uset_warning "grep -q '^tests/nastran/beam_modes.dat:58:1: warning: USET: card not used by treeflx, ignored' '$T/err'" \
    "$(cat "$T/err")"

# Its own modes: the f06 prints 4.566603E+02 and 3.554923E+03 cycles for modes 1 and 5.
check nastran_mode1_f06 "grep -q '^\\\$ nastran: mode 1 456.66 Hz' '$T/sum.dat'" "$(grep mode "$T/sum.dat" | head -2)"
check nastran_mode5_f06 "grep -q '^\\\$ nastran: mode 5 3554.92 Hz' '$T/sum.dat'" "$(grep mode "$T/sum.dat" | head -6)"

# NASTRAN's own modes from the f06: its eigenvalues, checked against the model.
"$BIN" --nastran tests/nastran/beam_modes.dat --f06 tests/nastran/beam_modes.f06 --check -o "$T/f06.dat" 2> "$T/err"
rc=$?
check nastran_f06_exit "[ $rc -eq 0 ]" "exit $rc: $(cat "$T/err")"
check nastran_f06_mode1 "grep -q '^\\\$ nastran: mode 1 456.66 Hz (eigenvalue 8232777)' '$T/f06.dat'" "$(grep mode "$T/f06.dat" | head -2)"
sed 's/^        3         3        2.824056E+08/        3         3        3.000000E+08/' tests/nastran/beam_modes.f06 > "$T/wrong.f06"
"$BIN" --nastran tests/nastran/beam_modes.dat --f06 "$T/wrong.f06" -o "$T/wrong.dat" 2> "$T/err"
rc=$?
check nastran_f06_mismatch "[ $rc -eq 2 ] && [ ! -e '$T/wrong.dat' ] && grep -q 'mode 3: the Rayleigh quotient' '$T/err'" "exit $rc: $(cat "$T/err")"

# Without --check the cards are made, and this model's CBEAM lumped torsional
# inertia (no bending inertia) is no rigid node inertia: exit 2, nothing written.
"$BIN" --nastran tests/nastran/beam_modes.dat -o "$T/cards.dat" 2> "$T/err"
rc=$?
check nastran_cbeam_inertia_refused "[ $rc -eq 2 ] && [ ! -e '$T/cards.dat' ] && grep -q 'GRID 10.*not that of a rigid body' '$T/err'" "exit $rc: $(cat "$T/err")"

# A structure with no constraint and no --keep-rigid: exit 2, says what to do.
printf 'GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nCBAR,1,1,1,2,0.,1.,0.\nPBAR,1,1,1.,1.,1.,1.\nMAT1,1,1.e7,,0.3,1.\n' > "$T/free.bdf"
"$BIN" --nastran "$T/free.bdf" -o "$T/free.out" > /dev/null 2> "$T/err"
rc=$?
check nastran_free_needs_keep_rigid "[ $rc -eq 2 ] && [ ! -e '$T/free.out' ] && grep -q 'rigid-body mode.*--keep-rigid' '$T/err'" "exit $rc: $(cat "$T/err")"
"$BIN" --nastran "$T/free.bdf" --keep-rigid -o "$T/free.out" > /dev/null 2> "$T/err"
rc=$?
check nastran_free_keep_rigid "[ $rc -eq 0 ] && grep -q 'mode 1 0 Hz' '$T/free.out'" "exit $rc: $(cat "$T/err")"

n=0; bad=0
for f in tests/bad_nastran/*.bdf; do
    n=$((n + 1))
    expect=$(head -1 "$f" | sed 's/^\$ expect: //')
    where=${expect%% *}
    text=${expect#* }
    echo keep > "$T/out.dat"
    "$BIN" --nastran "$f" -o "$T/out.dat" > /dev/null 2> "$T/err"
    rc=$?
    msg=$(head -1 "$T/err")
    if [ $rc -ne 2 ]; then fail "nastran_bad_$(basename "$f" .bdf)" "exit $rc, not 2: $msg"; bad=$((bad + 1)); continue; fi
    case "$msg" in
        "$f:$where error: "*"$text"*) ;;
        *) fail "nastran_bad_$(basename "$f" .bdf)" "expected $f:$where error: ...$text, got: $msg"; bad=$((bad + 1)); continue ;;
    esac
    if [ "$(cat "$T/out.dat")" != keep ] || [ "$(ls -A "$T" | grep -c '^\.out')" -ne 0 ]; then
        fail "nastran_bad_$(basename "$f" .bdf)" "the output file was written or a temporary left"; bad=$((bad + 1)); continue
    fi
done
check nastran_bad_models "[ $bad -eq 0 ] && [ $n -ge 30 ]" "$bad of $n malformed models not as expected"

# The model is never overwritten by -o.
cp tests/nastran/beam_modes.dat tests/nastran/cbar_cbeam.blk "$T/"
"$BIN" --nastran "$T/beam_modes.dat" -o "$T/beam_modes.dat" > /dev/null 2> "$T/err"
rc=$?
check nastran_output_is_model "[ $rc -eq 2 ] && cmp -s '$T/beam_modes.dat' tests/nastran/beam_modes.dat" "exit $rc: $(cat "$T/err")"
