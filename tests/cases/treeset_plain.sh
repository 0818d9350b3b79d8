#!/usr/bin/env bash
# treeset plain mode: answer files (tests/treeset/*.answers) piped into
# `treeset --plain OUT.dat` build a pendulum, a two-body chain with springs and
# initial conditions, and a FLEX body through an INCLUDE of a treeflx file; the
# written decks are compared byte for byte with hand-written expected decks and
# checked by `treetops --check`. Then: end of input before the save step, a
# killed session recovered from its journal, editing an existing deck (.bak
# kept), and quitting with unsaved changes.
set -u
cd "$(dirname "$0")/../.."
BIN=${TT_BIN:-$PWD/build}
SRC=$PWD/tests/treeset
T=$(mktemp -d "${TMPDIR:-/tmp}/treeset.XXXXXX")
trap 'rm -rf "$T"' EXIT

pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }
check() { if eval "$2"; then pass "$1"; else fail "$1" "$3"; fi; }

cd "$T"
"$BIN/treeflx" --length 2 --ei 1e4 --gj 5e3 --ea 1e7 --mass-per-length 1.5 --elements 2 --modes 2 --body 1 \
    -o beam.dat 2> treeflx.err || fail treeset_treeflx "treeflx failed: $(head -2 treeflx.err)"

for t in pendulum chain flex; do
    "$BIN/treeset" --plain "$t.dat" < "$SRC/$t.answers" > "$t.log" 2>&1
    rc=$?
    check "treeset_${t}_exit" "[ $rc -eq 0 ]" "exit $rc: $(tail -3 "$t.log")"
    check "treeset_${t}_deck" "cmp -s '$t.dat' '$SRC/$t.expected'" "$(diff "$t.dat" "$SRC/$t.expected" 2>&1 | head -6)"
    "$BIN/treetops" --check "$t.dat" > "$t.check" 2>&1
    rc=$?
    check "treeset_${t}_check" "[ $rc -eq 0 ]" "treetops --check exit $rc: $(head -3 "$t.check")"
    check "treeset_${t}_no_journal" "[ ! -e '$t.dat.journal' ] && ! ls -A | grep -q '^\.#'" "journal or temporary file left"
    "$BIN/treeset" --rewrite "$t.dat" > "$t.rewrite" 2>/dev/null
    check "treeset_${t}_normal_form" "cmp -s '$t.rewrite' '$t.dat'" "treeset --rewrite changes the written deck"
done
check treeset_reasks_invalid "grep -q 'error: no body 3 (choose from: 0 1 2)' chain.log && grep -q 'error: no node 7 on body 1' chain.log" \
    "invalid references were not refused with a message"

# End of input before the save step: exit 1, nothing written, the journal kept.
n=$(wc -l < "$SRC/chain.answers")
half=$((n / 2))
head -n "$half" "$SRC/chain.answers" | "$BIN/treeset" --plain eof.dat > eof.log 2> eof.err
rc=$?
check treeset_eof_exit "[ $rc -eq 1 ] && grep -q 'not saved' eof.err" "exit $rc: $(cat eof.err)"
check treeset_eof_no_deck "[ ! -e eof.dat ]" "deck written although the save step was not reached"
check treeset_eof_journal "[ \$(wc -l < eof.dat.journal) -eq $half ]" "journal does not hold the $half answers"
tail -n +$((half + 1)) "$SRC/chain.answers" | "$BIN/treeset" --plain --recover eof.dat > eof2.log 2>&1
rc=$?
check treeset_eof_recovered "[ $rc -eq 0 ] && cmp -s eof.dat '$SRC/chain.expected'" "exit $rc: $(diff eof.dat "$SRC/chain.expected" 2>&1 | head -4)"

