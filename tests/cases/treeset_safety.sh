#!/usr/bin/env bash
# treeset: no crash, nothing lost (issue 18). Through a pipe into --plain:
# cards of repeated fields added in the editor (OUTPUT with several names
# crashed), the journal of an unfinished session on a pipe (never asked about:
# --recover / --fresh, kept otherwise), a crash marked in the journal and
# recovery without the answer it crashed on, stale run copies of dead
# treesets removed, a read-only deck refused (mode kept), a journal that cannot
# be written said so, TERM=dumb. Expected decks are written by hand from the
# deck reference (manual/deck-reference.md).
set -u
cd "$(dirname "$0")/../.."
BIN=${TT_BIN:-$PWD/build}
SRC=$PWD/tests/treeset
T=$(mktemp -d "${TMPDIR:-/tmp}/treeset_safety.XXXXXX")
trap 'chmod -R u+w "$T" 2>/dev/null; rm -rf "$T"' EXIT

pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }
check() { if eval "$2"; then pass "$1"; else fail "$1" "$3"; fi; }

cd "$T"
P=$SRC/pendulum.expected   # TITLE BODY HINGE HROT GRAVITY TIME OUTPUT

# --- cards of repeated fields in the editor ------------------------------
cp "$P" rep.dat
printf '%s\n' "add OUTPUT" "H1.Q1 H1.U1 H1.Q1 H1.U1 ENERGY WORK H1.Q1" "H1.Q1 H1.U1" \
    "add TF" "" 1 1 "20.0 100.0" "0.01 1.0" \
    "add FUNC" "" SINE 2.0 0.5 "" "" save yes quit | "$BIN/treeset" --plain rep.dat > rep.log 2>&1
rc=$?
{
    head -n 6 "$P"
    echo "FUNC    1           SINE        2.0         0.5"
    echo "TF      1           1           1"
    echo "+       20.0        100.0       0.01        1.0"
    tail -n 2 "$P"
    echo "OUTPUT  H1.Q1       H1.U1"
} > rep.expected
check treeset_add_output_two_names "[ $rc -eq 0 ] && cmp -s rep.dat rep.expected" "exit $rc: $(diff rep.dat rep.expected | head -5; tail -2 rep.log)"
check treeset_add_output_no_count "! grep -q 'number of fields' rep.log && grep -q '^error: one OUTPUT card holds at most 6 names, got 7' rep.log" \
    "$(grep -n 'OUTPUT' rep.log | head -4)"
check treeset_add_tf_no_blank_coefficients "grep -q '^TF 1 NNUM: numerator degree (<= NDEN) \[0\]: 1' rep.log && ! grep -q 'COEF' rep.log" \
    "$(grep -n '^TF' rep.log | head -4)"
# Editing the new OUTPUT card (the 10th: BODY is one card on two lines) keeps its names as defaults.
printf '%s\n' "edit 10" "" "H1.U1" save yes quit | "$BIN/treeset" --plain rep.dat > repedit.log 2>&1
rc=$?
check treeset_edit_output "[ $rc -eq 0 ] && tail -n 1 rep.dat | grep -qx 'OUTPUT  H1.Q1       H1.U1' && grep -q 'OUTPUT H1.Q1 NAME' repedit.log" \
    "exit $rc: $(tail -3 repedit.log)"

# --- an unfinished session's journal on a pipe ----------------------------
cp "$P" j.dat
printf '%s\n' "delete 7" "delete 6" | "$BIN/treeset" --plain j.dat > j1.log 2> j1.err
cp j.dat.journal j.journal.saved
printf '%s\n' list quit | "$BIN/treeset" --plain j.dat > j2.log 2> j2.err
rc=$?
check treeset_pipe_never_asks "[ $rc -eq 0 ] && ! grep -q 'recover them' j2.log && grep -q '^   1 TITLE Simple pendulum' j2.log" \
    "exit $rc: $(head -3 j2.log)"
check treeset_pipe_journal_kept "cmp -s j.dat.journal j.journal.saved && grep -q 'j.dat.journal holds 2 answers of an unfinished session; not recovered.*--recover.*--fresh' j2.err" \
    "$(cat j2.err)"
printf '%s\n' list quit | "$BIN/treeset" --plain --fresh j.dat > j3.log 2> j3.err
check treeset_fresh_keeps_old "[ ! -e j.dat.journal ] && cmp -s j.dat.journal.old j.journal.saved && grep -q 'kept as j.dat.journal.old' j3.err" \
    "$(ls j.dat.journal* 2>&1; cat j3.err)"
"$BIN/treeset" --plain --recover --fresh j.dat < /dev/null > /dev/null 2> j4.err
rc=$?
check treeset_recover_fresh_exclusive "[ $rc -eq 2 ] && grep -q 'exclude each other' j4.err" "exit $rc: $(cat j4.err)"

# A deck written after its journal: the journal is not deleted without a word.
cp "$P" newer.dat
printf '%s\n' "delete 7" | "$BIN/treeset" --plain newer.dat > /dev/null 2>&1
touch -d '2000-01-01' newer.dat.journal
printf '%s\n' quit | "$BIN/treeset" --plain newer.dat > newer.log 2> newer.err
check treeset_newer_deck_journal_kept "[ -s newer.dat.journal ] && grep -q 'the deck was written after them' newer.err" "$(cat newer.err)"

