#!/usr/bin/env bash
# treeset's full screen at 80x24 through tmux (issue 18): add OUTPUT with two
# names from the menu (it crashed), a choice's meaning under the choices, the
# help line saying that F1 has the rest, long problems wrapped on the check
# screen and a long deck path elided in the title bar (not cut), keys ignored
# while the terminal is too small, TERM=dumb falling back to plain mode, and a
# crash (SIGSEGV) marked in the journal, recovered without the answer it hit.
set -u
cd "$(dirname "$0")/../.."
BIN=${TT_BIN:-$PWD/build}
SRC=$PWD/tests/treeset
if ! command -v tmux > /dev/null; then
    echo "treeset_tmux_safety: tmux is not installed (.ci/deps.sh installs it); curses tests skipped"
    exit 0
fi
T=$(mktemp -d "${TMPDIR:-/tmp}/treeset_tmux3.XXXXXX")
SOCK="treeset-test3-$$"
. tests/tmux_lib.sh   # tm, pass/fail/check, screen, wait_for, start
keys() { tm send-keys -t tt "$@"; }
text() { tm send-keys -t tt -l -- "$1"; }
TT_W=80 TT_H=24

# (a) add OUTPUT with two names: no crash, the card is in the deck.
cp "$SRC/pendulum.expected" "$T/out.dat"
TT_W=80 TT_H=24 start out.dat
wait_for "[title (1)]" 5 || fail treeset_tmux3_start "$(screen | head -5)"
for _ in $(seq 30); do screen | grep -q '^> \[outputs' && break; keys Down; sleep 0.05; done
keys a
wait_for ">   OUTPUT " 3
keys Enter
wait_for "OUTPUT: up to 6 names" 5
check treeset_tmux3_help_announces_f1 "screen | grep -q '^      .* \.\.\. (F1: all)\$'" "$(screen | tail -6)"
text "H1.Q1 H1.U1"
keys Enter
wait_for "[outputs (2)]" 5
check treeset_tmux3_add_output_no_crash "screen | grep -q '\[outputs (2)\]' && ! screen | grep -q treeset-exited" "$(screen | tail -8)"
keys F2
wait_for "Save out.dat?" 5
keys s
wait_for "saved out.dat" 5
check treeset_tmux3_output_saved "tail -n 1 '$T/out.dat' | grep -qx 'OUTPUT  H1.Q1       H1.U1'" "$(tail -n 2 "$T/out.dat")"

# (b) a choice's meaning under the choices: add SENSOR, TYPE, Down to RGYRO.
for _ in $(seq 30); do screen | grep -q '^> \[sensors' && break; keys Up; sleep 0.05; done
keys a
wait_for ">   SENSOR " 3
keys Enter
wait_for "SENSOR ID" 5
text 1
keys Enter
wait_for "SENSOR 1 TYPE" 5
keys Down
wait_for "RGYRO: rate gyro" 3
check treeset_tmux3_choice_meaning "screen | grep -q '^  RGYRO: rate gyro: inertial angular velocity of the node along the axis'" "$(screen | tail -12)"
keys Escape Escape
sleep 0.3
keys F10
sleep 0.3
keys y
wait_for treeset-exited 5
rm -f "$T/out.dat.journal"

# (c) long problems wrap on the check screen; a long path is elided in the title bar.
long="$T/a-folder-with-a-rather-long-name-for-the-title-bar/and-another-one-below"
mkdir -p "$long"
printf '%s\n' 'TITLE   Wrap' 'BODY    1           RIGID       1.0' '+       0.1         0.1         5.0' \
    'HINGE   1           0           0' 'HROT    1           0.0         0.0         1.0' 'TIME                1.0         0.01' \
    > "$long/wrapped-deck.dat"
TT_W=80 TT_H=24 start "$long/wrapped-deck.dat"
wait_for "error(s)" 5
check treeset_tmux3_title_elided "screen | head -1 | grep -q '^ treeset  /.*\.\.\..*/wrapped-deck.dat  *opened *\$'" "$(screen | head -1)"
# The triangle-inequality error is longer than 80 columns: its end is on a row of its own, indented.
check treeset_tmux3_problem_wraps "screen | grep -q '^> card 2:' && screen | grep -q '^    .*break the triangle inequality *\$'" "$(screen | sed -n 3,10p)"
keys Escape
wait_for "[title (1)]" 5
# (d) too small: keys do nothing until the terminal is big enough again.
tm resize-window -t tt -x 60 -y 20 2>/dev/null || tm resize-pane -t tt -x 60 -y 20
wait_for "enlarge it" 3
keys q
sleep 0.3
tm resize-window -t tt -x 80 -y 24 2>/dev/null || tm resize-pane -t tt -x 80 -y 24
wait_for "[title (1)]" 3
check treeset_tmux3_too_small_keys_ignored "! screen | grep -q treeset-exited && screen | grep -q '\[title (1)\]'" "$(screen | head -4)"
keys q
wait_for treeset-exited 5

# (e) TERM=dumb: plain questions and a message, not a broken screen.
cp "$SRC/pendulum.expected" "$T/dumb.dat"
TT_W=80 TT_H=24 TT_ENV=TERM=dumb start dumb.dat
wait_for "Command (list" 5
check treeset_tmux3_term_dumb "screen | grep -q 'treeset: the terminal type \"dumb\" cannot move the cursor: plain questions' && screen | grep -q '^Command (list'" "$(screen | head -6)"
text quit
keys Enter
wait_for treeset-exited 5
check treeset_tmux3_term_dumb_quit "screen | grep -q treeset-exited" "$(screen | tail -3)"

# (f) a crash in full screen: the journal marks it; the next start offers the answers before it (but-last).
TT_W=80 TT_H=24 start crash.dat
wait_for "TITLE: run title" 5
for a in "Crash test" 2; do text "$a"; keys Enter; sleep 0.2; done
wait_for "BODY ID" 5
pid=$(tm list-panes -t tt -F '#{pane_pid}')
kill -SEGV $(pgrep -P "$pid" treeset) 2>/dev/null
wait_for treeset-exited 5
check treeset_tmux3_crash_marked "tail -n 1 '$T/crash.dat.journal' | grep -q 'crashed at answer 2\$'" "$(od -c "$T/crash.dat.journal" | tail -3)"
check treeset_tmux3_crash_message "screen | grep -q '^treeset: internal error (crashed); the answers are kept in the journal'" "$(screen | tail -5)"
TT_W=80 TT_H=24 start crash.dat
wait_for "recover them?" 5
check treeset_tmux3_crash_offer "screen | tr '\n' ' ' | grep -q 'treeset crashed on answer 2, \"2\"' && screen | grep -q 'Enter takes the default: but-last'" "$(screen | sed -n 8,16p)"
keys Enter
wait_for "Number of bodies to add" 5
check treeset_tmux3_crash_replayed_before "screen | grep -q '^TITLE: run title.*: Crash test' && screen | grep -q '^Number of bodies to add'" "$(screen | head -8)"
keys F10
sleep 0.3
keys y
wait_for treeset-exited 5
