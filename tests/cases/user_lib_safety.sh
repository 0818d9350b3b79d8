#!/usr/bin/env bash
# USER libraries that misbehave (issue 18): treetops --check runs nothing of a
# USERLIB library (its constructor would write a marker file) and reports a
# missing file, a non-ELF file, a missing symbol and a data symbol as
# file:line:col errors with exit 2; a block that fills its message buffer
# without a terminator is reported with the buffer's 256 characters and
# nothing read past them, at run time and from init.
set -u
cd "$(dirname "$0")/../.."
SRC=$PWD
BIN=${TT_BIN:-$PWD/build}
T=$(mktemp -d "${TMPDIR:-/tmp}/user_lib_safety.XXXXXX")
trap 'rm -rf "$T"' EXIT

pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }

cat > "$T/hostile.c" <<'EOC'
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "treetops_user.h"
/* Deck code that must not run under --check: the loader runs it. */
__attribute__((constructor)) static void on_load(void) {
    const char *m = getenv("TT_TEST_MARKER");
    FILE *f = m ? fopen(m, "w") : NULL;
    if (f) fclose(f);
}
static int out_zero(tt_user_block *b) { b->out[0] = 0; return 0; }
/* Fills the whole buffer, no terminator. */
static int out_fill(tt_user_block *b) { memset(b->msg, 'x', TT_USER_MSG_LEN); return 1; }
static int init_fill(tt_user_block *b) { memset(b->msg, 'y', TT_USER_MSG_LEN); return 1; }
static const tt_user_table ok = {TT_USER_API_VERSION, 1, 1, 0, NULL, out_zero, NULL, NULL, NULL};
static const tt_user_table fill = {TT_USER_API_VERSION, 1, 1, 0, NULL, out_fill, NULL, NULL, NULL};
static const tt_user_table initfill = {TT_USER_API_VERSION, 1, 1, 0, init_fill, out_zero, NULL, NULL, NULL};
const tt_user_table *ok_entry(void) { return &ok; }
const tt_user_table *fill_entry(void) { return &fill; }
const tt_user_table *initfill_entry(void) { return &initfill; }
const int data_symbol = 42;
EOC
if ! cc -O1 -fPIC -shared -I"$SRC/lib/ctrl" -o "$T/hostile.so" "$T/hostile.c" 2> "$T/cc.log"; then
    fail "userlib/fixture" "cannot build the fixture library: $(head -3 "$T/cc.log")"
    exit 0
fi
printf 'not a library\n' > "$T/text.so"