# --- a crash: marked in the journal, recovered without the answer it crashed on
n=$(wc -l < "$SRC/chain.answers")
half=$((n / 2))
mkfifo crash.fifo
"$BIN/treeset" --plain crash.dat < crash.fifo > crash.log 2> crash.err &
pid=$!
exec 3> crash.fifo
head -n "$half" "$SRC/chain.answers" >&3
for _ in $(seq 100); do
    [ -e crash.dat.journal ] && [ "$(grep -c . crash.dat.journal)" -ge "$half" ] && break
    sleep 0.05
done
sleep 0.2
kill -SEGV "$pid"
wait "$pid" 2>/dev/null
rc=$?
exec 3>&-
check treeset_crash_marked "[ $rc -ne 0 ] && tail -n 1 crash.dat.journal | grep -q \"crashed at answer $half\$\" && grep -q 'recover all but the last' crash.err" \
    "exit $rc, journal tail: $(tail -n 1 crash.dat.journal | od -c | head -2), stderr: $(cat crash.err)"
# Recovery replays answers 1 .. half-1; the answer it crashed on is given again.
tail -n +"$half" "$SRC/chain.answers" | "$BIN/treeset" --plain --recover crash.dat > crash2.log 2> crash2.err
rc=$?
check treeset_crash_recovered "[ $rc -eq 0 ] && cmp -s crash.dat '$SRC/chain.expected'" "exit $rc: $(diff crash.dat "$SRC/chain.expected" 2>&1 | head -4; cat crash2.err)"
check treeset_crash_recovery_said "grep -q \"treeset crashed on answer $half\" crash2.err && grep -q \"replaying the first $((half - 1)) (all $half kept in crash.dat.journal.old)\" crash2.err" \
    "$(cat crash2.err)"

# --- stale run copies ------------------------------------------------------
sh -c 'exit 0' &
dead=$!
wait "$dead"
cp "$P" run.dat
cp "$P" ".treeset-run-$dead.dat"
cp "$P" ".treeset-run-$$.dat"
printf '%s\n' quit | "$BIN/treeset" --plain run.dat > /dev/null 2>&1
check treeset_stale_run_copy_removed "[ ! -e .treeset-run-$dead.dat ] && [ -e .treeset-run-$$.dat ]" "$(ls -A | grep treeset-run)"
rm -f ".treeset-run-$$.dat"

# --- a read-only deck --------------------------------------------------------
cp "$P" ro.dat
chmod 444 ro.dat
printf '%s\n' "delete 7" save yes quit yes | "$BIN/treeset" --plain ro.dat > ro.log 2>&1
check treeset_read_only_refused "cmp -s ro.dat '$P' && [ \"\$(stat -c %a ro.dat)\" = 444 ] && grep -q 'error: cannot save ro.dat: ro.dat is read-only: nothing was written.*chmod u+w' ro.log" \
    "mode $(stat -c %a ro.dat): $(grep -n 'save' ro.log | tail -2)"
# A writable deck keeps its mode when saved.
cp "$P" mode.dat
chmod 640 mode.dat
printf '%s\n' "delete 7" save yes quit | "$BIN/treeset" --plain mode.dat > mode.log 2>&1
check treeset_save_keeps_mode "[ \"\$(stat -c %a mode.dat)\" = 640 ] && ! grep -q '^OUTPUT' mode.dat" "mode $(stat -c %a mode.dat)"

# --- a journal that cannot be written is not claimed -------------------------
# (a folder in place of the journal: as unwritable as a read-only folder, also for root)
mkdir -p nj.dat.journal/keep
printf '%s\n' "" 1 | "$BIN/treeset" --plain nj.dat > nj.log 2> nj.err
rc=$?
check treeset_journal_unwritable_said "[ $rc -eq 1 ] && grep -q 'error: cannot write the journal nj.dat.journal: the answers of this session are not kept' nj.log && ! grep -q 'answers kept in' nj.err" \
    "exit $rc: $(cat nj.err; grep -n journal nj.log)"

# --- TERM=dumb: plain questions with a message (script gives it a terminal) --
if command -v script > /dev/null; then
    printf 'quit\n' > dumb.in
    cp "$P" dumb.dat
    TERM=dumb script -qec "'$BIN/treeset' dumb.dat" /dev/null < dumb.in > dumb.log 2>&1
    check treeset_term_dumb_plain "grep -q 'treeset: the terminal type \"dumb\" cannot move the cursor: plain questions' dumb.log && grep -q '^Command (list' dumb.log" \
        "$(head -5 dumb.log)"
fi

# --- sizes that would overflow: counted in 64 bits, refused at the field ----
cp "$P" big.dat
printf '%s\n' "add SS" "" 65536 1 1 1 1 "" "0" "1" "1" "0" "add TF" "" 0 2147483647 1 "1" "1.0" "1.0" quit yes | "$BIN/treeset" --plain big.dat > big.log 2>&1
check treeset_ss_size_64bit "grep -q '^error: NX 65536, NU 1, NY 1 make 4295098369 matrix entries, more than the 10000 treeset asks for' big.log" \
    "$(grep -n 'error\|SS 1' big.log | head -5)"
check treeset_tf_size_64bit "grep -q '^error: NNUM 0 and NDEN 2147483647 make 2147483649 coefficients, more than the 10000' big.log" \
    "$(grep -n 'error\|TF' big.log | head -5)"
