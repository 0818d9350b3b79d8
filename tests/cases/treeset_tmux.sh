#!/usr/bin/env bash
# treeset's full-screen interface driven through tmux (a 100x30 terminal):
# (a) a new two-body model with a sensor, an actuator and a CONNECT into the
#     actuator, typed into the guided setup and saved with F2: the deck equals
#     the one plain mode writes from the same answers, passes treetops --check
#     and simulates; F3 runs treetops from inside, F5 shows the summary;
# (b) an existing deck with comments: one field edited from the section menu,
#     saved: the comments are kept and the previous version is the .bak;
# (c) a session killed half-way, restarted, recovery accepted, finished: the
#     same deck as the uninterrupted run.
set -u
cd "$(dirname "$0")/../.."
BIN=${TT_BIN:-$PWD/build}
if ! command -v tmux > /dev/null; then
    echo "treeset_tmux: tmux is not installed (.ci/deps.sh installs it); curses tests skipped"
    exit 0
fi
T=$(mktemp -d "${TMPDIR:-/tmp}/treeset_tmux.XXXXXX")
SOCK="treeset-test-$$"
. tests/tmux_lib.sh   # tm, pass/fail/check, screen, wait_for, start
# Types each line of file $1 (from line $2 to $3) followed by Enter.
# (one tmux command for all of them).
type_lines() {
    local args=() l
    while IFS= read -r l; do
        [ -n "$l" ] && args+=(send-keys -t tt -l -- "$l" \;)
        args+=(send-keys -t tt Enter \;)
    done < <(sed -n "${2},${3}p" "$1")
    tm "${args[@]}"
}

cd "$T"
# The answers of the guided setup (the comments are stripped); the last one
# ("yes" to the save question) is given with F2 on the check screen instead.
sed 's/ *#.*$//' > model.answers <<'EOF'
Two bodies, a sensor and a motor  # TITLE
2        # number of bodies
         # BODY ID 1
         # TYPE RIGID
1        # MASS
         # CMX
-0.5     # CMY
         # CMZ
.1       # IXX
.1       # IYY
.01      # IZZ
         # IXY
         # IXZ
         # IYZ
         # BODY ID 2
         # TYPE RIGID
1
         # CMX
-0.5
         # CMZ
.1
.1
.01
         # IXY
         # IXZ
         # IYZ
         # fixed points of body 0
1        # nodes of body 1
         # node number 1
0        # X
-1       # Y
         # Z
         # nodes of body 2
         # HINGE 1 PARENT
         # PNODE
         # TYPE GIMBAL
         # rotational DOFs
z        # HROT axis
         # translational DOFs
no       # HFRAME
no       # HPOINT
no       # HSPRING
yes      # HINIT
0.3      # Q0
         # U0
no       # HPRESC
1        # HINGE 2 PARENT
1        # PNODE
         # TYPE
         # rotational DOFs
z
         # translational DOFs
no       # HFRAME
no       # HSPRING
no       # HINIT
no       # HPRESC
yes      # GRAVITY
0
-9.81
0
0        # SPRING
0        # BUSHING
0        # FUNC
1        # SENSOR
         # ID
POT      # TYPE
2        # hinge
1        # DOF
         # GAIN
         # BIAS
no       # SNOISE, SQUANT, SLAG
1        # ACTUATOR
         # ID
TMOTOR   # TYPE
2        # hinge
1        # DOF
         # GAIN
         # LIMIT
0        # controller blocks
1        # CONNECT
S1       # FROM
A1       # TO
-20      # GAIN
no       # INTEG
         # T0
2        # TF
0.01     # PRINTDT
         # OUTPUT: done
no       # LINEAR
yes      # save
EOF
n=$(wc -l < model.answers)
"$BIN/treeset" --plain plain.dat < model.answers > plain.log 2>&1 || fail treeset_tmux_plain_reference "plain mode failed: $(tail -2 plain.log)"

# (a) the guided setup of a new model.
start new.dat
wait_for "TITLE: run title" || fail treeset_tmux_start "no question screen: $(screen | head -5)"
check treeset_tmux_help_line "screen | grep -q '^Help: free text'" "no help line: $(screen | tail -5)"
check treeset_tmux_key_bar "screen | grep -q 'F1/? help  F2 save  F3 run  F4 check  F5 summary  F10 quit'" "no key bar"
type_lines model.answers 1 $((n - 1))
if wait_for "Save new.dat?" 20; then
    check treeset_tmux_check_screen "screen | grep -q 'the model is valid'" "$(screen | head -4)"
    tm send-keys -t tt F2
    wait_for "saved new.dat" 5
    check treeset_tmux_new_saved "cmp -s new.dat plain.dat" "$(diff new.dat plain.dat 2>&1 | head -5)"
else
    fail treeset_tmux_new_saved "the save screen did not come: $(screen | grep -v '^$' | tail -8)"
