# Helpers for the tests that drive treeset's curses screens through tmux
# (tests/cases/treeset_tmux*.sh source it; it is not a test itself). The caller
# sets T (its scratch folder, where treeset runs), SOCK (its own tmux socket
# name) and BIN (the programs), and has checked that tmux is installed.

tm() { tmux -L "$SOCK" -f /dev/null "$@"; }
trap 'tm kill-server 2>/dev/null; rm -rf "$T"' EXIT

pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }
check() { if eval "$2"; then pass "$1"; else fail "$1" "$3"; fi; }

screen() { tm capture-pane -p -t tt 2>/dev/null; }
# wait_for TEXT [SECONDS]: until the screen shows TEXT (default 10 s); 1 if it never does.
wait_for() {
    local n=$(( ${2:-10} * 20 ))
    for _ in $(seq "$n"); do
        screen | grep -qF -- "$1" && return 0
        sleep 0.05
    done
    return 1
}
# start DECK: treeset DECK in a fresh detached tmux session "tt", run in $T;
# 100x30 unless TT_W and TT_H say otherwise, TT_ENV (e.g. TERM=dumb) set for treeset.
start() {
    # The old server must be gone before a new one takes the socket (a new
    # session started while it is still exiting dies with it): wait, retry.
    local _
    for _ in 1 2 3; do
        tm kill-server 2>/dev/null
        for _ in $(seq 40); do tm list-sessions > /dev/null 2>&1 || break; sleep 0.05; done
        TERM=xterm tm new-session -d -s tt -x "${TT_W:-100}" -y "${TT_H:-30}" \
            "cd '$T' && ${TT_ENV:+env $TT_ENV} '$BIN/treeset' '$1'; echo treeset-exited; sleep 60" 2>/dev/null
        sleep 0.1
        tm has-session -t tt 2>/dev/null && return 0
    done
    return 1
}