# deck LIB SYMBOL [SECOND_ID SECOND_SYMBOL]: one rotor, a POT sensor, a torque
# motor, USER 1 between them; a second USER block (driving nothing) when asked.
deck() {
    cat <<EOD
TITLE   user library safety
BODY    1           RIGID       5.0         0.0         0.0         0.0
+       1.5         1.5         2.0
HINGE   1           0           0           GIMBAL
HROT    1           0.0         0.0         1.0
SENSOR  1           POT         1           1
ACTUATOR1           TMOTOR      1           1
USER    1           1           1           0           0.0         1
USERLIB 1 $1 $2
CONNECT S1          U1.1        1.0
CONNECT U1.1        A1          1.0
EOD
    if [ $# -ge 4 ]; then
        printf 'USER    %-12s1           1           0           0.0         1\n' "$3"
        echo "USERLIB $3 $1 $4"
        printf 'CONNECT S1          U%s.1        1.0\n' "$3"
    fi
    cat <<EOD
TIME    0.0         1.0         0.1
OUTPUT  H1.Q1
EOD
}

export TT_TEST_MARKER="$T/constructor_ran"

# --check of a good library: accepted, and its constructor did not run.
deck hostile.so ok_entry > "$T/ok.dat"
"$BIN/treetops" --check "$T/ok.dat" > "$T/ok.log" 2>&1
rc=$?
if [ "$rc" -eq 0 ] && [ ! -e "$TT_TEST_MARKER" ]; then pass "userlib/check_runs_nothing: --check accepted the library without loading it"
else fail "userlib/check_runs_nothing" "exit $rc, marker $([ -e "$TT_TEST_MARKER" ] && echo present || echo absent): $(tail -2 "$T/ok.log")"; fi
# (the fixture is a working library: a real run loads it and runs the constructor)
"$BIN/treetops" "$T/ok.dat" -o "$T/ok" > "$T/okrun.log" 2>&1
[ -e "$TT_TEST_MARKER" ] && pass "userlib/fixture_loads: a normal run loads the fixture (its constructor ran)" \
    || fail "userlib/fixture_loads" "$(tail -2 "$T/okrun.log")"
rm -f "$TT_TEST_MARKER"

# expect_check NAME DECK_ARGS... -- MESSAGE_REGEX: exit 2, file:9:col error (the USERLIB card), no marker.
expect_check() {
    local name=$1 lib=$2 sym=$3 re=$4
    deck "$lib" "$sym" > "$T/$name.dat"
    "$BIN/treetops" --check "$T/$name.dat" > "$T/$name.log" 2>&1
    local rc=$?
    if [ "$rc" -eq 2 ] && grep -Eq "^$T/$name.dat:9:[0-9]+: error: USERLIB 1: $re" "$T/$name.log" && [ ! -e "$TT_TEST_MARKER" ]; then
        pass "userlib/check_$name: exit 2, $(grep -m1 error: "$T/$name.log" | sed "s|$T/||")"
    else
        fail "userlib/check_$name" "exit $rc, marker $([ -e "$TT_TEST_MARKER" ] && echo present || echo absent): $(head -3 "$T/$name.log")"
    fi
    rm -f "$TT_TEST_MARKER"
}
expect_check missing_file nosuch.so ok_entry 'cannot load library ".*nosuch.so": No such file'
expect_check not_elf text.so ok_entry 'cannot load library ".*text.so": not an ELF file'
expect_check missing_symbol hostile.so no_such_entry 'symbol "no_such_entry" not found in ".*hostile.so"'
expect_check data_symbol hostile.so data_symbol 'symbol "data_symbol" in ".*hostile.so" is not a function'
expect_check folder . ok_entry 'cannot load library ".*": not a regular file'
# a function of another library that is not an entry is not called by --check
expect_check_libc() {
    local libc
    libc=$(ldd "$BIN/treetops" | awk '/libc\.so/ { print $3 }')
    [ -n "$libc" ] || return 0
    deck "$libc" rand > "$T/libc.dat"
    "$BIN/treetops" --check "$T/libc.dat" > "$T/libc.log" 2>&1
    local rc=$?
    [ "$rc" -eq 0 ] && pass "userlib/check_libc_rand: --check of USERLIB libc rand does not call rand (exit 0)" \
        || fail "userlib/check_libc_rand" "exit $rc: $(tail -2 "$T/libc.log")"
}
expect_check_libc
# a data symbol is refused at run time too, before anything is called
deck hostile.so data_symbol > "$T/data_run.dat"
"$BIN/treetops" "$T/data_run.dat" -o "$T/data_run" > "$T/data_run.log" 2>&1
rc=$?
[ "$rc" -eq 2 ] && grep -q 'is not a function' "$T/data_run.log" && [ ! -e "$TT_TEST_MARKER" ] \
    && pass "userlib/run_data_symbol: a run refuses a data symbol before loading (exit 2)" \
    || fail "userlib/run_data_symbol" "exit $rc: $(tail -2 "$T/data_run.log")"
rm -f "$TT_TEST_MARKER"

# An unterminated message: USER 1 fails with 256 'x' and no terminator; USER 65
# ('A' as a byte) is the next block in memory, so a read past the buffer would
# append "A" (or worse) to the message.
x256=$(printf 'x%.0s' $(seq 256))
deck hostile.so fill_entry 65 ok_entry > "$T/fill.dat"
"$BIN/treetops" "$T/fill.dat" -o "$T/fill" > "$T/fill.log" 2>&1
rc=$?
if [ "$rc" -eq 1 ] && grep -Eq "USER 1 output at t=0: ${x256}\$" "$T/fill.log"; then
    pass "userlib/message_cut: the unterminated message is the buffer's 256 characters, nothing after them"
else
    fail "userlib/message_cut" "exit $rc: $(grep -m1 'USER 1' "$T/fill.log" | sed "s/${x256}/<256 x>/" | cut -c1-200)"
fi
# the only block: its buffer ends the allocation (AddressSanitizer reported a
# 257-byte heap-buffer-overflow READ here before the fix, under make check-asan)
deck hostile.so fill_entry > "$T/fill1.dat"
"$BIN/treetops" "$T/fill1.dat" -o "$T/fill1" > "$T/fill1.log" 2>&1
rc=$?
if [ "$rc" -eq 1 ] && grep -Eq "USER 1 output at t=0: ${x256}\$" "$T/fill1.log" && ! grep -q AddressSanitizer "$T/fill1.log"; then
    pass "userlib/message_cut_last: the last block's unterminated message is cut at the buffer's end"
else
    fail "userlib/message_cut_last" "exit $rc: $(grep -m1 'USER 1\|Sanitizer' "$T/fill1.log" | sed "s/${x256}/<256 x>/" | cut -c1-200)"
fi
y256=$(printf 'y%.0s' $(seq 256))
deck hostile.so initfill_entry > "$T/initfill.dat"
"$BIN/treetops" "$T/initfill.dat" -o "$T/initfill" > "$T/initfill.log" 2>&1
rc=$?
if [ "$rc" -eq 2 ] && grep -Eq "USER 1: init of \"initfill_entry\" failed: ${y256}\$" "$T/initfill.log"; then
    pass "userlib/init_message_cut: init's unterminated message is cut at 256 characters (exit 2)"
else
    fail "userlib/init_message_cut" "exit $rc: $(grep -m1 'init' "$T/initfill.log" | sed "s/${y256}/<256 y>/" | cut -c1-200)"
fi