fi
"$BIN/treetops" --check new.dat > check.log 2>&1
check treeset_tmux_new_check "[ $? -eq 0 ]" "$(head -3 check.log)"
"$BIN/treetops" new.dat -o sim > sim.log 2>&1
check treeset_tmux_new_simulates "[ $? -eq 0 ] && [ -s sim.out ]" "$(tail -3 sim.log)"
check treeset_tmux_new_parts "grep -q '^SENSOR' new.dat && grep -q '^ACTUATOR' new.dat && grep -q '^CONNECT S1 *A1' new.dat" "$(cat new.dat)"
# From the menu: F5 summary, F3 run treetops, F10 quit.
wait_for "[title (1)]" 5
tm send-keys -t tt F5
wait_for "What is connected to what" 5
check treeset_tmux_summary "screen | grep -q 'NS = 2' && screen | grep -q 'S1 -> A1'" "$(screen | head -20)"
tm send-keys -t tt q
tm send-keys -t tt F3
wait_for "treetops exit" 15
check treeset_tmux_run "screen | head -1 | grep -q 'treetops exit 0' && screen | grep -q '^  2.000000e+00'" "$(screen | head -6)"
tm send-keys -t tt q
check treeset_tmux_run_cleaned "! ls -A | grep -q '^\.treeset-run'" "run files left: $(ls -A)"
tm send-keys -t tt F10
wait_for treeset-exited 5
check treeset_tmux_quit "screen | grep -q treeset-exited && [ ! -e new.dat.journal ]" "$(screen | tail -5)"

# (b) editing an existing deck with comments: BODY 2 MASS 1.0 -> 2.5.
{ echo '$ a deck with comments'; sed -n 1,3p plain.dat; echo '$ the second body'; sed -n '4,$p' plain.dat; echo '$ end'; } > edit.dat
cp edit.dat edit.orig
start edit.dat
wait_for "[title (1)]" 5 || fail treeset_tmux_menu "no menu: $(screen | head -5)"
check treeset_tmux_menu_sections "screen | grep -q '\[bodies (2)\]' && screen | grep -q '\[links (1)\]'" "$(screen | head -12)"
for _ in 1 2 3 4; do tm send-keys -t tt Down; done
tm send-keys -t tt Enter
wait_for "BODY ID: body ID" 5 || wait_for "ID" 1
tm send-keys -t tt Enter Enter
wait_for "MASS" 5
tm send-keys -t tt -l 2.5
tm send-keys -t tt Enter
for _ in $(seq 9); do tm send-keys -t tt Enter; done
wait_for "[title (1)]" 5
tm send-keys -t tt F2
wait_for "Save " 5
tm send-keys -t tt F2
wait_for "saved edit.dat" 5
tm send-keys -t tt q
wait_for treeset-exited 5
sed 's/^\(BODY    2           RIGID       \)1.0 /\12.5 /' edit.orig > edit.expected
check treeset_tmux_edit_field "grep -q '^BODY    2           RIGID       2.5' edit.dat" "$(grep -n BODY edit.dat)"
check treeset_tmux_edit_comments "[ \$(grep -c '^\\\$' edit.dat) -eq 3 ] && cmp -s edit.dat edit.expected" "$(diff edit.dat edit.expected | head -5)"
check treeset_tmux_edit_bak "cmp -s edit.dat.bak edit.orig" "no .bak of the previous version"

# (c) killed half-way, restarted, recovered.
half=$((n / 2))
start killed.dat
wait_for "TITLE: run title" 5
type_lines model.answers 1 "$half"
for _ in $(seq 200); do
    [ -e killed.dat.journal ] && [ "$(wc -l < killed.dat.journal)" -ge "$half" ] && break
    sleep 0.05
done
pid=$(tm list-panes -t tt -F '#{pane_pid}')
kill -KILL $(pgrep -P "$pid" treeset) 2>/dev/null
tm kill-server 2>/dev/null
check treeset_tmux_killed_journal "[ ! -e killed.dat ] && [ \$(wc -l < killed.dat.journal) -eq $half ]" \
    "journal: $(wc -l < killed.dat.journal 2>/dev/null) lines, expected $half"
start killed.dat
wait_for "recover them?" 5
check treeset_tmux_recovery_offered "screen | grep -q 'recover them?'" "$(screen | head -5)"
tm send-keys -t tt Enter
type_lines model.answers $((half + 1)) $((n - 1))
wait_for "Save " 20
tm send-keys -t tt F2
wait_for "saved killed.dat" 5
tm send-keys -t tt q
wait_for treeset-exited 5
check treeset_tmux_recovered "cmp -s killed.dat plain.dat" "$(diff killed.dat plain.dat 2>&1 | head -5)"
check treeset_tmux_recovered_journal "[ ! -e killed.dat.journal ]" "journal left after the save"
