#!/usr/bin/env bash
# treeset's newer curses screens driven through tmux (100x30):
# (a) guided setup: a body whose inertia breaks the triangle inequality is
#     reported on the next screen (check after each card); a FLEX body from a
#     beam: checkSpec's message is shown next to the field while typing, the
#     frequencies are listed above the question whether to write the cards;
# (b) the editor's controller wizard: a USER block whose library does not
#     exist gets a warning next to the field (the answer is still accepted);
# (c) F3 runs treetops without blocking: the run screen shows elapsed and
#     simulated time, Esc goes back to the menu while it runs (the title bar
#     shows the progress, F5 works), F3 returns, c cancels; the result screen
#     says so and no copy of the deck is left;
# (d) a deck opened with a field error shows its problems first (the checks
#     treetops makes); Enter on one edits its card, and the deck is saved;
# (e) an extension card added from the menu: each answer is checked by the
#     simulation's own checks, shown next to the field while typing;
# (f) Enter on the BODY card of a beam offers to compute it again.
set -u
cd "$(dirname "$0")/../.."
BIN=${TT_BIN:-$PWD/build}
if ! command -v tmux > /dev/null; then
    echo "treeset_tmux_screens: tmux is not installed (.ci/deps.sh installs it); curses tests skipped"
    exit 0
fi
T=$(mktemp -d "${TMPDIR:-/tmp}/treeset_tmux2.XXXXXX")
SOCK="treeset-test2-$$"
. tests/tmux_lib.sh   # tm, pass/fail/check, screen, wait_for, start
keys() { tm send-keys -t tt "$@"; }
text() { tm send-keys -t tt -l -- "$1"; }
answer() { [ -n "$1" ] && text "$1"; keys Enter; }   # answer TEXT: type it and Enter

cd "$T"

# (a) a bad rigid body, then a beam.
start new.dat
wait_for "TITLE: run title" || fail treeset_tmux2_start "no question screen: $(screen | head -5)"
for a in "" 2 "" "" 1 "" "" "" 1 1 3 "" "" ""; do answer "$a"; done
wait_for "BODY ID" 5
check treeset_tmux2_card_problem "screen | grep -q '^! check: error: BODY 1 field IXX: '" "$(screen | tail -8)"
for a in "" FLEX ""; do answer "$a"; done
wait_for "BODY 2 beam LENGTH" 5
text "-1"
wait_for "! LENGTH: must be positive, got -1" 3
check treeset_tmux2_checkspec_live "screen | grep -q '^  ! LENGTH: must be positive, got -1'" "$(screen | tail -10)"
keys BSpace BSpace
for a in 2 1e4 5e3 1e7 1.5 "" "" "" 2 2 "" "" "" "" "" "" ""; do answer "$a"; done
wait_for "write the cards of these modes" 5
check treeset_tmux2_frequencies "screen | grep -q '^  mode 1: [0-9.e+-]* Hz' && screen | grep -q '^  mode 2: '" "$(screen | head -20)"
keys F10
wait_for "(y/n)" 3
keys y
wait_for treeset-exited 5

# (b) a USER block from the editor: the library question warns about a missing file.
printf '%s\n' 'TITLE   Rotor' 'BODY    1           RIGID       5.0' '+       1.5         1.5         2.0' \
    'HINGE   1           0           0' 'HROT    1           0.0         0.0         1.0' 'TIME                1.0         0.01' > user.dat
start user.dat
wait_for "[title (1)]" 5
for _ in $(seq 12); do keys Down; done
wait_for "> [controller]" 3
keys w
wait_for "Number of controller blocks" 5
for a in 1 USER "" "" "" "" "" "" ""; do answer "$a"; done
wait_for "USERLIB 1: shared library" 5
text missing.so
wait_for "warning: there is no file" 3
check treeset_tmux2_userlib_warning "screen | grep -q '^  ok (warning: there is no file .*missing.so (yet)'" "$(screen | tail -10)"
tm kill-server 2>/dev/null
rm -f user.dat.journal

# (c) F3 on a long run: progress, back to the menu while it runs, cancel.
printf '%s\n' 'TITLE   Long pendulum' 'BODY    1           RIGID       1.0                     -0.5' '+       0.1         0.1         0.01' \
    'HINGE   1           0           0' 'HROT    1           0.0         0.0         1.0' 'HINIT   1           1           0.3' \
    'GRAVITY 0.0         -9.81       0.0' 'INTEG   RK4         1e-05' 'TIME                10000.0     1.0' > long.dat
start long.dat
wait_for "[title (1)]" 5
keys F3
wait_for "simulated   t = " 10
check treeset_tmux2_run_progress "screen | grep -q '^  elapsed  *[0-9.]* s' && screen | grep -q '^  simulated   t = .* s of 0 to 10000 s' && screen | grep -q '^ *\[#*\.*\] [0-9]*\.[0-9]%'" \
    "$(screen | head -8)"
