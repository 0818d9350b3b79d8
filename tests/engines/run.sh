#!/usr/bin/env bash
# The campaign executor tests that start real engines (sshd, a Slurm cluster):
# make test-engines, called by .ci/run. Ends with "N passed, N failed".
set -u
cd "$(dirname "$0")/../.."
export BUILD=${BUILD:-build}
export TT_BIN="$PWD/$BUILD"
pass=0; fail=0
for t in tests/engines/campaign_*.sh; do
    out=$(bash "$t" 2>&1)
    p=$(echo "$out" | grep -c '^PASS' || true)
    f=$(echo "$out" | grep -c '^FAIL' || true)
    pass=$((pass + p)); fail=$((fail + f))
    echo "$(basename "$t"): $p passed, $f failed"
    echo "$out" | grep -E '^(FAIL|SKIP)' | head -20
done
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
