#!/usr/bin/env bash
# manual/user-controller.md quotes files and commands: data/userctl/pd_user.c
# (after its header comment), the USER cards of data/user_controller.dat and the
# compiler line make prints for it. Each must be what the tree holds.
# Prints PASS/FAIL lines.
set -u
cd "$(dirname "$0")/../.."
. tests/manual_lib.sh
T=$(mktemp -d "${TMPDIR:-/tmp}/manual_user_controller.XXXXXX")
trap 'rm -rf "$T"' EXIT
P=manual/user-controller.md
fenced_block $P '#include "treetops_user.h"' > "$T/exp_c"
awk 'NR == 1 && /^\/\*/ { c = 1 } c { if (/\*\//) c = 0; next } { print }' data/userctl/pd_user.c > "$T/act_c"
same_block manual_user_controller_source "$T/exp_c" "$T/act_c"
fenced_block $P "USERLIB 1 userctl/pd_user.so pd_user" > "$T/exp_cards"
ok=1
while IFS= read -r line; do grep -qxF -- "$line" data/user_controller.dat || { ok=0; fail manual_user_controller_cards "not in data/user_controller.dat: $line"; }; done < "$T/exp_cards"
[ $ok -eq 1 ] && pass "manual_user_controller_cards ($(wc -l < "$T/exp_cards") cards)"
fenced_block $P "data/userctl/pd_user.so data/userctl/pd_user.c" > "$T/exp_cc"
make -n -B data/userctl/pd_user.so 2> /dev/null | grep 'pd_user.so' > "$T/act_cc"
same_block manual_user_controller_make_line "$T/exp_cc" "$T/act_cc"
