#!/usr/bin/env bash
# Decks that are legal but questionable (tests/warn/*.dat): a negative stiffness
# or damping, an indefinite modal matrix, a massless body (spec §3–4 set no sign
# on these: they are models, not deck errors). Each must run with the exit status
# of its `$ exit: N` line (default 0), print each of its
# `$ warn: LINE:COLUMN: warning: SUBSTRING` lines on stderr as
# `deck:LINE:COLUMN: warning: ...SUBSTRING...`, and repeat them in the listing
# (.out) when the run writes one.
set -u
cd "$(dirname "$0")/../.."
tt="${TT_BIN:-$PWD/build}/treetops"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
pass=0; fail=0
for deck in tests/warn/*.dat; do
    name=$(basename "$deck" .dat)
    want=$(sed -n 's/^\$ exit: \([0-9]*\).*/\1/p' "$deck"); want=${want:-0}
    "$tt" "$deck" -o "$work/$name" > "$work/$name.stdout" 2> "$work/$name.stderr"
    rc=$?
    problem=""
    [ "$rc" -eq "$want" ] || problem="exit $rc, expected $want: $(head -2 "$work/$name.stderr" | tr '\n' '|')"
    while IFS= read -r spec; do
        [ -n "$problem" ] && break
        [[ $spec =~ ^([0-9]+):([0-9]+):\ warning:\ (.*)$ ]] || { problem="malformed \$ warn: line \"$spec\""; break; }
        prefix="$deck:${BASH_REMATCH[1]}:${BASH_REMATCH[2]}: warning: "; sub=${BASH_REMATCH[3]}
        grep -F -- "$prefix" "$work/$name.stderr" | grep -qF -- "$sub" || { problem="no \"$prefix…$sub…\" on stderr"; break; }
        if [ -f "$work/$name.out" ]; then
            grep -F -- "$prefix" "$work/$name.out" | grep -qF -- "$sub" || problem="the listing does not repeat \"$prefix…$sub…\""
        fi
    done < <(sed -n 's/^\$ warn: //p' "$deck")
    if [ -z "$problem" ]; then echo "PASS $name"; pass=$((pass + 1)); else echo "FAIL $name: $problem"; fail=$((fail + 1)); fi
done
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