keys Escape
wait_for "[title (1)]" 3
check treeset_tmux2_run_background "screen | head -1 | grep -q '\[treetops [0-9]*\.[0-9]% [0-9]*s\]'" "$(screen | head -2)"
keys F5
wait_for "Degrees of freedom" 3
check treeset_tmux2_not_blocked "screen | grep -q 'NS = 1' && screen | head -1 | grep -q '\[treetops '" "$(screen | head -3)"
keys q
keys F3
wait_for "Running treetops on a copy of long.dat" 3
keys c
wait_for "treetops cancelled" 10
# a cancelled (SIGTERM) run keeps the rows it computed, marked incomplete;
# its report (now with the listing's tail) is read from the top
keys Home
sleep 0.3
check treeset_tmux2_cancelled "screen | grep -q 'cancelled after' && screen | grep -q 'long.csv  (time histories)'" "$(screen | head -16)"
check treeset_tmux2_cancel_cleaned "! ls -A | grep -q '^\.treeset-run' && tail -1 long.csv | grep -q '^# incomplete: t=.*: interrupted by SIGTERM at '" "$(ls -A)"
keys q
keys F10
wait_for treeset-exited 5
check treeset_tmux2_quit "screen | grep -q treeset-exited" "$(screen | tail -3)"

# (d) a deck opened with a field error: its problems first; Enter edits the card.
printf '%s\n' 'TITLE   Bad mass' 'BODY    1           RIGID       1x' '+       0.1         0.1         0.01' \
    'HINGE   1           0           0' 'HROT    1           0.0         0.0         1.0' 'TIME                1.0         0.01' > bad.dat
start bad.dat
wait_for "Opened bad.dat: 1 error(s)" 5
check treeset_tmux2_open_problems "screen | grep -q '^> card 2: bad.dat:2:33: error: BODY 1 field MASS: expected a real, got \"1x\"' && screen | head -1 | grep -q 'opened *$'" \
    "$(screen | head -6)"
keys Enter
wait_for "BODY ID: body ID" 5
for a in "" "" 2.0 "" "" "" "" "" "" "" "" ""; do answer "$a"; done
wait_for "[title (1)]" 5
keys F2
wait_for "the model is valid" 5
keys F2
wait_for "saved bad.dat" 5
check treeset_tmux2_open_corrected "grep -q '^BODY    1           RIGID       2.0' bad.dat" "$(head -3 bad.dat)"
keys F10
wait_for treeset-exited 5

# (e) an extension card from the menu: SNOISE for a sensor that has one already
# is refused next to the field, with the simulation's message.
printf '%s\n' 'BODY    1           RIGID       1.0' '+       0.1         0.1         0.01' 'HINGE   1           0           0' \
    'HROT    1           0.0         0.0         1.0' 'SENSOR  1           TACH        1           1' \
    'SNOISE  1           0.001                   0.01' 'TIME                1.0         0.01' > noise.dat
start noise.dat
wait_for "[title]" 5
for _ in $(seq 30); do screen | grep -q '^> \[sensors' && break; keys Down; sleep 0.05; done
keys a
wait_for ">   SENSOR " 3
keys Down
wait_for ">   SNOISE " 3
check treeset_tmux2_add_menu_snoise "screen | grep -q '^>   SNOISE   white noise on a sensor' && screen | grep -q '^  \[sensors\]'" "$(screen | tail -12)"
keys Enter
wait_for "SNOISE ID: sensor" 5
text 1
wait_for "duplicate SNOISE ID" 3
check treeset_tmux2_sim_check_live "screen | grep -q '^  ! SNOISE 1 field ID: duplicate SNOISE ID, first given at line 6'" "$(screen | tail -10)"
keys BSpace
text 2
wait_for "no sensor 2" 3
check treeset_tmux2_help_line "screen | grep -q '^Help: ID: sensor; required; choose from: 1'" "$(screen | tail -6)"
keys Escape
wait_for "[title]" 5
keys F5
wait_for "What is connected to what" 5
check treeset_tmux2_summary_extensions "screen | grep -q '^  S1 TACH measures hinge 1 DOF 1, noise 0.001 every 0.01 s'" "$(screen | tail -6)"
tm kill-server 2>/dev/null

# (f) a treeflx beam pasted into a deck (its header kept): Enter on its BODY
# card offers to compute it again, the recorded data as defaults.
"$BIN/treeflx" --length 2 --ei 1e4 --gj 5e3 --ea 1e7 --mass-per-length 1.5 --elements 2 --modes 2 --body 1 -o beam.flx 2>/dev/null
{ printf 'BODY    1           FLEX\n'; cat beam.flx; printf 'HINGE   1           0           0\nTIME                1.0         0.01\n'; } > pasted.dat
start pasted.dat
wait_for "[bodies (1)]" 5
keys Down Down
wait_for ">        1 BODY 1 FLEX" 3
keys Enter
wait_for "is a beam made by treeset or treeflx" 5
check treeset_tmux2_recompute_offer "screen | grep -q 'BODY 1 is a beam made by treeset or treeflx: change the beam data'" "$(screen | tail -10)"
answer ""
wait_for "BODY 1 beam LENGTH" 5
check treeset_tmux2_recompute_defaults "screen | grep -q 'Enter takes the default: 2.0'" "$(screen | tail -12)"
tm kill-server 2>/dev/null