# A killed session: half the answers, kill, then recover and give the rest.
mkfifo in.fifo
"$BIN/treeset" --plain killed.dat < in.fifo > killed.log 2>&1 &
pid=$!
exec 3> in.fifo
head -n "$half" "$SRC/chain.answers" >&3
for _ in $(seq 100); do
    [ -e killed.dat.journal ] && [ "$(wc -l < killed.dat.journal)" -ge "$half" ] && break
    sleep 0.05
done
{ kill -KILL "$pid"; wait "$pid"; } 2>/dev/null
exec 3>&-
check treeset_killed_journal "[ ! -e killed.dat ] && [ \$(wc -l < killed.dat.journal) -eq $half ]" "journal not flushed line by line"
tail -n +$((half + 1)) "$SRC/chain.answers" | "$BIN/treeset" --plain --recover killed.dat > killed2.log 2> killed2.err
rc=$?
check treeset_killed_offer "grep -q 'killed.dat.journal holds $half answers of an unfinished session; replaying them' killed2.err" \
    "the replay was not announced: $(cat killed2.err)"
check treeset_killed_recovered "[ $rc -eq 0 ] && cmp -s killed.dat '$SRC/chain.expected'" \
    "exit $rc: $(diff killed.dat "$SRC/chain.expected" 2>&1 | head -4)"
check treeset_killed_journal_removed "[ ! -e killed.dat.journal ]" "journal left after the save"

# Editing an existing deck: delete the OUTPUT card (7th), save; the old version is kept as .bak.
cp pendulum.dat edit.dat
printf '%s\n' list "delete 7" save yes quit | "$BIN/treeset" --plain edit.dat > edit.log 2>&1
rc=$?
grep -v '^OUTPUT' "$SRC/pendulum.expected" > edit.expected
check treeset_edit_exit "[ $rc -eq 0 ]" "exit $rc: $(tail -3 edit.log)"
check treeset_edit_deck "cmp -s edit.dat edit.expected" "$(diff edit.dat edit.expected | head -4)"
check treeset_edit_bak "cmp -s edit.dat.bak '$SRC/pendulum.expected'" "previous version not kept as edit.dat.bak"
check treeset_edit_list "grep -q '   7 OUTPUT H1.Q1 H1.U1 ENERGY' edit.log" "list does not number the cards"

# Editing field by field: the old value is the default.
cp pendulum.dat field.dat
printf '%s\n' "edit 2" "" "" 3.0 "" "" "" "" "" "" "" "" "" save yes quit | "$BIN/treeset" --plain field.dat > field.log 2>&1
sed 's/^BODY    1           RIGID       2.0 /BODY    1           RIGID       3.0 /' "$SRC/pendulum.expected" > field.expected
check treeset_edit_fields "cmp -s field.dat field.expected" "$(diff field.dat field.expected | head -4)"
check treeset_edit_old_default "grep -q 'BODY 1 MASS: mass of the body (blank for FLEX) (kg) \[2.0\]' field.log" "old value not offered as default"

# Included cards are read-only.
printf '%s\n' list "edit 4" quit | "$BIN/treeset" --plain flex.dat > ro.log 2>&1
check treeset_include_read_only "grep -q 'read-only' ro.log && cmp -s flex.dat '$SRC/flex.expected'" "included card editable or deck changed"

# Quitting with unsaved changes asks first; "no" keeps the session, then end of input.
cp pendulum.dat quit.dat
printf '%s\n' "delete 7" quit no | "$BIN/treeset" --plain quit.dat > quit.log 2>&1
rc=$?
check treeset_quit_asks "[ $rc -eq 1 ] && grep -q 'Discard the unsaved changes?' quit.log && cmp -s quit.dat '$SRC/pendulum.expected'" "exit $rc"
printf '%s\n' "delete 7" quit yes | "$BIN/treeset" --plain --fresh quit.dat > quit2.log 2>&1
rc=$?
check treeset_quit_discard "[ $rc -eq 0 ] && cmp -s quit.dat '$SRC/pendulum.expected' && [ ! -e quit.dat.journal ]" "exit $rc"
